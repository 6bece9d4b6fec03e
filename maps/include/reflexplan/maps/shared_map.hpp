#pragma once
/// @file
/// SharedMap: the sensed OctoMap shared between one writer (sensor integration, scenario events)
/// and many readers (collision monitor, planner) by copy-on-write.
///
/// Every published version is immutable. A reader takes a MapSnapshot (a reference-counted
/// pointer to one version plus its change stamp) and may query it for as long as it likes; it
/// never sees a half-applied update. The writer edits a private copy and publishes it with a
/// pointer swap, so it never waits for readers. The only lock is held for copying or swapping one
/// shared_ptr. Cost: each update copies the tree once (see docs/world-model.md for figures);
/// batch several edits into one `update` call.

#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>

#include <octomap/OcTree.h>

#include "reflexplan/maps/geometry.hpp"
#include "reflexplan/maps/occupancy_map.hpp"

namespace reflexplan::maps {

/// One immutable version of the sensed map. `tree` is never null.
struct MapSnapshot {
  std::shared_ptr<const octomap::OcTree> tree;
  /// Change stamp of this version: 0 for the initial map, +1 per published update.
  std::uint64_t stamp = 0;
};

/// What changed between two stamps.
struct ChangeSummary {
  /// World box containing every voxel changed in (since, current]; empty if nothing changed.
  Aabb region;
  /// False when the history no longer reaches back to `since`: treat the whole map as changed.
  bool complete = true;
  /// Stamp the summary reaches up to (the current stamp when it was computed).
  std::uint64_t up_to = 0;
};

class SharedMap {
 public:
  /// Starts from `initial` (copied), keeping the change regions of the last `history` updates.
  explicit SharedMap(const OccupancyMap& initial, std::size_t history = 1024);

  /// The current version. Never blocks for longer than a shared_ptr copy.
  MapSnapshot snapshot() const;
  /// The current change stamp.
  std::uint64_t stamp() const;

  /// Applies `edit` to a private copy of the current version and publishes the result.
  /// `edit` returns the world box of what it changed. Writers are serialized; readers are not
  /// blocked. Returns the new stamp. If `edit` throws, nothing is published.
  std::uint64_t update(const std::function<Aabb(octomap::OcTree&)>& edit);

  /// Union of the regions changed by updates with stamps in (since, stamp()].
  ChangeSummary changes_since(std::uint64_t since) const;

  double resolution() const { return resolution_; }

 private:
  struct Change {
    std::uint64_t stamp;
    Aabb region;
  };
  double resolution_;
  std::size_t history_limit_;
  mutable std::mutex publish_mutex_;  // guards current_, stamp_, history_
  std::mutex writer_mutex_;           // serializes writers
  std::shared_ptr<const octomap::OcTree> current_;
  std::uint64_t stamp_ = 0;
  std::deque<Change> history_;
};

}  // namespace reflexplan::maps
