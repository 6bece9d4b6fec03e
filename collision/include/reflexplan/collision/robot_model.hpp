#pragma once
/// @file
/// RobotModel: a robot's kinematic tree and collision geometry, read from URDF.
///
/// Frames: the root link's frame is the model frame W (for a mobile robot whose URDF starts with a
/// fixed "world"/"odom" link and virtual joints, W is that world frame). Every link L has its URDF
/// frame; X_WL is its pose in W. Units: SI (m, rad, s).
///
/// Configuration q: one value per *actuated* joint — revolute, continuous and prismatic joints
/// that are not mimic followers — in the order the joints appear in the URDF file. Mimic joints
/// follow their leader: q_follower = multiplier * q_leader + offset. Mobile bases are URDFs with
/// virtual joints (prismatic x, y; continuous yaw; prismatic z for a free-flyer), so arms, bases
/// and mobile manipulators share this one abstraction.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "reflexplan/collision/errors.hpp"
#include "reflexplan/collision/mesh.hpp"

namespace fcl {
template <typename S>
class OBBRSS;
template <typename BV>
class BVHModel;
}  // namespace fcl

namespace reflexplan::collision {

enum class JointType { kRevolute, kContinuous, kPrismatic, kFixed };

/// Limits of one actuated joint. Positions in rad (revolute, continuous) or m (prismatic);
/// velocity, acceleration and jerk in rad/s, rad/s², rad/s³ or m/s, m/s², m/s³.
/// Continuous joints have lower = -inf, upper = +inf.
struct JointLimits {
  double lower = 0.0;
  double upper = 0.0;
  double velocity = 0.0;
  double acceleration = 0.0;
  double jerk = 0.0;
};

/// Defaults used when neither the URDF nor a sidecar gives a value (URDF has no acceleration and
/// jerk limits at all). Documented defaults:
///   velocity      = 1.0 (rad/s or m/s), only when the URDF has no <limit velocity> (> 0)
///   acceleration  = acceleration_per_velocity * velocity   (default 2 /s)
///   jerk          = jerk_per_acceleration * acceleration   (default 10 /s)
struct LimitDefaults {
  double velocity = 1.0;
  double acceleration_per_velocity = 2.0;
  double jerk_per_acceleration = 10.0;
};

struct BoxGeometry {
  Eigen::Vector3d size;  ///< full edge lengths (m)
};
struct SphereGeometry {
  double radius;  ///< m
};
struct CylinderGeometry {
  double radius;  ///< m
  double length;  ///< full length along the geometry frame's z (m)
};
struct MeshGeometry {
  std::string uri;             ///< as written in the URDF
  std::filesystem::path path;  ///< resolved file
  Eigen::Vector3d scale{1, 1, 1};
  std::shared_ptr<const TriangleMesh> mesh;  ///< scaled triangles, geometry frame (may be null if
                                             ///< meshes were not loaded)
  /// Bounding-volume hierarchy over `mesh`, built once at load time (shared by all users).
  std::shared_ptr<fcl::BVHModel<fcl::OBBRSS<double>>> bvh;
};
using Geometry = std::variant<BoxGeometry, SphereGeometry, CylinderGeometry, MeshGeometry>;

/// One `<collision>` element: a shape G placed in its link frame L by X_LG.
struct CollisionElement {
  Geometry geometry;
  Eigen::Isometry3d X_LG = Eigen::Isometry3d::Identity();
  /// Radius of the smallest ball centred on the link frame origin that contains the shape (m).
  double reach = 0.0;
};

struct Link {
  std::string name;
  int parent_joint = -1;  ///< index into joints(); -1 for the root link
  std::vector<CollisionElement> collisions;
};

struct Joint {
  std::string name;
  JointType type = JointType::kFixed;
  int parent_link = -1;
  int child_link = -1;
  /// X_PJ: the joint frame J in the parent link frame P; at zero displacement the child frame is J.
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();
  /// Unit axis in J (rotation axis, or translation direction).
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();
  /// Index into q for actuated joints, -1 for fixed joints and mimic followers.
  int dof = -1;
  /// For mimic followers: the leader's q index, multiplier and offset (q = m * q_leader + offset).
  int mimic_dof = -1;
  double mimic_multiplier = 1.0;
  double mimic_offset = 0.0;
};

struct RobotModelOptions {
  /// Extra package search roots (the CLI's --package-path), searched before ROS_PACKAGE_PATH.
  std::vector<std::filesystem::path> package_path;
  bool use_ros_package_path = true;
  /// Acceleration/jerk sidecar (YAML). Empty: use `<urdf stem>.limits.yaml` beside the URDF if it
  /// exists. See scenarios/robots/README.md for the format.
  std::filesystem::path limits_file;
  LimitDefaults defaults;
  /// Load mesh files (off: mesh geometry is kept with a null mesh and ignored by collision).
  bool load_meshes = true;
};

class RobotModel {
 public:
  /// Reads a URDF file. Throws RobotModelError / MeshError naming the file and element for: a
  /// missing file, malformed XML, leftover xacro (${...}, $(...), <xacro:...>), an unknown or
  /// unsupported joint type, a revolute/prismatic joint without <limit>, a link defined twice or
  /// the child of two joints, unknown geometry, an unresolvable package:// URI, a corrupt or empty
  /// mesh, and bad sidecar content.
  static RobotModel from_urdf_file(const std::filesystem::path& path, const RobotModelOptions& options = {});
  /// Same, from a string; `source_name` appears in messages and `base_dir` resolves relative paths.
  static RobotModel from_urdf_string(const std::string& xml, const RobotModelOptions& options = {},
                                     const std::string& source_name = "<string>",
                                     const std::filesystem::path& base_dir = ".");

