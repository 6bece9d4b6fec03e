#include "reflexplan/maps/sensors.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace reflexplan::maps {
namespace {

void require_positive(double v, const char* what) {
  if (!std::isfinite(v) || v <= 0.0)
    throw std::invalid_argument(std::string("range sensor: ") + what + " must be finite and > 0");
}

octomap::point3d to_octomap(Vec3 p) {
  return {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)};
}

// Number of rays spanning a full angle `span` at spacing `step` (both ends included).
std::size_t ray_steps(double span, double step) {
  return static_cast<std::size_t>(std::floor(span / step + 1e-9)) + 1;
}

}  // namespace

RangeSensor::RangeSensor(std::vector<Vec3> directions, double min_range, double max_range,
                         SensorNoise noise)
    : directions_S_(std::move(directions)),
      min_range_(min_range),
      max_range_(max_range),
      noise_(noise),
      rng_(noise.seed) {}

RangeSensor RangeSensor::depth_camera(const DepthCameraModel& m, SensorNoise noise) {
  require_positive(m.horizontal_fov, "horizontal_fov");
  require_positive(m.vertical_fov, "vertical_fov");
  require_positive(m.angular_resolution, "angular_resolution");
  require_positive(m.max_range, "max_range");
  if (m.horizontal_fov >= 3.14159 || m.vertical_fov >= 3.14159)
    throw std::invalid_argument("range sensor: depth camera fields of view must be < pi");
  if (!(m.min_range >= 0.0 && m.min_range < m.max_range))
    throw std::invalid_argument("range sensor: min_range must be in [0, max_range)");
  if (!(noise.range_stddev >= 0.0))
    throw std::invalid_argument("range sensor: noise range_stddev must be >= 0");
  const std::size_t cols = ray_steps(m.horizontal_fov, m.angular_resolution);
  const std::size_t rows = ray_steps(m.vertical_fov, m.angular_resolution);
  std::vector<Vec3> dirs;
  dirs.reserve(cols * rows);
  const double h0 = -0.5 * (static_cast<double>(cols - 1) * m.angular_resolution);
  const double v0 = -0.5 * (static_cast<double>(rows - 1) * m.angular_resolution);
  for (std::size_t r = 0; r < rows; ++r) {
    const double elevation = v0 + static_cast<double>(r) * m.angular_resolution;
    for (std::size_t c = 0; c < cols; ++c) {
      const double azimuth = h0 + static_cast<double>(c) * m.angular_resolution;
      // Image-plane grid: tan-spaced rays of a pinhole camera with the given angular pitch at the
      // centre; keeps straight lines straight like a real depth image.
      Vec3 d{1.0, std::tan(azimuth), std::tan(elevation)};
      dirs.push_back((1.0 / norm(d)) * d);
    }
  }
  return RangeSensor(std::move(dirs), m.min_range, m.max_range, noise);
}

RangeSensor RangeSensor::laser_scanner(const LaserScannerModel& m, SensorNoise noise) {
  require_positive(m.angular_resolution, "angular_resolution");
  require_positive(m.max_range, "max_range");
  if (!(m.angle_max > m.angle_min))
    throw std::invalid_argument("range sensor: angle_max must be > angle_min");
  if (!(m.min_range >= 0.0 && m.min_range < m.max_range))
    throw std::invalid_argument("range sensor: min_range must be in [0, max_range)");
  if (!(noise.range_stddev >= 0.0))
    throw std::invalid_argument("range sensor: noise range_stddev must be >= 0");
  const std::size_t n = ray_steps(m.angle_max - m.angle_min, m.angular_resolution);
  std::vector<Vec3> dirs;
  dirs.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double a = m.angle_min + static_cast<double>(i) * m.angular_resolution;
    dirs.push_back({std::cos(a), std::sin(a), 0.0});
  }
  return RangeSensor(std::move(dirs), m.min_range, m.max_range, noise);
}

void RangeSensor::measure(const Pose& X_WS, const GroundTruth& world, RangeScan& scan) {
  scan.origin_W = X_WS.position;
  scan.max_range = max_range_;
  scan.hits_W.clear();
  scan.no_returns_W.clear();
  std::normal_distribution<double> gauss(0.0, noise_.range_stddev > 0 ? noise_.range_stddev : 1.0);
  for (const Vec3& d_S : directions_S_) {
    const Vec3 d = X_WS.orientation.rotate(d_S);
    std::optional<double> t = world.ray_cast(X_WS.position, d, max_range_);
    if (t && noise_.range_stddev > 0.0) *t += gauss(rng_);
    if (t && *t < min_range_) continue;  // too close: the sensor reports nothing
    if (t && *t <= max_range_) {
      scan.hits_W.push_back(X_WS.position + std::max(*t, 0.0) * d);
    } else {
      scan.no_returns_W.push_back(X_WS.position + max_range_ * d);
    }
  }
}

