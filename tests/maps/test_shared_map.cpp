#include <atomic>
#include <thread>

#include <gtest/gtest.h>

#include "reflexplan/maps/shared_map.hpp"
#include "support/seed.hpp"

using namespace reflexplan::maps;

namespace {

// Counts occupied voxels of `tree` inside box (voxel centres).
std::size_t occupied_in(const octomap::OcTree& tree, const Aabb& box) {
  std::size_t n = 0;
  const double r = tree.getResolution();
  for (double x = box.min.x + 0.5 * r; x < box.max.x; x += r)
    for (double y = box.min.y + 0.5 * r; y < box.max.y; y += r)
      for (double z = box.min.z + 0.5 * r; z < box.max.z; z += r) {
        const octomap::OcTreeNode* node = tree.search(x, y, z);
        if (node && tree.isNodeOccupied(node)) ++n;
      }
  return n;
}

const Primitive kBlockA{Box{{0.4, 0.4, 0.4}}, Pose::translation(0.2, 0.2, 0.2)};
const Primitive kBlockB{Box{{0.4, 0.4, 0.4}}, Pose::translation(1.2, 0.2, 0.2)};
const Aabb kRegionA{{0, 0, 0}, {0.4, 0.4, 0.4}};
const Aabb kRegionB{{1.0, 0, 0}, {1.4, 0.4, 0.4}};

}  // namespace

TEST(SharedMap, StampsAndChangeRegions) {
  SharedMap shared(OccupancyMap(0.1), 3);
  EXPECT_EQ(shared.stamp(), 0u);
  const MapSnapshot s0 = shared.snapshot();
  const auto s1 = shared.update([](octomap::OcTree& t) {
    return insert_primitive(t, kBlockA, Voxelization::kCentreInside);
  });
  EXPECT_EQ(s1, 1u);
  // The old snapshot is immutable: still empty.
  EXPECT_EQ(count_occupied_leaves(*s0.tree), 0u);
  EXPECT_EQ(s0.stamp, 0u);
  const MapSnapshot now = shared.snapshot();
  EXPECT_EQ(now.stamp, 1u);
  EXPECT_EQ(occupied_in(*now.tree, kRegionA), 64u);

  shared.update([](octomap::OcTree& t) {
    return insert_primitive(t, kBlockB, Voxelization::kCentreInside);
  });
  ChangeSummary c = shared.changes_since(1);
  EXPECT_TRUE(c.complete);
  EXPECT_EQ(c.up_to, 2u);
  EXPECT_NEAR(c.region.min.x, 1.0, 1e-6);  // only B changed since stamp 1
  c = shared.changes_since(0);
  EXPECT_NEAR(c.region.min.x, 0.0, 1e-6);
  EXPECT_NEAR(c.region.max.x, 1.4, 1e-6);
  EXPECT_TRUE(shared.changes_since(2).region.empty());

  // History of 3: after 4 updates, stamp 0 is no longer covered.
  shared.update([](octomap::OcTree&) { return Aabb{}; });
  shared.update([](octomap::OcTree&) { return Aabb{}; });
  EXPECT_FALSE(shared.changes_since(0).complete);
  EXPECT_TRUE(shared.changes_since(1).complete);
}

TEST(SharedMap, FailedEditPublishesNothing) {
  SharedMap shared(OccupancyMap(0.1));
  EXPECT_THROW(shared.update([](octomap::OcTree& t) -> Aabb {
    insert_primitive(t, kBlockA, Voxelization::kCentreInside);
    throw std::runtime_error("sensor failed");
  }),
               std::runtime_error);
  EXPECT_EQ(shared.stamp(), 0u);
  EXPECT_EQ(count_occupied_leaves(*shared.snapshot().tree), 0u);
}

// A writer alternates the map between two states (block A present / block B present) with one
// update each; readers must always see exactly one of the states — never a mix, never a partial
// block — and stamps that never go backwards. Run this under ThreadSanitizer (docs/world-model.md).
TEST(SharedMap, ConcurrentReadersNeverSeeTornUpdates) {
  OccupancyMap start(0.05);
  start.insert(kBlockA, Voxelization::kCentreInside);
  SharedMap shared(start);
  const std::size_t full = occupied_in(start.tree(), kRegionA);
  ASSERT_EQ(full, 512u);
  const int updates = reflexplan::test::scaled(60, 2000);
  std::atomic<bool> done{false};
  std::atomic<int> bad{0};
  std::atomic<long> reads{0};
  std::vector<std::thread> readers;
  for (int r = 0; r < 3; ++r)
    readers.emplace_back([&] {
      std::uint64_t last = 0;
      while (!done.load()) {
        const MapSnapshot s = shared.snapshot();
        if (s.stamp < last) ++bad;
        last = s.stamp;
        const std::size_t a = occupied_in(*s.tree, kRegionA);
        const std::size_t b = occupied_in(*s.tree, kRegionB);
        const bool state_a = a == full && b == 0;
        const bool state_b = a == 0 && b == full;
        if (!(state_a || state_b)) ++bad;
        // even stamps: A, odd: B (the writer's protocol)
        if ((s.stamp % 2 == 0) != state_a) ++bad;
        ++reads;
      }
    });
  for (int i = 0; i < updates; ++i) {
    const bool to_b = i % 2 == 0;
    shared.update([&](octomap::OcTree& t) {
      const Aabb gone = to_b ? kRegionA : kRegionB;
      const double r = t.getResolution();
      for (double x = gone.min.x + 0.5 * r; x < gone.max.x; x += r)
        for (double y = gone.min.y + 0.5 * r; y < gone.max.y; y += r)
          for (double z = gone.min.z + 0.5 * r; z < gone.max.z; z += r)
            t.setNodeValue(x, y, z, t.getClampingThresMinLog());
      Aabb changed = gone;
      changed.extend(insert_primitive(t, to_b ? kBlockB : kBlockA, Voxelization::kCentreInside));
      return changed;
    });
  }
  // let readers observe the final state too
  while (reads.load() < 10) std::this_thread::yield();
  done = true;
  for (auto& t : readers) t.join();
  EXPECT_EQ(bad.load(), 0) << "after " << reads.load() << " reads";
  EXPECT_EQ(shared.stamp(), static_cast<std::uint64_t>(updates));
}
