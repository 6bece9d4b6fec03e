#include <cmath>

#include <gtest/gtest.h>

#include "reflexplan/maps/sensors.hpp"
#include "support/seed.hpp"

using namespace reflexplan::maps;

namespace {

// A corridor along +x: floor, two side walls, an end wall at x = 6.
GroundTruth corridor() {
  GroundTruth world;
  world.add_static({Box{{8.0, 2.0, 0.1}}, Pose::translation(3.0, 0.0, -0.05)});  // floor
  world.add_static({Box{{8.0, 0.1, 2.0}}, Pose::translation(3.0, 1.05, 1.0)});   // left wall
  world.add_static({Box{{8.0, 0.1, 2.0}}, Pose::translation(3.0, -1.05, 1.0)});  // right wall
  world.add_static({Box{{0.1, 2.0, 2.0}}, Pose::translation(6.075, 0.0, 1.0)});  // end wall, face x = 6.025
  return world;
}

const Pose kSensorPose = Pose::translation(0.0, 0.0, 0.8);

}  // namespace

TEST(DepthCamera, RayGridAndHitsOnAWall) {
  GroundTruth world;
  world.add_static({Box{{0.1, 20.0, 20.0}}, Pose::translation(2.05, 0.0, 0.0)});  // wall x = 2
  DepthCameraModel model;  // defaults: 1.0 x 0.75 rad, 1/159 rad -> 160 x 120 rays
  RangeSensor camera = RangeSensor::depth_camera(model);
  EXPECT_EQ(camera.ray_count(), 160u * 120u);
  const RangeScan scan = camera.measure(Pose::translation(0, 0, 0), world);
  EXPECT_EQ(scan.hits_W.size(), 160u * 120u);
  EXPECT_TRUE(scan.no_returns_W.empty());
  double max_y = 0.0;
  for (const Vec3& p : scan.hits_W) {
    ASSERT_NEAR(p.x, 2.0, 1e-9);
    max_y = std::max(max_y, std::abs(p.y));
  }
  EXPECT_NEAR(max_y, 2.0 * std::tan(0.5), 1e-9);  // the edge ray leaves at half the fov
  // rotating the camera by yaw pi: it faces away, nothing within range
  const RangeScan away = camera.measure({{0, 0, 0}, Quaternion::from_rpy(0, 0, M_PI)}, world);
  EXPECT_TRUE(away.hits_W.empty());
  EXPECT_EQ(away.no_returns_W.size(), 160u * 120u);
}

TEST(LaserScanner, MeasuresDistancesInItsPlane) {
  GroundTruth world;
  world.add_static({Cylinder{0.5, 2.0}, Pose::translation(3.0, 0.0, 0.0)});
  LaserScannerModel model;
  model.angle_min = -0.1;
  model.angle_max = 0.1;
  model.angular_resolution = 0.1;
  RangeSensor scanner = RangeSensor::laser_scanner(model);
  ASSERT_EQ(scanner.ray_count(), 3u);
  const RangeScan scan = scanner.measure(Pose::translation(0, 0, 0), world);
  ASSERT_EQ(scan.hits_W.size(), 3u);
  EXPECT_NEAR(scan.hits_W[1].x, 2.5, 1e-9);  // the centre ray hits the near side
  for (const Vec3& p : scan.hits_W) EXPECT_NEAR(p.z, 0.0, 1e-12);
}

TEST(RangeSensor, NoiseIsSeededAndHasTheRequestedSpread) {
  REFLEXPLAN_SEEDED(31);
  GroundTruth world;
  world.add_static({Box{{0.1, 20.0, 20.0}}, Pose::translation(2.05, 0.0, 0.0)});
  const SensorNoise noise{0.01, seed};
  RangeSensor a = RangeSensor::depth_camera({}, noise);
  RangeSensor b = RangeSensor::depth_camera({}, noise);
  RangeSensor c = RangeSensor::depth_camera({}, {0.01, seed + 1});
  const RangeScan sa = a.measure({}, world), sb = b.measure({}, world), sc = c.measure({}, world);
  ASSERT_EQ(sa.hits_W.size(), sb.hits_W.size());
  double sum2 = 0.0;
  int differ = 0;
  for (std::size_t i = 0; i < sa.hits_W.size(); ++i) {
    EXPECT_EQ(sa.hits_W[i], sb.hits_W[i]);
    if (!(sa.hits_W[i] == sc.hits_W[i])) ++differ;
    // range error along the ray: compare with the exact distance to x = 2
    const Vec3 d = (1.0 / norm(sa.hits_W[i])) * sa.hits_W[i];
    const double exact = 2.0 / d.x;
    const double err = norm(sa.hits_W[i]) - exact;
    sum2 += err * err;
  }
  const double sigma = std::sqrt(sum2 / static_cast<double>(sa.hits_W.size()));
  EXPECT_NEAR(sigma, 0.01, 0.001);
  EXPECT_GT(differ, static_cast<int>(sa.hits_W.size() / 2));
}

