#include "reflexplan/maps/geometry.hpp"

namespace reflexplan::maps {

Quaternion Quaternion::from_axis_angle(Vec3 axis, double angle) {
  const double n = norm(axis);
  if (n == 0.0) return {};
  const double s = std::sin(0.5 * angle) / n;
  return {std::cos(0.5 * angle), axis.x * s, axis.y * s, axis.z * s};
}

Quaternion Quaternion::from_rpy(double roll, double pitch, double yaw) {
  return from_axis_angle({0, 0, 1}, yaw) * from_axis_angle({0, 1, 0}, pitch) *
         from_axis_angle({1, 0, 0}, roll);
}

Vec3 Quaternion::rotate(Vec3 v) const {
  // v' = v + 2 w (u x v) + 2 u x (u x v), u = (x, y, z)
  const Vec3 u{x, y, z};
  const Vec3 t = 2.0 * cross(u, v);
  return v + w * t + cross(u, t);
}

Quaternion operator*(const Quaternion& a, const Quaternion& b) {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
          a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
          a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

}  // namespace reflexplan::maps
