#pragma once
/// @file
/// Errors of the robot-description layer. Every message names the file and, where there is one,
/// the element (link, joint, collision index, attribute, key).

#include <stdexcept>

namespace reflexplan::collision {

/// A URDF, limits sidecar or package:// reference that cannot be used.
class RobotModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A mesh file that is missing, unreadable, corrupt or empty.
class MeshError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace reflexplan::collision
