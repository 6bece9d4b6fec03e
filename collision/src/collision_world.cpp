#include "reflexplan/collision/collision_world.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/octree/octree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

namespace reflexplan::collision {

namespace {

using Object = fcl::CollisionObjectd;
using GeometryPtr = std::shared_ptr<fcl::CollisionGeometryd>;

// FCL geometry of one collision element grown by `pad` (meshes are never grown).
GeometryPtr make_geometry(const Geometry& g, double pad) {
  return std::visit(
      [&](const auto& s) -> GeometryPtr {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, BoxGeometry>) {
          return std::make_shared<fcl::Boxd>(s.size.x() + 2 * pad, s.size.y() + 2 * pad, s.size.z() + 2 * pad);
        } else if constexpr (std::is_same_v<T, SphereGeometry>) {
          return std::make_shared<fcl::Sphered>(s.radius + pad);
        } else if constexpr (std::is_same_v<T, CylinderGeometry>) {
          return std::make_shared<fcl::Cylinderd>(s.radius + pad, s.length + 2 * pad);
        } else {
          return s.bvh;  // may be null when meshes were not loaded
        }
      },
      g);
}

bool collide(const Object& a, const Object& b) {
  fcl::CollisionRequestd request(1, false);
  fcl::CollisionResultd result;
  fcl::collide(&a, &b, request, result);
  return result.isCollision();
}

struct DistanceAnswer {
  double distance;
  Eigen::Vector3d p_a, p_b;
};

DistanceAnswer distance(const Object& a, const Object& b) {
  fcl::DistanceRequestd request(true);
  request.gjk_solver_type = fcl::GST_LIBCCD;
  fcl::DistanceResultd result;
  fcl::distance(&a, &b, request, result);
  return {result.min_distance, result.nearest_points[0], result.nearest_points[1]};
}

// Calls f(centre, size) for every occupied leaf of `tree` whose cube overlaps [lo, hi]; stops
// early when f returns true. Subtrees whose (max-of-children) occupancy is below the threshold are
// skipped, so free and unknown space cost nothing; so are subtrees for which skip(centre, size)
// holds (a caller's proof that no leaf inside can matter, e.g. a distance lower bound).
template <typename F, typename S>
bool for_occupied_leaves(const octomap::OcTree& tree, const octomap::OcTreeNode* node, const Eigen::Vector3d& centre,
                         double size, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, F&& f, S&& skip) {
  const double h = 0.5 * size;
  if ((centre.array() + h < lo.array()).any() || (centre.array() - h > hi.array()).any()) return false;
  if (!tree.isNodeOccupied(node)) return false;
  if (!tree.nodeHasChildren(node)) return f(centre, size);
  if (skip(centre, size)) return false;
  const double q = 0.5 * h;
  // Only the octants the box reaches (child i has the high half of axis a when bit a is set), in
  // ascending order: per axis from the low half (if reached) to the high half (if reached).
  unsigned first[3], last[3];
  for (int a = 0; a < 3; ++a) {
    first[a] = lo[a] <= centre[a] ? 0u : 1u;
    last[a] = hi[a] >= centre[a] ? 1u : 0u;
  }
  for (unsigned z = first[2]; z <= last[2]; ++z)
    for (unsigned y = first[1]; y <= last[1]; ++y)
      for (unsigned x = first[0]; x <= last[0]; ++x) {
        const unsigned i = x | y << 1 | z << 2;
        if (!tree.nodeChildExists(node, i)) continue;
        const Eigen::Vector3d c = centre + Eigen::Vector3d(x ? q : -q, y ? q : -q, z ? q : -q);
        if (for_occupied_leaves(tree, tree.getNodeChild(node, i), c, h, lo, hi, f, skip)) return true;
      }
  return false;
}

// Same, starting the descent at the deepest node whose cube contains [lo, hi] (found from the
// OctoMap keys of the corners) instead of the root: the levels above cost nothing then.
template <typename F, typename S>
bool for_occupied_leaves(const octomap::OcTree& tree, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, F&& f,
                         S&& skip) {
  const octomap::OcTreeNode* node = tree.getRoot();
  if (!node) return false;
  // OctoMap's root cube is centred on the origin with edge resolution * 2^depth; leaf key k spans
  // [(k - 2^(depth-1)) res, (k - 2^(depth-1) + 1) res) per axis.
  const unsigned depth = tree.getTreeDepth();
  const double res = tree.getResolution();
  double size = res * static_cast<double>(1u << depth);
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  const double half_keys = static_cast<double>(1u << (depth - 1));
  const double max_key = static_cast<double>((1u << depth) - 1);
  unsigned kmin[3], kmax[3];
  for (int a = 0; a < 3; ++a) {
    // Widened by a key on both sides so that rounding can never exclude a touching leaf.
    const double l = std::floor(lo[a] / res) + half_keys - 1.0, u = std::floor(hi[a] / res) + half_keys + 1.0;
    if (!(l >= 0.0) || !(u <= max_key)) return for_occupied_leaves(tree, node, centre, size, lo, hi, f, skip);
    kmin[a] = static_cast<unsigned>(l);
    kmax[a] = static_cast<unsigned>(u);
  }
  for (unsigned level = 0; level < depth; ++level) {
    const unsigned bit = depth - 1 - level;
    unsigned child = 0;
    bool same = true;
    for (int a = 0; a < 3; ++a) {
      const unsigned b = (kmin[a] >> bit) & 1u;
      if (b != ((kmax[a] >> bit) & 1u) || (kmin[a] >> (bit + 1)) != (kmax[a] >> (bit + 1))) same = false;
      child |= b << a;
    }
    if (!same || !tree.nodeHasChildren(node)) break;
    if (!tree.nodeChildExists(node, child)) return false;  // unknown space: nothing occupied inside
    const double q = 0.25 * size;
    centre += Eigen::Vector3d(child & 1 ? q : -q, child & 2 ? q : -q, child & 4 ? q : -q);
    size *= 0.5;
    node = tree.getNodeChild(node, child);
  }
  return for_occupied_leaves(tree, node, centre, size, lo, hi, f, skip);
}

template <typename F>
bool for_occupied_leaves(const octomap::OcTree& tree, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, F&& f) {
  return for_occupied_leaves(tree, lo, hi, f, [](const Eigen::Vector3d&, double) { return false; });
}

// Broad phase of box queries against one octree: a dense grid of blocks (2 x 2 x 2 finest voxels)
// over the occupied extent, a block set where an occupied leaf overlaps it. A box that overlaps no
// set block overlaps no occupied leaf the descent could reach: the leaves' cubes are those of the
// descent itself (same centres, same arithmetic), and block indices are floor((x - origin) · (1 /
// block)), monotone in x, so closed-interval overlap carries over to them. Stored as 3D prefix sums
// of the set blocks, so a query reads eight sums instead of scanning its blocks. Built on demand.
class BlockMask {
 public:
  explicit BlockMask(const octomap::OcTree& tree) : block_(2.0 * tree.getResolution()), per_block_(1.0 / block_) {
    std::vector<Eigen::Vector3d> leaf_lo, leaf_hi;
    if (const octomap::OcTreeNode* root = tree.getRoot()) {
      const Eigen::Vector3d everywhere = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
      for_occupied_leaves(
          tree, root, Eigen::Vector3d::Zero(), tree.getResolution() * static_cast<double>(1u << tree.getTreeDepth()),
          -everywhere, everywhere,
          [&](const Eigen::Vector3d& c, double size) {
            const double h = 0.5 * size;  // as in the descent's overlap test
            leaf_lo.emplace_back(c.array() - h);
            leaf_hi.emplace_back(c.array() + h);
            return false;
          },
          [](const Eigen::Vector3d&, double) { return false; });
    }
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (std::size_t k = 0; k < leaf_lo.size(); ++k) {
      lo = lo.cwiseMin(leaf_lo[k]);
      hi = hi.cwiseMax(leaf_hi[k]);
    }
    if (leaf_lo.empty()) return;
    origin_ = lo;
    for (int a = 0; a < 3; ++a) n_[a] = static_cast<int>((hi[a] - lo[a]) * per_block_) + 1;
    std::vector<unsigned char> set(static_cast<std::size_t>(n_[0]) * n_[1] * n_[2], 0);
    for (std::size_t k = 0; k < leaf_lo.size(); ++k) {
      int b0[3], b1[3];
      if (!range(leaf_lo[k], leaf_hi[k], b0, b1)) continue;
      for (int z = b0[2]; z <= b1[2]; ++z)
        for (int y = b0[1]; y <= b1[1]; ++y)
          for (int x = b0[0]; x <= b1[0]; ++x)
            set[(static_cast<std::size_t>(z) * n_[1] + static_cast<std::size_t>(y)) * n_[0] +
                static_cast<std::size_t>(x)] = 1;
    }
    // sums_ at (x, y, z): set blocks with indices below x, y and z.
    stride_y_ = static_cast<std::size_t>(n_[0]) + 1;
    stride_z_ = stride_y_ * (static_cast<std::size_t>(n_[1]) + 1);
    sums_.assign(stride_z_ * (static_cast<std::size_t>(n_[2]) + 1), 0);
    for (int z = 1; z <= n_[2]; ++z)
      for (int y = 1; y <= n_[1]; ++y)
        for (int x = 1; x <= n_[0]; ++x) {
          const std::uint32_t own =
              set[(static_cast<std::size_t>(z - 1) * n_[1] + static_cast<std::size_t>(y - 1)) * n_[0] +
                  static_cast<std::size_t>(x - 1)];
          sums_[index(x, y, z)] = own + sums_[index(x - 1, y, z)] + sums_[index(x, y - 1, z)] +
                                  sums_[index(x, y, z - 1)] - sums_[index(x - 1, y - 1, z)] -
                                  sums_[index(x - 1, y, z - 1)] - sums_[index(x, y - 1, z - 1)] +
                                  sums_[index(x - 1, y - 1, z - 1)];
        }
  }
  // False when no occupied leaf overlaps the closed box [lo, hi].
  bool any(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) const {
    int b0[3], b1[3];
    if (sums_.empty() || !range(lo, hi, b0, b1)) return false;
    // Inclusion-exclusion over the corners (b0, b1 + 1); unsigned wrap-around cancels.
    const std::uint32_t* s = sums_.data() + index(b0[0], b0[1], b0[2]);
    const std::size_t dx = static_cast<std::size_t>(b1[0] + 1 - b0[0]),
                      dy = static_cast<std::size_t>(b1[1] + 1 - b0[1]) * stride_y_,
                      dz = static_cast<std::size_t>(b1[2] + 1 - b0[2]) * stride_z_;
    const std::uint32_t count = s[dx + dy + dz] - s[dy + dz] - s[dx + dz] - s[dx + dy] + s[dz] + s[dy] + s[dx] - s[0];
    return count != 0;
  }

