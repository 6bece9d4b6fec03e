#include "reflexplan/collision/package_resolver.hpp"

#include <cstdlib>
#include <sstream>

#include <tinyxml.h>

#include "reflexplan/collision/errors.hpp"

namespace reflexplan::collision {
namespace fs = std::filesystem;

namespace {

std::optional<std::string> package_name(const fs::path& manifest) {
  TiXmlDocument doc;
  if (!doc.LoadFile(manifest.string().c_str())) return std::nullopt;
  const TiXmlElement* root = doc.RootElement();
  if (!root) return std::nullopt;
  const TiXmlElement* name = root->FirstChildElement("name");
  if (!name || !name->GetText()) return std::nullopt;
  std::string n = name->GetText();
  const auto b = n.find_first_not_of(" \t\r\n"), e = n.find_last_not_of(" \t\r\n");
  if (b == std::string::npos) return std::nullopt;
  return n.substr(b, e - b + 1);
}

void crawl(const fs::path& dir, int depth, std::map<std::string, fs::path>& out) {
  std::error_code ec;
  if (depth > 8 || !fs::is_directory(dir, ec)) return;
  const fs::path manifest = dir / "package.xml";
  if (fs::exists(manifest, ec)) {
    if (auto name = package_name(manifest); name && !out.count(*name)) out[*name] = dir;
    return;  // a package: do not descend (ROS convention)
  }
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string leaf = it->path().filename().string();
    if (leaf.empty() || leaf[0] == '.') continue;
    if (it->is_directory(ec)) crawl(it->path(), depth + 1, out);
  }
}

}  // namespace

PackageResolver::PackageResolver(std::vector<fs::path> roots, bool use_environment) : roots_(std::move(roots)) {
  if (use_environment) {
    if (const char* env = std::getenv("ROS_PACKAGE_PATH")) {
      std::stringstream in(env);
      std::string item;
      while (std::getline(in, item, ':'))
        if (!item.empty()) roots_.emplace_back(item);
    }
  }
}

void PackageResolver::index() const {
  if (indexed_) return;
  for (const fs::path& root : roots_) crawl(root, 0, packages_);
  indexed_ = true;
}

std::optional<fs::path> PackageResolver::find_package(const std::string& name) const {
  index();
  if (auto it = packages_.find(name); it != packages_.end()) return it->second;
  return std::nullopt;
}

fs::path PackageResolver::resolve(const std::string& uri, const fs::path& base_dir) const {
  fs::path path;
  const std::string package_prefix = "package://";
  const std::string file_prefix = "file://";
  if (uri.rfind(package_prefix, 0) == 0) {
    const std::string rest = uri.substr(package_prefix.size());
    const auto slash = rest.find('/');
    const std::string name = rest.substr(0, slash);
    if (name.empty()) throw RobotModelError("URI '" + uri + "' has no package name");
    const auto folder = find_package(name);
    if (!folder) {
      std::string searched;
      for (const fs::path& r : roots_) searched += (searched.empty() ? "" : ":") + r.string();
      throw RobotModelError("cannot resolve '" + uri + "': no package.xml with <name>" + name +
                            "</name> below the package path [" + searched +
                            "] (set ROS_PACKAGE_PATH or pass --package-path)");
    }
    path = slash == std::string::npos ? *folder : *folder / rest.substr(slash + 1);
  } else if (uri.rfind(file_prefix, 0) == 0) {
    path = uri.substr(file_prefix.size());
  } else if (uri.find("://") != std::string::npos) {
    throw RobotModelError("URI '" + uri + "' has an unsupported scheme (use package://, file:// or a path)");
  } else {
    path = fs::path(uri).is_absolute() ? fs::path(uri) : base_dir / uri;
  }
  std::error_code ec;
  if (!fs::exists(path, ec)) throw RobotModelError("'" + uri + "' resolves to '" + path.string() + "', which does not exist");
  return path;
}

}  // namespace reflexplan::collision
