#pragma once
/// @file
/// Resolution of mesh references in URDF files: `package://NAME/rel/path`, `file:///abs/path`,
/// absolute paths and paths relative to the URDF's folder.
///
/// NAME is the `<name>` of a package.xml (which may differ from the folder holding it). Packages
/// are found below search roots, ROS style: each root is searched recursively; a folder holding a
/// package.xml is a package and is not descended further. Roots come from the caller (the CLI's
/// `--package-path`) and, unless disabled, from the colon-separated `ROS_PACKAGE_PATH`.

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace reflexplan::collision {

class PackageResolver {
 public:
  /// `roots` are searched first, then ROS_PACKAGE_PATH when `use_environment` is true.
  explicit PackageResolver(std::vector<std::filesystem::path> roots = {},
                           bool use_environment = true);

  /// The folder of package NAME, if any root holds it.
  std::optional<std::filesystem::path> find_package(const std::string& name) const;

  /// Resolves a URDF file reference. Throws RobotModelError naming the URI (and the search roots
  /// for package:// URIs) when the package or file does not exist.
  std::filesystem::path resolve(const std::string& uri, const std::filesystem::path& base_dir) const;

  const std::vector<std::filesystem::path>& roots() const { return roots_; }

 private:
  void index() const;
  std::vector<std::filesystem::path> roots_;
  mutable bool indexed_ = false;
  mutable std::map<std::string, std::filesystem::path> packages_;  // name -> folder
};

}  // namespace reflexplan::collision