 private:
  std::size_t index(int x, int y, int z) const {
    return static_cast<std::size_t>(z) * stride_z_ + static_cast<std::size_t>(y) * stride_y_ +
           static_cast<std::size_t>(x);
  }
  // Blocks overlapping [lo, hi], clamped to the grid; false when none. The conversions truncate,
  // which is floor on [0, n).
  bool range(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int b0[3], int b1[3]) const {
    for (int a = 0; a < 3; ++a) {
      const double l = (lo[a] - origin_[a]) * per_block_, u = (hi[a] - origin_[a]) * per_block_;
      if (!(u >= 0.0) || !(l < n_[a])) return false;
      b0[a] = l > 0.0 ? static_cast<int>(l) : 0;
      b1[a] = u < n_[a] ? static_cast<int>(u) : n_[a] - 1;
    }
    return true;
  }
  double block_, per_block_;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  int n_[3] = {0, 0, 0};
  std::size_t stride_y_ = 0, stride_z_ = 0;
  std::vector<std::uint32_t> sums_;
};

// fcl::AABB::overlap, inline (FCL's is out of line).
bool overlap(const fcl::AABBd& a, const fcl::AABBd& b) {
  return !(a.min_.array() > b.max_.array()).any() && !(a.max_.array() < b.min_.array()).any();
}

double aabb_distance(const fcl::AABBd& a, const Eigen::Vector3d& c, double h) {
  const Eigen::Vector3d gap = (a.min_.array() - (c.array() + h)).max((c.array() - h) - a.max_.array()).max(0.0);
  return gap.norm();
}

}  // namespace

