// Speed of the robot-body layer: forward kinematics, full-robot collision checks and clearance of
// the 6-DOF arm against 0.02 m OctoMaps holding about 1e4, 1e5 and 1e6 occupied voxels.
//
// Map distribution ("shell"): occupied voxels drawn uniformly at random in the box
// [-2, 2] x [-2, 2] x [0, 2] m outside a ball of radius 1.0 m around the shoulder, i.e. nearly
// all of the reachable workspace is free (the wrist centre reaches 0.84 m, only the stretched tool
// tip reaches 1.03 m). Most checks run to completion (no early exit) with obstacles near links.
// Distribution ("cluttered"): the same density also inside the ball (except the robot's base), so many configurations
// collide and checks may stop at the first contact.
// Configurations: 4096 uniform samples within the joint limits (seed 7), cycled.
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include <benchmark/benchmark.h>

#include "support/latency.hpp"
#include "reflexplan/collision/collision_world.hpp"

using namespace reflexplan::collision;
namespace maps = reflexplan::maps;

namespace {

const std::filesystem::path kRobots = std::filesystem::path(REFLEXPLAN_SOURCE_DIR) / "scenarios/robots";

std::shared_ptr<const RobotModel> arm() {
  static auto model = std::make_shared<const RobotModel>(RobotModel::from_urdf_file(kRobots / "arm6.urdf"));
  return model;
}

std::shared_ptr<const RobotModel> mesh_arm() {
  RobotModelOptions o;
  o.package_path = {kRobots};
  static auto model = std::make_shared<const RobotModel>(RobotModel::from_urdf_file(kRobots / "arm6_meshes.urdf", o));
  return model;
}

const std::vector<std::vector<double>>& configurations() {
  static const std::vector<std::vector<double>> qs = [] {
    std::mt19937_64 rng(7);
    std::vector<std::vector<double>> out(4096, std::vector<double>(6));
    for (auto& q : out)
      for (std::size_t j = 0; j < 6; ++j)
        q[j] = std::uniform_real_distribution<double>(arm()->limits()[j].lower, arm()->limits()[j].upper)(rng);
    return out;
  }();
  return qs;
}

// Builds (once per size and kind) a 0.02 m map with about `target` occupied voxels.
std::shared_ptr<const octomap::OcTree> clutter_map(long target, bool inside_too) {
  static std::map<std::pair<long, bool>, std::shared_ptr<const octomap::OcTree>> cache;
  const auto key = std::make_pair(target, inside_too);
  if (auto it = cache.find(key); it != cache.end()) return it->second;
  const double res = 0.02;
  auto tree = std::make_shared<octomap::OcTree>(res);
  const int nx = 200, ny = 200, nz = 100;
  std::size_t candidates = 0;
  const Eigen::Vector3d shoulder(0, 0, 0.26);
  const auto centre = [&](int i, int j, int k) { return Eigen::Vector3d(-2 + (i + 0.5) * res, -2 + (j + 0.5) * res, (k + 0.5) * res); };
  // The robot's own base (r < 0.15 m, z < 0.3 m) is always kept free.
  const auto allowed = [&](const Eigen::Vector3d& c) {
    if (std::hypot(c.x(), c.y()) < 0.15 && c.z() < 0.3) return false;
    return inside_too || (c - shoulder).norm() > 1.0;
  };
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k)
        if (allowed(centre(i, j, k))) ++candidates;
  const double p = std::min(1.0, static_cast<double>(target) / static_cast<double>(candidates));
  std::mt19937_64 rng(11);
  std::bernoulli_distribution pick(p);
  const float occ = tree->getClampingThresMaxLog();
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k) {
        const Eigen::Vector3d c = centre(i, j, k);
        if (!allowed(c)) continue;
        if (pick(rng)) tree->setNodeValue(octomap::point3d(float(c.x()), float(c.y()), float(c.z())), occ, true);
      }
  tree->updateInnerOccupancy();
  cache[key] = tree;
  return tree;
}

