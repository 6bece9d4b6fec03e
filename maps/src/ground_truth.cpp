#include "reflexplan/maps/ground_truth.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace reflexplan::maps {
namespace {

// Slab test of a ray against an AABB; returns false when the box is missed within [0, t_max].
bool ray_hits_box(Vec3 o, Vec3 d, const Aabb& b, double t_max) {
  double t0 = 0.0;
  double t1 = t_max;
  const double oc[3] = {o.x, o.y, o.z};
  const double dc[3] = {d.x, d.y, d.z};
  const double lo[3] = {b.min.x, b.min.y, b.min.z};
  const double hi[3] = {b.max.x, b.max.y, b.max.z};
  for (int i = 0; i < 3; ++i) {
    if (std::abs(dc[i]) < 1e-300) {
      if (oc[i] < lo[i] || oc[i] > hi[i]) return false;
      continue;
    }
    double ta = (lo[i] - oc[i]) / dc[i];
    double tb = (hi[i] - oc[i]) / dc[i];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

}  // namespace

GroundTruth::Entry GroundTruth::make_entry(const Primitive& primitive, const std::string& what) {
  validate(primitive, what);
  return {primitive, bounds(primitive)};
}

void GroundTruth::add_static(const Primitive& primitive) {
  static_.push_back(make_entry(primitive, "static obstacle " + std::to_string(static_.size())));
}

void GroundTruth::set_dynamic(const std::string& id, const Primitive& primitive) {
  Entry e = make_entry(primitive, "dynamic obstacle '" + id + "'");
  for (Dynamic& d : dynamic_)
    if (d.id == id) {
      d.entry = e;
      return;
    }
  dynamic_.push_back({id, e});
}

bool GroundTruth::remove_dynamic(const std::string& id) {
  const auto it = std::find_if(dynamic_.begin(), dynamic_.end(),
                               [&](const Dynamic& d) { return d.id == id; });
  if (it == dynamic_.end()) return false;
  dynamic_.erase(it);
  return true;
}

std::vector<Primitive> GroundTruth::primitives() const {
  std::vector<Primitive> out;
  out.reserve(size());
  for (const Entry& e : static_) out.push_back(e.primitive);
  for (const Dynamic& d : dynamic_) out.push_back(d.entry.primitive);
  return out;
}

std::optional<double> GroundTruth::ray_cast(Vec3 o, Vec3 d, double max_range) const {
  std::optional<double> best;
  double limit = max_range;
  const auto consider = [&](const Entry& e) {
    if (!ray_hits_box(o, d, e.box, limit)) return;
    const std::optional<double> t = maps::ray_cast(e.primitive, o, d, limit);
    if (t && (!best || *t < *best)) {
      best = t;
      limit = *t;
    }
  };
  for (const Entry& e : static_) consider(e);
  for (const Dynamic& dyn : dynamic_) consider(dyn.entry);
  return best;
}

double GroundTruth::signed_distance(Vec3 p) const {
  double best = std::numeric_limits<double>::infinity();
  for (const Entry& e : static_) best = std::min(best, maps::signed_distance(e.primitive, p));
  for (const Dynamic& d : dynamic_)
    best = std::min(best, maps::signed_distance(d.entry.primitive, p));
  return best;
}

}  // namespace reflexplan::maps