// One collision element of one link, in three paddings (shared geometry where equal).
struct Body {
  int link;
  Eigen::Isometry3d X_LG;
  bool X_LG_translation_only = false;  // X_LG has no rotation
  bool is_mesh;
  // Bounding shape in the geometry frame G for cheap distance lower bounds:
  // kind 0 box (centre, half), 1 sphere (radius = half.x), 2 cylinder (radius half.x, half length half.z).
  int bound_kind = 0;
  Eigen::Vector3d bound_centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d bound_half = Eigen::Vector3d::Zero();
  bool bound_centred = true;                               // bound_centre is zero
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();  // geometry frame in the world at the last query

  // Only the narrow phase reads the inverse pose and the FCL objects' poses, so they are computed
  // on first use after a query placed the body.
  mutable Eigen::Isometry3d X_GW_cached = Eigen::Isometry3d::Identity();
  mutable bool X_GW_current = false;
  mutable bool objects_placed = false;
  const Eigen::Isometry3d& X_GW() const {
    if (!X_GW_current) {
      X_GW_cached = X_WG.inverse(Eigen::Isometry);
      X_GW_current = true;
    }
    return X_GW_cached;
  }
  // The FCL objects at X_WG; call before any FCL query with raw, env or self.
  const Body& placed() const {
    if (!objects_placed) {
      raw->setTransform(X_WG);
      env->setTransform(X_WG);
      self->setTransform(X_WG);
      objects_placed = true;
    }
    return *this;
  }
  void place(const Eigen::Isometry3d& X_WL) {
    if (X_LG_translation_only) {
      // X_WL·X_LG without the product by an identity rotation (see forward_kinematics).
      X_WG.linear() = X_WL.linear();
      X_WG.translation() = X_WL.linear() * X_LG.translation() + X_WL.translation();
    } else {
      X_WG = X_WL * X_LG;
    }
    X_GW_current = false;
    objects_placed = false;
  }

  // World-frame boxes around the bounding shape grown by `pad` and by `pad2` (exact for boxes,
  // spheres and cylinders; FCL's object AABBs are sphere-based and looser when rotated). The
  // half-extents are linear in the padding, h = h0 + pad·g, so both come from one rotation.
  // m, m2: margins for the rounding of the rotation and of the sums, 1e-9 · (1 + pad) and (1 + pad2).
  void padded_boxes(double pad, double m, fcl::AABBd& box, double pad2, double m2, fcl::AABBd* box2) const {
    const Eigen::Matrix3d& R = X_WG.linear();
    // With the centre at the origin of G, X_WG · 0 would differ from the translation only in the
    // sign of zeros, which c ± h cannot see.
    const Eigen::Vector3d c = bound_centred ? Eigen::Vector3d(X_WG.translation()) : X_WG * bound_centre;
    double h0[3], g[3];
    if (bound_kind == 1) {
      for (int a = 0; a < 3; ++a) {
        h0[a] = bound_half.x();
        g[a] = 1.0;
      }
    } else if (bound_kind == 2) {
      for (int a = 0; a < 3; ++a) {
        const double r2 = std::abs(R(a, 2));
        const double radial = std::sqrt(std::max(0.0, 1.0 - r2 * r2));
        h0[a] = r2 * bound_half.z() + bound_half.x() * radial;
        g[a] = r2 + radial;
      }
    } else {
      for (int a = 0; a < 3; ++a) {
        const double r0 = std::abs(R(a, 0)), r1 = std::abs(R(a, 1)), r2 = std::abs(R(a, 2));
        h0[a] = r0 * bound_half.x() + r1 * bound_half.y() + r2 * bound_half.z();
        g[a] = r0 + r1 + r2;
      }
    }
    for (int a = 0; a < 3; ++a) {
      const double h = h0[a] + pad * g[a] + m;
      box.min_[a] = c[a] - h;
      box.max_[a] = c[a] + h;
    }
    if (box2)
      for (int a = 0; a < 3; ++a) {
        const double h2 = h0[a] + pad2 * g[a] + m2;
        box2->min_[a] = c[a] - h2;
        box2->max_[a] = c[a] + h2;
      }
  }

