#pragma once
/// @file
/// CollisionWorld: collision, clearance and certified sweep queries of one robot against the
/// sensed OctoMap and explicit primitive obstacles, plus self-collision.
///
/// Frames: everything in the robot model frame W (the root link frame), which is also the frame
/// of the map and obstacles. Units: metres, radians, seconds.
///
/// Padding: environment checks use the robot geometry grown by `padding` (boxes by 2·padding per
/// edge, spheres and cylinders by padding in radius and 2·padding in length; for mesh links the
/// check is "distance < padding"). Collision-free with padding therefore means every point of the
/// true robot is at least `padding` away from the environment. Unknown (never observed) map space
/// counts as free; occupied means OctoMap's occupancy threshold (0.5 by default).
///
/// Thread safety: queries mutate internal buffers (link poses, FCL transforms); use one
/// CollisionWorld per thread. They can share the RobotModel and the allowed-collision matrix
/// (pass `acm()` of the first world to the others) and the same map snapshot.

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <octomap/OcTree.h>
#include <Eigen/Geometry>

#include "reflexplan/collision/robot_model.hpp"
#include "reflexplan/maps/primitives.hpp"
#include "reflexplan/maps/shared_map.hpp"

namespace reflexplan::collision {

/// Which link pairs are never checked against each other for self-collision.
class AllowedCollisionMatrix {
 public:
  explicit AllowedCollisionMatrix(std::size_t link_count = 0)
      : n_(link_count), allowed_(link_count * link_count, false) {}
  void allow(std::size_t a, std::size_t b) { allowed_[a * n_ + b] = allowed_[b * n_ + a] = true; }
  void forbid(std::size_t a, std::size_t b) { allowed_[a * n_ + b] = allowed_[b * n_ + a] = false; }
  bool allowed(std::size_t a, std::size_t b) const { return a == b || allowed_[a * n_ + b]; }
  std::size_t size() const { return n_; }

 private:
  std::size_t n_;
  std::vector<bool> allowed_;
};

/// How robot bodies are tested against the octree once the broad phase (occupied leaves in the
/// body's padded bounding box) found candidates.
enum class MapTraversal {
  /// Each candidate leaf cube is culled by the body's bounding shape, then tested with FCL's
  /// shape-vs-box narrow phase. Default: as fast as kFclOcTree when the robot is clear of the
  /// map, about 2.4x faster in clutter (bench_collision, docs/world-model.md).
  kLeafCubes,
  /// FCL's fcl::OcTree traversal (collide(shape, octree)); kept for comparison.
  kFclOcTree,
};

struct CollisionWorldOptions {
  MapTraversal map_traversal = MapTraversal::kLeafCubes;
  double padding = 0.01;      ///< environment safety padding (m, >= 0)
  double self_padding = 0.0;  ///< padding between robot links (m, >= 0)
  /// Random configurations sampled to find link pairs that always or never collide.
  std::size_t acm_samples = 3000;
  std::uint64_t acm_seed = 1;
  /// Exclude pairs that collided in none of the samples (MoveIt's "never in collision").
  bool exclude_never_colliding = true;
  /// Extra pairs to exclude, by link name. Throws if a name is not a link.
  std::vector<std::pair<std::string, std::string>> allowed_pairs;
};

enum class ContactKind { kNone, kSelf, kMap, kObstacle };

/// Result of a collision check: the first colliding pair found.
struct CollisionReport {
  ContactKind kind = ContactKind::kNone;
  int link = -1;        ///< robot link index (RobotModel::links())
  int other_link = -1;  ///< second link for kSelf
  int obstacle = -1;    ///< obstacle id for kObstacle
  bool collision() const { return kind != ContactKind::kNone; }
  /// e.g. "link 'forearm' vs map" or "link 'tool' vs link 'base'".
  std::string describe(const RobotModel& model) const;
};

/// Minimum distance of the robot (unpadded) to the environment.
struct Clearance {
  double distance = 0.0;  ///< m; 0 when touching or penetrating; +inf if there is no environment
  int link = -1;          ///< closest link
  int obstacle = -1;      ///< closest obstacle id, -1 for the map
  Eigen::Vector3d point_on_robot_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d point_on_environment_W = Eigen::Vector3d::Zero();
};

/// Result of a sweep check along a motion.
struct SweepReport {
  bool collision_free = true;
  /// Time (trajectory) or path parameter in [0, 1] (segment) of the first colliding sample.
  double time = 0.0;
  CollisionReport contact;
  std::size_t samples = 0;         ///< configurations checked
  double step_displacement = 0.0;  ///< bound on any point's motion between samples (m)
  /// True when self-collision is certified too (self_padding > 0); otherwise self-collision is
  /// only checked at the samples.
  bool self_collision_certified = false;
};

/// A motion t -> q, writing q(t) into the span (size dof()).
using Motion = std::function<void(double t, std::span<double> q)>;

class CollisionWorld {
 public:
  /// Builds padded geometry and, unless `acm` is given, the allowed-collision matrix.
  /// Throws std::invalid_argument for negative padding or unknown link names.
  CollisionWorld(std::shared_ptr<const RobotModel> model, const CollisionWorldOptions& options = {},
                 std::shared_ptr<const AllowedCollisionMatrix> acm = nullptr);
  ~CollisionWorld();
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;

