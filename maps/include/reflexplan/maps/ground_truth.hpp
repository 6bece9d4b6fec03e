#pragma once
/// @file
/// GroundTruth: the real world of a simulation (static primitives plus movable dynamic obstacles),
/// used to simulate sensors and to evaluate runs. Planner and monitor never see it directly.
/// All geometry in the world frame W, metres.

#include <optional>
#include <string>
#include <vector>

#include "reflexplan/maps/primitives.hpp"

namespace reflexplan::maps {

class GroundTruth {
 public:
  /// Adds a fixed solid. Throws std::invalid_argument for a degenerate primitive.
  void add_static(const Primitive& primitive);
  /// Adds the dynamic obstacle `id` or moves/replaces it.
  void set_dynamic(const std::string& id, const Primitive& primitive);
  /// Removes the dynamic obstacle `id`; returns false if there was none.
  bool remove_dynamic(const std::string& id);

  /// All solids, static first then dynamic in insertion order.
  std::vector<Primitive> primitives() const;
  std::size_t size() const { return static_.size() + dynamic_.size(); }

  /// Distance t (m) to the first solid along origin + t * direction (unit), t in [0, max_range].
  std::optional<double> ray_cast(Vec3 origin_W, Vec3 direction_W, double max_range) const;
  /// Minimum signed distance (m) of p_W to any solid (+infinity if the world is empty).
  double signed_distance(Vec3 p_W) const;

 private:
  struct Entry {
    Primitive primitive;
    Aabb box;
  };
  struct Dynamic {
    std::string id;
    Entry entry;
  };
  static Entry make_entry(const Primitive& primitive, const std::string& what);
  std::vector<Entry> static_;
  std::vector<Dynamic> dynamic_;
};

}  // namespace reflexplan::maps