  // Lower bound on the distance from the (unpadded) body to a cube of edge `size` at c_W.
  double distance_lower_bound(const Eigen::Vector3d& c_W, double size) const {
    const Eigen::Vector3d p = X_GW() * c_W - bound_centre;
    double d;
    if (bound_kind == 1) {
      d = p.norm() - bound_half.x();
    } else if (bound_kind == 2) {
      {
        const double r = std::max(std::sqrt(p.x() * p.x() + p.y() * p.y()) - bound_half.x(), 0.0);
        const double z = std::max(std::abs(p.z()) - bound_half.z(), 0.0);
        d = std::sqrt(r * r + z * z);
      }
    } else {
      d = (p.cwiseAbs() - bound_half).cwiseMax(0.0).norm();
    }
    return d - 0.5 * std::sqrt(3.0) * size;
  }
  bool in_self_pair = false;  // some self pair includes this body
  // World boxes of the padded geometries at the last query, from the bounding shape (exact for
  // boxes, spheres and cylinders): FCL's own AABBs of rotated objects are sphere-based, looser, and
  // computing them was a fifth of the time spent placing the bodies.
  fcl::AABBd env_box, self_box;
  std::unique_ptr<Object> raw;   // unpadded, for clearance and mesh padding by distance
  std::unique_ptr<Object> env;   // grown by padding (== raw for meshes / zero padding)
  std::unique_ptr<Object> self;  // grown by self_padding
};

struct Obstacle {
  int id;
  std::unique_ptr<Object> object;
};

struct CollisionWorld::Impl {
  std::vector<Body> bodies;
  // The block mask of `tree`, built once the map has served enough box queries to pay for it
  // (a quarter of its node count).
  std::unique_ptr<BlockMask> mask;
  std::size_t map_queries = 0;
  // Occupied leaves overlapping [lo, hi] (for_occupied_leaves), with the block mask in front.
  template <typename F, typename S>
  bool occupied_leaves(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, F&& f, S&& skip) {
    if (!mask && ++map_queries > std::max<std::size_t>(256, tree->size() / 4))
      mask = std::make_unique<BlockMask>(*tree);
    if (mask && !mask->any(lo, hi)) return false;
    return for_occupied_leaves(*tree, lo, hi, f, skip);
  }
  // Bodies of links not allowed to touch; by_distance: a mesh with self padding (distance test).
  struct SelfPair {
    const Body* a;
    const Body* b;
    bool by_distance;
  };
  std::vector<SelfPair> self_pairs;
  std::shared_ptr<const octomap::OcTree> tree;
  std::shared_ptr<fcl::OcTreed> fcl_tree;
  std::unique_ptr<Object> map_object;
  std::shared_ptr<fcl::Boxd> voxel_box = std::make_shared<fcl::Boxd>(1.0, 1.0, 1.0);
  std::unique_ptr<Object> voxel = std::make_unique<Object>(voxel_box);
  double voxel_size = 1.0;
  std::vector<std::pair<double, Eigen::Vector4d>> candidates;  // (lower bound, centre + size)
  std::vector<char> done;

  // Places the reusable voxel object at a leaf cube.
  const Object& place_voxel(const Eigen::Vector3d& c, double size) {
    if (size != voxel_size) {
      voxel_box->side = Eigen::Vector3d::Constant(size);
      voxel_box->computeLocalAABB();
      voxel_size = size;
    }
    fcl::Transform3d X = fcl::Transform3d::Identity();
    X.translation() = c;
    voxel->setTransform(X);
    voxel->computeAABB();
    return *voxel;
  }
  std::vector<Obstacle> obstacles;
  std::vector<std::pair<int, std::string>> obstacle_names;  // id, name (may be empty)
  int next_obstacle = 0;
};

std::string CollisionReport::describe(const RobotModel& model) const {
  const auto link_name = [&](int l) {
    return l >= 0 && static_cast<std::size_t>(l) < model.link_count()
               ? "link '" + model.links()[static_cast<std::size_t>(l)].name + "'"
               : std::string("link ?");
  };
  switch (kind) {
    case ContactKind::kNone:
      return "no collision";
    case ContactKind::kSelf:
      return link_name(link) + " vs " + link_name(other_link);
    case ContactKind::kMap:
      return link_name(link) + " vs map";
    case ContactKind::kObstacle:
      return link_name(link) + " vs obstacle " + std::to_string(obstacle);
  }
  return "?";
}

