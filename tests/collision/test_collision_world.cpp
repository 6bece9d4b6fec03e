#include <array>
#include <atomic>
#include <cmath>
#include <fstream>
#include <random>
#include <thread>

#include <gtest/gtest.h>

#include "reflexplan/maps/occupancy_map.hpp"
#include "reflexplan/maps/shared_map.hpp"
#include "support/seed.hpp"
#include "world_fixtures.hpp"

using namespace reflexplan::collision;
using namespace reflexplan::test;
namespace maps = reflexplan::maps;

namespace {

maps::Primitive box_at(double x, double y, double z, double sx, double sy, double sz) {
  return {maps::Box{{sx, sy, sz}}, maps::Pose::translation(x, y, z)};
}

// Distance from point c to the axis-aligned box [lo, hi].
double point_box_distance(const Eigen::Vector3d& c, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  return (c - c.cwiseMax(lo).cwiseMin(hi)).norm();
}

// Brute-force clearance of a ball against all occupied leaves of a tree.
double ball_clearance_brute_force(const octomap::OcTree& tree, const Eigen::Vector3d& c, double r) {
  double best = std::numeric_limits<double>::infinity();
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const double h = 0.5 * it.getSize();
    const Eigen::Vector3d m(it.getX(), it.getY(), it.getZ());
    best = std::min(best, point_box_distance(c, m.array() - h, m.array() + h) - r);
  }
  return std::max(best, 0.0);
}

}  // namespace

TEST(CollisionWorld, BoxJustTouchingVersusJustClearOfALink) {
  // Upright arm: the upper arm box spans x in [-0.04, 0.04], z in [0.26, 0.68].
  for (double padding : {0.0, 0.01}) {
    SCOPED_TRACE("padding " + std::to_string(padding));
    CollisionWorldOptions options;
    options.padding = padding;
    CollisionWorld world(arm(), options);
    const std::vector<double> q(6, 0.0);
    const double face = 0.04 + padding;                                      // where the padded link surface is
    world.add_obstacle(box_at(face + 0.05 - 1e-4, 0, 0.45, 0.1, 0.1, 0.1));  // overlaps by 0.1 mm
    CollisionReport r = world.check(q);
    ASSERT_TRUE(r.collision());
    EXPECT_EQ(r.kind, ContactKind::kObstacle);
    EXPECT_EQ(world.model().links()[static_cast<std::size_t>(r.link)].name, "upper_arm_link");
    world.clear_obstacles();
    world.add_obstacle(box_at(face + 0.05 + 1e-4, 0, 0.45, 0.1, 0.1, 0.1));  // 0.1 mm gap
    EXPECT_FALSE(world.check(q).collision());
    const Clearance c = world.clearance(q);
    EXPECT_NEAR(c.distance, padding + 1e-4, 1e-6);
    EXPECT_EQ(world.model().links()[static_cast<std::size_t>(c.link)].name, "upper_arm_link");
    EXPECT_NEAR(c.point_on_robot_W.x(), 0.04, 1e-6);
    EXPECT_NEAR(c.point_on_environment_W.x(), 0.04 + padding + 1e-4, 1e-6);
  }
}

TEST(CollisionWorld, DescribeNamesObstacles) {
  CollisionWorld world(arm(), {});
  const std::vector<double> q(6, 0.0);
  const int unnamed = world.add_obstacle(box_at(5, 5, 5, 0.1, 0.1, 0.1));
  const int post = world.add_obstacle(box_at(0.0, 0.0, 0.45, 0.2, 0.2, 0.2), "post");
  EXPECT_EQ(world.obstacle_name(unnamed), "");
  EXPECT_EQ(world.obstacle_name(post), "post");
  EXPECT_EQ(world.obstacle_name(99), "");
  const CollisionReport r = world.check(q);
  ASSERT_EQ(r.kind, ContactKind::kObstacle);
  EXPECT_EQ(r.obstacle, post);
  const std::string text = world.describe(r);
  EXPECT_EQ(text, r.describe(world.model()) + " 'post'");
  EXPECT_NE(text.find("vs obstacle " + std::to_string(post) + " 'post'"), std::string::npos) << text;
  world.clear_obstacles();
  EXPECT_EQ(world.obstacle_name(post), "");
}

