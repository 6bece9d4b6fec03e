#pragma once
/// @file
/// Triangle meshes for collision geometry, loaded through assimp (STL binary/ASCII, COLLADA .dae,
/// OBJ and every other format assimp reads). Units: the file's numbers are taken as metres, then
/// multiplied by `scale` (URDF's `<mesh scale>`). Frame: the mesh's own frame, exactly as the
/// file's node hierarchy places the vertices — assimp's COLLADA up-axis root rotation is
/// disabled, as in ROS tools.

#include <filesystem>
#include <memory>

#include <Eigen/Core>
#include <vector>

namespace reflexplan::collision {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;   ///< m, mesh frame
  std::vector<Eigen::Vector3i> triangles;  ///< indices into `vertices`
};

/// Loads all triangles of `path`, applying node transforms and `scale`.
/// Throws MeshError naming the file when it is missing, unreadable or holds no triangles.
TriangleMesh load_mesh(const std::filesystem::path& path,
                       const Eigen::Vector3d& scale = Eigen::Vector3d::Ones());

}  // namespace reflexplan::collision
