#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "support/seed.hpp"
#include "world_fixtures.hpp"

using namespace reflexplan::collision;
using namespace reflexplan::test;
namespace maps = reflexplan::maps;

namespace {

// A 4 mm plate standing radially at pan angle 0 in the path of the horizontal arm.
const maps::Primitive kThinPlate{maps::Box{{0.4, 0.004, 0.3}}, maps::Pose::translation(0.7, 0.0, 0.26)};

std::vector<double> horizontal(double pan) { return {pan, M_PI / 2, 0, 0, 0, 0}; }

}  // namespace

TEST(Sweep, FindsAThinObstacleThatEndpointChecksMiss) {
  CollisionWorldOptions options;
  options.padding = 0.01;
  CollisionWorld world(arm(), options);
  world.add_obstacle(kThinPlate);
  const auto qa = horizontal(-1.0), qb = horizontal(1.0);
  ASSERT_FALSE(world.check(qa).collision());
  ASSERT_FALSE(world.check(qb).collision());
  const SweepReport r = world.check_segment(qa, qb);
  ASSERT_FALSE(r.collision_free);
  EXPECT_EQ(r.contact.kind, ContactKind::kObstacle);
  EXPECT_NEAR(r.time, 0.5, 0.1);  // the plate sits half way
  EXPECT_LE(r.step_displacement, options.padding + 1e-12);
  // The reported time really is in collision.
  std::vector<double> q(6);
  for (std::size_t j = 0; j < 6; ++j) q[j] = qa[j] + r.time * (qb[j] - qa[j]);
  EXPECT_TRUE(world.check(q).collision());
  // The sampling is as dense as the bound requires: max displacement / padding.
  const double bound = world.model().max_displacement(qa, qb);
  EXPECT_GE(static_cast<double>(r.samples), r.time * bound / options.padding);
  // A naive check at 8 evenly spaced configurations misses the plate.
  int naive_hits = 0;
  for (int k = 0; k <= 7; ++k) naive_hits += world.check(horizontal(-1.0 + 2.0 * k / 7.0)).collision();
  EXPECT_EQ(naive_hits, 0);
}

TEST(Sweep, FreeVerdictIsCertifiedByDenseUnpaddedSampling) {
  REFLEXPLAN_SEEDED(71);
  std::mt19937_64 rng(seed);
  CollisionWorldOptions padded;
  padded.padding = 0.01;
  CollisionWorldOptions exact;
  exact.padding = 0.0;
  auto model = arm();
  CollisionWorld world(model, padded), truth(model, exact, world.acm());
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 6; ++k) {
    // thin plates and rods scattered in the workspace
    const maps::Primitive p{maps::Box{{0.3 * std::abs(u(rng)) + 0.02, 0.005, 0.3}},
                            {{0.8 * u(rng), 0.8 * u(rng), 0.4 + 0.4 * u(rng)}, maps::Quaternion::from_rpy(0, 0, 3 * u(rng))}};
    world.add_obstacle(p);
    truth.add_obstacle(p);
  }
  int free_segments = 0, blocked = 0;
  std::vector<double> qa(6), qb(6), q(6);
  for (int i = 0; i < reflexplan::test::scaled(60, 1000); ++i) {
    for (std::size_t j = 0; j < 6; ++j) {
      std::uniform_real_distribution<double> uj(model->limits()[j].lower, model->limits()[j].upper);
      qa[j] = uj(rng);
      qb[j] = qa[j] + 0.3 * (uj(rng) - qa[j]);
    }
    if (world.check(qa).collision() || world.check(qb).collision()) continue;
    const SweepReport r = world.check_segment(qa, qb);
    if (!r.collision_free) {
      ++blocked;
      continue;
    }
    ++free_segments;
    // Ten times denser than the certificate, with exact geometry: nothing may be hit.
    const std::size_t dense = 10 * r.samples;
    for (std::size_t s = 0; s <= dense; ++s) {
      const double t = static_cast<double>(s) / static_cast<double>(dense);
      for (std::size_t j = 0; j < 6; ++j) q[j] = qa[j] + t * (qb[j] - qa[j]);
      ASSERT_FALSE(truth.check_environment(q).collision()) << "segment " << i << " at s = " << t;
    }
  }
  EXPECT_GT(free_segments, 3);
  EXPECT_GT(blocked + free_segments, 10);
}

TEST(Sweep, TrajectoryCheckUsesTheSpeedBound) {
  CollisionWorldOptions options;
  options.padding = 0.01;
  CollisionWorld world(arm(), options);
  world.add_obstacle(kThinPlate);
  // pan swings as 1.2 sin(2 t): speed <= 2.4 rad/s
  const Motion motion = [](double t, std::span<double> q) {
    const auto h = horizontal(-1.2 * std::cos(2.0 * t));
    std::copy(h.begin(), h.end(), q.begin());
  };
  const std::vector<double> speed = {2.4, 0, 0, 0, 0, 0};
  const SweepReport r = world.check_trajectory(motion, 0.0, 1.2, speed);
  ASSERT_FALSE(r.collision_free);
  EXPECT_NEAR(r.time, M_PI / 4, 0.05);  // pan crosses 0 at t = pi/4
  std::vector<double> q(6);
  motion(r.time, q);
  EXPECT_TRUE(world.check(q).collision());
  // Before the plate the motion is free.
  const SweepReport early = world.check_trajectory(motion, 0.0, 0.5, speed);
  EXPECT_TRUE(early.collision_free);
  EXPECT_LE(early.step_displacement, options.padding + 1e-12);
}

TEST(Sweep, NeedsPositivePadding) {
  CollisionWorldOptions options;
  options.padding = 0.0;
  CollisionWorld world(arm(), options);
  EXPECT_THROW(world.check_segment(horizontal(0), horizontal(1)), std::invalid_argument);
}
