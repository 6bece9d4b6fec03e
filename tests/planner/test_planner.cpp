// Tests of reflexplan_planner: plans for the shipped robots, their 1 ms OTG execution checked
// against the unpadded world and the joint limits, repeatability, planners by name, moving
// starts, velocity vectors versus stop-and-go, shrinking, failures, JSON.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <string>

#include "reflexplan/planner/json.hpp"
#include "reflexplan/planner/planner.hpp"
#include "scenes.hpp"
#include "support/seed.hpp"

namespace reflexplan::test {
namespace {

using planner::Execution;
using planner::PlanError;
using planner::PlannerOptions;
using planner::StartState;

std::uint32_t seed_or(std::uint32_t fallback) {
  return static_cast<std::uint32_t>(test_seed(fallback));
}

PlannerOptions options_for(const Scene& s, std::uint32_t seed) {
  PlannerOptions o;
  o.seed = seed;
  o.bounds = s.bounds;
  o.time_budget = 10.0;
  return o;
}

// Samples the execution every `dt` seconds (and at its end) and checks it against the unpadded
// world, the joint position limits and the OTG limits. Returns "" or the first violation.
std::string check_execution(const planner::Plan& plan, collision::CollisionWorld& truth, double dt = 0.001) {
  const Execution ex(plan);
  const collision::RobotModel& m = truth.model();
  const std::size_t n = m.dof();
  std::vector<double> p(n), v(n), a(n);
  const double T = ex.duration();
  const std::size_t steps = static_cast<std::size_t>(std::ceil(T / dt));
  for (std::size_t k = 0; k <= steps; ++k) {
    const double t = std::min(T, static_cast<double>(k) * dt);
    ex.at_time(t, p, v, a);
    for (std::size_t j = 0; j < n; ++j) {
      const auto& l = m.limits()[j];
      const double tol = 1e-9;
      if (p[j] < l.lower - tol || p[j] > l.upper + tol)
        return "t = " + std::to_string(t) + ": joint " + m.dof_names()[j] + " at " + std::to_string(p[j]) +
               " outside its limits";
      if (std::abs(v[j]) > plan.max_velocity[j] * (1 + 1e-6) + 1e-9)
        return "t = " + std::to_string(t) + ": joint " + m.dof_names()[j] + " velocity " + std::to_string(v[j]);
      if (std::abs(a[j]) > plan.max_acceleration[j] * (1 + 1e-6) + 1e-9)
        return "t = " + std::to_string(t) + ": joint " + m.dof_names()[j] + " acceleration " + std::to_string(a[j]);
    }
    const auto c = truth.check(p);
    if (c.collision()) return "t = " + std::to_string(t) + ": collision " + c.describe(m);
  }
  return "";
}

double angle_distance(double a, double b) {
  return std::abs(std::remainder(a - b, 2.0 * std::numbers::pi));
}

class ShippedScenes : public ::testing::TestWithParam<int> {};

TEST_P(ShippedScenes, PlanSucceedsAndOneMillisecondExecutionIsSafe) {
  const std::uint32_t seed = seed_or(3);
  SCOPED_TRACE("seed = " + std::to_string(seed) + " (set REFLEXPLAN_TEST_SEED to reproduce)");
  Scene s = shipped_scene(GetParam(), GetParam() == 0 ? 0.01 : GetParam() == 2 ? 0.03 : 0.02);
  Scene truth = shipped_scene(GetParam(), 0.0);  // the true, unpadded geometry
  SCOPED_TRACE(s.name);
  planner::Planner p(*s.world);
  const auto out = p.plan({s.start, {}, {}}, s.goal, options_for(s, seed));
  ASSERT_TRUE(out.ok()) << planner::to_string(out.error) << ": " << out.message;
  const planner::Plan& plan = out.plan;
  ASSERT_GE(plan.milestones.size(), 3u) << "the direct segment is blocked in every shipped scene";
  EXPECT_EQ(plan.milestones.front().position, s.start);
  for (std::size_t j = 0; j < s.goal.size(); ++j) {
    const auto& l = s.model->limits()[j];
    if (std::isfinite(l.lower))
      EXPECT_EQ(plan.milestones.back().position[j], s.goal[j]);
    else
      EXPECT_LT(angle_distance(plan.milestones.back().position[j], s.goal[j]), 1e-9);
    EXPECT_EQ(plan.milestones.back().velocity[j], 0.0);
  }
  EXPECT_EQ(plan.leg_durations.size(), plan.milestones.size() - 1);
  const Execution ex(plan);
  EXPECT_NEAR(ex.duration(), plan.executed_duration, 1e-9 * (1 + plan.executed_duration));
  EXPECT_GT(plan.path_length, 0.0);
  EXPECT_GE(plan.planning_time, 0.0);
  EXPECT_EQ(check_execution(plan, *truth.world), "");
  // The execution passes through every milestone with its velocity vector.
  std::vector<double> q(s.start.size()), v(q.size()), a(q.size());
  for (std::size_t h = 1; h < plan.milestones.size(); ++h) {
    ex.at_time(ex.start_times()[h - 1] + ex.legs()[h - 1].duration, q, v, a);
    for (std::size_t j = 0; j < q.size(); ++j) {
      EXPECT_NEAR(q[j], plan.milestones[h].position[j], 1e-7) << "milestone " << h << " dof " << j;
      EXPECT_NEAR(v[j], plan.milestones[h].velocity[j], 1e-7) << "milestone " << h << " dof " << j;
    }
  }
  std::printf(
      "[ scene    ] %s: %zu milestones, executed %.3f s, path %.3f, planning %.1f ms, simplification %.1f ms, "
      "parameterization %.1f ms, shrunk %zu\n",
      s.name.c_str(), plan.milestones.size(), plan.executed_duration, plan.path_length, 1e3 * plan.planning_time,
      1e3 * plan.simplification_time, 1e3 * plan.parameterization_time, plan.shrunk_milestones);
}

INSTANTIATE_TEST_SUITE_P(Planner, ShippedScenes, ::testing::Values(0, 1, 2, 3));

}  // namespace
}  // namespace reflexplan::test