  const std::string& name() const { return name_; }
  /// Number of actuated joints (length of q).
  std::size_t dof() const { return dof_joint_.size(); }
  /// Names of the actuated joints, in q order.
  const std::vector<std::string>& dof_names() const { return dof_names_; }
  /// Index of an actuated joint in q, if `joint_name` is one.
  std::optional<std::size_t> dof_index(const std::string& joint_name) const;
  /// Per-dof limits, in q order.
  const std::vector<JointLimits>& limits() const { return limits_; }
  /// Replaces the limits (sizes must match dof(); values validated) and recomputes the motion
  /// bounds. Throws std::invalid_argument.
  void set_limits(std::vector<JointLimits> limits);
  /// Reads an acceleration/jerk/velocity sidecar (YAML) and applies it.
  void apply_limits_file(const std::filesystem::path& path);

  /// Links in topological order (parents before children); links()[0] is the root.
  const std::vector<Link>& links() const { return links_; }
  /// Joints in topological order (joint i moves links()[joints()[i].child_link]).
  const std::vector<Joint>& joints() const { return joints_; }
  std::optional<std::size_t> link_index(const std::string& link_name) const;
  std::size_t link_count() const { return links_.size(); }

  /// Forward kinematics: X_WL for every link (in links() order) at configuration q.
  /// Sizes: q.size() == dof(), X_WL.size() == link_count(). Allocation-free; no checks beyond
  /// sizes (asserted in debug builds).
  void forward_kinematics(std::span<const double> q, std::span<Eigen::Isometry3d> X_WL) const;
  /// Convenience overload that allocates the result.
  std::vector<Eigen::Isometry3d> forward_kinematics(std::span<const double> q) const;

  /// Motion bound M (link_count x dof, row-major): for any two configurations q_a, q_b and the
  /// straight segment between them, no point of link l's collision geometry moves farther than
  /// sum_j M(l, j) * |q_b[j] - q_a[j]| (m). Derived from the kinematics: for a revolute joint the
  /// largest possible distance from its axis, for a prismatic joint 1; mimic multipliers included.
  double motion_bound(std::size_t link, std::size_t dof) const { return motion_bound_[link * dof_joint_.size() + dof]; }
  /// Largest distance any point of any link moves along the straight segment q_a -> q_b (m).
  double max_displacement(std::span<const double> q_a, std::span<const double> q_b) const;

  /// Links joined by a joint (either way) — used to seed the allowed-collision matrix.
  bool adjacent(std::size_t link_a, std::size_t link_b) const;

  /// The URDF file (empty for strings).
  const std::filesystem::path& source() const { return source_; }

 private:
  friend class UrdfReader;
  RobotModel() = default;
  void compute_motion_bounds();
  void prepare_kinematics();

  // Per joint, precomputed for the forward kinematics: X_PJ has no rotation (the product with it
  // keeps the parent's rotation), and the index k of a revolute axis ±e_k (-1 for other axes).
  struct JointKinematics {
    bool translation_only = false;
    int axis_index = -1;
  };

  std::string name_;
  std::filesystem::path source_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  std::vector<JointKinematics> joint_kinematics_;
  std::vector<int> dof_joint_;  // q index -> joint index
  std::vector<std::string> dof_names_;
  std::vector<JointLimits> limits_;
  std::vector<double> motion_bound_;
  LimitDefaults defaults_;
  std::vector<bool> velocity_from_urdf_;
};

}  // namespace reflexplan::collision
