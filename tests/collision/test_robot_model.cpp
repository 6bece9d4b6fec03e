#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "reflexplan/collision/package_resolver.hpp"
#include "reflexplan/collision/robot_model.hpp"
#include "support/seed.hpp"

using namespace reflexplan::collision;
namespace fs = std::filesystem;

namespace {

const fs::path kSource = REFLEXPLAN_SOURCE_DIR;
const fs::path kRobots = kSource / "scenarios/robots";
const fs::path kRosWs = kSource / "tests/collision/data/ros_ws";

Eigen::Vector3d tool_position(const RobotModel& m, const std::vector<double>& q,
                              const std::string& link = "tool_link") {
  const auto X = m.forward_kinematics(q);
  return X[*m.link_index(link)].translation();
}

void expect_near(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double tol = 1e-12) {
  EXPECT_NEAR((a - b).norm(), 0.0, tol) << "got " << a.transpose() << ", expected " << b.transpose();
}

}  // namespace

TEST(RobotModel, ArmJointOrderAndLimits) {
  const RobotModel arm = RobotModel::from_urdf_file(kRobots / "arm6.urdf");
  ASSERT_EQ(arm.dof(), 6u);
  const std::vector<std::string> names = {"shoulder_pan", "shoulder_lift", "elbow",
                                          "wrist_roll",   "wrist_bend",    "flange_roll"};
  EXPECT_EQ(arm.dof_names(), names);
  EXPECT_EQ(arm.link_count(), 8u);
  EXPECT_EQ(arm.links()[0].name, "base_link");
  // URDF limits
  EXPECT_DOUBLE_EQ(arm.limits()[1].lower, -1.745);
  EXPECT_DOUBLE_EQ(arm.limits()[1].upper, 2.269);
  EXPECT_DOUBLE_EQ(arm.limits()[2].velocity, 3.1);
  // sidecar arm6.limits.yaml found beside the URDF
  EXPECT_DOUBLE_EQ(arm.limits()[0].acceleration, 6.0);
  EXPECT_DOUBLE_EQ(arm.limits()[5].jerk, 160.0);
}

TEST(RobotModel, DocumentedDefaultsWithoutSidecar) {
  RobotModelOptions options;
  options.limits_file = "";
  // Load from a string: no file, so no sidecar is looked up.
  std::ifstream in(kRobots / "arm6.urdf");
  const std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const RobotModel arm = RobotModel::from_urdf_string(xml, options, "arm6 (string)", kRobots);
  EXPECT_DOUBLE_EQ(arm.limits()[0].velocity, 2.6);
  EXPECT_DOUBLE_EQ(arm.limits()[0].acceleration, 2.0 * 2.6);
  EXPECT_DOUBLE_EQ(arm.limits()[0].jerk, 10.0 * 2.0 * 2.6);
}

TEST(ForwardKinematics, ArmMatchesHandComputedPoses) {
  const RobotModel arm = RobotModel::from_urdf_file(kRobots / "arm6.urdf");
  // Stretched upright: 0.10 + 0.16 + 0.42 + 0.36 + 0.06 + 0.05 + 0.04 = 1.19 m.
  expect_near(tool_position(arm, {0, 0, 0, 0, 0, 0}), {0, 0, 1.19});
  // Shoulder lift +90 deg about y turns +z into +x: the arm lies horizontal at shoulder height.
  expect_near(tool_position(arm, {0, M_PI / 2, 0, 0, 0, 0}), {0.93, 0, 0.26});
  // ...and the elbow -90 deg points the forearm up again.
  expect_near(tool_position(arm, {0, M_PI / 2, -M_PI / 2, 0, 0, 0}), {0.42, 0, 0.26 + 0.51});
  // Pan +90 deg swings everything from +x to +y.
  expect_near(tool_position(arm, {M_PI / 2, M_PI / 2, 0, 0, 0, 0}), {0, 0.93, 0.26});
  // Wrist bend +90 deg at the upright pose: the last 0.05 + 0.04 + tool point along +x.
  expect_near(tool_position(arm, {0, 0, 0, 0, M_PI / 2, 0}), {0.09, 0, 1.10});
  // Orientation: wrist roll then bend compose as Rz(a) Ry(b).
  const auto X = arm.forward_kinematics(std::vector<double>{0, 0, 0, 0.3, 0.4, 0.5});
  const Eigen::Matrix3d R =
      (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()))
          .toRotationMatrix();
  EXPECT_NEAR((X[*arm.link_index("tool_link")].linear() - R).norm(), 0.0, 1e-12);
}