long voxel_count(const octomap::OcTree& t) {
  long n = 0;
  for (auto it = t.begin_leafs(); it != t.end_leafs(); ++it)
    if (t.isNodeOccupied(*it)) n += 1L << (3 * (16 - it.getDepth()));
  return n;
}

void BM_ForwardKinematics_Arm(benchmark::State& state) {
  const auto model = arm();
  std::vector<Eigen::Isometry3d> X(model->link_count());
  const auto& qs = configurations();
  std::size_t i = 0;
  for (auto _ : state) {
    model->forward_kinematics(qs[i++ & 4095], X);
    benchmark::DoNotOptimize(X.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ForwardKinematics_Arm)->Unit(benchmark::kNanosecond);

void BM_ForwardKinematics_MobileManipulator(benchmark::State& state) {
  static const RobotModel model = RobotModel::from_urdf_file(kRobots / "mobile_manipulator.urdf");
  std::vector<Eigen::Isometry3d> X(model.link_count());
  std::vector<double> q(9, 0.3);
  for (auto _ : state) {
    q[0] += 1e-9;
    model.forward_kinematics(q, X);
    benchmark::DoNotOptimize(X.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ForwardKinematics_MobileManipulator)->Unit(benchmark::kNanosecond);

enum Query { kCheck, kClearance };

void run_world(benchmark::State& state, std::shared_ptr<const RobotModel> model, bool inside_too, Query query,
               MapTraversal traversal = MapTraversal::kLeafCubes) {
  const auto tree = clutter_map(state.range(0), inside_too);
  CollisionWorldOptions options;
  options.padding = 0.01;
  options.map_traversal = traversal;
  static std::map<const RobotModel*, std::shared_ptr<const AllowedCollisionMatrix>> acms;
  CollisionWorld world(model, options, acms.count(model.get()) ? acms[model.get()] : nullptr);
  acms[model.get()] = world.acm();
  world.set_map(tree);
  const auto& qs = configurations();
  std::size_t i = 0, collisions = 0;
  {
    reflexplan::bench::Latency lat(state);
    for (auto _ : state) {
      const auto& q = qs[i++ & 4095];
      lat.time([&] {
        if (query == kCheck) {
          collisions += world.check(q).collision();
        } else {
          benchmark::DoNotOptimize(world.clearance(q).distance);
        }
      });
    }
  }
  state.counters["voxels"] = static_cast<double>(voxel_count(*tree));
  if (query == kCheck) state.counters["colliding_share"] = static_cast<double>(collisions) / static_cast<double>(std::max<std::size_t>(i, 1));
}

void BM_CollisionCheck_Arm_Shell(benchmark::State& s) { run_world(s, arm(), false, kCheck); }
void BM_CollisionCheck_Arm_Cluttered(benchmark::State& s) { run_world(s, arm(), true, kCheck); }
void BM_Clearance_Arm_Shell(benchmark::State& s) { run_world(s, arm(), false, kClearance); }
void BM_CollisionCheck_MeshArm_Shell(benchmark::State& s) { run_world(s, mesh_arm(), false, kCheck); }
void BM_CollisionCheck_Arm_Shell_FclOcTree(benchmark::State& s) { run_world(s, arm(), false, kCheck, MapTraversal::kFclOcTree); }
void BM_CollisionCheck_Arm_Cluttered_FclOcTree(benchmark::State& s) { run_world(s, arm(), true, kCheck, MapTraversal::kFclOcTree); }
BENCHMARK(BM_CollisionCheck_Arm_Shell_FclOcTree)->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CollisionCheck_Arm_Cluttered_FclOcTree)->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CollisionCheck_Arm_Shell)->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CollisionCheck_Arm_Cluttered)->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Clearance_Arm_Shell)->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CollisionCheck_MeshArm_Shell)->Arg(100000)->Unit(benchmark::kMicrosecond);