CollisionWorld::CollisionWorld(std::shared_ptr<const RobotModel> model, const CollisionWorldOptions& options,
                               std::shared_ptr<const AllowedCollisionMatrix> acm)
    : model_(std::move(model)), options_(options), impl_(std::make_unique<Impl>()) {
  if (!model_) throw std::invalid_argument("CollisionWorld: null robot model");
  if (!(options_.padding >= 0.0) || !std::isfinite(options_.padding))
    throw std::invalid_argument("CollisionWorld: padding must be finite and >= 0");
  if (!(options_.self_padding >= 0.0) || !std::isfinite(options_.self_padding))
    throw std::invalid_argument("CollisionWorld: self_padding must be finite and >= 0");
  const RobotModel& m = *model_;
  X_WL_.assign(m.link_count(), Eigen::Isometry3d::Identity());
  q_buffer_.assign(m.dof(), 0.0);
  for (std::size_t l = 0; l < m.link_count(); ++l) {
    for (const CollisionElement& c : m.links()[l].collisions) {
      GeometryPtr raw = make_geometry(c.geometry, 0.0);
      if (!raw) continue;  // mesh not loaded
      Body b;
      b.link = static_cast<int>(l);
      b.X_LG = c.X_LG;
      b.X_LG_translation_only = c.X_LG.linear() == Eigen::Matrix3d::Identity();
      b.is_mesh = std::holds_alternative<MeshGeometry>(c.geometry);
      if (const auto* box = std::get_if<BoxGeometry>(&c.geometry)) {
        b.bound_half = 0.5 * box->size;
      } else if (const auto* sphere = std::get_if<SphereGeometry>(&c.geometry)) {
        b.bound_kind = 1;
        b.bound_half = Eigen::Vector3d::Constant(sphere->radius);
      } else if (const auto* cyl = std::get_if<CylinderGeometry>(&c.geometry)) {
        b.bound_kind = 2;
        b.bound_half = Eigen::Vector3d(cyl->radius, cyl->radius, 0.5 * cyl->length);
      } else if (const auto* mesh = std::get_if<MeshGeometry>(&c.geometry)) {
        Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
        for (const Eigen::Vector3d& v : mesh->mesh->vertices) {
          lo = lo.cwiseMin(v);
          hi = hi.cwiseMax(v);
        }
        b.bound_centre = 0.5 * (lo + hi);
        b.bound_centred = b.bound_centre == Eigen::Vector3d::Zero();
        b.bound_half = 0.5 * (hi - lo);
      }
      b.raw = std::make_unique<Object>(raw);
      b.env = std::make_unique<Object>(
          b.is_mesh || options_.padding == 0.0 ? raw : make_geometry(c.geometry, options_.padding));
      b.self = std::make_unique<Object>(
          b.is_mesh || options_.self_padding == 0.0 ? raw : make_geometry(c.geometry, options_.self_padding));
      impl_->bodies.push_back(std::move(b));
    }
  }
  if (acm) {
    if (acm->size() != m.link_count()) throw std::invalid_argument("CollisionWorld: ACM size does not match the model");
    acm_ = std::move(acm);
  } else {
    auto computed = std::make_shared<AllowedCollisionMatrix>(m.link_count());
    for (std::size_t a = 0; a < m.link_count(); ++a)
      for (std::size_t b = a + 1; b < m.link_count(); ++b)
        if (m.adjacent(a, b)) computed->allow(a, b);
    for (const auto& [na, nb] : options_.allowed_pairs) {
      const auto a = m.link_index(na), b = m.link_index(nb);
      if (!a) throw std::invalid_argument("CollisionWorld: allowed pair names unknown link '" + na + "'");
      if (!b) throw std::invalid_argument("CollisionWorld: allowed pair names unknown link '" + nb + "'");
      computed->allow(*a, *b);
    }
    // Sample configurations: pairs in collision always or never are excluded.
    const std::size_t n = m.link_count();
    std::vector<std::size_t> hits(n * n, 0);
    std::mt19937_64 rng(options_.acm_seed);
    std::vector<double> q(m.dof());
    const std::size_t samples = options_.acm_samples;
    std::vector<std::pair<int, int>> candidates;
    for (std::size_t i = 0; i < impl_->bodies.size(); ++i)
      for (std::size_t k = i + 1; k < impl_->bodies.size(); ++k) {
        const int la = impl_->bodies[i].link, lb = impl_->bodies[k].link;
        if (la != lb && !computed->allowed(static_cast<std::size_t>(la), static_cast<std::size_t>(lb)))
          candidates.emplace_back(static_cast<int>(i), static_cast<int>(k));
      }
    for (std::size_t s = 0; s < samples; ++s) {
      for (std::size_t j = 0; j < m.dof(); ++j) {
        const JointLimits& lim = m.limits()[j];
        const double lo = std::isfinite(lim.lower) ? lim.lower : -M_PI;
        const double hi = std::isfinite(lim.upper) ? lim.upper : M_PI;
        q[j] = std::uniform_real_distribution<double>(lo, hi)(rng);
      }
      update_poses(q);
      std::vector<bool> pair_hit(n * n, false);
      for (const auto& [i, k] : candidates) {
        const Body& a = impl_->bodies[static_cast<std::size_t>(i)];
        const Body& b = impl_->bodies[static_cast<std::size_t>(k)];
        const std::size_t key = static_cast<std::size_t>(a.link) * n + static_cast<std::size_t>(b.link);
        if (pair_hit[key]) continue;
        if (collide(*a.placed().self, *b.placed().self)) pair_hit[key] = true;
      }
      for (std::size_t key = 0; key < n * n; ++key) hits[key] += pair_hit[key] ? 1 : 0;
    }
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = a + 1; b < n; ++b) {
        const std::size_t h = hits[a * n + b] + hits[b * n + a];
        if (samples > 0 && (h == samples || (options_.exclude_never_colliding && h == 0))) computed->allow(a, b);
      }
    acm_ = std::move(computed);
  }
  for (std::size_t i = 0; i < impl_->bodies.size(); ++i)
    for (std::size_t k = i + 1; k < impl_->bodies.size(); ++k) {
      const int la = impl_->bodies[i].link, lb = impl_->bodies[k].link;
      if (la == lb || acm_->allowed(static_cast<std::size_t>(la), static_cast<std::size_t>(lb))) continue;
      Body& a = impl_->bodies[i];
      Body& b = impl_->bodies[k];
      impl_->self_pairs.push_back({&a, &b, (a.is_mesh || b.is_mesh) && options_.self_padding > 0.0});
      a.in_self_pair = b.in_self_pair = true;
    }
}

