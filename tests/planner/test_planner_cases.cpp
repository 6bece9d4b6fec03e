// Planner cases: repeatability, planners by name, moving starts, the yaw seam, velocity vectors
// versus stop-and-go, velocity shrinking, each failure, JSON.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include "joint_straightening.hpp"
#include "reflexplan/otg/otg.hpp"
#include "reflexplan/planner/json.hpp"
#include "reflexplan/planner/planner.hpp"
#include "scenes.hpp"
#include "support/seed.hpp"

namespace reflexplan::test {
namespace {

using planner::Execution;
using planner::PlanError;
using planner::PlannerOptions;

std::uint32_t env_seed(std::uint32_t fallback) {
  return static_cast<std::uint32_t>(test_seed(std::uint64_t{fallback}));
}

PlannerOptions options_for(const Scene& s, std::uint32_t seed) {
  PlannerOptions o;
  o.seed = seed;
  o.bounds = s.bounds;
  o.time_budget = 10.0;
  return o;
}

bool same_milestones(const planner::Plan& a, const planner::Plan& b) {
  if (a.milestones.size() != b.milestones.size()) return false;
  for (std::size_t i = 0; i < a.milestones.size(); ++i)
    if (a.milestones[i].position != b.milestones[i].position || a.milestones[i].velocity != b.milestones[i].velocity)
      return false;
  return true;
}

// Collision check of the execution at 1 ms against a world (used with unpadded geometry).
std::string first_collision(const planner::Plan& plan, collision::CollisionWorld& truth) {
  const Execution ex(plan);
  std::vector<double> p(plan.start.position.size()), v(p.size()), a(p.size());
  for (double t = 0.0;; t += 0.001) {
    ex.at_time(std::min(t, ex.duration()), p, v, a);
    if (const auto c = truth.check(p); c.collision()) return std::to_string(t) + " s: " + c.describe(truth.model());
    if (t >= ex.duration()) return "";
  }
}

TEST(Planner, SameSeedSamePlanAndSeedsMatter) {
  const std::uint32_t seed = env_seed(11);
  SCOPED_TRACE("seed = " + std::to_string(seed) + " (set REFLEXPLAN_TEST_SEED to reproduce)");
  Scene s = base_through_room();
  planner::Planner p(*s.world);
  const auto a = p.plan({s.start, {}, {}}, s.goal, options_for(s, seed));
  const auto b = p.plan({s.start, {}, {}}, s.goal, options_for(s, seed));
  ASSERT_TRUE(a.ok() && b.ok()) << a.message << b.message;
  EXPECT_TRUE(same_milestones(a.plan, b.plan));
  EXPECT_EQ(a.plan.leg_durations, b.plan.leg_durations);
  // A second planner instance on a fresh world of the same scene gives the same plan too.
  Scene s2 = base_through_room();
  planner::Planner p2(*s2.world);
  const auto c = p2.plan({s2.start, {}, {}}, s2.goal, options_for(s2, seed));
  ASSERT_TRUE(c.ok()) << c.message;
  EXPECT_TRUE(same_milestones(a.plan, c.plan));
  // Different seeds explore differently: not all of four seeds give the same path.
  bool any_different = false;
  for (std::uint32_t k = 1; k <= 4 && !any_different; ++k) {
    const auto d = p.plan({s.start, {}, {}}, s.goal, options_for(s, seed + k));
    ASSERT_TRUE(d.ok()) << d.message;
    any_different = !same_milestones(a.plan, d.plan);
  }
  EXPECT_TRUE(any_different);
}

TEST(Planner, EveryNamedPlannerSolvesTheDroneScene) {
  const std::uint32_t seed = env_seed(5);
  SCOPED_TRACE("seed = " + std::to_string(seed));
  Scene s = drone_in_geb079();
  Scene truth = drone_in_geb079(0.0);
  planner::Planner p(*s.world);
  for (const std::string& name : planner::planner_names()) {
    SCOPED_TRACE(name);
    PlannerOptions o = options_for(s, seed);
    o.planner = name;
    const auto out = p.plan({s.start, {}, {}}, s.goal, o);
    ASSERT_TRUE(out.ok()) << planner::to_string(out.error) << ": " << out.message;
    EXPECT_EQ(out.plan.planner, name);
    std::printf("[ planner  ] %-16s planning %.1f ms, %zu milestones, executed %.3f s\n", name.c_str(),
                1e3 * out.plan.planning_time, out.plan.milestones.size(), out.plan.executed_duration);
    EXPECT_EQ(first_collision(out.plan, *truth.world), "");
  }
}

TEST(Planner, OptimizingPlannerWithFullBudgetIsNoLongerThanFirstSolution) {
  Scene s = base_through_room();
  planner::Planner p(*s.world);
  PlannerOptions o = options_for(s, env_seed(2));
  o.planner = "RRTstar";
  o.simplify = false;
  o.optimize_path_length = true;
  const auto first = p.plan({s.start, {}, {}}, s.goal, o);
  o.stop_at_first_solution = false;
  o.time_budget = 0.5;
  const auto refined = p.plan({s.start, {}, {}}, s.goal, o);
  ASSERT_TRUE(first.ok() && refined.ok()) << first.message << refined.message;
  EXPECT_GE(refined.plan.planning_time, 0.45);
  EXPECT_LE(refined.plan.path_length, first.plan.path_length + 1e-9);
}

TEST(Planner, MovingStartContinuesFromItsStateOfMotion) {
  Scene s = base_through_room();
  Scene truth = base_through_room(0.0);
  planner::Planner p(*s.world);
  planner::StartState start{s.start, {0.8, 0.3, 0.5}, {0.4, -0.2, 0.0}};
  const auto out = p.plan(start, s.goal, options_for(s, env_seed(4)));
  ASSERT_TRUE(out.ok()) << out.message;
  const Execution ex(out.plan);
  std::vector<double> q(3), v(3), a(3);
  ex.at_time(0.0, q, v, a);
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_DOUBLE_EQ(q[j], start.position[j]);
    EXPECT_DOUBLE_EQ(v[j], start.velocity[j]);
    EXPECT_DOUBLE_EQ(a[j], start.acceleration[j]);
  }
  EXPECT_EQ(out.plan.milestones[0].velocity, start.velocity);
  EXPECT_EQ(first_collision(out.plan, *truth.world), "");
}

TEST(Planner, MovingStartThatCannotStopIsRejected) {
  Scene s = base_through_room();
  planner::Planner p(*s.world);
  // 0.6 m from the west wall, driving into it at 1 m/s: braking needs about 0.7 m.
  planner::StartState start{{0.65, 4.0, 0.0}, {-1.0, 0.0, 0.0}, {}};
  const auto out = p.plan(start, s.goal, options_for(s, 1));
  EXPECT_EQ(out.error, PlanError::start_motion_unsafe) << out.message;
  EXPECT_NE(out.message.find("base_link"), std::string::npos) << out.message;
}

TEST(Planner, YawTakesTheShortWayAcrossTheSeam) {
  auto model = load_robot("base.urdf");
  collision::CollisionWorld world(model, padded(0.02));
  planner::Planner p(world);
  const auto out = p.plan({{0.0, 0.0, 3.0}, {}, {}}, std::vector<double>{1.0, 0.0, -3.0});
  ASSERT_TRUE(out.ok()) << out.message;
  const double yaw = out.plan.milestones.back().position[2];
  EXPECT_NEAR(yaw, 3.0 + (2.0 * std::numbers::pi - 6.0), 1e-12);  // +0.283 rad through pi, not -6 rad
  EXPECT_EQ(out.plan.milestones.size(), 2u);
}

// Velocity vectors make the same path faster than stop-and-go (zero velocity, phase sync), and
// stop-and-go moves exactly on the straight edges.
TEST(Planner, VelocityVectorsBeatStopAndGoOnTheSamePath) {
  Scene s = base_through_room();
  planner::Planner p(*s.world);
  std::vector<std::vector<double>> path;
  const auto geo = p.plan_path(s.start, s.goal, options_for(s, env_seed(9)), path);
  ASSERT_TRUE(geo.ok()) << geo.message;
  ASSERT_GE(path.size(), 3u);
  const auto limits = planner::limits_from(s.model->limits());
  planner::VelocityOptions stop;
  stop.enabled = false;
  const auto with = planner::parameterize(*s.world, {s.start, {}, {}}, path, limits);
  const auto without = planner::parameterize(*s.world, {s.start, {}, {}}, path, limits, stop);
  ASSERT_TRUE(with.ok() && without.ok()) << with.message << without.message;
  double t_with = 0, t_without = 0;
  for (double d : with.leg_durations) t_with += d;
  for (double d : without.leg_durations) t_without += d;
  EXPECT_LT(t_with, t_without);
  std::printf("[ ratio    ] velocity vectors %.3f s / stop-and-go %.3f s = %.3f\n", t_with, t_without,
              t_with / t_without);
  for (const auto& m : without.milestones)
    for (double v : m.velocity) EXPECT_EQ(v, 0.0);
  // Stop-and-go legs lie on the edges.
  planner::Plan plan;
  plan.start = {s.start, std::vector<double>(3, 0.0), std::vector<double>(3, 0.0)};
  plan.milestones = without.milestones;
  plan.max_velocity = limits.velocity;
  plan.max_acceleration = limits.acceleration;
  plan.max_jerk = limits.jerk;
  const Execution ex(plan);
  std::vector<double> q(3), v(3), a(3);
  for (std::size_t h = 0; h < ex.legs().size(); ++h) {
    const auto& A = path[h];
    const auto& B = path[h + 1];
    for (int k = 0; k <= 50; ++k) {
      ex.at_time(ex.start_times()[h] + ex.legs()[h].duration * k / 50.0, q, v, a);
      // Cross-product style deviation from the line A-B.
      double len2 = 0, dot = 0;
      for (int j = 0; j < 3; ++j) {
        len2 += (B[j] - A[j]) * (B[j] - A[j]);
        dot += (q[j] - A[j]) * (B[j] - A[j]);
      }
      double dev2 = 0;
      for (int j = 0; j < 3; ++j) {
        const double d = q[j] - A[j] - dot / len2 * (B[j] - A[j]);
        dev2 += d * d;
      }
      EXPECT_LT(std::sqrt(dev2), 1e-6) << "leg " << h;
    }
  }
}

// A corridor turning a corner: passing the corner with a velocity vector bulges outwards, into
// the outer walls 3 cm beyond the straight edges; the corner's velocity is shrunk (down to zero if
// needed) and the result stays collision-free.
TEST(Planner, FailingMilestoneVelocitiesShrink) {
  auto model = load_robot("base.urdf");
  collision::CollisionWorld world(model, padded(0.02));
  collision::CollisionWorld truth(model, padded(0.0));
  // The base is 0.6 x 0.5 m: along edge 1 (y = 0) it spans y in [-0.25, 0.25], along edge 2
  // (x = 2) x in [1.7, 2.3].
  for (const auto& wall : {box(-0.5, -0.64, 0.5, 7.0, 0.72, 1.0), box(2.665, 2.5, 0.5, 0.67, 7.0, 1.0)}) {
    world.add_obstacle(wall);
    truth.add_obstacle(wall);
  }
  const std::vector<std::vector<double>> path = {{-3.0, 0.0, 0.0}, {2.0, 0.0, 0.0}, {2.0, 5.0, 0.0}};
  ASSERT_TRUE(world.check_segment(path[0], path[1]).collision_free);
  ASSERT_TRUE(world.check_segment(path[1], path[2]).collision_free);
  const auto limits = planner::limits_from(model->limits());
  const auto nominal = planner::nominal_velocities(path, {}, limits);
  ASSERT_GT(std::hypot(nominal[1][0], nominal[1][1]), 0.1);
  const auto r = planner::parameterize(world, {path[0], {}, {}}, path, limits);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_GE(r.shrunk_milestones, 1u);
  EXPECT_LT(std::hypot(r.milestones[1].velocity[0], r.milestones[1].velocity[1]),
            std::hypot(nominal[1][0], nominal[1][1]));
  planner::Plan plan;
  plan.start = {path[0], std::vector<double>(3, 0.0), std::vector<double>(3, 0.0)};
  plan.milestones = r.milestones;
  plan.max_velocity = limits.velocity;
  plan.max_acceleration = limits.acceleration;
  plan.max_jerk = limits.jerk;
  EXPECT_EQ(first_collision(plan, truth), "");
  // The unshrunk velocity really collides (the shrinking was needed).
  planner::Plan naive = plan;
  naive.milestones[1].velocity = nominal[1];
  EXPECT_NE(first_collision(naive, truth), "");
}

// The optimized milestone velocities (the default) never make the execution longer than the
// heuristic alone or than stop-and-go on the same path, and the plan they give is safe at 1 ms
// against the unpadded geometry.
TEST(Planner, OptimizedVelocitiesNeverSlowerThanHeuristicOrStopAndGo) {
  for (int which : {1, 0}) {
    Scene s = which == 1 ? base_through_room() : arm_over_table();
    Scene truth = which == 1 ? base_through_room(0.0) : arm_over_table(0.0);
    SCOPED_TRACE(s.name);
    planner::Planner p(*s.world);
    const auto limits = planner::limits_from(s.model->limits());
    planner::VelocityOptions heuristic, stop;
    heuristic.optimize = false;
    stop.enabled = false;
    for (std::uint32_t seed = env_seed(1); seed < env_seed(1) + 3; ++seed) {
      SCOPED_TRACE("seed = " + std::to_string(seed));
      std::vector<std::vector<double>> path;
      ASSERT_TRUE(p.plan_path(s.start, s.goal, options_for(s, seed), path).ok());
      const auto opt = planner::parameterize(*s.world, {s.start, {}, {}}, path, limits);
      const auto heu = planner::parameterize(*s.world, {s.start, {}, {}}, path, limits, heuristic);
      const auto sag = planner::parameterize(*s.world, {s.start, {}, {}}, path, limits, stop);
      ASSERT_TRUE(opt.ok() && heu.ok() && sag.ok()) << opt.message << heu.message << sag.message;
      double t_opt = 0, t_heu = 0, t_sag = 0;
      for (double d : opt.leg_durations) t_opt += d;
      for (double d : heu.leg_durations) t_heu += d;
      for (double d : sag.leg_durations) t_sag += d;
      EXPECT_LE(t_opt, t_heu * (1 + 1e-12));
      EXPECT_LE(t_opt, t_sag * (1 + 1e-12));
      std::printf("[ optimize ] %s seed %u: stop-and-go %.3f s, heuristic %.3f s, optimized %.3f s\n", s.name.c_str(),
                  seed, t_sag, t_heu, t_opt);
      ASSERT_EQ(opt.leg_synchronizations.size(), opt.leg_durations.size());
      planner::Plan plan;
      plan.start = {s.start, std::vector<double>(s.start.size(), 0.0), std::vector<double>(s.start.size(), 0.0)};
      plan.milestones = opt.milestones;
      plan.leg_synchronizations = opt.leg_synchronizations;
      plan.max_velocity = limits.velocity;
      plan.max_acceleration = limits.acceleration;
      plan.max_jerk = limits.jerk;
      const Execution ex(plan);
      for (std::size_t h = 0; h < ex.legs().size(); ++h) EXPECT_NEAR(ex.legs()[h].duration, opt.leg_durations[h], 1e-9);
      EXPECT_EQ(first_collision(plan, *truth.world), "");
    }
  }
}

// Per-leg time synchronization (off by default) keeps the guarantees: never slower, executable.
TEST(Planner, PerLegSynchronizationIsValidatedAndRecorded) {
  Scene s = base_through_room();
  Scene truth = base_through_room(0.0);
  planner::Planner p(*s.world);
  PlannerOptions o = options_for(s, env_seed(6));
  o.velocities.per_leg_synchronization = true;
  const auto out = p.plan({s.start, {}, {}}, s.goal, o);
  ASSERT_TRUE(out.ok()) << out.message;
  EXPECT_EQ(out.plan.leg_synchronizations.size(), out.plan.leg_durations.size());
  EXPECT_EQ(first_collision(out.plan, *truth.world), "");
  // JSON keeps the per-leg synchronizations.
  planner::Plan edited = out.plan;
  edited.leg_synchronizations.back() = otg::Synchronization::time;
  const planner::Plan back = planner::plan_from_json(planner::plan_to_json(edited));
  EXPECT_EQ(back.leg_synchronizations, edited.leg_synchronizations);
}

// Lazy motion checks (the default) and certified checks throughout both give paths whose every
// edge passes the certified segment check; a very coarse lazy factor forces the fallbacks.
TEST(Planner, LazyChecksEndInCertifiedEdges) {
  Scene s = base_through_room();
  planner::Planner p(*s.world);
  std::size_t fallbacks = 0;
  for (unsigned lazy : {1u, 4u, 64u}) {
    for (std::uint32_t seed = env_seed(1); seed < env_seed(1) + 3; ++seed) {
      SCOPED_TRACE("lazy_factor " + std::to_string(lazy) + ", seed " + std::to_string(seed));
      PlannerOptions o = options_for(s, seed);
      o.lazy_factor = lazy;
      std::vector<std::vector<double>> path;
      const auto out = p.plan_path(s.start, s.goal, o, path);
      ASSERT_TRUE(out.ok()) << out.message;
      if (lazy == 1) {
        EXPECT_EQ(out.plan.lazy_retries, 0u);
      }
      fallbacks += out.plan.lazy_retries > 0 ? 1 : 0;
      for (std::size_t k = 1; k < path.size(); ++k)
        EXPECT_TRUE(s.world->check_segment(path[k - 1], path[k]).collision_free);
      // Repeatable, fallbacks included.
      std::vector<std::vector<double>> again;
      ASSERT_TRUE(p.plan_path(s.start, s.goal, o, again).ok());
      EXPECT_EQ(path, again);
    }
  }
  EXPECT_GT(fallbacks, 0u) << "lazy_factor 64 (1.28 m between samples) should need certified re-simplification";
  PlannerOptions bad = options_for(s, 1);
  bad.lazy_factor = 0;
  EXPECT_EQ(p.plan({s.start, {}, {}}, s.goal, bad).error, PlanError::invalid_input);
}

// Per joint along a polyline: direction changes between consecutive non-zero moves, and travel.
std::size_t reversals_of(const std::vector<std::vector<double>>& path, std::size_t j) {
  std::size_t count = 0;
  int dir = 0;
  for (std::size_t k = 1; k < path.size(); ++k) {
    const double d = path[k][j] - path[k - 1][j];
    if (d == 0.0) continue;
    if (dir != 0 && (d > 0.0 ? 1 : -1) != dir) ++count;
    dir = d > 0.0 ? 1 : -1;
  }
  return count;
}

double travel_of(const std::vector<std::vector<double>>& path, std::size_t j) {
  double t = 0.0;
  for (std::size_t k = 1; k < path.size(); ++k) t += std::abs(path[k][j] - path[k - 1][j]);
  return t;
}

// The joint-wise straightening post-pass (PlannerOptions::straighten_joints) on the same OMPL
// solution: every edge still passes the full certified check_segment and stays within limits and
// sampling bounds; same endpoints (the goal modulo 2π); no joint reverses more often or travels
// farther; repeatable; and on the shipped scenes it does remove reversals.
TEST(Planner, JointStraighteningKeepsEdgesCertifiedAndAddsNoReversalOrTravel) {
  std::size_t reversals_before = 0, reversals_after = 0;
  for (int which = 0; which < 4; ++which) {
    Scene s = shipped_scene(which);
    planner::Planner p(*s.world);
    const std::size_t n = s.model->dof();
    for (std::uint32_t seed = env_seed(1); seed < env_seed(1) + (which == 3 ? 1 : 3); ++seed) {
      SCOPED_TRACE(s.name + ", seed " + std::to_string(seed));
      PlannerOptions o = options_for(s, seed);
      o.straighten_joints = false;
      std::vector<std::vector<double>> before, after, again;
      ASSERT_TRUE(p.plan_path(s.start, s.goal, o, before).ok());
      o.straighten_joints = true;
      const auto out = p.plan_path(s.start, s.goal, o, after);
      ASSERT_TRUE(out.ok()) << out.message;
      ASSERT_GE(after.size(), 2u);
      EXPECT_LE(after.size(), before.size());
      EXPECT_EQ(after.front(), before.front());
      for (std::size_t j = 0; j < n; ++j) {
        const auto& l = s.model->limits()[j];
        if (std::isfinite(l.lower)) {
          EXPECT_EQ(after.back()[j], s.goal[j]);
        } else {
          EXPECT_NEAR(std::remainder(after.back()[j] - s.goal[j], 2.0 * std::numbers::pi), 0.0, 1e-9);
        }
        EXPECT_LE(reversals_of(after, j), reversals_of(before, j)) << "joint " << j;
        EXPECT_LE(travel_of(after, j), travel_of(before, j) + 1e-9) << "joint " << j;
        reversals_before += reversals_of(before, j);
        reversals_after += reversals_of(after, j);
      }
      for (std::size_t k = 0; k < after.size(); ++k) {
        EXPECT_TRUE(s.world->within_limits(after[k])) << "vertex " << k;
        for (std::size_t j = 0; j < n && !s.bounds.empty(); ++j)
          if (std::isfinite(s.model->limits()[j].lower)) {
            EXPECT_GE(after[k][j], s.bounds[j].lower);
            EXPECT_LE(after[k][j], s.bounds[j].upper);
          }
        if (k > 0) {
          EXPECT_TRUE(s.world->check_segment(after[k - 1], after[k]).collision_free) << "edge " << k;
        }
      }
      ASSERT_TRUE(p.plan_path(s.start, s.goal, o, again).ok());
      EXPECT_EQ(after, again);
    }
  }
  EXPECT_LT(reversals_after, reversals_before);
}

// The map broad phase (block mask, built after enough queries) and the octree descent from the
// deepest enclosing node answer exactly like a fresh world that descends from the root: the mobile
// manipulator in the room from primitives and the drone in the real geb079 map (float leaf
// coordinates up to 39 m from the origin).
TEST(CollisionBroadPhase, SameAnswersOnceTheBlockMaskIsBuilt) {
  for (const char* file : {"mobile-manipulator-reach.yaml", "drone-geb079.yaml"}) {
    SCOPED_TRACE(file);
    Scene s = scenario_scene(file);
    Scene fresh = scenario_scene(file);
    const auto& m = *s.model;
    std::mt19937 rng(env_seed(3));
    std::vector<double> q(m.dof());
    const auto random_q = [&] {
      for (std::size_t j = 0; j < m.dof(); ++j) {
        double lo = std::isfinite(m.limits()[j].lower) ? m.limits()[j].lower : -3.14159;
        double hi = std::isfinite(m.limits()[j].upper) ? m.limits()[j].upper : 3.14159;
        if (!s.bounds.empty() && std::isfinite(m.limits()[j].lower)) lo = s.bounds[j].lower, hi = s.bounds[j].upper;
        q[j] = std::uniform_real_distribution<double>(lo, hi)(rng);
      }
    };
    std::size_t collisions = 0;
    const auto tree = scenarios::load_scenario(kPlannerSource / "scenarios/planning" / file).world.map.tree;
    ASSERT_TRUE(tree);
    // Every check queries the map at least once: enough of them build the mask (a quarter of the
    // tree's node count).
    for (std::size_t k = 0; k < tree->size() / 4 + 300; ++k) {
      random_q();
      s.world->check_environment(q);
    }
    for (int k = 0; k < 4000; ++k) {
      random_q();
      fresh.world->set_map(tree);  // resets the broad phase: the first queries descend the octree
      const auto a = s.world->check_environment(q);
      const auto b = fresh.world->check_environment(q);
      ASSERT_EQ(a.collision(), b.collision()) << "configuration " << k;
      collisions += a.collision() ? 1 : 0;
    }
    EXPECT_GT(collisions, 400u);
    EXPECT_LT(collisions, 3600u);
  }
}

TEST(NominalVelocities, BisectorWithinLimitsZeroAtEndsAndReversals) {
  const std::uint32_t seed = env_seed(21);
  SCOPED_TRACE("seed = " + std::to_string(seed));
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  planner::Limits lim{{1.0, 0.5, 2.0}, {1.0, 2.0, 3.0}, {5.0, 10.0, 20.0}};
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<std::vector<double>> pts(5, std::vector<double>(3));
    for (auto& p : pts)
      for (double& x : p) x = u(rng);
    const auto v = planner::nominal_velocities(pts, {0.1, 0.2, 0.3}, lim);
    EXPECT_EQ(v.front(), (std::vector<double>{0.1, 0.2, 0.3}));
    EXPECT_EQ(v.back(), (std::vector<double>(3, 0.0)));
    for (std::size_t i = 1; i + 1 < pts.size(); ++i) {
      double din[3], dout[3], nin = 0, nout = 0;
      for (int j = 0; j < 3; ++j) {
        din[j] = pts[i][j] - pts[i - 1][j];
        dout[j] = pts[i + 1][j] - pts[i][j];
        nin += din[j] * din[j];
        nout += dout[j] * dout[j];
      }
      nin = std::sqrt(nin);
      nout = std::sqrt(nout);
      double b[3], nb = 0, speed = 0;
      for (int j = 0; j < 3; ++j) {
        b[j] = din[j] / nin + dout[j] / nout;
        nb += b[j] * b[j];
        speed += v[i][j] * v[i][j];
        EXPECT_LE(std::abs(v[i][j]), lim.velocity[j] * (1 + 1e-12)) << "trial " << trial;
      }
      nb = std::sqrt(nb);
      speed = std::sqrt(speed);
      if (speed == 0) continue;
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(v[i][j] / speed, b[j] / nb, 1e-9) << "trial " << trial;
    }
  }
  // Reversal: zero velocity.
  const auto r = planner::nominal_velocities({{0, 0, 0}, {1, 0, 0}, {0, 0, 0}}, {}, lim);
  EXPECT_EQ(r[1], (std::vector<double>(3, 0.0)));
  // Straight on with long edges: the velocity limit along the line.
  const auto s = planner::nominal_velocities({{0, 0, 0}, {100, 0, 0}, {200, 0, 0}}, {}, lim);
  EXPECT_NEAR(s[1][0], 1.0, 1e-9);
  // Short edges limit the speed.
  const auto t = planner::nominal_velocities({{0, 0, 0}, {0.01, 0, 0}, {0.02, 0, 0}}, {}, lim);
  EXPECT_LT(t[1][0], 0.5);
  EXPECT_GT(t[1][0], 0.0);
}

