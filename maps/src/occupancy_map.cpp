#include "reflexplan/maps/occupancy_map.hpp"

#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>

#include <octomap/AbstractOcTree.h>

#include "octomap_validation.hpp"

namespace reflexplan::maps {
namespace {

std::string lower_extension(const std::filesystem::path& p) {
  std::string e = p.extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

std::string read_whole_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw MapError("map file '" + path.string() + "': file not found");
  if (std::filesystem::is_directory(path, ec))
    throw MapError("map file '" + path.string() + "': is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MapError("map file '" + path.string() + "': cannot open for reading");
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

octomap::point3d to_octomap(Vec3 p) {
  return {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)};
}

}  // namespace

OccupancyMap::OccupancyMap(double resolution) {
  if (!std::isfinite(resolution) || resolution <= 0.0)
    throw std::invalid_argument("OccupancyMap: resolution must be finite and > 0 (got " +
                                std::to_string(resolution) + ")");
  tree_ = std::make_shared<octomap::OcTree>(resolution);
}

OccupancyMap::OccupancyMap(std::shared_ptr<octomap::OcTree> tree) : tree_(std::move(tree)) {
  if (!tree_) throw std::invalid_argument("OccupancyMap: null tree");
}

OccupancyMap OccupancyMap::load(const std::filesystem::path& path) {
  const std::string ext = lower_extension(path);
  if (ext != ".bt" && ext != ".ot")
    throw MapError("map file '" + path.string() + "': unknown extension '" +
                   path.extension().string() + "' (expected .bt or .ot)");
  const bool binary = ext == ".bt";
  const std::string content = read_whole_file(path);
  detail::OctomapHeader header;
  try {
    header = detail::parse_header(content, binary);
    if (!header.id.empty() && header.id != "OcTree")
      throw std::runtime_error("tree type '" + header.id +
                               "' is not supported (only plain OcTree occupancy maps)");
    detail::validate_node_stream(content, header, binary);
  } catch (const std::runtime_error& e) {
    throw MapError("map file '" + path.string() + "': " + e.what());
  }
  std::istringstream in(content, std::ios::binary);
  if (binary) {
    auto tree = std::make_shared<octomap::OcTree>(header.resolution);
    if (!tree->readBinary(in))
      throw MapError("map file '" + path.string() + "': OctoMap failed to read the binary tree");
    return OccupancyMap(std::move(tree));
  }
  std::unique_ptr<octomap::AbstractOcTree> abstract(octomap::AbstractOcTree::read(in));
  auto* as_octree = dynamic_cast<octomap::OcTree*>(abstract.get());
  if (!as_octree)
    throw MapError("map file '" + path.string() + "': OctoMap could not read an OcTree");
  abstract.release();
  return OccupancyMap(std::shared_ptr<octomap::OcTree>(as_octree));
}

OccupancyMap OccupancyMap::from_primitives(std::span<const Primitive> primitives,
                                           double resolution, Voxelization mode) {
  OccupancyMap map(resolution);
  for (std::size_t i = 0; i < primitives.size(); ++i)
    validate(primitives[i], "primitive " + std::to_string(i));
  for (const Primitive& p : primitives) map.insert(p, mode);
  return map;
}

void OccupancyMap::save(const std::filesystem::path& path) const {
  const std::string ext = lower_extension(path);
  bool ok = false;
  if (ext == ".bt") {
    ok = tree_->writeBinaryConst(path.string());
  } else if (ext == ".ot") {
    ok = tree_->write(path.string());
  } else {
    throw MapError("map file '" + path.string() + "': unknown extension '" +
                   path.extension().string() + "' (expected .bt or .ot)");
  }
  if (!ok) throw MapError("map file '" + path.string() + "': write failed");
}

Aabb OccupancyMap::insert(const Primitive& primitive, Voxelization mode) {
  validate(primitive);
  return insert_primitive(*tree_, primitive, mode);
}

Aabb OccupancyMap::clear(const Aabb& box) { return clear_box(*tree_, box); }

Aabb clear_box(octomap::OcTree& tree, const Aabb& box) {
  if (box.empty()) return box;
  // Leaves may be pruned (larger than one voxel); write at voxel level so only `box` changes.
  const double res = tree.getResolution();
  const float free_value = tree.getClampingThresMinLog();
  for (double x = box.min.x + 0.5 * res; x < box.max.x; x += res)
    for (double y = box.min.y + 0.5 * res; y < box.max.y; y += res)
      for (double z = box.min.z + 0.5 * res; z < box.max.z; z += res)
        if (tree.search(x, y, z)) tree.setNodeValue(octomap::point3d(x, y, z), free_value);
  return box;
}

std::size_t OccupancyMap::occupied_leaf_count() const { return count_occupied_leaves(*tree_); }

std::size_t OccupancyMap::occupied_voxel_count() const {
  std::size_t n = 0;
  const unsigned depth = tree_->getTreeDepth();
  for (auto it = tree_->begin_leafs(); it != tree_->end_leafs(); ++it)
    if (tree_->isNodeOccupied(*it)) n += std::size_t{1} << (3 * (depth - it.getDepth()));
  return n;
}

Aabb OccupancyMap::occupied_bounds() const { return maps::occupied_bounds(*tree_); }

bool OccupancyMap::is_occupied(Vec3 p) const {
  const octomap::OcTreeNode* n = tree_->search(p.x, p.y, p.z);
  return n && tree_->isNodeOccupied(n);
}

bool OccupancyMap::is_unknown(Vec3 p) const { return tree_->search(p.x, p.y, p.z) == nullptr; }

std::size_t count_occupied_leaves(const octomap::OcTree& tree) {
  std::size_t n = 0;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it)
    if (tree.isNodeOccupied(*it)) ++n;
  return n;
}

Aabb occupied_bounds(const octomap::OcTree& tree) {
  Aabb b;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const double h = 0.5 * it.getSize();
    const octomap::point3d c = it.getCoordinate();
    b.extend(Vec3{c.x() - h, c.y() - h, c.z() - h});
    b.extend(Vec3{c.x() + h, c.y() + h, c.z() + h});
  }
  return b;
}

