#pragma once
/// @file
/// Simulated range sensors that cast rays against GroundTruth and integrate what they see into an
/// OctoMap with ray insertion (free space along each ray is cleared, end points marked).
///
/// Sensor frame S (ROS body convention): x forward along the optical axis, y left, z up.
/// The sensor pose X_WS places S in the world frame W. Angles in radians, ranges in metres.

#include <cstdint>
#include <random>
#include <vector>

#include <octomap/OcTree.h>

#include "reflexplan/maps/geometry.hpp"
#include "reflexplan/maps/ground_truth.hpp"
#include "reflexplan/maps/occupancy_map.hpp"

namespace reflexplan::maps {

/// A depth camera: a rectangular grid of rays centred on +x of S.
struct DepthCameraModel {
  double horizontal_fov = 1.0;              ///< full horizontal field of view (rad), about z_S
  double vertical_fov = 0.75;               ///< full vertical field of view (rad), about y_S
  double angular_resolution = 1.0 / 159.0;  ///< angle between neighbouring rays (rad)
  double max_range = 4.0;                   ///< rays longer than this report "no return" (m)
  double min_range = 0.0;                   ///< returns closer than this are dropped (m)
};

/// A planar laser scanner: a fan of rays in the x-y plane of S.
struct LaserScannerModel {
  double angle_min = -2.0;                   ///< first ray angle about z_S (rad), 0 = +x_S
  double angle_max = 2.0;                    ///< last ray angle (rad)
  double angular_resolution = 0.25 * 3.14159265358979 / 180.0;  ///< between rays (rad)
  double max_range = 10.0;                   ///< m
  double min_range = 0.0;                    ///< m
};

/// Optional Gaussian range noise; reproducible for a given seed.
struct SensorNoise {
  double range_stddev = 0.0;  ///< standard deviation of the measured range (m); 0 = exact
  std::uint64_t seed = 0;
};

/// One measurement in the world frame.
struct RangeScan {
  Vec3 origin_W;                  ///< sensor origin (m)
  std::vector<Vec3> hits_W;       ///< end points of rays that hit a solid within range
  std::vector<Vec3> no_returns_W; ///< points at max_range of rays that hit nothing
  double max_range = 0.0;         ///< the sensor's max range (m)
};

/// A range sensor: fixed ray directions in S, computed once at construction.
class RangeSensor {
 public:
  /// Throws std::invalid_argument for non-positive fields of view, resolution or range.
  static RangeSensor depth_camera(const DepthCameraModel& model, SensorNoise noise = {});
  static RangeSensor laser_scanner(const LaserScannerModel& model, SensorNoise noise = {});

  std::size_t ray_count() const { return directions_S_.size(); }
  double max_range() const { return max_range_; }
  /// Unit ray directions in the sensor frame S.
  const std::vector<Vec3>& directions() const { return directions_S_; }

  /// Casts every ray from pose X_WS against `world`, writing into `scan` (capacity reused).
  void measure(const Pose& X_WS, const GroundTruth& world, RangeScan& scan);
  RangeScan measure(const Pose& X_WS, const GroundTruth& world);

 private:
  RangeSensor(std::vector<Vec3> directions, double min_range, double max_range, SensorNoise noise);
  std::vector<Vec3> directions_S_;
  double min_range_;
  double max_range_;
  SensorNoise noise_;
  std::mt19937_64 rng_;
};

/// Integrates `scan` with OctoMap's ray insertion: voxels along each ray are updated as free
/// (also for rays without return, up to max range), hit voxels as occupied. Returns the world box
/// of all voxels that may have changed.
Aabb insert_scan(octomap::OcTree& tree, const RangeScan& scan);

/// "Perfect" sensing: inside the ball of radius `range` around origin_W, every voxel is set to the
/// ground truth directly — voxels of solids occupied (Voxelization `mode`), previously occupied
/// voxels not in any solid freed. Returns the world box of the ball.
Aabb insert_perfect(octomap::OcTree& tree, const GroundTruth& world, Vec3 origin_W, double range,
                    Voxelization mode = Voxelization::kTouching);

}  // namespace reflexplan::maps
