#pragma once
/// @file
/// Solid geometric primitives with a pose: the ground-truth building blocks of maps.
/// Frames: each primitive has its own frame P, centred on the primitive; `pose` is X_WP.

#include <optional>
#include <string>
#include <variant>

#include "reflexplan/maps/geometry.hpp"

namespace reflexplan::maps {

/// Solid box centred on its frame origin; `size` holds the full edge lengths along x, y, z (m).
struct Box {
  Vec3 size;
};
/// Solid ball centred on its frame origin; radius in metres.
struct Sphere {
  double radius = 0.0;
};
/// Solid cylinder centred on its frame origin, axis along its frame's z; radius and full length (m).
/// (The same convention as URDF's `<cylinder>`.)
struct Cylinder {
  double radius = 0.0;
  double length = 0.0;
};

using Shape = std::variant<Box, Sphere, Cylinder>;

/// A solid shape placed in the world: `pose` is X_WP, the shape frame in the world frame W.
struct Primitive {
  Shape shape;
  Pose pose;
};

/// Throws std::invalid_argument (naming `what`) when a dimension is not finite and positive.
void validate(const Primitive& primitive, const std::string& what = "primitive");

/// Signed distance (m) from world point p_W to the surface: negative inside, positive outside.
/// Exact for all three shapes.
double signed_distance(const Primitive& primitive, Vec3 p_W);

/// First intersection of the ray origin_W + t * direction_W (unit direction) with the solid,
/// for t in [0, max_range]; returns t (m). A ray starting inside returns 0.
std::optional<double> ray_cast(const Primitive& primitive, Vec3 origin_W, Vec3 direction_W,
                               double max_range);

/// Axis-aligned bounding box in the world frame (tight for spheres and axis-aligned boxes).
Aabb bounds(const Primitive& primitive);

}  // namespace reflexplan::maps