Aabb insert_primitive(octomap::OcTree& tree, const Primitive& primitive, Voxelization mode) {
  const double res = tree.getResolution();
  // kTouching: a voxel is marked when the solid comes within half a voxel diagonal of its centre.
  // Every voxel the solid touches passes this test (conservative); a thin rim of voxels that come
  // close without touching may be marked as well.
  const double threshold = mode == Voxelization::kTouching ? 0.5 * std::sqrt(3.0) * res : 0.0;
  const Aabb box = bounds(primitive).inflated(mode == Voxelization::kTouching ? 0.5 * res : 0.0);
  octomap::OcTreeKey kmin, kmax;
  if (!tree.coordToKeyChecked(to_octomap(box.min), kmin) ||
      !tree.coordToKeyChecked(to_octomap(box.max), kmax))
    throw std::out_of_range("primitive lies outside the octree's addressable volume");
  Aabb touched;
  const float occupied = tree.getClampingThresMaxLog();
  for (unsigned kx = kmin[0]; kx <= kmax[0]; ++kx)
    for (unsigned ky = kmin[1]; ky <= kmax[1]; ++ky)
      for (unsigned kz = kmin[2]; kz <= kmax[2]; ++kz) {
        const octomap::OcTreeKey key(static_cast<octomap::key_type>(kx),
                                     static_cast<octomap::key_type>(ky),
                                     static_cast<octomap::key_type>(kz));
        const octomap::point3d c = tree.keyToCoord(key);
        if (signed_distance(primitive, {c.x(), c.y(), c.z()}) > threshold) continue;
        tree.setNodeValue(key, occupied, /*lazy_eval=*/true);
        touched.extend(Vec3{c.x() - 0.5 * res, c.y() - 0.5 * res, c.z() - 0.5 * res});
        touched.extend(Vec3{c.x() + 0.5 * res, c.y() + 0.5 * res, c.z() + 0.5 * res});
      }
  tree.updateInnerOccupancy();
  return touched;
}

}  // namespace reflexplan::maps
