#pragma once
/// @file
/// Small value types of the world model: points, rotations, rigid poses and axis-aligned boxes.
/// All lengths are in metres. A pose X_WB maps coordinates in frame B to coordinates in frame W.

#include <algorithm>
#include <cmath>
#include <limits>

namespace reflexplan::maps {

/// A point or vector in 3-D, metres (or unitless for directions).
struct Vec3 {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;

  friend Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
  friend Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
  friend Vec3 operator*(double s, Vec3 a) { return {s * a.x, s * a.y, s * a.z}; }
  friend Vec3 operator*(Vec3 a, double s) { return {s * a.x, s * a.y, s * a.z}; }
  friend bool operator==(Vec3 a, Vec3 b) = default;
};

inline double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 cross(Vec3 a, Vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double norm(Vec3 a) { return std::sqrt(dot(a, a)); }

/// A rotation as a unit quaternion (w, x, y, z). The default is the identity.
struct Quaternion {
  double w = 1.0;
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;

  /// Rotation of `angle` radians about the unit `axis` (right-hand rule).
  static Quaternion from_axis_angle(Vec3 axis, double angle);
  /// Rotation from roll, pitch, yaw in radians (URDF convention: R = Rz(yaw) Ry(pitch) Rx(roll)).
  static Quaternion from_rpy(double roll, double pitch, double yaw);
  /// Rotates vector v.
  Vec3 rotate(Vec3 v) const;
  /// Inverse (conjugate) rotation.
  Quaternion conjugate() const { return {w, -x, -y, -z}; }
  /// Hamilton product: (a * b).rotate(v) == a.rotate(b.rotate(v)).
  friend Quaternion operator*(const Quaternion& a, const Quaternion& b);
};

/// A rigid transform X_AB (rotation then translation): p_A = rotation.rotate(p_B) + position.
struct Pose {
  Vec3 position;          ///< origin of frame B expressed in frame A, metres
  Quaternion orientation; ///< orientation of frame B relative to frame A

  static Pose translation(double x, double y, double z) { return {{x, y, z}, {}}; }
  /// Maps a point from frame B to frame A.
  Vec3 transform(Vec3 p_B) const { return orientation.rotate(p_B) + position; }
  /// Maps a point from frame A to frame B.
  Vec3 inverse_transform(Vec3 p_A) const { return orientation.conjugate().rotate(p_A - position); }
  /// Composition X_AC = X_AB * X_BC.
  friend Pose operator*(const Pose& X_AB, const Pose& X_BC) {
    return {X_AB.transform(X_BC.position), X_AB.orientation * X_BC.orientation};
  }
};

/// An axis-aligned box [min, max] in some frame (metres). Empty when min > max in any axis.
struct Aabb {
  Vec3 min{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
           std::numeric_limits<double>::infinity()};
  Vec3 max{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
           -std::numeric_limits<double>::infinity()};

  bool empty() const { return min.x > max.x || min.y > max.y || min.z > max.z; }
  /// Grows the box to contain point p.
  void extend(Vec3 p) {
    min = {std::min(min.x, p.x), std::min(min.y, p.y), std::min(min.z, p.z)};
    max = {std::max(max.x, p.x), std::max(max.y, p.y), std::max(max.z, p.z)};
  }
  /// Grows the box to contain box b (an empty b changes nothing).
  void extend(const Aabb& b) {
    if (b.empty()) return;
    extend(b.min);
    extend(b.max);
  }
  /// Grows the box by `margin` metres on every side.
  Aabb inflated(double margin) const {
    if (empty()) return *this;
    return {{min.x - margin, min.y - margin, min.z - margin},
            {max.x + margin, max.y + margin, max.z + margin}};
  }
  bool contains(Vec3 p) const {
    return p.x >= min.x && p.x <= max.x && p.y >= min.y && p.y <= max.y && p.z >= min.z &&
           p.z <= max.z;
  }
  bool intersects(const Aabb& b) const {
    return !empty() && !b.empty() && min.x <= b.max.x && b.min.x <= max.x && min.y <= b.max.y &&
           b.min.y <= max.y && min.z <= b.max.z && b.min.z <= max.z;
  }
};

}  // namespace reflexplan::maps
