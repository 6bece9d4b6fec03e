#include "reflexplan/maps/primitives.hpp"

#include <cmath>
#include <stdexcept>

namespace reflexplan::maps {
namespace {

bool positive(double v) { return std::isfinite(v) && v > 0.0; }

// Ray / axis-aligned slab box [-h, h] in the primitive frame. Returns entry t (>=0) if hit.
std::optional<double> ray_box(Vec3 o, Vec3 d, Vec3 h, double max_range) {
  double t0 = 0.0;
  double t1 = max_range;
  const double oc[3] = {o.x, o.y, o.z};
  const double dc[3] = {d.x, d.y, d.z};
  const double hc[3] = {h.x, h.y, h.z};
  for (int i = 0; i < 3; ++i) {
    if (std::abs(dc[i]) < 1e-300) {
      if (oc[i] < -hc[i] || oc[i] > hc[i]) return std::nullopt;
      continue;
    }
    double ta = (-hc[i] - oc[i]) / dc[i];
    double tb = (hc[i] - oc[i]) / dc[i];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return std::nullopt;
  }
  return t0;
}

std::optional<double> ray_sphere(Vec3 o, Vec3 d, double r, double max_range) {
  const double b = dot(o, d);
  const double c = dot(o, o) - r * r;
  if (c <= 0.0) return 0.0;  // inside
  const double disc = b * b - c;
  if (disc < 0.0) return std::nullopt;
  const double t = -b - std::sqrt(disc);
  if (t < 0.0 || t > max_range) return std::nullopt;
  return t;
}

std::optional<double> ray_cylinder(Vec3 o, Vec3 d, double r, double half, double max_range) {
  // Intersect the infinite cylinder x^2 + y^2 <= r^2 and the slab |z| <= half.
  double t0 = 0.0;
  double t1 = max_range;
  // slab
  if (std::abs(d.z) < 1e-300) {
    if (o.z < -half || o.z > half) return std::nullopt;
  } else {
    double ta = (-half - o.z) / d.z;
    double tb = (half - o.z) / d.z;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  // infinite cylinder
  const double a = d.x * d.x + d.y * d.y;
  const double b = o.x * d.x + o.y * d.y;
  const double c = o.x * o.x + o.y * o.y - r * r;
  if (a < 1e-300) {
    if (c > 0.0) return std::nullopt;
  } else {
    const double disc = b * b - a * c;
    if (disc < 0.0) return std::nullopt;
    const double s = std::sqrt(disc);
    t0 = std::max(t0, (-b - s) / a);
    t1 = std::min(t1, (-b + s) / a);
  }
  if (t0 > t1) return std::nullopt;
  return t0;
}

}  // namespace

void validate(const Primitive& primitive, const std::string& what) {
  const auto fail = [&](const std::string& msg) { throw std::invalid_argument(what + ": " + msg); };
  std::visit(
      [&](const auto& s) {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, Box>) {
          if (!positive(s.size.x) || !positive(s.size.y) || !positive(s.size.z))
            fail("box size must be finite and > 0 in x, y and z");
        } else if constexpr (std::is_same_v<T, Sphere>) {
          if (!positive(s.radius)) fail("sphere radius must be finite and > 0");
        } else {
          if (!positive(s.radius) || !positive(s.length))
            fail("cylinder radius and length must be finite and > 0");
        }
      },
      primitive.shape);
  const Vec3 p = primitive.pose.position;
  const Quaternion q = primitive.pose.orientation;
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
    fail("pose position must be finite");
  const double qn = q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z;
  if (!std::isfinite(qn) || std::abs(qn - 1.0) > 1e-6) fail("pose orientation must be a unit quaternion");
}

double signed_distance(const Primitive& primitive, Vec3 p_W) {
  const Vec3 p = primitive.pose.inverse_transform(p_W);
  return std::visit(
      [&](const auto& s) -> double {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, Box>) {
          const Vec3 q{std::abs(p.x) - 0.5 * s.size.x, std::abs(p.y) - 0.5 * s.size.y,
                       std::abs(p.z) - 0.5 * s.size.z};
          const Vec3 outside{std::max(q.x, 0.0), std::max(q.y, 0.0), std::max(q.z, 0.0)};
          return norm(outside) + std::min(std::max(q.x, std::max(q.y, q.z)), 0.0);
        } else if constexpr (std::is_same_v<T, Sphere>) {
          return norm(p) - s.radius;
        } else {
          const double dr = std::hypot(p.x, p.y) - s.radius;
          const double dz = std::abs(p.z) - 0.5 * s.length;
          const double ox = std::max(dr, 0.0);
          const double oz = std::max(dz, 0.0);
          return std::hypot(ox, oz) + std::min(std::max(dr, dz), 0.0);
        }
      },
      primitive.shape);
}

std::optional<double> ray_cast(const Primitive& primitive, Vec3 origin_W, Vec3 direction_W,
                               double max_range) {
  const Vec3 o = primitive.pose.inverse_transform(origin_W);
  const Vec3 d = primitive.pose.orientation.conjugate().rotate(direction_W);
  return std::visit(
      [&](const auto& s) -> std::optional<double> {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, Box>) {
          return ray_box(o, d, 0.5 * s.size, max_range);
        } else if constexpr (std::is_same_v<T, Sphere>) {
          return ray_sphere(o, d, s.radius, max_range);
        } else {
          return ray_cylinder(o, d, s.radius, 0.5 * s.length, max_range);
        }
      },
      primitive.shape);
}

Aabb bounds(const Primitive& primitive) {
  const Pose& X = primitive.pose;
  // Half extents of the rotated local box: sum over local axes of |R e_i| * h_i.
  const auto rotated_half = [&](Vec3 h) {
    const Vec3 ex = X.orientation.rotate({1, 0, 0});
    const Vec3 ey = X.orientation.rotate({0, 1, 0});
    const Vec3 ez = X.orientation.rotate({0, 0, 1});
    return Vec3{std::abs(ex.x) * h.x + std::abs(ey.x) * h.y + std::abs(ez.x) * h.z,
                std::abs(ex.y) * h.x + std::abs(ey.y) * h.y + std::abs(ez.y) * h.z,
                std::abs(ex.z) * h.x + std::abs(ey.z) * h.y + std::abs(ez.z) * h.z};
  };
  Vec3 half = std::visit(
      [&](const auto& s) -> Vec3 {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, Box>) {
          return rotated_half(0.5 * s.size);
        } else if constexpr (std::is_same_v<T, Sphere>) {
          return {s.radius, s.radius, s.radius};
        } else {
          // Tight box of a cylinder: along world axis k, r * sqrt(1 - a_k^2) + h * |a_k|.
          const Vec3 a = X.orientation.rotate({0, 0, 1});
          const double h = 0.5 * s.length;
          const auto e = [&](double ak) {
            return s.radius * std::sqrt(std::max(0.0, 1.0 - ak * ak)) + h * std::abs(ak);
          };
          return {e(a.x), e(a.y), e(a.z)};
        }
      },
      primitive.shape);
  return {X.position - half, X.position + half};
}

}  // namespace reflexplan::maps