// ---- failures -------------------------------------------------------------------------------

TEST(PlannerFailures, StartInCollisionNamesLinkAndObstacle) {
  Scene s = arm_over_table();
  planner::Planner p(*s.world);
  const std::vector<double> into_table = {0.0, 1.6, 0.6, 0.0, 0.0, 0.0};
  const auto c = s.world->check(into_table);
  ASSERT_TRUE(c.collision());
  const auto out = p.plan({into_table, {}, {}}, s.goal);
  EXPECT_EQ(out.error, PlanError::start_in_collision);
  EXPECT_NE(out.message.find(c.describe(*s.model)), std::string::npos) << out.message;
  // The obstacle by the name it has in the scenario file.
  EXPECT_NE(
      out.message.find("vs obstacle " + std::to_string(c.obstacle) + " '" + s.world->obstacle_name(c.obstacle) + "'"),
      std::string::npos)
      << out.message;
  EXPECT_FALSE(s.world->obstacle_name(c.obstacle).empty());
}

TEST(PlannerFailures, GoalInCollisionNamesLinkAndMap) {
  Scene s = base_through_room();
  planner::Planner p(*s.world);
  const std::vector<double> in_box = {4.6, 1.5, 0.0};
  const auto out = p.plan({s.start, {}, {}}, in_box, options_for(s, 1));
  EXPECT_EQ(out.error, PlanError::goal_in_collision);
  EXPECT_NE(out.message.find("link 'base_link' vs map"), std::string::npos) << out.message;
}