// A link whose collision mesh is a 100,352-triangle sphere (r = 0.2 m), on a prismatic x joint,
// moved through the 1e5-voxel shell map; 0.01 m padding (mesh padding = distance per voxel).
void BM_CollisionCheck_100kTriangleMesh(benchmark::State& state) {
  static std::shared_ptr<const RobotModel> model = [] {
    const auto dir = std::filesystem::temp_directory_path() / "reflexplan_bench_mesh";
    std::filesystem::create_directories(dir);
    std::ofstream out(dir / "ball.stl", std::ios::binary);
    const int n = 224;
    const std::uint32_t count = 2u * n * n;
    char header[80] = {};
    out.write(header, 80);
    out.write(reinterpret_cast<const char*>(&count), 4);
    const auto v = [&](int i, int j) {
      const double th = M_PI * i / n, ph = 2 * M_PI * j / n;
      return std::array<float, 3>{float(0.2 * std::sin(th) * std::cos(ph)), float(0.2 * std::sin(th) * std::sin(ph)), float(0.2 * std::cos(th))};
    };
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const auto a = v(i, j), b = v(i + 1, j), c = v(i + 1, j + 1), d = v(i, j + 1);
        for (const auto& tri : {std::array{a, b, c}, std::array{a, c, d}}) {
          const float normal[3] = {0, 0, 0};
          out.write(reinterpret_cast<const char*>(normal), 12);
          for (const auto& p : tri) out.write(reinterpret_cast<const char*>(p.data()), 12);
          out.write("\0\0", 2);
        }
      }
    out.close();
    std::ofstream(dir / "big.urdf") << R"(<robot name="big"><link name="world"/>
      <link name="body"><collision><geometry><mesh filename="ball.stl"/></geometry></collision></link>
      <joint name="x" type="prismatic"><parent link="world"/><child link="body"/><origin xyz="0 0 0.5"/>
      <axis xyz="1 0 0"/><limit lower="-2" upper="2" velocity="1" effort="1"/></joint></robot>)";
    return std::make_shared<const RobotModel>(RobotModel::from_urdf_file(dir / "big.urdf"));
  }();
  CollisionWorldOptions options;
  options.padding = 0.01;
  CollisionWorld world(model, options);
  world.set_map(clutter_map(100000, false));
  std::vector<double> q(1);
  std::size_t i = 0, hits = 0;
  {
    reflexplan::bench::Latency lat(state);
    for (auto _ : state) {
      q[0] = -1.9 + 3.8 * static_cast<double>(i++ % 1000) / 1000.0;  // sweeps through free space and clutter
      lat.time([&] { hits += world.check(q).collision(); });
    }
  }
  state.counters["colliding_share"] = static_cast<double>(hits) / static_cast<double>(std::max<std::size_t>(i, 1));
}
BENCHMARK(BM_CollisionCheck_100kTriangleMesh)->Unit(benchmark::kMicrosecond);

void BM_SelfCollision_Arm(benchmark::State& state) {
  CollisionWorld world(arm());
  const auto& qs = configurations();
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(world.check_self(qs[i++ & 4095]).collision());
}
BENCHMARK(BM_SelfCollision_Arm)->Unit(benchmark::kMicrosecond);

// Certified sweep of a 0.5 rad joint-space segment at 0.01 m padding, 1e5-voxel shell map.
void BM_SweepSegment_Arm(benchmark::State& state) {
  CollisionWorldOptions options;
  options.padding = 0.01;
  CollisionWorld world(arm(), options);
  world.set_map(clutter_map(100000, false));
  const auto& qs = configurations();
  std::size_t i = 0;
  double samples = 0;
  for (auto _ : state) {
    const auto& a = qs[i++ & 4095];
    std::vector<double> b = a;
    for (double& v : b) v += 0.5 / std::sqrt(6.0);
    const SweepReport r = world.check_segment(a, b);
    samples += static_cast<double>(r.samples);
  }
  state.counters["samples_per_sweep"] = samples / static_cast<double>(state.iterations());
}
BENCHMARK(BM_SweepSegment_Arm)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
