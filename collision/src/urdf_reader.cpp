// URDF -> RobotModel. A TinyXML pre-pass gives precise errors (file, line, element) for the
// problems urdfdom reports only vaguely or accepts silently (leftover xacro); urdfdom then parses
// the model; finally links and joints are put in topological order and geometry is loaded.
#include <cmath>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <set>
#include <sstream>

#include <console_bridge/console.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBBRSS.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include "reflexplan/collision/package_resolver.hpp"
#include "reflexplan/collision/robot_model.hpp"

namespace reflexplan::collision {

namespace {

[[noreturn]] void fail(const std::string& source, const std::string& msg) {
  throw RobotModelError("URDF '" + source + "': " + msg);
}

std::string at_line(const TiXmlElement* e) { return "line " + std::to_string(e->Row()); }

std::string describe(const TiXmlElement* e) {
  std::string d = "<" + std::string(e->Value());
  if (const char* n = e->Attribute("name")) d += " name=\"" + std::string(n) + "\"";
  return d + "> (" + at_line(e) + ")";
}

bool has_xacro(const std::string& s) {
  return s.find("${") != std::string::npos || s.find("$(") != std::string::npos;
}

// Leftover xacro anywhere: attributes, text, or xacro: elements.
void check_xacro(const std::string& source, const TiXmlElement* e) {
  const std::string tag = e->Value();
  if (tag.rfind("xacro:", 0) == 0)
    fail(source, "unexpanded xacro element " + describe(e) + "; run xacro first");
  for (const TiXmlAttribute* a = e->FirstAttribute(); a; a = a->Next())
    if (has_xacro(a->ValueStr()))
      fail(source, "element " + describe(e) + " attribute '" + a->NameTStr() +
                       "' contains unexpanded xacro '" + a->ValueStr() + "'; run xacro first");
  if (const char* text = e->GetText(); text && has_xacro(text))
    fail(source, "element " + describe(e) + " contains unexpanded xacro text; run xacro first");
  for (const TiXmlElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement())
    check_xacro(source, c);
}

std::vector<double> parse_numbers(const std::string& source, const TiXmlElement* e,
                                  const char* attribute, std::size_t count,
                                  const std::string& owner = "") {
  const std::string who = owner.empty() ? "" : owner + ": ";
  const char* text = e->Attribute(attribute);
  if (!text) return {};
  std::istringstream in(text);
  std::vector<double> v;
  std::string token;
  while (in >> token) {
    char* end = nullptr;
    const double x = std::strtod(token.c_str(), &end);
    if (end == token.c_str() || *end != '\0' || !std::isfinite(x))
      fail(source, who + "element " + describe(e) + " attribute '" + attribute + "' has a non-number '" +
                       token + "'");
    v.push_back(x);
  }
  if (v.size() != count)
    fail(source, who + "element " + describe(e) + " attribute '" + attribute + "' needs " +
                     std::to_string(count) + " numbers, has " + std::to_string(v.size()));
  return v;
}

double positive_attribute(const std::string& source, const TiXmlElement* e, const char* attribute,
                          const std::string& owner) {
  const auto v = parse_numbers(source, e, attribute, 1, owner);
  if (v.empty()) fail(source, owner + ": " + describe(e) + " has no '" + attribute + "'");
  if (!(v[0] > 0.0)) fail(source, owner + ": " + describe(e) + " '" + attribute + "' must be > 0");
  return v[0];
}

struct PrepassResult {
  std::vector<std::string> joint_order;  // document order
};

// Geometry element validation: exactly one known shape with valid dimensions.
void check_geometry(const std::string& source, const TiXmlElement* geometry, const std::string& owner) {
  const TiXmlElement* shape = geometry->FirstChildElement();
  if (!shape) fail(source, owner + ": <geometry> (" + at_line(geometry) + ") is empty");
  if (shape->NextSiblingElement())
    fail(source, owner + ": <geometry> (" + at_line(geometry) + ") has more than one shape");
  const std::string kind = shape->Value();
  if (kind == "box") {
    const auto size = parse_numbers(source, shape, "size", 3, owner);
    if (size.empty()) fail(source, owner + ": <box> (" + at_line(shape) + ") has no 'size'");
    for (double s : size)
      if (!(s > 0.0)) fail(source, owner + ": <box> (" + at_line(shape) + ") size must be > 0");
  } else if (kind == "sphere") {
    positive_attribute(source, shape, "radius", owner);
  } else if (kind == "cylinder") {
    positive_attribute(source, shape, "radius", owner);
    positive_attribute(source, shape, "length", owner);
  } else if (kind == "mesh") {
    const char* f = shape->Attribute("filename");
    if (!f || std::string(f).empty())
      fail(source, owner + ": <mesh> (" + at_line(shape) + ") has no 'filename'");
    const auto scale = parse_numbers(source, shape, "scale", 3, owner);
    for (double s : scale)
      if (s == 0.0) fail(source, owner + ": <mesh> (" + at_line(shape) + ") scale must not be 0");
  } else {
    fail(source, owner + ": unknown geometry <" + kind + "> (" + at_line(shape) +
                     "); expected box, cylinder, sphere or mesh");
  }
}

PrepassResult prepass(const std::string& source, const std::string& xml) {
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  if (doc.Error())
    fail(source, "malformed XML at line " + std::to_string(doc.ErrorRow()) + ", column " +
                     std::to_string(doc.ErrorCol()) + ": " + doc.ErrorDesc());
  const TiXmlElement* robot = doc.RootElement();
  if (!robot || std::string(robot->Value()) != "robot")
    fail(source, "the root element must be <robot>");
  if (!robot->Attribute("name")) fail(source, "<robot> has no 'name' attribute");
  check_xacro(source, robot);

  std::map<std::string, int> link_line;
  for (const TiXmlElement* l = robot->FirstChildElement("link"); l; l = l->NextSiblingElement("link")) {
    const char* name = l->Attribute("name");
    if (!name || std::string(name).empty()) fail(source, "<link> at " + at_line(l) + " has no name");
    if (auto it = link_line.find(name); it != link_line.end())
      fail(source, "link '" + std::string(name) + "' is defined twice (lines " +
                       std::to_string(it->second) + " and " + std::to_string(l->Row()) + ")");
    link_line[name] = l->Row();
    int index = 0;
    for (const TiXmlElement* c = l->FirstChildElement("collision"); c;
         c = c->NextSiblingElement("collision"), ++index) {
      const std::string owner = "link '" + std::string(name) + "' collision " + std::to_string(index);
      const TiXmlElement* g = c->FirstChildElement("geometry");
      if (!g) fail(source, owner + " (" + at_line(c) + ") has no <geometry>");
      check_geometry(source, g, owner);
      if (const TiXmlElement* o = c->FirstChildElement("origin")) {
        parse_numbers(source, o, "xyz", 3, owner);
        parse_numbers(source, o, "rpy", 3, owner);
      }
    }
  }
  if (link_line.empty()) fail(source, "the robot has no <link>");

  PrepassResult result;
  std::map<std::string, std::string> parent_of;  // child link -> joint
  std::set<std::string> joint_names;
  std::map<std::string, std::string> joint_type;
  std::map<std::string, std::pair<std::string, int>> mimics;  // follower -> (leader, line)
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const char* name = j->Attribute("name");
    if (!name || std::string(name).empty()) fail(source, "<joint> at " + at_line(j) + " has no name");
    const std::string jn = name;
    const std::string owner = "joint '" + jn + "' (" + at_line(j) + ")";
    if (!joint_names.insert(jn).second) fail(source, owner + " is defined twice");
    const char* type = j->Attribute("type");
    if (!type) fail(source, owner + " has no 'type'");
    const std::string t = type;
    if (t == "floating" || t == "planar")
      fail(source, owner + " has type '" + t +
                       "', which is not supported; model it with virtual prismatic and continuous "
                       "joints (see docs/world-model.md)");
    if (t != "revolute" && t != "continuous" && t != "prismatic" && t != "fixed")
      fail(source, owner + " has unknown type '" + t + "'");
    joint_type[jn] = t;
    const TiXmlElement* parent = j->FirstChildElement("parent");
    const TiXmlElement* child = j->FirstChildElement("child");
    if (!parent || !parent->Attribute("link")) fail(source, owner + " has no <parent link=...>");
    if (!child || !child->Attribute("link")) fail(source, owner + " has no <child link=...>");
    const std::string pl = parent->Attribute("link"), cl = child->Attribute("link");
    if (!link_line.count(pl)) fail(source, owner + " names parent link '" + pl + "', which does not exist");
    if (!link_line.count(cl)) fail(source, owner + " names child link '" + cl + "', which does not exist");
    if (pl == cl) fail(source, owner + " connects link '" + pl + "' to itself");
    if (auto it = parent_of.find(cl); it != parent_of.end())
      fail(source, "link '" + cl + "' is referenced twice as a child: by joint '" + it->second +
                       "' and by joint '" + jn + "'");
    parent_of[cl] = jn;
    if (const TiXmlElement* o = j->FirstChildElement("origin")) {
      parse_numbers(source, o, "xyz", 3, owner);
      parse_numbers(source, o, "rpy", 3, owner);
    }
    if (const TiXmlElement* a = j->FirstChildElement("axis")) {
      const auto axis = parse_numbers(source, a, "xyz", 3, owner);
      if (!axis.empty() && std::hypot(axis[0], axis[1], axis[2]) < 1e-12)
        fail(source, owner + " has a zero <axis>");
    }
    const TiXmlElement* limit = j->FirstChildElement("limit");
    if ((t == "revolute" || t == "prismatic") && !limit)
      fail(source, owner + " of type '" + t + "' has no <limit>; position limits are required");
    if (limit) {
      const auto lower = parse_numbers(source, limit, "lower", 1, owner);
      const auto upper = parse_numbers(source, limit, "upper", 1, owner);
      const auto velocity = parse_numbers(source, limit, "velocity", 1, owner);
      parse_numbers(source, limit, "effort", 1, owner);
      if (t == "revolute" || t == "prismatic") {
        if (lower.empty() && upper.empty())
          fail(source, owner + " <limit> has neither 'lower' nor 'upper'");
        const double lo = lower.empty() ? 0.0 : lower[0], hi = upper.empty() ? 0.0 : upper[0];
        if (lo > hi) fail(source, owner + " <limit> has lower > upper");
      }
      if (!velocity.empty() && velocity[0] < 0.0)
        fail(source, owner + " <limit> velocity must be >= 0");
    }
    if (const TiXmlElement* m = j->FirstChildElement("mimic")) {
      const char* leader = m->Attribute("joint");
      if (!leader) fail(source, owner + " <mimic> has no 'joint'");
      parse_numbers(source, m, "multiplier", 1, owner);
      parse_numbers(source, m, "offset", 1, owner);
      mimics[jn] = {leader, m->Row()};
    }
    result.joint_order.push_back(jn);
  }
  for (const auto& [follower, leader] : mimics) {
    if (!joint_type.count(leader.first))
      fail(source, "joint '" + follower + "' <mimic> (line " + std::to_string(leader.second) +
                       ") names joint '" + leader.first + "', which does not exist");
    if (joint_type[follower] == "fixed" || joint_type[leader.first] == "fixed")
      fail(source, "joint '" + follower + "' <mimic>: mimic joints and leaders must not be fixed");
  }
  std::size_t roots = 0;
  for (const auto& [l, line] : link_line)
    if (!parent_of.count(l)) ++roots;
  if (roots != 1)
    fail(source, "the links form " + std::to_string(roots) +
                     " separate trees; a robot needs exactly one root link");
  return result;
}

Eigen::Isometry3d to_eigen(const urdf::Pose& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  X.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return X;
}

std::shared_ptr<fcl::BVHModel<fcl::OBBRSS<double>>> build_bvh(const TriangleMesh& mesh) {
  auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSS<double>>>();
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(mesh.triangles.size());
  for (const Eigen::Vector3i& t : mesh.triangles) triangles.emplace_back(t[0], t[1], t[2]);
  bvh->beginModel(static_cast<int>(triangles.size()), static_cast<int>(mesh.vertices.size()));
  bvh->addSubModel(mesh.vertices, triangles);
  bvh->endModel();
  return bvh;
}

// One cache per load: the same file at the same scale is loaded and its BVH built once.
struct MeshCache {
  std::map<std::pair<std::string, std::array<double, 3>>, MeshGeometry> entries;
};

}  // namespace