TEST(PlannerFailures, GoalOutsideJointLimitsNamesTheJoint) {
  Scene s = arm_over_table();
  planner::Planner p(*s.world);
  std::vector<double> goal = s.goal;
  goal[2] = 3.0;  // elbow limit is 2.618
  const auto out = p.plan({s.start, {}, {}}, goal);
  EXPECT_EQ(out.error, PlanError::goal_outside_limits);
  EXPECT_NE(out.message.find("'elbow'"), std::string::npos) << out.message;
  EXPECT_NE(out.message.find("2.618"), std::string::npos) << out.message;
}

TEST(PlannerFailures, StartOutsideLimitsNamesTheJoint) {
  Scene s = arm_over_table();
  planner::Planner p(*s.world);
  std::vector<double> start = s.start;
  start[1] = -2.0;  // shoulder_lift lower limit is -1.745
  const auto out = p.plan({start, {}, {}}, s.goal);
  EXPECT_EQ(out.error, PlanError::start_outside_limits);
  EXPECT_NE(out.message.find("'shoulder_lift'"), std::string::npos) << out.message;
}

TEST(PlannerFailures, EnclosedGoalGivesNoSolutionWithinBudget) {
  Scene s = base_through_room();
  // A closed pen around the goal (explicit obstacles on top of the map).
  for (const auto& wall : {box(9.0, 6.2, 0.5, 1.8, 0.1, 1.0), box(9.0, 7.8, 0.5, 1.8, 0.1, 1.0),
                           box(8.2, 7.0, 0.5, 0.1, 1.8, 1.0), box(9.8, 7.0, 0.5, 0.1, 1.8, 1.0)})
    s.world->add_obstacle(wall);
  planner::Planner p(*s.world);
  PlannerOptions o = options_for(s, 1);
  o.time_budget = 0.3;
  const auto out = p.plan({s.start, {}, {}}, s.goal, o);
  EXPECT_EQ(out.error, PlanError::no_solution) << out.message;
  EXPECT_NE(out.message.find("RRTConnect"), std::string::npos) << out.message;
}