TEST(CollisionWorld, SphereInsideAnOccupiedVoxel) {
  maps::OccupancyMap map(0.1);
  map.mutable_tree().updateNode(octomap::point3d(0.05f, 0.05f, 0.05f), true);
  ASSERT_TRUE(map.is_occupied({0.05, 0.05, 0.05}));
  CollisionWorldOptions options;
  options.padding = 0.0;
  CollisionWorld world(ball_robot(0.01), options);
  world.set_map(map.share());
  EXPECT_EQ(world.check(std::vector<double>{0.05, 0.05, 0.05}).kind, ContactKind::kMap);  // wholly inside
  EXPECT_TRUE(world.check(std::vector<double>{0.105, 0.05, 0.05}).collision());           // straddles the face
  EXPECT_FALSE(world.check(std::vector<double>{0.115, 0.05, 0.05}).collision());          // clear by 5 mm
  EXPECT_FALSE(world.check(std::vector<double>{0.25, 0.05, 0.05}).collision());           // unknown = free
  // a free voxel does not collide
  map.mutable_tree().updateNode(octomap::point3d(0.15f, 0.05f, 0.05f), false);
  world.set_map(map.share());
  EXPECT_FALSE(world.check(std::vector<double>{0.15, 0.05, 0.05}).collision());
  // clearance to the voxel from x = 0.3: 0.3 - 0.1 - 0.01
  EXPECT_NEAR(world.clearance(std::vector<double>{0.3, 0.05, 0.05}).distance, 0.19, 1e-6);
}

TEST(CollisionWorld, SelfCollisionOfFoldedArmPoses) {
  CollisionWorld world(arm());
  const RobotModel& m = world.model();
  // Adjacent links never count.
  for (std::size_t l = 1; l < m.link_count(); ++l) {
    const auto parent =
        static_cast<std::size_t>(m.joints()[static_cast<std::size_t>(m.links()[l].parent_joint)].parent_link);
    EXPECT_TRUE(world.acm()->allowed(l, parent));
  }
  EXPECT_FALSE(world.check_self(std::vector<double>{0, 0, 0, 0, 0, 0}).collision());
  EXPECT_FALSE(world.check_self(std::vector<double>{0, 1.2, -0.5, 0, 1.0, 0}).collision());
  // Elbow folded fully and the wrist bent back: the tool swings into the upper arm.
  const std::vector<double> folded = {0, 0, 2.618, 0, 1.9, 0};
  const auto X = m.forward_kinematics(folded);
  const Eigen::Vector3d tool_tip = X[*m.link_index("tool_link")] * Eigen::Vector3d(0, 0, 0.1);
  const Eigen::Vector3d in_upper = X[*m.link_index("upper_arm_link")].inverse() * tool_tip;
  SCOPED_TRACE("tool tip in upper arm frame: " + std::to_string(in_upper.x()) + " " + std::to_string(in_upper.z()));
  const CollisionReport r = world.check_self(folded);
  ASSERT_TRUE(r.collision());
  EXPECT_EQ(r.kind, ContactKind::kSelf);
  // And the tool driven down into the base with the shoulder lifted forward.
  const CollisionReport r2 = world.check_self(std::vector<double>{0, 2.269, 2.618, 0, 0, 0});
  EXPECT_TRUE(r2.collision()) << r2.describe(m);
}

TEST(CollisionWorld, RealSensedMapAgreesWithBruteForce) {
  REFLEXPLAN_SEEDED(61);
  std::mt19937_64 rng(seed);
  const maps::OccupancyMap map = maps::OccupancyMap::load(kSource / "scenarios/maps/geb079.bt");
  const maps::Aabb b = map.occupied_bounds();
  const double r = 0.3;
  CollisionWorldOptions options;
  options.padding = 0.0;
  CollisionWorld world(ball_robot(r), options);
  world.set_map(map.share());
  std::uniform_real_distribution<double> ux(b.min.x, b.max.x), uy(b.min.y, b.max.y), uz(b.min.z + 0.5, b.max.z - 0.5);
  int free_count = 0, colliding = 0;
  for (int i = 0; i < reflexplan::test::scaled(40, 1000); ++i) {
    const Eigen::Vector3d c(ux(rng), uy(rng), uz(rng));
    const double truth = ball_clearance_brute_force(map.tree(), c, r);
    if (truth > 0.0 && truth < 1e-4) continue;  // too close to call either way
    const std::vector<double> q = {c.x(), c.y(), c.z()};
    const bool fcl_hit = world.check(q).collision();
    EXPECT_EQ(fcl_hit, truth == 0.0) << "ball at " << c.transpose() << ", brute-force clearance " << truth;
    (fcl_hit ? colliding : free_count)++;
    if (!fcl_hit && i % 4 == 0) {
      EXPECT_NEAR(world.clearance(q).distance, truth, 1e-3) << "ball at " << c.transpose();
    }
  }
  EXPECT_GT(free_count, 0);
  EXPECT_GT(colliding, 0);
}