CollisionWorld::~CollisionWorld() = default;

void CollisionWorld::set_map(std::shared_ptr<const octomap::OcTree> tree) {
  impl_->tree = std::move(tree);
  impl_->mask.reset();
  impl_->map_queries = 0;
  if (!impl_->tree) {
    impl_->fcl_tree.reset();
    impl_->map_object.reset();
    return;
  }
  impl_->fcl_tree = std::make_shared<fcl::OcTreed>(impl_->tree);
  impl_->map_object = std::make_unique<Object>(impl_->fcl_tree);
}

int CollisionWorld::add_obstacle(const maps::Primitive& p, std::string name) {
  maps::validate(p, "obstacle");
  GeometryPtr g = std::visit(
      [](const auto& s) -> GeometryPtr {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, maps::Box>)
          return std::make_shared<fcl::Boxd>(s.size.x, s.size.y, s.size.z);
        else if constexpr (std::is_same_v<T, maps::Sphere>)
          return std::make_shared<fcl::Sphered>(s.radius);
        else
          return std::make_shared<fcl::Cylinderd>(s.radius, s.length);
      },
      p.shape);
  fcl::Transform3d X = fcl::Transform3d::Identity();
  X.linear() =
      Eigen::Quaterniond(p.pose.orientation.w, p.pose.orientation.x, p.pose.orientation.y, p.pose.orientation.z)
          .toRotationMatrix();
  X.translation() = Eigen::Vector3d(p.pose.position.x, p.pose.position.y, p.pose.position.z);
  auto object = std::make_unique<Object>(g, X);
  object->computeAABB();
  const int id = impl_->next_obstacle++;
  impl_->obstacles.push_back({id, std::move(object)});
  impl_->obstacle_names.emplace_back(id, std::move(name));
  return id;
}

void CollisionWorld::clear_obstacles() {
  impl_->obstacles.clear();
  impl_->obstacle_names.clear();
}

const std::string& CollisionWorld::obstacle_name(int id) const {
  static const std::string kNone;
  for (const auto& [i, name] : impl_->obstacle_names)
    if (i == id) return name;
  return kNone;
}

std::string CollisionWorld::describe(const CollisionReport& report) const {
  std::string text = report.describe(*model_);
  if (report.kind == ContactKind::kObstacle && !obstacle_name(report.obstacle).empty())
    text += " '" + obstacle_name(report.obstacle) + "'";
  return text;
}

bool CollisionWorld::within_limits(std::span<const double> q) const {
  if (q.size() != model_->dof()) return false;
  for (std::size_t j = 0; j < q.size(); ++j) {
    const JointLimits& l = model_->limits()[j];
    if (!(q[j] >= l.lower && q[j] <= l.upper)) return false;
  }
  return true;
}

void CollisionWorld::update_poses(std::span<const double> q) {
  if (q.size() != model_->dof())
    throw std::invalid_argument("CollisionWorld: q has " + std::to_string(q.size()) + " values, robot '" +
                                model_->name() + "' has " + std::to_string(model_->dof()) + " actuated joints");
  model_->forward_kinematics(q, X_WL_);
  // Margins for the rounding in the boxes.
  const double m = 1e-9 * (1.0 + options_.padding), m2 = 1e-9 * (1.0 + options_.self_padding);
  for (Body& b : impl_->bodies) {
    b.place(X_WL_[static_cast<std::size_t>(b.link)]);
    // Boxes only where a query reads them: env (map and obstacles), self for bodies in a self pair;
    // FCL's AABBs only for FCL's octree traversal and, unpadded, on demand (clearance, mesh self
    // pairs).
    b.padded_boxes(options_.padding, m, b.env_box, options_.self_padding, m2, b.in_self_pair ? &b.self_box : nullptr);
    if (options_.map_traversal == MapTraversal::kFclOcTree) b.placed().env->computeAABB();
  }
}

namespace {

// Self-collision test of two bodies of which one is a mesh: distance below twice the self padding.
bool mesh_pair_hit(const Body& a, const Body& b, double self_padding) {
  a.placed();
  b.placed();
  a.raw->computeAABB();
  b.raw->computeAABB();
  fcl::AABBd box = a.raw->getAABB();
  box.min_ -= Eigen::Vector3d::Constant(2.0 * self_padding);
  box.max_ += Eigen::Vector3d::Constant(2.0 * self_padding);
  if (!overlap(box, b.raw->getAABB())) return false;
  return collide(*a.raw, *b.raw) || distance(*a.raw, *b.raw).distance < 2.0 * self_padding;
}

}  // namespace