  const RobotModel& model() const { return *model_; }
  const CollisionWorldOptions& options() const { return options_; }
  std::shared_ptr<const AllowedCollisionMatrix> acm() const { return acm_; }

  /// Uses `tree` (e.g. MapSnapshot::tree) as the sensed environment; null clears it.
  void set_map(std::shared_ptr<const octomap::OcTree> tree);
  void set_map(const maps::MapSnapshot& snapshot) { set_map(snapshot.tree); }
  /// Adds an explicit obstacle (world frame); returns its id. `name` (optional, e.g. from a
  /// scenario file) is what describe() reports instead of the id.
  int add_obstacle(const maps::Primitive& obstacle, std::string name = {});
  /// The name given to obstacle `id`, or "" (also for unknown ids).
  const std::string& obstacle_name(int id) const;
  /// Like CollisionReport::describe, naming obstacles: "link 'tool' vs obstacle 'table'".
  std::string describe(const CollisionReport& report) const;
  void clear_obstacles();

  /// q inside the position limits (continuous joints are unbounded).
  bool within_limits(std::span<const double> q) const;
  /// Self and environment collision at q (first pair found). Size of q: model().dof().
  CollisionReport check(std::span<const double> q);
  CollisionReport check_self(std::span<const double> q);
  CollisionReport check_environment(std::span<const double> q);
  /// Validity for a planner: within limits and collision-free (with padding).
  bool is_valid(std::span<const double> q) { return within_limits(q) && !check(q).collision(); }

  /// Minimum distance of any link to the environment (map and obstacles), unpadded geometry.
  Clearance clearance(std::span<const double> q);

  /// Certified check of the straight segment q_a -> q_b: configurations are sampled so that no
  /// point of any link moves more than the padding between samples (from the kinematic motion
  /// bound). Requires padding > 0. `time` in the report is the path parameter in [0, 1].
  SweepReport check_segment(std::span<const double> q_a, std::span<const double> q_b);
  /// Certified check of a motion on [t0, t1] whose joint speeds never exceed `max_speed`
  /// (rad/s or m/s per dof; empty = the model's velocity limits): the time step is chosen so no
  /// point moves more than the padding between samples. Returns the first colliding time.
  SweepReport check_trajectory(const Motion& motion, double t0, double t1, std::span<const double> max_speed = {});

  /// Number of check() calls so far (also those made by is_valid and the sweeps); for profiling.
  std::size_t check_count() const { return check_count_; }

  /// Link poses of the last query (links() order).
  const std::vector<Eigen::Isometry3d>& link_poses() const { return X_WL_; }

 private:
  struct Impl;
  void update_poses(std::span<const double> q);
  CollisionReport self_collision_at_current_poses() const;
  std::shared_ptr<const RobotModel> model_;
  CollisionWorldOptions options_;
  std::shared_ptr<const AllowedCollisionMatrix> acm_;
  std::vector<Eigen::Isometry3d> X_WL_;
  std::vector<double> q_buffer_;
  std::size_t check_count_ = 0;
  std::unique_ptr<Impl> impl_;
};

}  // namespace reflexplan::collision