TEST(PlannerFailures, BadInputIsNamed) {
  Scene s = arm_over_table();
  planner::Planner p(*s.world);
  PlannerOptions o;
  o.planner = "FancyRRT";
  auto out = p.plan({s.start, {}, {}}, s.goal, o);
  EXPECT_EQ(out.error, PlanError::invalid_input);
  EXPECT_NE(out.message.find("FancyRRT"), std::string::npos);
  out = p.plan({s.start, {}, {}}, std::vector<double>{0.0, 1.0});
  EXPECT_EQ(out.error, PlanError::invalid_input);
  EXPECT_NE(out.message.find("goal has 2 values"), std::string::npos) << out.message;
  out = p.plan({s.start, {0.0, 0.0}, {}}, s.goal);
  EXPECT_EQ(out.error, PlanError::invalid_input);
  EXPECT_NE(out.message.find("start.velocity"), std::string::npos) << out.message;
  std::vector<double> nan_goal = s.goal;
  nan_goal[3] = std::nan("");
  out = p.plan({s.start, {}, {}}, nan_goal);
  EXPECT_EQ(out.error, PlanError::invalid_input);
  EXPECT_NE(out.message.find("goal[3]"), std::string::npos) << out.message;
  o = PlannerOptions{};
  o.time_budget = 0.0;
  out = p.plan({s.start, {}, {}}, s.goal, o);
  EXPECT_NE(out.message.find("time_budget"), std::string::npos) << out.message;
}