CollisionReport CollisionWorld::check(std::span<const double> q) {
  ++check_count_;
  CollisionReport r = check_environment(q);  // updates the poses
  if (r.collision()) return r;
  return self_collision_at_current_poses();
}

CollisionReport CollisionWorld::check_self(std::span<const double> q) {
  update_poses(q);
  return self_collision_at_current_poses();
}

CollisionReport CollisionWorld::self_collision_at_current_poses() const {
  for (const Impl::SelfPair& p : impl_->self_pairs) {
    const Body& a = *p.a;
    const Body& b = *p.b;
    const bool hit = p.by_distance ? mesh_pair_hit(a, b, options_.self_padding)
                                   : overlap(a.self_box, b.self_box) && collide(*a.placed().self, *b.placed().self);
    if (hit) return {ContactKind::kSelf, a.link, b.link, -1};
  }
  return {};
}

CollisionReport CollisionWorld::check_environment(std::span<const double> q) {
  update_poses(q);
  const double pad = options_.padding;
  for (const Body& b : impl_->bodies) {
    if (impl_->map_object) {
      // Broad phase: occupied leaves overlapping the (padded) body box. None -> no contact.
      const fcl::AABBd& box = b.env_box;
      bool hit = false;
      if (b.is_mesh) {
        // Narrow phase per voxel: mesh vs voxel cube, "distance < padding".
        // Candidates culled by the mesh's bounding box; cheap BVH collisions first (early exit),
        // distances only when nothing touches.
        impl_->candidates.clear();
        impl_->occupied_leaves(
            box.min_, box.max_,
            [&](const Eigen::Vector3d& c, double size) {
              const double lb = b.distance_lower_bound(c, size);
              if (lb < pad || (pad == 0.0 && lb <= 0.0))
                impl_->candidates.push_back({lb, Eigen::Vector4d(c.x(), c.y(), c.z(), size)});
              return false;
            },
            [&](const Eigen::Vector3d& c, double size) {
              const double lb = b.distance_lower_bound(c, size);
              return !(lb < pad || (pad == 0.0 && lb <= 0.0));
            });
        b.placed();
        for (const auto& cand : impl_->candidates)
          if (collide(*b.raw, impl_->place_voxel(cand.second.head<3>(), cand.second[3]))) {
            hit = true;
            break;
          }
        if (!hit && pad > 0.0)
          for (const auto& cand : impl_->candidates)
            if (distance(*b.raw, impl_->place_voxel(cand.second.head<3>(), cand.second[3])).distance < pad) {
              hit = true;
              break;
            }
      } else if (options_.map_traversal == MapTraversal::kFclOcTree) {
        if (for_occupied_leaves(*impl_->tree, box.min_, box.max_, [](const Eigen::Vector3d&, double) { return true; }))
          hit = collide(*b.placed().env, *impl_->map_object);  // FCL's own octree traversal (OBB culling)
      } else {
        // Narrow phase per voxel: cull by the body's own bounding shape, then FCL shape vs cube.
        // Inner nodes are culled by the same bound (it holds for any cube).
        const auto far = [&](const Eigen::Vector3d& c, double size) { return b.distance_lower_bound(c, size) >= pad; };
        hit = impl_->occupied_leaves(
            box.min_, box.max_,
            [&](const Eigen::Vector3d& c, double size) {
              return !far(c, size) && collide(*b.placed().env, impl_->place_voxel(c, size));
            },
            far);
      }
      if (hit) return {ContactKind::kMap, b.link, -1, -1};
    }
    for (const Obstacle& o : impl_->obstacles) {
      // The padded body's box (for meshes: the mesh grown by the padding, which the distance test
      // below makes its boundary).
      const fcl::AABBd& grown = b.env_box;
      if (!overlap(grown, o.object->getAABB())) continue;
      b.placed();
      bool hit = collide(*b.env, *o.object);
      if (!hit && b.is_mesh && pad > 0.0) hit = distance(*b.raw, *o.object).distance < pad;
      if (hit) return {ContactKind::kObstacle, b.link, -1, o.id};
    }
  }
  return {};
}