TEST(ForwardKinematics, MobileBasesDroneAndManipulator) {
  const RobotModel base = RobotModel::from_urdf_file(kRobots / "base.urdf");
  ASSERT_EQ(base.dof(), 3u);
  EXPECT_TRUE(std::isinf(base.limits()[2].upper));  // continuous yaw
  auto X = base.forward_kinematics(std::vector<double>{1.0, 2.0, M_PI / 2});
  const Eigen::Isometry3d& B = X[*base.link_index("base_link")];
  expect_near(B.translation(), {1, 2, 0});
  expect_near(B.linear() * Eigen::Vector3d::UnitX(), {0, 1, 0});

  const RobotModel drone = RobotModel::from_urdf_file(kRobots / "drone.urdf");
  ASSERT_EQ(drone.dof(), 4u);
  X = drone.forward_kinematics(std::vector<double>{1, -2, 3, 0.7});
  expect_near(X[*drone.link_index("body")].translation(), {1, -2, 3});

  const RobotModel mm = RobotModel::from_urdf_file(kRobots / "mobile_manipulator.urdf");
  ASSERT_EQ(mm.dof(), 9u);
  EXPECT_EQ(mm.dof_names()[0], "base_x");
  EXPECT_EQ(mm.dof_names()[3], "arm_shoulder_pan");
  std::vector<double> q(9, 0.0);
  q[0] = 2.0;
  q[2] = M_PI / 2;  // base yawed: the arm mount (0.15, 0, 0.4) goes to (0, 0.15, 0.4)
  expect_near(tool_position(mm, q, "arm_tool_link"), {2.0, 0.15, 0.4 + 1.19});
  EXPECT_DOUBLE_EQ(mm.limits()[3].acceleration, 6.0);  // sidecar
}

TEST(RobotModel, MeshArmResolvesPackageUrisEndToEnd) {
  RobotModelOptions options;
  options.package_path = {kRobots};
  const RobotModel arm = RobotModel::from_urdf_file(kRobots / "arm6_meshes.urdf", options);
  ASSERT_EQ(arm.dof(), 6u);
  const auto& tool = arm.links()[*arm.link_index("tool_link")].collisions.at(0);
  const auto* mesh = std::get_if<MeshGeometry>(&tool.geometry);
  ASSERT_NE(mesh, nullptr);
  EXPECT_EQ(mesh->path, kRobots / "arm6_description/meshes/tool_link.stl");
  ASSERT_TRUE(mesh->mesh);
  EXPECT_EQ(mesh->mesh->triangles.size(), 12u);
  // the box mesh spans the same volume as the primitive: 0.04 x 0.04 x 0.10 from z = 0
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  for (const auto& v : mesh->mesh->vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  expect_near(lo, {-0.02, -0.02, 0.0}, 1e-6);
  expect_near(hi, {0.02, 0.02, 0.10}, 1e-6);
  // same kinematics as the primitive arm
  const RobotModel prim = RobotModel::from_urdf_file(kRobots / "arm6.urdf");
  const std::vector<double> q = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6};
  expect_near(tool_position(arm, q), tool_position(prim, q));
}

