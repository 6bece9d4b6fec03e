// reflexplan: command-line entry point.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "commands.hpp"

int main(int argc, char** argv) {
  using namespace reflexplan::cli;
  CLI::App app{"reflexplan: planning-to-reflex pipeline (on-line trajectory generation, planning, reflexes)"};
  app.require_subcommand(1);

  OtgArgs otg;
  CLI::App* otg_cmd = app.add_subcommand(
      "otg", "Solve OTG problems given as JSON lines (FILE or stdin); one result line per problem, same order");
  otg_cmd->add_option("FILE", otg.file, "input file with one JSON problem per line (default: stdin)");
  otg_cmd->add_flag("--time", otg.time, "add calc_us, the calculate time in microseconds");
  otg_cmd->add_option("--sample", otg.sample_dt, "sampling interval DT in s for --csv / --plot (default 0.001)")
      ->check(CLI::PositiveNumber);
  otg_cmd->add_option("--csv", otg.csv, "write t, p, v, a, j per DOF sampled every DT (single problem)");
  otg_cmd->add_option("--plot", otg.plot,
                      "write an SVG figure: position, velocity, acceleration, jerk (single problem)");
  otg_cmd->add_option("--switch-at", otg.switch_at,
                      "switch instant in s (or 'reached': when the previous target is reached); repeatable, "
                      "paired with --switch-target; the motion is then run through the per-cycle generator with "
                      "cycle DT");
  otg_cmd->add_option("--switch-target", otg.switch_target,
                      "JSON object of input keys to replace at the matching --switch-at, e.g. "
                      "'{\"target_position\":[0.8,0.6],\"target_velocity\":[0.1,0.1]}'");

  SoakArgs soak;
  CLI::App* soak_cmd =
      app.add_subcommand("otg-soak",
                         "Run N random OTG problems on all cores through every property check; failing "
                         "problems are printed as JSON lines with a \"failure\" key");
  soak_cmd->add_option("N", soak.count, "number of problems")->required();
  soak_cmd->add_option("--seed", soak.seed, "seed (problem i of seed S is reproducible)");
  soak_cmd->add_option("--threads", soak.threads, "worker threads (default: all cores)");
  soak_cmd->add_option("--family", soak.family, "all | ruckig | book | edge")
      ->check(CLI::IsMember({"all", "ruckig", "book", "edge"}));
  soak_cmd->add_flag("--strict", soak.strict, "also require recalculated trajectories to coincide with the first");
  soak_cmd->add_option("--max-reported", soak.max_reported, "print at most this many failures (default 100)");

  PlanArgs plan;
  CLI::App* plan_cmd = app.add_subcommand(
      "plan",
      "Plan a scenario file (YAML, docs/scenarios.md): print a summary, write the plan as JSON; exit 2 for a "
      "bad scenario or option, 3 when planning fails");
  plan_cmd->add_option("SCENARIO", plan.scenario, "scenario file")->required();
  plan_cmd->add_option("--json", plan.json, "write the outcome as JSON (plan_to_json) to FILE, '-' for stdout");
  plan_cmd->add_option("--planner", plan.planner, "override planner.name (e.g. RRTConnect, BITstar)");
  plan_cmd->add_option("--seed", plan.seed, "override planner.seed (> 0)");
  plan_cmd->add_option("--time-budget", plan.time_budget, "override planner.time_budget in s (> 0)");
  plan_cmd->add_option("--csv", plan.csv,
                       "write the executed trajectory sampled every DT: t, then p, v, a, j per joint");
  plan_cmd->add_option("--plot", plan.plot, "write an SVG figure of the executed trajectory (milestones as lines)");
  plan_cmd->add_option("--sample", plan.sample_dt, "sampling interval DT in s for --csv / --plot (default 0.01)");

  CLI11_PARSE(app, argc, argv);
  try {
    if (otg_cmd->parsed()) return run_otg(otg);
    if (soak_cmd->parsed()) return run_soak(soak);
    if (plan_cmd->parsed()) {
      if (plan_cmd->count("--seed") && plan.seed == 0) {
        std::cerr << "reflexplan plan: --seed must be > 0\n";
        return kPlanBadInput;
      }
      if (plan_cmd->count("--time-budget") && !(plan.time_budget > 0.0)) {
        std::cerr << "reflexplan plan: --time-budget must be > 0 s\n";
        return kPlanBadInput;
      }
      return run_plan(plan);
    }
  } catch (const std::exception& e) {
    std::cerr << "reflexplan: " << e.what() << '\n';
    return 2;
  }
  return 2;
}