Clearance CollisionWorld::clearance(std::span<const double> q) {
  update_poses(q);
  for (Body& b : impl_->bodies) b.placed().raw->computeAABB();
  Clearance best;
  best.distance = std::numeric_limits<double>::infinity();
  const auto consider = [&](const Body& b, const Object& env, int obstacle) {
    DistanceAnswer d = distance(*b.raw, env);
    if (d.distance <= 0.0 || collide(*b.raw, env)) {
      // touching or penetrating: FCL's distance is not meaningful; report 0 at the link
      if (best.distance > 0.0 || best.link < 0) {
        best = {0.0, b.link, obstacle, d.p_a, d.p_b};
      }
      return;
    }
    if (d.distance < best.distance) best = {d.distance, b.link, obstacle, d.p_a, d.p_b};
  };
  for (const Body& b : impl_->bodies)
    for (const Obstacle& o : impl_->obstacles) consider(b, *o.object, o.id);
  if (!impl_->tree || !impl_->tree->getRoot()) return best;
  // Map: search occupied leaves in growing boxes around each body; exact distances only for
  // leaves whose box-to-box lower bound can still beat the best distance so far.
  const double root = impl_->tree->getResolution() * static_cast<double>(1u << impl_->tree->getTreeDepth());
  // Radii grow for all bodies together, so the closest body bounds everyone's search early.
  std::vector<char>& done = impl_->done;
  done.assign(impl_->bodies.size(), 0);
  for (double r = 0.05;; r *= 2.0) {
    bool all_done = true;
    for (std::size_t bi = 0; bi < impl_->bodies.size(); ++bi) {
      if (done[bi]) continue;
      const Body& b = impl_->bodies[bi];
      const fcl::AABBd& a = b.raw->getAABB();
      const double reach = std::min(r, best.distance);
      impl_->candidates.clear();
      const Eigen::Vector3d lo = a.min_ - Eigen::Vector3d::Constant(reach),
                            hi = a.max_ + Eigen::Vector3d::Constant(reach);
      for_occupied_leaves(*impl_->tree, lo, hi, [&](const Eigen::Vector3d& c, double size) {
        const double lb = std::max(aabb_distance(a, c, 0.5 * size), b.distance_lower_bound(c, size));
        if (lb < best.distance) impl_->candidates.push_back({lb, Eigen::Vector4d(c.x(), c.y(), c.z(), size)});
        return false;
      });
      std::sort(impl_->candidates.begin(), impl_->candidates.end(),
                [](const auto& x, const auto& y) { return x.first < y.first; });
      for (const auto& [lb, v] : impl_->candidates) {
        if (lb >= best.distance) break;
        const Object& voxel = impl_->place_voxel(v.head<3>(), v[3]);
        consider(b, voxel, -1);
        if (best.distance == 0.0) return best;
      }
      // Finished once the searched box surely holds everything closer than the best so far.
      if (best.distance <= r || r > root)
        done[bi] = 1;
      else
        all_done = false;
    }
    if (all_done) break;
  }
  return best;
}

SweepReport CollisionWorld::check_segment(std::span<const double> q_a, std::span<const double> q_b) {
  const std::size_t n = model_->dof();
  if (q_a.size() != n || q_b.size() != n)
    throw std::invalid_argument("check_segment: configurations must have " + std::to_string(n) + " values");
  const double step =
      options_.self_padding > 0.0 ? std::min(options_.padding, options_.self_padding) : options_.padding;
  if (!(step > 0.0)) throw std::invalid_argument("check_segment: a certified sweep needs padding > 0");
  const double d = model_->max_displacement(q_a, q_b);
  if (!std::isfinite(d)) throw std::invalid_argument("check_segment: unbounded motion (infinite prismatic travel)");
  const std::size_t intervals = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(d / step)));
  SweepReport report;
  report.step_displacement = d / static_cast<double>(intervals);
  report.self_collision_certified = options_.self_padding > 0.0;
  for (std::size_t i = 0; i <= intervals; ++i) {
    const double s = static_cast<double>(i) / static_cast<double>(intervals);
    for (std::size_t j = 0; j < n; ++j) q_buffer_[j] = q_a[j] + s * (q_b[j] - q_a[j]);
    ++report.samples;
    const CollisionReport c = check(q_buffer_);
    if (c.collision()) {
      report.collision_free = false;
      report.time = s;
      report.contact = c;
      return report;
    }
  }
  return report;
}

SweepReport CollisionWorld::check_trajectory(const Motion& motion, double t0, double t1,
                                             std::span<const double> max_speed) {
  const std::size_t n = model_->dof();
  std::vector<double> speed(n);
  for (std::size_t j = 0; j < n; ++j) speed[j] = max_speed.empty() ? model_->limits()[j].velocity : max_speed[j];
  if (!max_speed.empty() && max_speed.size() != n)
    throw std::invalid_argument("check_trajectory: max_speed must have " + std::to_string(n) + " values");
  if (!(t1 >= t0)) throw std::invalid_argument("check_trajectory: needs t1 >= t0");
  const double step =
      options_.self_padding > 0.0 ? std::min(options_.padding, options_.self_padding) : options_.padding;
  if (!(step > 0.0)) throw std::invalid_argument("check_trajectory: a certified sweep needs padding > 0");
  // Fastest any point can move (m/s) under the speed bound.
  double rate = 0.0;
  for (std::size_t l = 0; l < model_->link_count(); ++l) {
    double s = 0.0;
    for (std::size_t j = 0; j < n; ++j) s += model_->motion_bound(l, j) * std::abs(speed[j]);
    rate = std::max(rate, s);
  }
  if (!std::isfinite(rate)) throw std::invalid_argument("check_trajectory: unbounded point speed");
  const double duration = t1 - t0;
  const std::size_t intervals =
      rate == 0.0 ? 1 : std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(duration * rate / step)));
  SweepReport report;
  report.step_displacement = rate * duration / static_cast<double>(intervals);
  report.self_collision_certified = options_.self_padding > 0.0;
  for (std::size_t i = 0; i <= intervals; ++i) {
    const double t = i == intervals ? t1 : t0 + duration * static_cast<double>(i) / static_cast<double>(intervals);
    motion(t, q_buffer_);
    ++report.samples;
    const CollisionReport c = check(q_buffer_);
    if (c.collision()) {
      report.collision_free = false;
      report.time = t;
      report.contact = c;
      return report;
    }
  }
  return report;
}

}  // namespace reflexplan::collision