TEST(CollisionWorld, MeshArmContainsThePrimitiveArm) {
  // The generated meshes circumscribe the primitives, so whenever the primitive arm collides the
  // mesh arm must collide too; and both agree far from obstacles.
  REFLEXPLAN_SEEDED(62);
  std::mt19937_64 rng(seed);
  RobotModelOptions mo;
  mo.package_path = {kRobots};
  auto mesh_arm = std::make_shared<const RobotModel>(RobotModel::from_urdf_file(kRobots / "arm6_meshes.urdf", mo));
  CollisionWorldOptions options;
  options.padding = 0.0;
  options.acm_samples = 0;
  CollisionWorld prim(arm(), options), mesh(mesh_arm, options);
  std::uniform_real_distribution<double> u(-0.8, 0.8);
  for (int k = 0; k < 12; ++k) {
    const maps::Primitive p = box_at(u(rng), u(rng), 0.5 + 0.5 * u(rng), 0.1, 0.1, 0.1);
    prim.add_obstacle(p);
    mesh.add_obstacle(p);
  }
  int hits = 0;
  std::vector<double> q(6);
  for (int i = 0; i < reflexplan::test::scaled(300, 20000); ++i) {
    for (std::size_t j = 0; j < 6; ++j)
      q[j] = std::uniform_real_distribution<double>(mesh_arm->limits()[j].lower, mesh_arm->limits()[j].upper)(rng);
    const bool a = prim.check_environment(q).collision();
    const bool b = mesh.check_environment(q).collision();
    if (a) {
      ++hits;
      EXPECT_TRUE(b) << "config " << i;
    }
    if (!b) {
      EXPECT_GT(prim.clearance(q).distance, 0.0);
    }
  }
  EXPECT_GT(hits, 10);
}

TEST(CollisionWorld, LargeMeshChecks) {
  // A 100k-triangle sphere mesh as a link: loads, builds its BVH once, answers correctly.
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("reflexplan_bigmesh_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  {
    std::ofstream out(dir / "ball.stl", std::ios::binary);
    const int n_lat = 224, n_lon = 224;  // 2 * 224 * 224 = 100,352 triangles
    const std::uint32_t count = 2u * n_lat * n_lon;
    char header[80] = {};
    out.write(header, 80);
    out.write(reinterpret_cast<const char*>(&count), 4);
    const auto vertex = [](int i, int j, int n_lat_, int n_lon_) {
      const double th = M_PI * i / n_lat_, ph = 2 * M_PI * j / n_lon_;
      return Eigen::Vector3f(float(0.2 * std::sin(th) * std::cos(ph)), float(0.2 * std::sin(th) * std::sin(ph)),
                             float(0.2 * std::cos(th)));
    };
    for (int i = 0; i < n_lat; ++i)
      for (int j = 0; j < n_lon; ++j) {
        const Eigen::Vector3f a = vertex(i, j, n_lat, n_lon), b = vertex(i + 1, j, n_lat, n_lon),
                              c = vertex(i + 1, j + 1, n_lat, n_lon), d = vertex(i, j + 1, n_lat, n_lon);
        for (const auto& tri : {std::array<Eigen::Vector3f, 3>{a, b, c}, std::array<Eigen::Vector3f, 3>{a, c, d}}) {
          const float normal[3] = {0, 0, 0};
          out.write(reinterpret_cast<const char*>(normal), 12);
          for (const auto& v : tri) out.write(reinterpret_cast<const char*>(v.data()), 12);
          const char attr[2] = {0, 0};
          out.write(attr, 2);
        }
      }
  }
  std::ofstream(dir / "big.urdf") << R"(<robot name="big"><link name="world"/>
    <link name="body"><collision><geometry><mesh filename="ball.stl"/></geometry></collision></link>
    <joint name="x" type="prismatic"><parent link="world"/><child link="body"/><axis xyz="1 0 0"/><limit lower="-5" upper="5" velocity="1" effort="1"/></joint>
  </robot>)";
  auto model = std::make_shared<const RobotModel>(RobotModel::from_urdf_file(dir / "big.urdf"));
  const auto& g = std::get<MeshGeometry>(model->links()[1].collisions[0].geometry);
  EXPECT_GE(g.mesh->triangles.size(), 100000u);
  CollisionWorldOptions options;
  options.padding = 0.01;
  CollisionWorld world(model, options);
  maps::OccupancyMap map(0.02);
  map.insert({maps::Box{{0.1, 1.0, 1.0}}, maps::Pose::translation(0.5, 0, 0)}, maps::Voxelization::kCentreInside);
  world.set_map(map.share());
  // the box face is at x = 0.44 (voxel centres from 0.45 inward, voxel edge at 0.44)
  EXPECT_TRUE(world.check(std::vector<double>{0.3}).collision());    // sphere reaches 0.5
  EXPECT_TRUE(world.check(std::vector<double>{0.235}).collision());  // 5 mm gap < 10 mm padding
  EXPECT_FALSE(world.check(std::vector<double>{0.2}).collision());   // 40 mm gap
  std::filesystem::remove_all(dir);
}