TEST(RobotModel, RealWorldStyleDescription) {
  RobotModelOptions options;
  options.package_path = {kRosWs};
  options.use_ros_package_path = false;
  const fs::path urdf = kRosWs / "src/acme_gripper_bot/urdf/acme_gripper_bot.urdf";
  const RobotModel bot = RobotModel::from_urdf_file(urdf, options);
  // Actuated joints in document order; the mimic finger is not actuated.
  const std::vector<std::string> names = {"left_wheel_joint", "right_wheel_joint", "gripper_lift_joint",
                                          "left_finger_joint"};
  EXPECT_EQ(bot.dof_names(), names);
  // Wheels without <limit>: unbounded, documented default velocity.
  EXPECT_TRUE(std::isinf(bot.limits()[0].lower) && std::isinf(bot.limits()[0].upper));
  EXPECT_DOUBLE_EQ(bot.limits()[0].velocity, 1.0);
  EXPECT_DOUBLE_EQ(bot.limits()[2].velocity, 0.2);
  // The mimic finger moves opposite to its leader.
  const auto X = bot.forward_kinematics(std::vector<double>{0, 0, 0.1, 0.03});
  expect_near(X[*bot.link_index("left_finger_link")].translation(), {0.2, 0.05, 0.25 + 0.1 + 0.04});
  expect_near(X[*bot.link_index("right_finger_link")].translation(), {0.2, -0.05, 0.25 + 0.1 + 0.04});
  // Upper-case .STL (ASCII) with scale z 0.5: 0.08 m tall finger becomes 0.04 m.
  const auto& finger = std::get<MeshGeometry>(bot.links()[*bot.link_index("left_finger_link")].collisions[0].geometry);
  double zmax = 0;
  for (const auto& v : finger.mesh->vertices) zmax = std::max(zmax, v.z());
  EXPECT_NEAR(zmax, 0.04, 1e-6);
  // Both fingers share one loaded mesh (cache).
  const auto& other = std::get<MeshGeometry>(bot.links()[*bot.link_index("right_finger_link")].collisions[0].geometry);
  EXPECT_EQ(finger.mesh.get(), other.mesh.get());
  // COLLADA Z_UP: no root rotation, node translation applied (z in [0.1, 0.4], x in +-0.02).
  const auto& mast = std::get<MeshGeometry>(bot.links()[*bot.link_index("mast_link")].collisions[0].geometry);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  for (const auto& v : mast.mesh->vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  expect_near(lo, {-0.02, -0.02, 0.1}, 1e-6);
  expect_near(hi, {0.02, 0.02, 0.4}, 1e-6);
}

TEST(PackageResolver, RosPackagePathAndNameDifferentFromFolder) {
  ::setenv("ROS_PACKAGE_PATH", (kSource.string() + "/does-not-exist:" + kRosWs.string()).c_str(), 1);
  const PackageResolver resolver;
  ::unsetenv("ROS_PACKAGE_PATH");
  const auto folder = resolver.find_package("acme_gripper_description");
  ASSERT_TRUE(folder);
  EXPECT_EQ(folder->filename(), "acme_gripper_bot");
  EXPECT_FALSE(resolver.find_package("acme_gripper_bot"));  // the folder name is not the package name
  EXPECT_EQ(resolver.resolve("package://acme_gripper_description/package.xml", "/"), *folder / "package.xml");
  EXPECT_EQ(resolver.resolve("meshes/collision/FINGER.STL", *folder), *folder / "meshes/collision/FINGER.STL");
  EXPECT_EQ(resolver.resolve("file://" + (*folder / "package.xml").string(), "/"), *folder / "package.xml");
  try {
    resolver.resolve("package://no_such_pkg/m.stl", "/");
    FAIL();
  } catch (const RobotModelError& e) {
    EXPECT_NE(std::string(e.what()).find("package://no_such_pkg/m.stl"), std::string::npos) << e.what();
  }
  EXPECT_THROW(resolver.resolve("http://example.com/m.stl", "/"), RobotModelError);
}

TEST(MotionBound, BoundsTheTrueDisplacementOfGeometryPoints) {
  REFLEXPLAN_SEEDED(41);
  std::mt19937_64 rng(seed);
  for (const char* robot : {"arm6.urdf", "mobile_manipulator.urdf"}) {
    const RobotModel m = RobotModel::from_urdf_file(kRobots / robot);
    std::vector<double> qa(m.dof()), qb(m.dof()), q(m.dof());
    for (int trial = 0; trial < reflexplan::test::scaled(50, 2000); ++trial) {
      for (std::size_t j = 0; j < m.dof(); ++j) {
        const double lo = std::max(m.limits()[j].lower, -3.0), hi = std::min(m.limits()[j].upper, 3.0);
        std::uniform_real_distribution<double> u(lo, hi);
        qa[j] = u(rng);
        qb[j] = qa[j] + 0.2 * (u(rng) - qa[j]);
      }
      const double bound = m.max_displacement(qa, qb);
      // Track corner points of every collision shape along the segment.
      std::vector<Eigen::Vector3d> previous;
      std::vector<double> travelled;
      for (int k = 0; k <= 200; ++k) {
        const double s = k / 200.0;
        for (std::size_t j = 0; j < m.dof(); ++j) q[j] = qa[j] + s * (qb[j] - qa[j]);
        const auto X = m.forward_kinematics(q);
        std::size_t idx = 0;
        for (std::size_t l = 0; l < m.link_count(); ++l)
          for (const auto& c : m.links()[l].collisions)
            for (int corner = 0; corner < 8; ++corner) {
              const double r = c.reach - c.X_LG.translation().norm();
              const Eigen::Vector3d local(corner & 1 ? r : -r, corner & 2 ? r : -r, corner & 4 ? r : -r);
              const Eigen::Vector3d p = X[l] * (c.X_LG * (local / std::sqrt(3.0)));
              if (k == 0) {
                previous.push_back(p);
                travelled.push_back(0.0);
              } else {
                travelled[idx] += (p - previous[idx]).norm();
                previous[idx] = p;
              }
              ++idx;
            }
      }
      for (double t : travelled) ASSERT_LE(t, bound * (1 + 1e-9) + 1e-12) << robot << " trial " << trial;
    }
  }
}

namespace {

// A chain of eight revolute joints, one per kind of axis (the six signed unit axes, a general one,
// an unnormalized one), each joint frame at `xyz` with its own `rpy`.
std::string axis_chain_urdf(const char* xyz, const char* const (&rpy)[8]) {
  const char* axes[8] = {"1 0 0", "0 1 0", "0 0 1", "-1 0 0", "0 -1 0", "0 0 -1", "0.3 -0.5 0.8", "1 1 0"};
  std::string chain = R"(<robot name="axes"><link name="l0"/>)";
  for (int k = 0; k < 8; ++k) {
    chain += "<link name=\"l" + std::to_string(k + 1) + "\"/><joint name=\"j" + std::to_string(k) +
             "\" type=\"revolute\"><parent link=\"l" + std::to_string(k) + "\"/><child link=\"l" +
             std::to_string(k + 1) + "\"/><origin xyz=\"" + xyz + "\" rpy=\"" + rpy[k] + "\"/><axis xyz=\"" + axes[k] +
             "\"/><limit lower=\"-3\" upper=\"3\" effort=\"1\" velocity=\"1\"/></joint>";
  }
  return chain + "</robot>";
}

// Reference link poses, composed plainly: X_WP·X_PJ, then the joint's motion (a mimic joint's value
// from its leader); `rotate(X, joint, angle)` turns a revolute joint's child frame.
template <class Rotate>
std::vector<Eigen::Isometry3d> reference_poses(const RobotModel& m, const std::vector<double>& q, Rotate&& rotate) {
  std::vector<Eigen::Isometry3d> ref(m.links().size(), Eigen::Isometry3d::Identity());
  for (const Joint& j : m.joints()) {
    Eigen::Isometry3d Xc = ref[static_cast<std::size_t>(j.parent_link)] * j.X_PJ;
    if (j.type != JointType::kFixed) {
      const double v = j.dof >= 0 ? q[static_cast<std::size_t>(j.dof)]
                                  : j.mimic_multiplier * q[static_cast<std::size_t>(j.mimic_dof)] + j.mimic_offset;
      if (j.type == JointType::kPrismatic) {
        Xc.translation() += Xc.linear() * (v * j.axis);
      } else {
        rotate(Xc, j, v);
      }
    }
    ref[static_cast<std::size_t>(j.child_link)] = Xc;
  }
  return ref;
}

}  // namespace

// The forward kinematics rotates about the usual axes (±x, ±y, ±z) by two columns only; every
// link pose must equal the plain composition X_WP·X_PJ·R(axis, q) (AngleAxis), also for tilted
// axes, on the shipped robots and on a chain with every kind of axis.
TEST(ForwardKinematics, AxisAlignedJointsMatchTheGeneralRotation) {
  const char* rpy[8] = {"0.4 -0.5 0.6", "0.4 -0.5 0.6", "0.4 -0.5 0.6", "0.4 -0.5 0.6",
                        "0.4 -0.5 0.6", "0.4 -0.5 0.6", "0.4 -0.5 0.6", "0.4 -0.5 0.6"};
  std::vector<RobotModel> models;
  models.push_back(RobotModel::from_urdf_string(axis_chain_urdf("0.1 0.2 0.3", rpy)));
  for (const char* file : {"arm6.urdf", "base.urdf", "drone.urdf", "mobile_manipulator.urdf"})
    models.push_back(RobotModel::from_urdf_file(kRobots / file));
  REFLEXPLAN_SEEDED(21);
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> U(-3.0, 3.0);
  for (const RobotModel& m : models) {
    for (int trial = 0; trial < 200; ++trial) {
      std::vector<double> q(m.dof());
      for (double& v : q) v = U(g);
      const auto X = m.forward_kinematics(q);
      const auto ref = reference_poses(m, q, [](Eigen::Isometry3d& Xc, const Joint& j, double v) {
        Xc.linear() = Xc.linear() * Eigen::AngleAxisd(v, j.axis).toRotationMatrix();
      });
      for (std::size_t l = 0; l < ref.size(); ++l)
        ASSERT_NEAR((X[l].matrix() - ref[l].matrix()).norm(), 0.0, 1e-12)
            << m.name() << " link " << l << " trial " << trial;
    }
  }
}

// Joint frames without rotation skip the product with the identity: every entry of every link
// pose must equal (==) that of the full products X_WP·X_PJ with the same column rotations, also at
// configurations with exact zeros and right angles.
TEST(ForwardKinematics, SkippedIdentityProductsChangeNoValue) {
  const char* rpy[8] = {"0 0 0", "0 0 0", "0.4 -0.5 0.6", "0 0 0", "0 0 0", "0 0 1.5707963267948966", "0 0 0", "0 0 0"};
  std::vector<RobotModel> models;
  models.push_back(RobotModel::from_urdf_string(axis_chain_urdf("0.1 -0.2 0.3", rpy)));
  for (const char* file : {"arm6.urdf", "base.urdf", "drone.urdf", "mobile_manipulator.urdf"})
    models.push_back(RobotModel::from_urdf_file(kRobots / file));
  RobotModelOptions ros;  // mimic joints and rotated joint frames
  ros.package_path = {kRosWs};
  ros.use_ros_package_path = false;
  models.push_back(RobotModel::from_urdf_file(kRosWs / "src/acme_gripper_bot/urdf/acme_gripper_bot.urdf", ros));
  REFLEXPLAN_SEEDED(22);
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> U(-3.0, 3.0);
  const double special[] = {0.0, -0.0, M_PI / 2, -M_PI / 2, M_PI, 1.0};
  for (const RobotModel& m : models) {
    for (int trial = 0; trial < 300; ++trial) {
      std::vector<double> q(m.dof());
      for (double& v : q) v = trial % 3 == 0 ? special[g() % 6] : U(g);
      const auto X = m.forward_kinematics(q);
      // The same column rotations about coordinate axes as the model, AngleAxis otherwise.
      const auto ref = reference_poses(m, q, [](Eigen::Isometry3d& Xc, const Joint& j, double v) {
        int k = -1;
        for (int i = 0; i < 3; ++i)
          if (j.axis[i] == 1.0 || j.axis[i] == -1.0) k = i;
        if (k < 0 || j.axis.squaredNorm() != 1.0) {
          Xc.linear() = Xc.linear() * Eigen::AngleAxisd(v, j.axis).toRotationMatrix();
          return;
        }
        const double c = std::cos(v), s = j.axis[k] * std::sin(v);
        const int a = (k + 1) % 3, b = (k + 2) % 3;
        const Eigen::Vector3d La = Xc.linear().col(a), Lb = Xc.linear().col(b);
        Xc.linear().col(a) = c * La + s * Lb;
        Xc.linear().col(b) = c * Lb - s * La;
      });
      for (std::size_t l = 0; l < ref.size(); ++l)
        for (int e = 0; e < 16; ++e)
          ASSERT_EQ(X[l].matrix()(e), ref[l].matrix()(e)) << m.name() << " link " << l << " trial " << trial;
    }
  }
}
