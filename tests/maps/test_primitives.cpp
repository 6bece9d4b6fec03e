#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "reflexplan/maps/primitives.hpp"
#include "support/seed.hpp"

using namespace reflexplan::maps;

namespace {

Primitive random_primitive(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> size(0.05, 1.0);
  std::uniform_real_distribution<double> pos(-1.0, 1.0);
  std::uniform_real_distribution<double> ang(-3.14, 3.14);
  std::uniform_int_distribution<int> kind(0, 2);
  Primitive p;
  const int k = kind(rng);
  if (k == 0) p.shape = Box{{size(rng), size(rng), size(rng)}};
  if (k == 1) p.shape = Sphere{size(rng)};
  if (k == 2) p.shape = Cylinder{size(rng), size(rng)};
  p.pose = {{pos(rng), pos(rng), pos(rng)}, Quaternion::from_rpy(ang(rng), ang(rng), ang(rng))};
  return p;
}

}  // namespace

TEST(Primitives, SignedDistanceOfHandPlacedPoints) {
  Primitive box{Box{{2.0, 1.0, 0.5}}, Pose::translation(1, 0, 0)};
  EXPECT_NEAR(signed_distance(box, {1, 0, 0}), -0.25, 1e-12);   // centre: nearest face is z
  EXPECT_NEAR(signed_distance(box, {3, 0, 0}), 1.0, 1e-12);     // beyond the +x face
  EXPECT_NEAR(signed_distance(box, {2.0 + 3, 0.5 + 4, 0}), 5.0, 1e-12);  // edge: 3-4-5
  Primitive cyl{Cylinder{0.5, 2.0}, {{0, 0, 0}, Quaternion::from_axis_angle({1, 0, 0}, M_PI / 2)}};
  // The cylinder axis is now world -y; its end cap is at |y| = 1.
  EXPECT_NEAR(signed_distance(cyl, {0, -1.5, 0}), 0.5, 1e-12);
  EXPECT_NEAR(signed_distance(cyl, {0, 0, 1.5}), 1.0, 1e-12);
  Primitive ball{Sphere{0.3}, Pose::translation(0, 0, 1)};
  EXPECT_NEAR(signed_distance(ball, {0, 0, 0}), 0.7, 1e-12);
}

TEST(Primitives, RayCastOfHandPlacedRays) {
  Primitive box{Box{{1.0, 1.0, 1.0}}, Pose::translation(5, 0, 0)};
  auto t = ray_cast(box, {0, 0, 0}, {1, 0, 0}, 10.0);
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 4.5, 1e-12);
  EXPECT_FALSE(ray_cast(box, {0, 0, 0}, {1, 0, 0}, 4.4));
  EXPECT_FALSE(ray_cast(box, {0, 0, 0}, {0, 1, 0}, 10.0));
  EXPECT_FALSE(ray_cast(box, {0, 0, 0}, {-1, 0, 0}, 10.0));
  Primitive cyl{Cylinder{1.0, 2.0}, Pose::translation(0, 0, 5)};
  t = ray_cast(cyl, {0, 0, 0}, {0, 0, 1}, 10.0);  // into the bottom cap
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 4.0, 1e-12);
  t = ray_cast(cyl, {-5, 0, 5}, {1, 0, 0}, 10.0);  // into the side
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 4.0, 1e-12);
}

TEST(Primitives, RayCastAgreesWithSignedDistance) {
  REFLEXPLAN_SEEDED(11);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = reflexplan::test::scaled(2000, 200000);
  int hits = 0;
  for (int i = 0; i < n; ++i) {
    const Primitive p = random_primitive(rng);
    const Vec3 o{3 * u(rng), 3 * u(rng), 3 * u(rng)};
    if (signed_distance(p, o) <= 0.0) continue;
    // aim near the primitive so that a good share of rays hit
    Vec3 d = p.pose.position + Vec3{0.5 * u(rng), 0.5 * u(rng), 0.5 * u(rng)} - o;
    if (norm(d) < 1e-3) continue;
    d = (1.0 / norm(d)) * d;
    const auto t = ray_cast(p, o, d, 10.0);
    if (t) {
      ++hits;
      // the hit point is on the surface, and the ray before it is outside
      EXPECT_NEAR(signed_distance(p, o + *t * d), 0.0, 1e-9) << "case " << i;
      EXPECT_GT(signed_distance(p, o + 0.999 * *t * d), 0.0) << "case " << i;
    } else {
      // a missed ray stays outside: sample along it
      for (int k = 0; k <= 200; ++k)
        ASSERT_GT(signed_distance(p, o + (10.0 * k / 200.0) * d), -1e-9) << "case " << i;
    }
  }
  EXPECT_GT(hits, n / 5);  // the distribution does exercise hits
}

TEST(Primitives, BoundsContainTheSolid) {
  REFLEXPLAN_SEEDED(12);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int i = 0; i < reflexplan::test::scaled(300, 30000); ++i) {
    const Primitive p = random_primitive(rng);
    const Aabb b = bounds(p);
    for (int k = 0; k < 200; ++k) {
      const Vec3 q{u(rng), u(rng), u(rng)};
      if (signed_distance(p, q) < 0.0) {
        ASSERT_TRUE(b.contains(q)) << "case " << i;
      }
    }
  }
}

TEST(Primitives, DegenerateDimensionsAreRejected) {
  EXPECT_THROW(validate({Box{{1, 0, 1}}, {}}), std::invalid_argument);
  EXPECT_THROW(validate({Sphere{-1}, {}}), std::invalid_argument);
  EXPECT_THROW(validate({Cylinder{1, NAN}, {}}), std::invalid_argument);
  EXPECT_THROW(validate({Sphere{1}, {{0, 0, 0}, {2, 0, 0, 0}}}), std::invalid_argument);
  try {
    validate({Sphere{0}, {}}, "obstacle 'pillar'");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("obstacle 'pillar'"), std::string::npos);
  }
}