TEST(CollisionWorld, WrongSizesAndOptionsAreRejected) {
  CollisionWorldOptions options;
  options.padding = -1;
  EXPECT_THROW(CollisionWorld(arm(), options), std::invalid_argument);
  options = {};
  options.allowed_pairs = {{"base_link", "no_such_link"}};
  EXPECT_THROW(CollisionWorld(arm(), options), std::invalid_argument);
  CollisionWorld world(arm());
  EXPECT_THROW(world.check(std::vector<double>{0, 0}), std::invalid_argument);
  EXPECT_FALSE(world.within_limits(std::vector<double>{0, 0, 0, 0, 0, 10}));
  EXPECT_TRUE(world.within_limits(std::vector<double>(6, 0.0)));
}

// The monitor's pattern: a reader thread takes a fresh snapshot per query and checks the robot
// against it while a writer keeps publishing updates. Every answer must match the snapshot it came
// from (even stamps: block at A, odd: block at B). Run under ThreadSanitizer too.
TEST(CollisionWorld, QueriesOnSnapshotsDuringMapUpdates) {
  const maps::Primitive block_a{maps::Box{{0.4, 0.4, 0.4}}, maps::Pose::translation(0.2, 0.2, 0.2)};
  const maps::Primitive block_b{maps::Box{{0.4, 0.4, 0.4}}, maps::Pose::translation(1.2, 0.2, 0.2)};
  maps::OccupancyMap start(0.05);
  start.insert(block_a, maps::Voxelization::kCentreInside);
  maps::SharedMap shared(start);
  auto ball = ball_robot(0.05);
  CollisionWorldOptions options;
  options.padding = 0.0;
  std::atomic<bool> done{false};
  std::atomic<int> wrong{0}, queries{0};
  std::thread reader([&] {
    CollisionWorld world(ball, options);
    while (!done.load()) {
      const maps::MapSnapshot s = shared.snapshot();
      world.set_map(s);
      const bool at_a = world.check(std::vector<double>{0.2, 0.2, 0.2}).collision();
      const bool at_b = world.check(std::vector<double>{1.2, 0.2, 0.2}).collision();
      if (at_a != (s.stamp % 2 == 0) || at_b != (s.stamp % 2 == 1)) ++wrong;
      ++queries;
    }
  });
  const int updates = reflexplan::test::scaled(40, 1000);
  for (int i = 0; i < updates; ++i) {
    const bool to_b = i % 2 == 0;
    shared.update([&](octomap::OcTree& t) {
      const maps::Aabb gone = to_b ? maps::Aabb{{0, 0, 0}, {0.4, 0.4, 0.4}} : maps::Aabb{{1.0, 0, 0}, {1.4, 0.4, 0.4}};
      maps::clear_box(t, gone);
      maps::Aabb changed = gone;
      changed.extend(maps::insert_primitive(t, to_b ? block_b : block_a, maps::Voxelization::kCentreInside));
      return changed;
    });
  }
  while (queries.load() < 5) std::this_thread::yield();
  done = true;
  reader.join();
  EXPECT_EQ(wrong.load(), 0) << "of " << queries.load() << " queries";
}

// Both octree narrow phases give the same verdicts on the real map.
TEST(CollisionWorld, LeafCubeAndFclOcTreeTraversalsAgree) {
  REFLEXPLAN_SEEDED(63);
  std::mt19937_64 rng(seed);
  const maps::OccupancyMap map = maps::OccupancyMap::load(kSource / "scenarios/maps/geb079.bt");
  const maps::Aabb b = map.occupied_bounds();
  auto drone = std::make_shared<const RobotModel>(RobotModel::from_urdf_file(kRobots / "drone.urdf"));
  CollisionWorldOptions fast, fcl_tree;
  fcl_tree.map_traversal = MapTraversal::kFclOcTree;
  CollisionWorld a(drone, fast), c(drone, fcl_tree, a.acm());
  a.set_map(map.share());
  c.set_map(map.share());
  std::uniform_real_distribution<double> ux(b.min.x, b.max.x), uy(b.min.y, b.max.y), uz(0.2, 2.5), yaw(-3, 3);
  int hits = 0;
  for (int i = 0; i < reflexplan::test::scaled(300, 20000); ++i) {
    const std::vector<double> q = {ux(rng), uy(rng), uz(rng), yaw(rng)};
    const bool ha = a.check(q).collision();
    EXPECT_EQ(ha, c.check(q).collision()) << "q = " << q[0] << " " << q[1] << " " << q[2] << " " << q[3];
    hits += ha;
  }
  EXPECT_GT(hits, 10);
}
