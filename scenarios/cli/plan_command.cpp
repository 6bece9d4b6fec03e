// `reflexplan plan SCENARIO`: load a scenario file, plan, print a summary, write the outcome as
// JSON and optionally the executed trajectory as CSV / SVG.
#include <cmath>
#include <fstream>
#include <iostream>
#include <string>

#include "commands.hpp"
#include "reflexplan/planner/json.hpp"
#include "reflexplan/planner/planner.hpp"
#include "reflexplan/scenarios/plan_output.hpp"
#include "reflexplan/scenarios/scenario.hpp"

namespace reflexplan::cli {

namespace {

bool write_text(const std::string& file, const std::string& text, const char* what) {
  std::ofstream out(file);
  out << text;
  out.close();
  if (!out) {
    std::cerr << "reflexplan plan: cannot write " << what << " '" << file << "'\n";
    return false;
  }
  return true;
}

}  // namespace

int run_plan(const PlanArgs& args) {
  using namespace reflexplan::scenarios;
  std::ostream& report = args.json == "-" ? std::cerr : std::cout;
  Scenario scenario;
  try {
    scenario = load_scenario(args.scenario);
  } catch (const ScenarioError& e) {
    std::cerr << "reflexplan plan: bad scenario: " << e.what() << '\n';
    return kPlanBadInput;
  }
  planner::PlannerOptions options = scenario.planner;
  if (!args.planner.empty()) {
    const auto& names = planner::planner_names();
    if (std::find(names.begin(), names.end(), args.planner) == names.end()) {
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      std::cerr << "reflexplan plan: --planner: unknown planner '" << args.planner << "' (known: " << list << ")\n";
      return kPlanBadInput;
    }
    options.planner = args.planner;
  }
  if (args.seed != 0) {
    if (args.seed > 0xffffffffu) {
      std::cerr << "reflexplan plan: --seed must be at most 4294967295\n";
      return kPlanBadInput;
    }
    options.seed = static_cast<std::uint32_t>(args.seed);
  }
  if (args.time_budget > 0.0) options.time_budget = args.time_budget;
  if ((!args.csv.empty() || !args.plot.empty()) && !(args.sample_dt > 0.0 && std::isfinite(args.sample_dt))) {
    std::cerr << "reflexplan plan: --sample must be > 0 s\n";
    return kPlanBadInput;
  }

  auto world = make_world(scenario);
  planner::Planner planner(*world);
  const planner::PlanOutcome outcome = planner.plan(scenario.start, scenario.goal, options);
  report << plan_summary(scenario, options, outcome);

  int code = kPlanOk;
  if (!outcome.ok()) {
    std::cerr << "reflexplan plan: " << planner::to_string(outcome.error) << ": " << outcome.message << '\n';
    code = outcome.error == planner::PlanError::invalid_input ? kPlanBadInput : kPlanFailed;
  }
  const std::string json = planner::plan_to_json(outcome);
  if (args.json == "-") {
    std::cout << json << '\n';
  } else if (!args.json.empty()) {
    if (!write_text(args.json, json + "\n", "JSON file")) return kPlanBadInput;
    report << "wrote       " << args.json << '\n';
  }
  if (!outcome.ok() || (args.csv.empty() && args.plot.empty())) return code;

  Samples samples;
  try {
    samples = sample_execution(outcome.plan, args.sample_dt);
  } catch (const std::exception& e) {
    std::cerr << "reflexplan plan: --sample: " << e.what() << '\n';
    return kPlanBadInput;
  }
  if (!args.csv.empty()) {
    std::ofstream out(args.csv);
    write_execution_csv(out, samples, outcome.plan.joint_names);
    out.close();
    if (!out) {
      std::cerr << "reflexplan plan: cannot write CSV file '" << args.csv << "'\n";
      return kPlanBadInput;
    }
    report << "wrote       " << args.csv << " (" << samples.size() << " samples every " << args.sample_dt << " s)\n";
  }
  if (!args.plot.empty()) {
    std::ofstream out(args.plot);
    PlotOptions po;
    po.title = scenario.name + ": executed trajectory (" + options.planner + ", seed " + std::to_string(options.seed) +
               "), milestones as vertical lines";
    po.labels = outcome.plan.joint_names;
    write_svg(out, samples, po);
    out.close();
    if (!out) {
      std::cerr << "reflexplan plan: cannot write plot file '" << args.plot << "'\n";
      return kPlanBadInput;
    }
    report << "wrote       " << args.plot << '\n';
  }
  return code;
}

}  // namespace reflexplan::cli
