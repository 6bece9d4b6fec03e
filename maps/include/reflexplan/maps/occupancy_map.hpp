#pragma once
/// @file
/// OccupancyMap: an OctoMap occupancy octree (world frame W, metres) with loading, saving,
/// construction from primitives and summary statistics.

#include <cstddef>
#include <filesystem>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>

#include <octomap/OcTree.h>

#include "reflexplan/maps/geometry.hpp"
#include "reflexplan/maps/primitives.hpp"

namespace reflexplan::maps {

/// Error raised for unreadable, corrupt or unsupported map files; the message names the file.
class MapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// How primitives are turned into voxels.
enum class Voxelization {
  /// Every voxel the solid touches is occupied (conservative: the map never under-reports).
  kTouching,
  /// Only voxels whose centre lies inside the solid are occupied.
  kCentreInside,
};

/// An OctoMap occupancy octree in the world frame W. Voxel edge = resolution (m).
/// Owns its tree; `share()` hands out a read-only reference-counted view.
class OccupancyMap {
 public:
  /// An empty map (everything unknown) with the given resolution (m, > 0).
  explicit OccupancyMap(double resolution);
  /// Takes ownership of an existing tree (must not be null).
  explicit OccupancyMap(std::shared_ptr<octomap::OcTree> tree);

  /// Loads an OctoMap file: `.bt` (binary, occupied/free bits) or `.ot` (full node data).
  /// The file is structurally validated before OctoMap parses it.
  /// Throws MapError naming the file and the problem (missing, empty, bad header, truncated,
  /// corrupt node stream, not an OcTree).
  static OccupancyMap load(const std::filesystem::path& path);

  /// Builds a map from solid primitives at `resolution` (m). Throws std::invalid_argument for a
  /// non-positive resolution or a degenerate primitive (naming its index).
  static OccupancyMap from_primitives(std::span<const Primitive> primitives, double resolution,
                                      Voxelization mode = Voxelization::kTouching);

  /// Saves to `.bt` (maximum-likelihood binary) or `.ot` (full data), chosen by extension.
  /// Throws MapError on an unknown extension or write failure.
  void save(const std::filesystem::path& path) const;

  /// Marks the voxels of `primitive` occupied (log-odds set to the clamping maximum).
  /// Returns the world box of the voxels touched.
  Aabb insert(const Primitive& primitive, Voxelization mode = Voxelization::kTouching);
  /// Marks every known voxel inside `box` free (clamping minimum). Returns `box`.
  Aabb clear(const Aabb& box);

  double resolution() const { return tree_->getResolution(); }
  /// Number of occupied leaves (after pruning a leaf may be larger than one voxel).
  std::size_t occupied_leaf_count() const;
  /// Number of occupied voxels of edge `resolution()` (pruned leaves counted by volume).
  std::size_t occupied_voxel_count() const;
  /// Bounding box of all occupied leaves (empty box if nothing is occupied), world frame.
  Aabb occupied_bounds() const;
  /// True when the voxel containing p_W is known and occupied.
  bool is_occupied(Vec3 p_W) const;
  /// True when the voxel containing p_W has never been observed.
  bool is_unknown(Vec3 p_W) const;

  const octomap::OcTree& tree() const { return *tree_; }
  octomap::OcTree& mutable_tree() { return *tree_; }
  /// Read-only shared view of the tree (stays valid while the map object lives or is moved).
  std::shared_ptr<const octomap::OcTree> share() const { return tree_; }

 private:
  std::shared_ptr<octomap::OcTree> tree_;
};

/// Counts occupied leaves of any tree (helper shared by OccupancyMap and snapshots).
std::size_t count_occupied_leaves(const octomap::OcTree& tree);
/// Bounding box of occupied leaves of any tree.
Aabb occupied_bounds(const octomap::OcTree& tree);
/// Marks every known voxel of `tree` inside `box` free; returns `box` (for SharedMap edits).
Aabb clear_box(octomap::OcTree& tree, const Aabb& box);
/// Writes the voxels of `primitive` into `tree` as occupied; returns the touched box.
Aabb insert_primitive(octomap::OcTree& tree, const Primitive& primitive, Voxelization mode);

}  // namespace reflexplan::maps
