// Speed of the sensed-world layer: depth-sensor simulation and ray insertion, map snapshots.
#include <filesystem>

#include <benchmark/benchmark.h>

#include "support/latency.hpp"
#include "reflexplan/maps/sensors.hpp"
#include "reflexplan/maps/shared_map.hpp"

using namespace reflexplan::maps;

namespace {

// A 6 x 4 x 2.5 m room with a few boxes and pillars; the camera stands at one end.
GroundTruth room() {
  GroundTruth w;
  w.add_static({Box{{6, 4, 0.1}}, Pose::translation(3, 0, -0.05)});
  w.add_static({Box{{0.1, 4, 2.5}}, Pose::translation(6.05, 0, 1.25)});
  w.add_static({Box{{6, 0.1, 2.5}}, Pose::translation(3, 2.05, 1.25)});
  w.add_static({Box{{6, 0.1, 2.5}}, Pose::translation(3, -2.05, 1.25)});
  for (int i = 0; i < 6; ++i) {
    w.add_static({Box{{0.4, 0.4, 0.8}}, Pose::translation(1.5 + 0.7 * i, (i % 2 ? 0.8 : -0.8), 0.4)});
    w.add_static({Cylinder{0.1, 2.5}, Pose::translation(2 + 0.6 * i, (i % 2 ? -1.4 : 1.4), 1.25)});
  }
  return w;
}

const Pose kCamera{{0.2, 0, 1.2}, Quaternion::from_rpy(0, 0.3, 0)};

// 160 x 120 rays (1.0 x 0.75 rad, 1/159 rad spacing), 4 m range.
void BM_DepthCamera_Measure(benchmark::State& state) {
  const GroundTruth world = room();
  RangeSensor camera = RangeSensor::depth_camera({});
  RangeScan scan;
  reflexplan::bench::Latency lat(state);
  for (auto _ : state) lat.time([&] { camera.measure(kCamera, world, scan); });
  state.counters["rays"] = static_cast<double>(camera.ray_count());
}
BENCHMARK(BM_DepthCamera_Measure)->Unit(benchmark::kMicrosecond);

// Measurement plus OctoMap ray insertion (argument: resolution in mm). The first scan into an
// empty map (which allocates every node along 19,200 rays) is done before timing; the loop times
// the steady state of a sensor re-observing a known room. BM_DepthCamera_FirstScan times the
// first scan alone.
void BM_DepthCamera_MeasureAndInsert(benchmark::State& state) {
  const GroundTruth world = room();
  RangeSensor camera = RangeSensor::depth_camera({});
  OccupancyMap map(state.range(0) / 1000.0);
  RangeScan scan;
  camera.measure(kCamera, world, scan);
  insert_scan(map.mutable_tree(), scan);
  reflexplan::bench::Latency lat(state);
  for (auto _ : state)
    lat.time([&] {
      camera.measure(kCamera, world, scan);
      insert_scan(map.mutable_tree(), scan);
    });
  state.counters["occupied_leaves"] = static_cast<double>(map.occupied_leaf_count());
}
BENCHMARK(BM_DepthCamera_MeasureAndInsert)->Arg(20)->Arg(50)->Unit(benchmark::kMillisecond);

void BM_DepthCamera_FirstScan(benchmark::State& state) {
  const GroundTruth world = room();
  RangeSensor camera = RangeSensor::depth_camera({});
  RangeScan scan;
  camera.measure(kCamera, world, scan);
  for (auto _ : state) {
    OccupancyMap map(state.range(0) / 1000.0);
    insert_scan(map.mutable_tree(), scan);
  }
}
BENCHMARK(BM_DepthCamera_FirstScan)->Arg(20)->Arg(50)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_PerfectSensing(benchmark::State& state) {
  GroundTruth world = room();
  OccupancyMap map(0.05);
  for (auto _ : state) insert_perfect(map.mutable_tree(), world, {0.2, 0, 1.2}, 3.0);
}
BENCHMARK(BM_PerfectSensing)->Unit(benchmark::kMillisecond);

// Copy-on-write cost on the real map (143,729 occupied leaves): one update = one tree copy.
void BM_SharedMap_UpdateGeb079(benchmark::State& state) {
  const OccupancyMap map = OccupancyMap::load(std::filesystem::path(REFLEXPLAN_SOURCE_DIR) / "scenarios/maps/geb079.bt");
  SharedMap shared(map);
  for (auto _ : state)
    shared.update([](octomap::OcTree& t) {
      t.updateNode(octomap::point3d(0.0f, 0.0f, 1.0f), true);
      return Aabb{{0, 0, 1}, {0, 0, 1}};
    });
}
BENCHMARK(BM_SharedMap_UpdateGeb079)->Unit(benchmark::kMillisecond);

void BM_SharedMap_Snapshot(benchmark::State& state) {
  SharedMap shared(OccupancyMap(0.05));
  for (auto _ : state) benchmark::DoNotOptimize(shared.snapshot());
}
BENCHMARK(BM_SharedMap_Snapshot);

}  // namespace

BENCHMARK_MAIN();
