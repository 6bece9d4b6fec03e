// Planner benchmarks on the shipped scenes (tests/planner/scenes.hpp):
//  - BM_Plan/<scene>: the whole Planner::plan (RRTConnect, seeds 1..N cycling), with counters for
//    the median OMPL solve ("solve"), simplification incl. the certification of the final edges
//    ("simplify"), their sum per plan ("planning" = what the docs call planning time: median and
//    worst) and the parameterization (velocity optimization + validated OTG legs), plus the count
//    of lazy-check fallbacks.
//  - BM_VelocityVsStopAndGo/<scene>: on the same OMPL path per seed, the executed OTG duration with
//    milestone velocity vectors divided by the stop-and-go duration (zero velocity at every
//    milestone, phase synchronized). Counters: "ratio" = optimized velocities (the default), mean
//    over seeds, "ratio_worst" = largest; "ratio_heuristic" = the heuristic alone (optimize off);
//    "bound" = mean of a lower bound on any execution through the same vertices (each DOF stops
//    where its coordinate sequence reverses; the largest per-DOF sum of time-optimal rest-to-rest
//    durations over its monotone runs) divided by stop-and-go.
// Environment: PLAN_NO_JOINTS turns PlannerOptions::straighten_joints off (before/after figures).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <numeric>
#include <vector>

#include "joint_straightening.hpp"  // execution_lower_bound (planner/src)
#include "reflexplan/planner/planner.hpp"
#include "scenes.hpp"

namespace {

using namespace reflexplan;

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

void BM_Plan(benchmark::State& state) {
  test::Scene s = test::shipped_scene(static_cast<int>(state.range(0)));
  planner::Planner p(*s.world);
  std::vector<double> plan_t, simp_t, total_t, par_t;
  std::uint32_t seed = 1;
  std::size_t failures = 0, fallbacks = 0;
  for (auto _ : state) {
    planner::PlannerOptions o;
    o.seed = seed++;
    o.bounds = s.bounds;
    o.time_budget = 10.0;
    o.straighten_joints = !std::getenv("PLAN_NO_JOINTS");
    const auto out = p.plan({s.start, {}, {}}, s.goal, o);
    if (!out.ok()) {
      ++failures;
      continue;
    }
    plan_t.push_back(out.plan.planning_time);
    simp_t.push_back(out.plan.simplification_time);
    total_t.push_back(out.plan.planning_time + out.plan.simplification_time);
    par_t.push_back(out.plan.parameterization_time);
    fallbacks += out.plan.lazy_retries > 0 ? 1 : 0;
  }
  state.SetLabel(s.name);
  state.counters["solve_ms_median"] = 1e3 * median(plan_t);
  state.counters["simplify_ms_median"] = 1e3 * median(simp_t);
  state.counters["planning_ms_median"] = 1e3 * median(total_t);
  state.counters["planning_ms_worst"] = total_t.empty() ? 0.0 : 1e3 * *std::max_element(total_t.begin(), total_t.end());
  state.counters["parameterize_ms_median"] = 1e3 * median(par_t);
  state.counters["lazy_fallbacks"] = static_cast<double>(fallbacks);
  state.counters["failures"] = static_cast<double>(failures);
}

void BM_VelocityVsStopAndGo(benchmark::State& state) {
  test::Scene s = test::shipped_scene(static_cast<int>(state.range(0)));
  planner::Planner p(*s.world);
  const planner::Limits limits = planner::limits_from(s.model->limits());
  planner::VelocityOptions stop, heuristic;
  stop.enabled = false;
  heuristic.optimize = false;
  std::vector<double> ratios, ratios_heuristic, bounds;
  std::uint32_t seed = 1;
  for (auto _ : state) {
    planner::PlannerOptions o;
    o.seed = seed++;
    o.bounds = s.bounds;
    o.time_budget = 10.0;
    o.straighten_joints = !std::getenv("PLAN_NO_JOINTS");
    std::vector<std::vector<double>> path;
    if (!p.plan_path(s.start, s.goal, o, path).ok()) continue;
    const auto with = planner::parameterize(*s.world, {s.start, {}, {}}, path, limits);
    const auto heur = planner::parameterize(*s.world, {s.start, {}, {}}, path, limits, heuristic);
    const auto without = planner::parameterize(*s.world, {s.start, {}, {}}, path, limits, stop);
    if (!with.ok() || !heur.ok() || !without.ok()) continue;
    const double a = std::accumulate(with.leg_durations.begin(), with.leg_durations.end(), 0.0);
    const double h = std::accumulate(heur.leg_durations.begin(), heur.leg_durations.end(), 0.0);
    const double b = std::accumulate(without.leg_durations.begin(), without.leg_durations.end(), 0.0);
    ratios.push_back(a / b);
    ratios_heuristic.push_back(h / b);
    bounds.push_back(planner::detail::execution_lower_bound(path, limits) / b);
  }
  state.SetLabel(s.name);
  state.counters["ratio"] = ratios.empty() ? 0.0 : std::accumulate(ratios.begin(), ratios.end(), 0.0) / ratios.size();
  state.counters["ratio_worst"] = ratios.empty() ? 0.0 : *std::max_element(ratios.begin(), ratios.end());
  state.counters["ratio_heuristic"] =
      ratios.empty() ? 0.0 : std::accumulate(ratios_heuristic.begin(), ratios_heuristic.end(), 0.0) / ratios.size();
  state.counters["bound"] = ratios.empty() ? 0.0 : std::accumulate(bounds.begin(), bounds.end(), 0.0) / ratios.size();
  state.counters["paths"] = static_cast<double>(ratios.size());
}

}  // namespace

BENCHMARK(BM_Plan)->DenseRange(0, 3)->Iterations(20)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_VelocityVsStopAndGo)->DenseRange(0, 3)->Iterations(20)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