class UrdfReader {
 public:
  static RobotModel read(const std::string& xml, const RobotModelOptions& options,
                         const std::string& source, const std::filesystem::path& base_dir,
                         const std::filesystem::path& file);
};

RobotModel UrdfReader::read(const std::string& xml, const RobotModelOptions& options,
                            const std::string& source, const std::filesystem::path& base_dir,
                            const std::filesystem::path& file) {
  const PrepassResult pre = prepass(source, xml);
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);
  const urdf::ModelInterfaceSharedPtr urdf_model = urdf::parseURDF(xml);
  if (!urdf_model) fail(source, "urdfdom rejected the description (after all checks passed)");

  RobotModel model;
  model.name_ = urdf_model->getName();
  model.source_ = file;
  model.defaults_ = options.defaults;

  // Topological order: breadth-first from the root, children in document order.
  std::map<std::string, int> joint_doc_index;
  for (std::size_t i = 0; i < pre.joint_order.size(); ++i) joint_doc_index[pre.joint_order[i]] = static_cast<int>(i);
  std::map<std::string, int> link_index;
  std::vector<urdf::LinkConstSharedPtr> order{urdf_model->getRoot()};
  for (std::size_t i = 0; i < order.size(); ++i) {
    std::vector<urdf::JointSharedPtr> children = order[i]->child_joints;
    std::sort(children.begin(), children.end(), [&](const auto& a, const auto& b) {
      return joint_doc_index[a->name] < joint_doc_index[b->name];
    });
    for (const auto& j : children) order.push_back(urdf_model->getLink(j->child_link_name));
  }

  const PackageResolver resolver(options.package_path, options.use_ros_package_path);
  MeshCache cache;
  for (const auto& ulink : order) {
    Link link;
    link.name = ulink->name;
    int index = 0;
    for (const auto& c : ulink->collision_array) {
      const std::string owner = "link '" + link.name + "' collision " + std::to_string(index++);
      CollisionElement element;
      element.X_LG = to_eigen(c->origin);
      const double offset = element.X_LG.translation().norm();
      switch (c->geometry->type) {
        case urdf::Geometry::BOX: {
          const auto& b = static_cast<const urdf::Box&>(*c->geometry);
          element.geometry = BoxGeometry{{b.dim.x, b.dim.y, b.dim.z}};
          element.reach = offset + 0.5 * std::sqrt(b.dim.x * b.dim.x + b.dim.y * b.dim.y + b.dim.z * b.dim.z);
          break;
        }
        case urdf::Geometry::SPHERE: {
          const auto& s = static_cast<const urdf::Sphere&>(*c->geometry);
          element.geometry = SphereGeometry{s.radius};
          element.reach = offset + s.radius;
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto& s = static_cast<const urdf::Cylinder&>(*c->geometry);
          element.geometry = CylinderGeometry{s.radius, s.length};
          element.reach = offset + std::hypot(s.radius, 0.5 * s.length);
          break;
        }
        case urdf::Geometry::MESH: {
          const auto& m = static_cast<const urdf::Mesh&>(*c->geometry);
          MeshGeometry mg;
          mg.uri = m.filename;
          mg.scale = {m.scale.x, m.scale.y, m.scale.z};
          try {
            mg.path = resolver.resolve(m.filename, base_dir);
          } catch (const RobotModelError& e) {
            fail(source, owner + ": " + e.what());
          }
          if (options.load_meshes) {
            const auto key = std::make_pair(mg.path.string(), std::array<double, 3>{mg.scale.x(), mg.scale.y(), mg.scale.z()});
            if (auto it = cache.entries.find(key); it != cache.entries.end()) {
              mg.mesh = it->second.mesh;
              mg.bvh = it->second.bvh;
            } else {
              try {
                auto mesh = std::make_shared<TriangleMesh>(load_mesh(mg.path, mg.scale));
                mg.bvh = build_bvh(*mesh);
                mg.mesh = std::move(mesh);
              } catch (const MeshError& e) {
                throw MeshError("URDF '" + source + "': " + owner + ": " + e.what());
              }
              cache.entries[key] = mg;
            }
            double r = 0.0;
            for (const Eigen::Vector3d& v : mg.mesh->vertices) r = std::max(r, (element.X_LG * v).norm());
            element.reach = r;
          }
          element.geometry = std::move(mg);
          break;
        }
      }
      link.collisions.push_back(std::move(element));
    }
    link_index[link.name] = static_cast<int>(model.links_.size());
    model.links_.push_back(std::move(link));
  }

  // Joints, in topological order of their child links.
  std::map<std::string, int> joint_index;
  for (std::size_t li = 1; li < order.size(); ++li) {
    const urdf::JointConstSharedPtr& uj = order[li]->parent_joint;
    Joint j;
    j.name = uj->name;
    j.parent_link = link_index.at(uj->parent_link_name);
    j.child_link = static_cast<int>(li);
    j.X_PJ = to_eigen(uj->parent_to_joint_origin_transform);
    switch (uj->type) {
      case urdf::Joint::REVOLUTE: j.type = JointType::kRevolute; break;
      case urdf::Joint::CONTINUOUS: j.type = JointType::kContinuous; break;
      case urdf::Joint::PRISMATIC: j.type = JointType::kPrismatic; break;
      case urdf::Joint::FIXED: j.type = JointType::kFixed; break;
      default: fail(source, "joint '" + j.name + "' has an unsupported type");
    }
    Eigen::Vector3d axis(uj->axis.x, uj->axis.y, uj->axis.z);
    if (j.type != JointType::kFixed) {
      if (axis.norm() < 1e-12) axis = Eigen::Vector3d::UnitX();  // URDF default axis
      j.axis = axis.normalized();
    }
    model.links_[li].parent_joint = static_cast<int>(model.joints_.size());
    joint_index[j.name] = static_cast<int>(model.joints_.size());
    model.joints_.push_back(j);
  }

  // Actuated joints in document order.
  for (const std::string& name : pre.joint_order) {
    const urdf::JointConstSharedPtr uj = urdf_model->getJoint(name);
    if (uj->type == urdf::Joint::FIXED || uj->mimic) continue;
    Joint& j = model.joints_[joint_index.at(name)];
    j.dof = static_cast<int>(model.dof_joint_.size());
    model.dof_joint_.push_back(joint_index.at(name));
    model.dof_names_.push_back(name);
    JointLimits lim;
    const bool bounded = uj->type != urdf::Joint::CONTINUOUS;
    lim.lower = bounded ? uj->limits->lower : -std::numeric_limits<double>::infinity();
    lim.upper = bounded ? uj->limits->upper : std::numeric_limits<double>::infinity();
    const bool has_velocity = uj->limits && uj->limits->velocity > 0.0;
    lim.velocity = has_velocity ? uj->limits->velocity : options.defaults.velocity;
    lim.acceleration = options.defaults.acceleration_per_velocity * lim.velocity;
    lim.jerk = options.defaults.jerk_per_acceleration * lim.acceleration;
    model.limits_.push_back(lim);
    model.velocity_from_urdf_.push_back(has_velocity);
  }
  // Mimic followers: resolve chains down to an actuated leader.
  for (Joint& j : model.joints_) {
    const urdf::JointConstSharedPtr uj = urdf_model->getJoint(j.name);
    if (!uj->mimic) continue;
    double m = uj->mimic->multiplier, off = uj->mimic->offset;
    std::string leader = uj->mimic->joint_name;
    std::set<std::string> seen{j.name};
    while (true) {
      if (!seen.insert(leader).second)
        fail(source, "joint '" + j.name + "' <mimic>: the mimic chain forms a cycle");
      const urdf::JointConstSharedPtr ul = urdf_model->getJoint(leader);
      if (!ul->mimic) break;
      off = m * ul->mimic->offset + off;
      m *= ul->mimic->multiplier;
      leader = ul->mimic->joint_name;
    }
    j.mimic_dof = model.joints_[joint_index.at(leader)].dof;
    j.mimic_multiplier = m;
    j.mimic_offset = off;
  }

  model.prepare_kinematics();
  model.compute_motion_bounds();

  std::filesystem::path limits_file = options.limits_file;
  if (limits_file.empty() && !file.empty()) {
    std::filesystem::path candidate = file;
    candidate.replace_extension(".limits.yaml");
    if (std::filesystem::exists(candidate)) limits_file = candidate;
  }
  if (!limits_file.empty()) model.apply_limits_file(limits_file);
  return model;
}

RobotModel RobotModel::from_urdf_file(const std::filesystem::path& path, const RobotModelOptions& options) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) fail(path.string(), "file not found");
  if (std::filesystem::is_directory(path, ec)) fail(path.string(), "is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path.string(), "cannot open for reading");
  const std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (xml.find_first_not_of(" \t\r\n") == std::string::npos) fail(path.string(), "file is empty");
  return UrdfReader::read(xml, options, path.string(), path.parent_path(), path);
}

RobotModel RobotModel::from_urdf_string(const std::string& xml, const RobotModelOptions& options,
                                        const std::string& source_name,
                                        const std::filesystem::path& base_dir) {
  if (xml.find_first_not_of(" \t\r\n") == std::string::npos) fail(source_name, "description is empty");
  return UrdfReader::read(xml, options, source_name, base_dir, {});
}

}  // namespace reflexplan::collision