TEST(RangeSensor, InvalidModelsAreRejected) {
  DepthCameraModel m;
  m.angular_resolution = 0.0;
  EXPECT_THROW(RangeSensor::depth_camera(m), std::invalid_argument);
  m = {};
  m.horizontal_fov = 4.0;
  EXPECT_THROW(RangeSensor::depth_camera(m), std::invalid_argument);
  LaserScannerModel l;
  l.angle_max = l.angle_min;
  EXPECT_THROW(RangeSensor::laser_scanner(l), std::invalid_argument);
  l = {};
  l.max_range = -1;
  EXPECT_THROW(RangeSensor::laser_scanner(l), std::invalid_argument);
}

// An obstacle stands in the corridor while the map is built; after it leaves, repeated scans
// clear its voxels through ray insertion while walls stay occupied.
TEST(RayInsertion, ClearsTheCorridorAnObstacleLeft) {
  GroundTruth world = corridor();
  world.set_dynamic("crate", {Box{{0.4, 0.4, 0.6}}, Pose::translation(3.025, 0.0, 0.3)});  // front face x = 2.825
  // (faces sit mid-voxel so hit points are not on voxel boundaries)
  OccupancyMap map(0.05);
  DepthCameraModel model;
  model.max_range = 8.0;
  model.angular_resolution = 1.0 / 120.0;
  RangeSensor camera = RangeSensor::depth_camera(model);
  const Pose look{kSensorPose.position, Quaternion::from_rpy(0, 0.35, 0)};  // pitched down
  for (int i = 0; i < 3; ++i) insert_scan(map.mutable_tree(), camera.measure(look, world));
  const Vec3 crate_front{2.83, 0.0, 0.4};
  ASSERT_TRUE(map.is_occupied(crate_front));
  const Vec3 wall_point{6.03, 0.6, 0.5};  // seen past the crate
  ASSERT_TRUE(map.is_occupied(wall_point));

  world.remove_dynamic("crate");
  int scans = 0;
  while (map.is_occupied(crate_front) && scans < 30) {
    insert_scan(map.mutable_tree(), camera.measure(look, world));
    ++scans;
  }
  EXPECT_FALSE(map.is_occupied(crate_front)) << "still occupied after " << scans << " scans";
  EXPECT_GE(scans, 2);  // OctoMap's clamped log-odds need several misses: evidence accumulates
  EXPECT_TRUE(map.is_occupied(wall_point));
  // The whole crate volume that rays pass through is free now, not unknown.
  EXPECT_FALSE(map.is_unknown(crate_front));
}

TEST(RayInsertion, NoReturnRaysClearFreeSpaceToMaxRange) {
  GroundTruth empty;
  OccupancyMap map(0.1);
  map.insert({Sphere{0.2}, Pose::translation(1.5, 0.0, 0.0)});
  ASSERT_TRUE(map.is_occupied({1.5, 0.0, 0.0}));
  LaserScannerModel model;
  model.max_range = 3.0;
  RangeSensor scanner = RangeSensor::laser_scanner(model);
  for (int i = 0; i < 10; ++i) insert_scan(map.mutable_tree(), scanner.measure({}, empty));
  EXPECT_FALSE(map.is_occupied({1.5, 0.0, 0.0}));
  EXPECT_FALSE(map.is_unknown({2.8, 0.0, 0.0}));
  EXPECT_TRUE(map.is_unknown({3.5, 0.0, 0.0}));  // beyond max range nothing is known
}

TEST(PerfectSensing, InsertsGroundTruthWithinRangeOnly) {
  GroundTruth world;
  world.set_dynamic("near", {Sphere{0.2}, Pose::translation(1.0, 0.0, 0.0)});
  world.add_static({Sphere{0.2}, Pose::translation(5.0, 0.0, 0.0)});
  OccupancyMap map(0.05);
  insert_perfect(map.mutable_tree(), world, {0, 0, 0}, 2.0);
  EXPECT_TRUE(map.is_occupied({1.0, 0.0, 0.0}));
  EXPECT_TRUE(map.is_occupied({1.19, 0.0, 0.0}));
  EXPECT_FALSE(map.is_occupied({1.3, 0.0, 0.0}));
  EXPECT_FALSE(map.is_occupied({5.0, 0.0, 0.0}));  // out of range
  // the obstacle moves: its old voxels are freed, the new ones marked
  world.set_dynamic("near", {Sphere{0.2}, Pose::translation(0.0, 1.0, 0.0)});
  insert_perfect(map.mutable_tree(), world, {0, 0, 0}, 2.0);
  EXPECT_FALSE(map.is_occupied({1.0, 0.0, 0.0}));
  EXPECT_TRUE(map.is_occupied({0.0, 1.0, 0.0}));
}
