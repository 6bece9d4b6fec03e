// Per-seed report of the shipped planning scenes (tests/planner/scenes.hpp): path vertices, edge
// lengths, executed durations of stop-and-go, the heuristic and the optimized velocity vectors,
// planning / simplification / parameterization times, the duration lower bound, collision checks.
// Usage: plan_report [SEEDS] [SCENE...] (scenes 0 arm, 1 base, 2 drone, 3 mobile manipulator), or
// plan_report --checks (mean cost of one collision check at random configurations).
// Environment: PLAN_RANGE, PLAN_PLANNER, PLAN_LAZY (PlannerOptions range, planner, lazy_factor),
// PLAN_NO_JOINTS (straighten_joints off), OPT_SYNC (per-leg synchronization on), OPT_PASSES (optimization passes),
// PRINT_PATH.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "joint_straightening.hpp"  // execution_lower_bound (planner/src)
#include "reflexplan/planner/planner.hpp"
#include "scenes.hpp"

using namespace reflexplan;

namespace {

double sum(const std::vector<double>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0);
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

}  // namespace

// Mean cost of one CollisionWorld::check at random configurations inside the sampling bounds.
void check_costs() {
  for (int which = 0; which < 4; ++which) {
    test::Scene s = test::shipped_scene(which);
    const auto& m = *s.model;
    std::mt19937 rng(1);
    std::vector<double> q(m.dof());
    std::size_t free = 0;
    const int N = 20000;
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < N; ++k) {
      for (std::size_t j = 0; j < m.dof(); ++j) {
        double lo = std::isfinite(m.limits()[j].lower) ? m.limits()[j].lower : -3.14159;
        double hi = std::isfinite(m.limits()[j].upper) ? m.limits()[j].upper : 3.14159;
        if (!s.bounds.empty() && std::isfinite(m.limits()[j].lower)) lo = s.bounds[j].lower, hi = s.bounds[j].upper;
        q[j] = std::uniform_real_distribution<double>(lo, hi)(rng);
      }
      free += s.world->check(q).collision() ? 0 : 1;
    }
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%s: %.2f us per check, %.0f%% free\n", s.name.c_str(), 1e6 * dt / N, 100.0 * free / N);
  }
}

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "--checks") {
    check_costs();
    return 0;
  }
  const int seeds = argc > 1 ? std::atoi(argv[1]) : 20;
  std::vector<int> scenes;
  for (int i = 2; i < argc; ++i) scenes.push_back(std::atoi(argv[i]));
  if (scenes.empty()) scenes = {0, 1, 2, 3};
  using Clock = std::chrono::steady_clock;
  for (int which : scenes) {
    test::Scene s = test::shipped_scene(which);
    planner::Planner p(*s.world);
    const planner::Limits limits = planner::limits_from(s.model->limits());
    planner::VelocityOptions stop, heur, opt;
    stop.enabled = false;
    heur.optimize = false;
    if (std::getenv("OPT_SYNC")) opt.per_leg_synchronization = true;
    if (const char* r = std::getenv("OPT_PASSES")) opt.optimization_passes = static_cast<unsigned>(std::atoi(r));
    std::vector<double> d_stop, d_opt, r_lb, t_cpu, r_heur, r_opt, t_plan, t_simp, t_par_h, t_par_o, verts;
    std::printf("== %s\n", s.name.c_str());
    for (int seed = 1; seed <= seeds; ++seed) {
      planner::PlannerOptions o;
      o.seed = static_cast<std::uint32_t>(seed);
      o.bounds = s.bounds;
      o.time_budget = 10.0;
      if (const char* r = std::getenv("PLAN_RANGE")) o.range = std::atof(r);
      if (const char* r = std::getenv("PLAN_PLANNER")) o.planner = r;
      if (const char* r = std::getenv("PLAN_LAZY")) o.lazy_factor = static_cast<unsigned>(std::atoi(r));
      if (std::getenv("PLAN_NO_JOINTS")) o.straighten_joints = false;
      std::vector<std::vector<double>> path;
      const std::size_t checks0 = s.world->check_count();
      const auto c0 = std::clock();
      const auto geo = p.plan_path(s.start, s.goal, o, path);
      if (!geo.ok()) {
        std::printf("seed %d: %s\n", seed, geo.message.c_str());
        continue;
      }
      const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
      const std::size_t checks = s.world->check_count() - checks0;
      t_cpu.push_back(cpu);
      const auto a = planner::parameterize(*s.world, {s.start, {}, {}}, path, limits, stop);
      const auto t1 = Clock::now();
      const auto b = planner::parameterize(*s.world, {s.start, {}, {}}, path, limits, heur);
      const auto t2 = Clock::now();
      const auto c = planner::parameterize(*s.world, {s.start, {}, {}}, path, limits, opt);
      const auto t3 = Clock::now();
      if (!a.ok() || !b.ok() || !c.ok()) {
        std::printf("seed %d: parameterization failed\n", seed);
        continue;
      }
      const double ta = sum(a.leg_durations), tb = sum(b.leg_durations), tc = sum(c.leg_durations);
      d_stop.push_back(ta);
      d_opt.push_back(tc);
      r_heur.push_back(tb / ta);
      r_opt.push_back(tc / ta);
      const double lb = planner::detail::execution_lower_bound(path, limits);
      r_lb.push_back(lb / ta);
      t_plan.push_back(geo.plan.planning_time);
      t_simp.push_back(geo.plan.simplification_time);
      t_par_h.push_back(std::chrono::duration<double>(t2 - t1).count());
      t_par_o.push_back(std::chrono::duration<double>(t3 - t2).count());
      verts.push_back(static_cast<double>(path.size()));
      if (std::getenv("PRINT_PATH"))
        for (const auto& v : path) {
          std::printf("   q =");
          for (double x : v) std::printf(" %7.3f", x);
          std::printf("\n");
        }
      std::string edges;
      for (std::size_t k = 1; k < path.size(); ++k) {
        double l = 0;
        for (std::size_t j = 0; j < path[k].size(); ++j)
          l += (path[k][j] - path[k - 1][j]) * (path[k][j] - path[k - 1][j]);
        edges += " " + std::to_string(std::sqrt(l)).substr(0, 5);
      }
      std::printf(
          "seed %2d: %zu vertices, edges [%s ], bound %.3f, stop-and-go %.3f s, heuristic %.3f (%.3f), optimized %.3f "
          "(%.3f), "
          "retry %zu plan %.1f ms simp %.1f ms (cpu %.1f ms, %zu checks) par %.1f/%.1f ms, otg %zu, sweeps %zu\n",
          seed, path.size(), edges.c_str(), lb / ta, ta, tb, tb / ta, tc, tc / ta, geo.plan.lazy_retries,
          1e3 * geo.plan.planning_time, 1e3 * geo.plan.simplification_time, 1e3 * cpu, checks,
          1e3 * std::chrono::duration<double>(t2 - t1).count(), 1e3 * std::chrono::duration<double>(t3 - t2).count(),
          c.otg_calculations, c.sweeps);
    }
    std::vector<double> t_total(t_plan.size());
    for (std::size_t i = 0; i < t_plan.size(); ++i) t_total[i] = t_plan[i] + t_simp[i];
    std::printf(
        "-- %s: bound %.3f, ratio heuristic %.3f, optimized %.3f (worst %.3f); mean duration stop-and-go %.3f s, "
        "optimized %.3f s; vertices %.1f; planning median %.1f ms (worst %.1f), simplification %.1f ms, "
        "planning+simplification median %.1f ms, plan+simplify cpu median %.1f ms, parameterization heuristic "
        "%.1f ms, optimized %.1f ms\n",
        s.name.c_str(), sum(r_lb) / r_lb.size(), sum(r_heur) / r_heur.size(), sum(r_opt) / r_opt.size(),
        *std::max_element(r_opt.begin(), r_opt.end()), sum(d_stop) / d_stop.size(), sum(d_opt) / d_opt.size(),
        sum(verts) / verts.size(), 1e3 * median(t_plan), 1e3 * *std::max_element(t_plan.begin(), t_plan.end()),
        1e3 * median(t_simp), 1e3 * median(t_total), 1e3 * median(t_cpu), 1e3 * median(t_par_h), 1e3 * median(t_par_o));
  }
}