RangeScan RangeSensor::measure(const Pose& X_WS, const GroundTruth& world) {
  RangeScan scan;
  measure(X_WS, world, scan);
  return scan;
}

Aabb insert_scan(octomap::OcTree& tree, const RangeScan& scan) {
  Aabb changed;
  changed.extend(scan.origin_W);
  const octomap::point3d origin = to_octomap(scan.origin_W);
  octomap::Pointcloud hits;
  hits.reserve(scan.hits_W.size());
  for (const Vec3& p : scan.hits_W) {
    hits.push_back(to_octomap(p));
    changed.extend(p);
  }
  // OctoMap truncates rays longer than maxrange and then only clears free space, which is what a
  // "no return" means. Place those end points just beyond max range.
  octomap::Pointcloud misses;
  misses.reserve(scan.no_returns_W.size());
  for (const Vec3& p : scan.no_returns_W) {
    const Vec3 beyond = scan.origin_W + 1.01 * (p - scan.origin_W);
    misses.push_back(to_octomap(beyond));
    changed.extend(p);
  }
  // Lazy evaluation: leaves are updated per ray, inner nodes once at the end (much faster than
  // OctoMap's default of re-evaluating the path to the root after every voxel).
  tree.insertPointCloud(hits, origin, scan.max_range, /*lazy_eval=*/true);
  if (misses.size() > 0) tree.insertPointCloud(misses, origin, scan.max_range, /*lazy_eval=*/true);
  tree.updateInnerOccupancy();
  return changed.inflated(tree.getResolution());
}

Aabb insert_perfect(octomap::OcTree& tree, const GroundTruth& world, Vec3 origin, double range,
                    Voxelization mode) {
  if (!std::isfinite(range) || range <= 0.0)
    throw std::invalid_argument("insert_perfect: range must be finite and > 0");
  const double res = tree.getResolution();
  const Aabb ball{{origin.x - range, origin.y - range, origin.z - range},
                  {origin.x + range, origin.y + range, origin.z + range}};
  const double threshold = mode == Voxelization::kTouching ? 0.5 * std::sqrt(3.0) * res : 0.0;
  // 1) free occupied voxels that no solid explains
  std::vector<octomap::point3d> to_free;
  for (auto it = tree.begin_leafs_bbx(to_octomap(ball.min), to_octomap(ball.max));
       it != tree.end_leafs_bbx(); ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const octomap::point3d c = it.getCoordinate();
    const Vec3 cw{c.x(), c.y(), c.z()};
    if (norm(cw - origin) > range) continue;
    if (it.getSize() > res * 1.5) {
      // a pruned block: resolve it voxel by voxel
      const double h = 0.5 * it.getSize();
      for (double x = c.x() - h + 0.5 * res; x < c.x() + h; x += res)
        for (double y = c.y() - h + 0.5 * res; y < c.y() + h; y += res)
          for (double z = c.z() - h + 0.5 * res; z < c.z() + h; z += res)
            if (world.signed_distance({x, y, z}) > threshold &&
                norm(Vec3{x, y, z} - origin) <= range)
              to_free.emplace_back(x, y, z);
    } else if (world.signed_distance(cw) > threshold) {
      to_free.push_back(c);
    }
  }
  const float free_value = tree.getClampingThresMinLog();
  for (const octomap::point3d& p : to_free) tree.setNodeValue(p, free_value, true);
  // 2) mark solids within range
  const float occupied = tree.getClampingThresMaxLog();
  for (const Primitive& prim : world.primitives()) {
    Aabb box = bounds(prim).inflated(0.5 * res);
    if (!box.intersects(ball)) continue;
    box.min = {std::max(box.min.x, ball.min.x), std::max(box.min.y, ball.min.y),
               std::max(box.min.z, ball.min.z)};
    box.max = {std::min(box.max.x, ball.max.x), std::min(box.max.y, ball.max.y),
               std::min(box.max.z, ball.max.z)};
    octomap::OcTreeKey kmin, kmax;
    if (!tree.coordToKeyChecked(to_octomap(box.min), kmin) ||
        !tree.coordToKeyChecked(to_octomap(box.max), kmax))
      continue;
    for (unsigned kx = kmin[0]; kx <= kmax[0]; ++kx)
      for (unsigned ky = kmin[1]; ky <= kmax[1]; ++ky)
        for (unsigned kz = kmin[2]; kz <= kmax[2]; ++kz) {
          const octomap::OcTreeKey key(static_cast<octomap::key_type>(kx),
                                       static_cast<octomap::key_type>(ky),
                                       static_cast<octomap::key_type>(kz));
          const octomap::point3d c = tree.keyToCoord(key);
          const Vec3 cw{c.x(), c.y(), c.z()};
          if (norm(cw - origin) > range) continue;
          if (signed_distance(prim, cw) <= threshold) tree.setNodeValue(key, occupied, true);
        }
  }
  tree.updateInnerOccupancy();
  return ball;
}

}  // namespace reflexplan::maps