// ---- JSON -----------------------------------------------------------------------------------

TEST(PlanJson, RoundTripAndErrors) {
  Scene s = arm_over_table();
  planner::Planner p(*s.world);
  const auto out = p.plan({s.start, {}, {}}, s.goal, options_for(s, 3));
  ASSERT_TRUE(out.ok()) << out.message;
  const std::string text = planner::plan_to_json(out.plan);
  const planner::Plan back = planner::plan_from_json(text);
  EXPECT_TRUE(same_milestones(out.plan, back));
  EXPECT_EQ(back.leg_durations, out.plan.leg_durations);
  EXPECT_EQ(back.joint_names, s.model->dof_names());
  EXPECT_EQ(back.executed_duration, out.plan.executed_duration);
  EXPECT_EQ(Execution(back).duration(), Execution(out.plan).duration());
  const std::string ok_text = planner::plan_to_json(out, -1);
  EXPECT_EQ(ok_text.rfind("{\"ok\":true", 0), 0u) << ok_text.substr(0, 40);

  planner::PlanOutcome bad;
  bad.error = PlanError::goal_in_collision;
  bad.message = "goal configuration in collision: link 'tool' vs obstacle 1";
  const std::string err = planner::plan_to_json(bad, -1);
  EXPECT_NE(err.find("\"error\":\"goal_in_collision\""), std::string::npos) << err;
  EXPECT_NE(err.find("link 'tool' vs obstacle 1"), std::string::npos) << err;

  std::string broken = text;
  broken.replace(broken.find("\"max_jerk\"") == std::string::npos ? broken.find("\"jerk\"") : 0, 6, "\"jerq\"");
  try {
    planner::plan_from_json(broken);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("limits.jerk"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace reflexplan::test

// The straightening's cost and the benchmark's lower bound use a closed-form rest-to-rest duration;
// it must be the OTG's time-optimal one (every regime: jerk only, acceleration limit, cruise).
TEST(JointStraightening, RestToRestDurationIsTheOtgs) {
  REFLEXPLAN_SEEDED(31);
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> U(-2.0, 2.0);
  for (int trial = 0; trial < 3000; ++trial) {
    const double d = std::pow(10.0, U(g)), v = std::pow(10.0, U(g)), a = std::pow(10.0, U(g)), j = std::pow(10.0, U(g));
    reflexplan::otg::Input in(1);
    in.target_position = {d};
    in.max_velocity = {v};
    in.max_acceleration = {a};
    in.max_jerk = {j};
    reflexplan::otg::Trajectory t(1);
    ASSERT_FALSE(reflexplan::otg::is_error(reflexplan::otg::calculate(in, t))) << "trial " << trial;
    EXPECT_NEAR(reflexplan::planner::detail::rest_to_rest_duration(d, v, a, j), t.duration, 1e-9 * t.duration)
        << "trial " << trial << ": d " << d << " v " << v << " a " << a << " j " << j;
  }
}
