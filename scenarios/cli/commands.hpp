#pragma once
// The subcommands of the `reflexplan` CLI.

#include <cstdint>
#include <string>
#include <vector>

namespace reflexplan::cli {

struct OtgArgs {
  std::string file;                        ///< "" or "-": stdin
  bool time = false;                       ///< add calc_us
  double sample_dt = 0.0;                  ///< s; 0: 1 ms
  std::string csv, plot;                   ///< single-problem outputs
  std::vector<std::string> switch_at;      ///< seconds, or "reached"
  std::vector<std::string> switch_target;  ///< JSON objects of keys to override
};

struct SoakArgs {
  std::uint64_t count = 0;
  std::uint64_t seed = 1;
  unsigned threads = 0;        ///< 0: all cores
  std::string family = "all";  ///< all | ruckig | book | edge
  bool strict = false;         ///< strict consistency (fresh trajectory equals the old one)
  std::uint64_t max_reported = 100;
};

struct PlanArgs {
  std::string scenario;      ///< scenario file (YAML)
  std::string json;          ///< "" none, "-" stdout (the summary then goes to stderr)
  std::string planner;       ///< override, "" = the scenario's
  std::uint64_t seed = 0;    ///< override, 0 = the scenario's
  double time_budget = 0.0;  ///< override (s), 0 = the scenario's
  std::string csv, plot;     ///< executed trajectory sampled every sample_dt
  double sample_dt = 0.01;   ///< s
};

/// Exit codes of `reflexplan plan`.
enum PlanExit { kPlanOk = 0, kPlanBadInput = 2, kPlanFailed = 3 };

int run_otg(const OtgArgs& args);
int run_plan(const PlanArgs& args);
int run_soak(const SoakArgs& args);

}  // namespace reflexplan::cli
