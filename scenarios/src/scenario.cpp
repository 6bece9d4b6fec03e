#include "reflexplan/scenarios/scenario.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <utility>

#include <yaml-cpp/yaml.h>

namespace reflexplan::scenarios {

namespace fs = std::filesystem;

namespace {

std::string compose(const std::string& file, const std::string& key, const std::string& problem, int line) {
  std::string s = file;
  if (line > 0) s += ":" + std::to_string(line);
  s += ": ";
  s += key.empty() ? "(top level)" : key;
  s += ": " + problem;
  return s;
}

}  // namespace

ScenarioError::ScenarioError(std::string file, std::string key, std::string problem, int line)
    : std::runtime_error(compose(file, key, problem, line)),
      file_(std::move(file)),
      key_(std::move(key)),
      problem_(std::move(problem)),
      line_(line) {}

std::vector<maps::Primitive> Scenario::all_primitives() const {
  std::vector<maps::Primitive> all;
  for (const auto& p : world.map.primitives) all.push_back(p.primitive);
  for (const auto& p : world.obstacles) all.push_back(p.primitive);
  return all;
}

// ---------------------------------------------------------------------------------------------
// Numbers: plain decimals (from_chars, the whole text) or multiples of pi.

namespace {

std::optional<double> parse_decimal(std::string_view s) {
  if (!s.empty() && s.front() == '+') {
    s.remove_prefix(1);
    if (!s.empty() && (s.front() == '-' || s.front() == '+')) return std::nullopt;
  }
  if (s.empty()) return std::nullopt;
  double v = 0.0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

std::string trim(std::string_view s) {
  std::size_t a = 0, b = s.size();
  while (a < b && (s[a] == ' ' || s[a] == '\t')) ++a;
  while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t')) --b;
  return std::string(s.substr(a, b - a));
}

}  // namespace

std::optional<double> parse_number(const std::string& text) {
  std::string s;
  for (char c : text)
    if (c != ' ' && c != '\t') s += c;
  if (s.empty()) return std::nullopt;
  // YAML 1.2 spellings of the special values (rejected later as not finite, with a clear message).
  static const std::map<std::string, double> special = {
      {".nan", std::nan("")}, {".NaN", std::nan("")}, {".NAN", std::nan("")}, {".inf", HUGE_VAL},
      {".Inf", HUGE_VAL},     {".INF", HUGE_VAL},     {"+.inf", HUGE_VAL},    {"+.Inf", HUGE_VAL},
      {"+.INF", HUGE_VAL},    {"-.inf", -HUGE_VAL},   {"-.Inf", -HUGE_VAL},   {"-.INF", -HUGE_VAL}};
  if (const auto it = special.find(s); it != special.end()) return it->second;
  // from_chars also reads "nan", "inf" and "infinity"; let them through (rejected as not finite).
  const std::size_t pi = s.find("pi");
  if (pi == std::string::npos) return parse_decimal(s);
  if (s.find("pi", pi + 2) != std::string::npos) return std::nullopt;
  // [sign][NUM[*]]pi[/NUM]
  std::string_view before(s.data(), pi);
  std::string_view after(s.data() + pi + 2, s.size() - pi - 2);
  double sign = 1.0;
  if (!before.empty() && (before.front() == '-' || before.front() == '+')) {
    if (before.front() == '-') sign = -1.0;
    before.remove_prefix(1);
  }
  double factor = 1.0;
  if (!before.empty()) {
    if (before.back() == '*') before.remove_suffix(1);
    if (before.empty() || before.front() == '-' || before.front() == '+') return std::nullopt;
    const auto f = parse_decimal(before);
    if (!f) return std::nullopt;
    factor = *f;
  }
  double divisor = 1.0;
  if (!after.empty()) {
    if (after.front() != '/') return std::nullopt;
    after.remove_prefix(1);
    if (after.empty() || after.front() == '-' || after.front() == '+') return std::nullopt;
    const auto d = parse_decimal(after);
    if (!d || *d == 0.0) return std::nullopt;
    divisor = *d;
  }
  return sign * factor * std::numbers::pi / divisor;
}

// ---------------------------------------------------------------------------------------------
// Reading YAML with key paths.

namespace {

/// The file being read: its name for messages and its folder for relative paths.
struct Source {
  std::string name;
  fs::path dir;
};

int line_of(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return m.line >= 0 ? m.line + 1 : 0;
}

std::string describe(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null:
      return "nothing (null)";
    case YAML::NodeType::Scalar: {
      std::string v = n.Scalar();
      if (v.size() > 40) v = v.substr(0, 37) + "...";
      return "'" + v + "'";
    }
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a mapping";
    default:
      return "nothing";
  }
}

std::string index_key(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

std::string quoted_list(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

/// A node with its key path in a file.
struct At {
  YAML::Node node;
  std::string key;
  const Source* src;

  [[noreturn]] void fail(const std::string& problem) const {
    throw ScenarioError(src->name, key, problem, line_of(node));
  }
  At child(const YAML::Node& n, const std::string& k) const { return {n, key.empty() ? k : key + "." + k, src}; }
  At element(std::size_t i) const {
    const YAML::Node& n = node;  // const access never inserts
    return {n[i], index_key(key, i), src};
  }
};

/// A YAML mapping whose keys are checked: each may appear once, and finish() rejects the keys
/// nobody asked for (with a suggestion for near misses). Keys listed as `reserved` are rejected as
/// not supported yet.
class Fields {
 public:
  /// `keys`: every key this mapping may have; any other is reported at once (before the values are
  /// read, so a misspelt key is not reported as a missing one).
  Fields(const At& at, const std::string& expected, std::initializer_list<const char*> keys) : Fields(at, expected) {
    declare(keys);
    finish();
  }
  explicit Fields(const At& at, const std::string& expected = "a mapping") : at_(at) {
    if (!at.node.IsMap()) at.fail("expected " + expected + ", got " + describe(at.node));
    for (const auto& kv : at.node) {
      if (!kv.first.IsScalar()) at.fail("keys must be plain names, got " + describe(kv.first));
      const std::string k = kv.first.Scalar();
      for (const auto& e : entries_)
        if (e.first == k) at.child(kv.first, k).fail("key given twice");
      entries_.emplace_back(k, kv.second);
    }
  }
  /// Reserved keys must be given before the unknown-key check runs.
  Fields(const At& at, std::initializer_list<std::pair<const char*, const char*>> reserved, const std::string& expected,
         std::initializer_list<const char*> keys)
      : Fields(at, expected) {
    for (const auto& [k, why] : reserved) reserve(k, why);
    declare(keys);
    finish();
  }

  /// The value of `key` if present (marks it as known).
  std::optional<At> get(const std::string& key) {
    known_.push_back(key);
    for (const auto& e : entries_)
      if (e.first == key) return at_.child(e.second, key);
    return std::nullopt;
  }
  At require(const std::string& key, const std::string& what) {
    auto v = get(key);
    if (!v) at_.fail("missing key '" + key + "' (" + what + ")");
    return *v;
  }
  bool has(const std::string& key) const {
    return std::any_of(entries_.begin(), entries_.end(), [&](const auto& e) { return e.first == key; });
  }
  void reserve(const std::string& key, const std::string& what) { reserved_.emplace_back(key, what); }
  /// Declares keys as known without reading them (so finish() can run before they are read).
  void declare(std::initializer_list<const char*> keys) {
    for (const char* k : keys) known_.emplace_back(k);
  }

  /// Throws for the first key that was neither read nor known.
  void finish() const {
    for (const auto& e : entries_) {
      if (std::find(known_.begin(), known_.end(), e.first) != known_.end()) continue;
      const At bad = at_.child(e.second, e.first);
      for (const auto& r : reserved_)
        if (r.first == e.first) bad.fail("not supported yet (" + r.second + ")");
      std::string best;
      std::size_t best_d = 3;
      for (const auto& k : known_) {
        const std::size_t d = edit_distance(e.first, k);
        if (d < best_d) best_d = d, best = k;
      }
      std::string msg = "unknown key";
      if (!best.empty()) msg += " (did you mean '" + best + "'?)";
      msg += "; known keys here: " + quoted_list(known_);
      bad.fail(msg);
    }
  }

  const At& at() const { return at_; }

 private:
  At at_;
  std::vector<std::pair<std::string, YAML::Node>> entries_;
  std::vector<std::string> known_;
  std::vector<std::pair<std::string, std::string>> reserved_;
};

double number(const At& at) {
  if (!at.node.IsScalar()) at.fail("expected a number, got " + describe(at.node));
  const auto v = parse_number(at.node.Scalar());
  if (!v) at.fail("expected a number, got " + describe(at.node));
  if (!std::isfinite(*v)) at.fail("must be finite, got " + describe(at.node));
  return *v;
}

double positive(const At& at, const char* unit) {
  const double v = number(at);
  if (!(v > 0.0)) at.fail(std::string("must be > 0 (") + unit + "), got " + at.node.Scalar());
  return v;
}

double non_negative(const At& at, const char* unit) {
  const double v = number(at);
  if (!(v >= 0.0)) at.fail(std::string("must be >= 0 (") + unit + "), got " + at.node.Scalar());
  return v;
}

bool boolean(const At& at) {
  if (at.node.IsScalar()) {
    const std::string s = at.node.Scalar();
    if (s == "true" || s == "True" || s == "TRUE") return true;
    if (s == "false" || s == "False" || s == "FALSE") return false;
  }
  at.fail("expected true or false, got " + describe(at.node));
}

std::string text(const At& at) {
  if (!at.node.IsScalar()) at.fail("expected a text, got " + describe(at.node));
  return at.node.Scalar();
}

std::uint64_t unsigned_integer(const At& at, std::uint64_t lo, std::uint64_t hi) {
  const std::string range = "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (!at.node.IsScalar()) at.fail("expected " + range + ", got " + describe(at.node));
  const std::string s = trim(at.node.Scalar());
  std::uint64_t v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size() || v < lo || v > hi)
    at.fail("expected " + range + ", got " + describe(at.node));
  return v;
}

/// A list of exactly `n` numbers.
std::vector<double> numbers(const At& at, std::size_t n, const std::string& what) {
  if (!at.node.IsSequence())
    at.fail("expected a list of " + std::to_string(n) + " numbers (" + what + "), got " + describe(at.node));
  if (at.node.size() != n)
    at.fail("expected " + std::to_string(n) + " numbers (" + what + "), got " + std::to_string(at.node.size()));
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = number(at.element(i));
  return v;
}

/// A file path relative to the source's folder (or absolute) that must exist as a regular file.
fs::path existing_file(const At& at, const std::string& what) {
  const std::string s = text(at);
  if (s.empty()) at.fail("expected a file path (" + what + "), got an empty text");
  fs::path p(s);
  if (p.is_relative()) p = at.src->dir / p;
  p = p.lexically_normal();
  std::error_code ec;
  if (!fs::exists(p, ec)) at.fail(what + " '" + p.string() + "' does not exist");
  if (!fs::is_regular_file(p, ec)) at.fail(what + " '" + p.string() + "' is not a regular file");
  return p;
}

fs::path existing_folder(const At& at, const std::string& what) {
  const std::string s = text(at);
  fs::path p(s.empty() ? "." : s);
  if (p.is_relative()) p = at.src->dir / p;
  p = p.lexically_normal();
  std::error_code ec;
  if (!fs::is_directory(p, ec)) at.fail(what + " '" + p.string() + "' is not a folder");
  return p;
}

// ---------------------------------------------------------------------------------------------
// Joint vectors: a list in q order or a mapping joint name -> value.

std::string joint_list(const collision::RobotModel& model) {
  return std::to_string(model.dof()) + " DOFs: " + quoted_list(model.dof_names());
}

/// `required`: every joint must be given in the mapping form; otherwise missing joints get `fill`.
std::vector<double> joint_vector(const At& at, const collision::RobotModel& model, bool required, double fill,
                                 const std::string& what) {
  const std::size_t n = model.dof();
  if (at.node.IsSequence()) {
    if (at.node.size() != n)
      at.fail("expected " + std::to_string(n) + " values (" + what + ", one per DOF in q order), got " +
              std::to_string(at.node.size()) + "; the robot has " + joint_list(model));
    std::vector<double> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = number(at.element(i));
    return v;
  }
  if (!at.node.IsMap())
    at.fail("expected a list of " + std::to_string(n) + " values in q order or a mapping joint name -> value (" + what +
            "), got " + describe(at.node) + "; the robot has " + joint_list(model));
  Fields f(at);
  for (const auto& name : model.dof_names()) f.declare({name.c_str()});
  f.finish();  // a misspelt joint is reported as such, not as a missing one
  std::vector<double> v(n, fill);
  for (std::size_t i = 0; i < n; ++i) {
    const auto e = f.get(model.dof_names()[i]);
    if (e) {
      v[i] = number(*e);
    } else if (required) {
      at.fail("missing joint '" + model.dof_names()[i] + "' (" + what + "); the robot has " + joint_list(model));
    }
  }
  f.finish();
  return v;
}

std::string unit_of(const collision::RobotModel& model, std::size_t dof) {
  for (const auto& j : model.joints())
    if (j.dof == static_cast<int>(dof)) return j.type == collision::JointType::kPrismatic ? "m" : "rad";
  return "";
}

bool continuous(const collision::RobotModel& model, std::size_t dof) {
  const auto& l = model.limits()[dof];
  return !std::isfinite(l.lower) || !std::isfinite(l.upper);
}

/// Sampling bounds: a list in q order (entries [lower, upper] or null = the joint limits), or a
/// mapping joint name -> [lower, upper] (joints not listed: their joint limits).
std::vector<planner::Bounds> bounds(const At& at, const collision::RobotModel& model) {
  const std::size_t n = model.dof();
  std::vector<planner::Bounds> b(n);
  for (std::size_t j = 0; j < n; ++j)
    if (!continuous(model, j)) b[j] = {model.limits()[j].lower, model.limits()[j].upper};
  const auto read = [&](const At& e, std::size_t j) {
    if (e.node.IsNull()) return;
    const std::string& name = model.dof_names()[j];
    if (continuous(model, j))
      e.fail("joint '" + name + "' is continuous (planned on SO(2), no sampling bounds); leave it out or write null");
    const auto v = numbers(e, 2, "[lower, upper] in " + unit_of(model, j));
    const auto& l = model.limits()[j];
    if (!(v[0] < v[1])) e.fail("lower must be < upper");
    if (v[0] < l.lower || v[1] > l.upper) {
      std::ostringstream s;
      s << "must lie within the joint limits of '" << name << "' [" << l.lower << ", " << l.upper << "] "
        << unit_of(model, j);
      e.fail(s.str());
    }
    b[j] = {v[0], v[1]};
  };
  if (at.node.IsSequence()) {
    if (at.node.size() != n)
      at.fail("expected " + std::to_string(n) + " entries (one per DOF in q order, [lower, upper] or null), got " +
              std::to_string(at.node.size()) + "; the robot has " + joint_list(model));
    for (std::size_t j = 0; j < n; ++j) read(at.element(j), j);
    return b;
  }
  if (!at.node.IsMap())
    at.fail("expected a mapping joint name -> [lower, upper] or a list in q order, got " + describe(at.node));
  Fields f(at);
  for (std::size_t j = 0; j < n; ++j)
    if (const auto e = f.get(model.dof_names()[j])) read(*e, j);
  f.finish();
  return b;
}

// ---------------------------------------------------------------------------------------------
// Primitives.

maps::Pose pose(Fields& f) {
  maps::Pose p;
  const At pos = f.require("position", "the primitive's centre [x, y, z] in m, world frame");
  const auto v = numbers(pos, 3, "x, y, z in m");
  p.position = {v[0], v[1], v[2]};
  const auto rpy = f.get("rpy");
  const auto quat = f.get("quaternion");
  if (rpy && quat) quat->fail("give either 'rpy' or 'quaternion', not both");
  if (rpy) {
    const auto r = numbers(*rpy, 3, "roll, pitch, yaw in rad");
    p.orientation = maps::Quaternion::from_rpy(r[0], r[1], r[2]);
  }
  if (quat) {
    const auto q = numbers(*quat, 4, "w, x, y, z");
    const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (!(norm > 1e-9) || !std::isfinite(norm)) quat->fail("must not be zero");
    if (std::abs(norm - 1.0) > 1e-3)
      quat->fail("must be a unit quaternion [w, x, y, z], its norm is " + std::to_string(norm));
    p.orientation = {q[0] / norm, q[1] / norm, q[2] / norm, q[3] / norm};
  }
  return p;
}

NamedPrimitive primitive(const At& at) {
  Fields f(at, "a mapping with name, shape, its dimensions and position",
           {"name", "shape", "size", "radius", "length", "position", "rpy", "quaternion"});
  NamedPrimitive out;
  const At name = f.require("name", "a unique name");
  out.name = text(name);
  if (out.name.empty()) name.fail("must not be empty");
  const At shape = f.require("shape", "box, sphere or cylinder");
  const std::string s = text(shape);
  if (s == "box") {
    const At size = f.require("size", "full edge lengths [x, y, z] in m");
    const auto v = numbers(size, 3, "full edge lengths x, y, z in m");
    for (std::size_t i = 0; i < 3; ++i)
      if (!(v[i] > 0.0)) size.element(i).fail("must be > 0 (m), got " + size.node[i].Scalar());
    out.primitive.shape = maps::Box{{v[0], v[1], v[2]}};
  } else if (s == "sphere") {
    out.primitive.shape = maps::Sphere{positive(f.require("radius", "m"), "m")};
  } else if (s == "cylinder") {
    const double r = positive(f.require("radius", "m"), "m");
    const double l = positive(f.require("length", "full length along the cylinder's z axis, m"), "m");
    out.primitive.shape = maps::Cylinder{r, l};
  } else {
    shape.fail("unknown shape " + describe(shape.node) + " (known: box, sphere, cylinder)");
  }
  const std::vector<const char*> used = s == "box"      ? std::vector<const char*>{"size"}
                                        : s == "sphere" ? std::vector<const char*>{"radius"}
                                                        : std::vector<const char*>{"radius", "length"};
  for (const char* k : {"size", "radius", "length"})
    if (f.has(k) &&
        std::find_if(used.begin(), used.end(), [&](const char* u) { return std::string(u) == k; }) == used.end())
      f.get(k)->fail("a " + s + " has no " + k + " (a box has size, a sphere radius, a cylinder radius and length)");
  out.primitive.pose = pose(f);
  f.finish();
  return out;
}

std::vector<NamedPrimitive> primitive_list(const At& at) {
  if (!at.node.IsSequence()) at.fail("expected a list of primitives, got " + describe(at.node));
  std::vector<NamedPrimitive> v;
  for (std::size_t i = 0; i < at.node.size(); ++i) v.push_back(primitive(at.element(i)));
  return v;
}

YAML::Node parse_yaml(const std::string& yaml, const Source& src) {
  try {
    return YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    const int line = e.mark.line >= 0 ? e.mark.line + 1 : 0;
    throw ScenarioError(src.name, "", "malformed YAML: " + e.msg, line);
  }
}

std::string read_file(const fs::path& file, const std::string& what, const At* referenced_from) {
  const auto fail = [&](const std::string& problem) {
    if (referenced_from) referenced_from->fail(problem);
    throw ScenarioError(file.string(), "", problem);
  };
  std::error_code ec;
  if (!fs::exists(file, ec)) fail(what + " '" + file.string() + "' does not exist");
  if (!fs::is_regular_file(file, ec)) fail(what + " '" + file.string() + "' is not a regular file");
  std::ifstream in(file, std::ios::binary);
  if (!in) fail("cannot read " + what + " '" + file.string() + "'");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A primitives file: a mapping with the single key `primitives` (a list).
std::vector<NamedPrimitive> primitives_file(const fs::path& file, const At& referenced_from) {
  const std::string yaml = read_file(file, "primitives file", &referenced_from);
  const Source src{file.string(), file.parent_path()};
  const YAML::Node root = parse_yaml(yaml, src);
  Fields f(At{root, "", &src}, "a mapping with the key 'primitives'", {"description", "primitives"});
  auto list = primitive_list(f.require("primitives", "a list of named primitives"));
  f.finish();
  return list;
}

// ---------------------------------------------------------------------------------------------
// Sections.

/// OctoMap keys are 16 bits: at resolution r the tree spans +-32768 r around the origin.
constexpr double kMaxVoxels = 1e7;  // estimated voxels a primitives map may touch (about 10 s of work)

void check_voxelizable(const At& at, const std::vector<NamedPrimitive>& prims, double resolution) {
  double voxels = 0.0;
  const double extent = 32767.0 * resolution;
  for (const auto& p : prims) {
    const maps::Aabb b = maps::bounds(p.primitive).inflated(resolution);
    for (double c : {b.min.x, b.min.y, b.min.z, b.max.x, b.max.y, b.max.z})
      if (std::abs(c) >= extent) {
        std::ostringstream s;
        s << "primitive '" << p.name << "' reaches beyond the octree's extent of +-" << extent << " m at resolution "
          << resolution << " m";
        at.fail(s.str());
      }
    voxels += (b.max.x - b.min.x) * (b.max.y - b.min.y) * (b.max.z - b.min.z) / (resolution * resolution * resolution);
  }
  if (voxels > kMaxVoxels) {
    std::ostringstream s;
    s << "the primitives would cover about " << voxels << " voxels at resolution " << resolution << " m (at most "
      << kMaxVoxels << "); use a coarser resolution";
    at.fail(s.str());
  }
}

void read_robot(const At& at, RobotSection& r) {
  Fields f(at, "a mapping with 'urdf' (and optional 'limits', 'package_path', 'load_meshes')",
           {"urdf", "limits", "package_path", "load_meshes"});
  const At urdf = f.require("urdf", "the robot's URDF file, relative to the scenario file");
  r.urdf = existing_file(urdf, "URDF file");
  std::optional<At> limits = f.get("limits");
  if (limits) r.limits = existing_file(*limits, "limits file");
  std::optional<At> pp = f.get("package_path");
  if (pp) {
    if (pp->node.IsScalar()) {
      r.package_path.push_back(existing_folder(*pp, "package path"));
    } else if (pp->node.IsSequence()) {
      for (std::size_t i = 0; i < pp->node.size(); ++i)
        r.package_path.push_back(existing_folder(pp->element(i), "package path"));
    } else {
      pp->fail("expected a folder or a list of folders, got " + describe(pp->node));
    }
  }
  if (const auto m = f.get("load_meshes")) r.load_meshes = boolean(*m);
  f.finish();

  collision::RobotModelOptions o;
  o.package_path = r.package_path;
  o.limits_file = r.limits;
  o.load_meshes = r.load_meshes;
  try {
    r.model = std::make_shared<const collision::RobotModel>(collision::RobotModel::from_urdf_file(r.urdf, o));
  } catch (const std::exception& e) {
    (limits ? *limits : urdf).fail(std::string("cannot load the robot: ") + e.what());
  }
  if (r.model->dof() == 0) urdf.fail("the robot has no actuated joints");
}

void read_map(const At& at, MapSection& m) {
  Fields f(at, "a mapping with 'file', or 'resolution' and 'primitives' / 'primitives_file'",
           {"file", "resolution", "primitives", "primitives_file", "voxelization"});
  const auto file = f.get("file");
  const auto res = f.get("resolution");
  const auto prims = f.get("primitives");
  const auto prims_file = f.get("primitives_file");
  const auto vox = f.get("voxelization");
  f.finish();
  if (file) {
    for (const auto* other : {&res, &prims, &prims_file, &vox})
      if (*other) (*other)->fail("not allowed together with 'file' (a loaded map has its own resolution)");
    m.source = MapSection::Source::file;
    m.file = existing_file(*file, "map file");
    const std::string ext = m.file.extension().string();
    if (ext != ".bt" && ext != ".ot") file->fail("expected an OctoMap file ending in .bt or .ot, got '" + ext + "'");
    try {
      m.tree = maps::OccupancyMap::load(m.file).share();
    } catch (const std::exception& e) {
      file->fail(std::string("cannot load the map: ") + e.what());
    }
    return;
  }
  if (!res) at.fail("missing key 'file' (an OctoMap .bt/.ot) or 'resolution' (m, for a map built from primitives)");
  if (!prims && !prims_file)
    at.fail("missing key 'primitives' or 'primitives_file' (the solids the map is built from)");
  m.source = MapSection::Source::primitives;
  m.resolution = positive(*res, "m");
  if (m.resolution < 1e-3) res->fail("must be >= 0.001 m (finer maps are beyond this tool)");
  if (vox) {
    const std::string v = text(*vox);
    if (v == "touching") {
      m.voxelization = maps::Voxelization::kTouching;
    } else if (v == "centre_inside") {
      m.voxelization = maps::Voxelization::kCentreInside;
    } else {
      vox->fail("unknown voxelization " + describe(vox->node) + " (known: touching, centre_inside)");
    }
  }
  if (prims_file) {
    m.primitives_file = existing_file(*prims_file, "primitives file");
    m.primitives = primitives_file(m.primitives_file, *prims_file);
  }
  if (prims) {
    auto inline_prims = primitive_list(*prims);
    m.primitives.insert(m.primitives.end(), inline_prims.begin(), inline_prims.end());
  }
  check_voxelizable(*res, m.primitives, m.resolution);
  std::vector<maps::Primitive> solids;
  for (const auto& p : m.primitives) solids.push_back(p.primitive);
  try {
    m.tree = maps::OccupancyMap::from_primitives(solids, m.resolution, m.voxelization).share();
  } catch (const std::exception& e) {
    at.fail(std::string("cannot build the map: ") + e.what());
  }
}

void read_world(const At& at, WorldSection& w) {
  Fields f(at, {{"ground_truth", "simulation ground truth comes with the reflex layer"}},
           "a mapping with 'padding', 'map', 'obstacles'", {"padding", "self_padding", "map", "obstacles"});
  if (const auto p = f.get("padding")) {
    w.padding = positive(*p, "m; the planner's certified motion checks need a padding");
    if (w.padding > 1.0) p->fail("must be at most 1 m, got " + p->node.Scalar());
  }
  if (const auto p = f.get("self_padding")) w.self_padding = non_negative(*p, "m");
  if (const auto m = f.get("map")) read_map(*m, w.map);
  if (const auto o = f.get("obstacles")) w.obstacles = primitive_list(*o);
  f.finish();
  // Unique names across the map's primitives and the obstacles (later events refer to them).
  std::map<std::string, std::string> seen;
  const auto check = [&](const std::vector<NamedPrimitive>& list, const std::string& where) {
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string key = index_key(where, i);
      const auto [it, fresh] = seen.emplace(list[i].name, key);
      if (!fresh) at.fail("primitive name '" + list[i].name + "' is used twice: " + it->second + " and " + key);
    }
  };
  check(w.map.primitives, "world.map.primitives");
  check(w.obstacles, "world.obstacles");
}

/// Checks q against the joint position limits (continuous joints are unbounded).
void check_within_limits(const At& at, const collision::RobotModel& model, const std::vector<double>& q) {
  for (std::size_t j = 0; j < model.dof(); ++j) {
    const auto& l = model.limits()[j];
    if (!continuous(model, j) && (q[j] < l.lower || q[j] > l.upper)) {
      std::ostringstream m;
      m << "joint '" << model.dof_names()[j] << "' at " << q[j] << " " << unit_of(model, j)
        << " is outside its limits [" << l.lower << ", " << l.upper << "]";
      at.fail(m.str());
    }
  }
}

/// Reads `start:`; returns the node of its position (for later messages).
At read_state(const At& at, const collision::RobotModel& model, planner::StartState& s) {
  Fields f(at, "a mapping with 'position' (and optional 'velocity', 'acceleration')",
           {"position", "velocity", "acceleration"});
  const At position = f.require("position", "q in m / rad");
  s.position = joint_vector(position, model, true, 0.0, "positions in m / rad");
  if (const auto v = f.get("velocity")) s.velocity = joint_vector(*v, model, false, 0.0, "velocities in m/s / rad/s");
  if (const auto a = f.get("acceleration"))
    s.acceleration = joint_vector(*a, model, false, 0.0, "accelerations in m/s² / rad/s²");
  f.finish();
  check_within_limits(position, model, s.position);
  return position;
}

void read_planner(const At& at, const collision::RobotModel& model, planner::PlannerOptions& o) {
  Fields f(at, "a mapping of planner options",
           {"name", "time_budget", "seed", "optimize_path_length", "stop_at_first_solution", "simplify", "try_direct",
            "range", "bounds", "velocities"});
  if (const auto n = f.get("name")) {
    o.planner = text(*n);
    const auto& names = planner::planner_names();
    if (std::find(names.begin(), names.end(), o.planner) == names.end())
      n->fail("unknown planner '" + o.planner + "' (known: " + quoted_list(names) + ")");
  }
  if (const auto t = f.get("time_budget")) {
    o.time_budget = positive(*t, "s");
    if (o.time_budget > 3600.0) t->fail("must be at most 3600 s, got " + t->node.Scalar());
  }
  if (const auto s = f.get("seed")) o.seed = static_cast<std::uint32_t>(unsigned_integer(*s, 1, 4294967295u));
  if (const auto b = f.get("optimize_path_length")) o.optimize_path_length = boolean(*b);
  if (const auto b = f.get("stop_at_first_solution")) o.stop_at_first_solution = boolean(*b);
  if (const auto b = f.get("simplify")) o.simplify = boolean(*b);
  if (const auto b = f.get("try_direct")) o.try_direct = boolean(*b);
  if (const auto r = f.get("range")) o.range = non_negative(*r, "OMPL state-space distance; 0 = OMPL's default");
  if (const auto b = f.get("bounds")) o.bounds = bounds(*b, model);
  if (const auto v = f.get("velocities")) {
    Fields vf(*v, "a mapping with 'enabled', 'scale', 'halvings'", {"enabled", "scale", "halvings"});
    if (const auto e = vf.get("enabled")) o.velocities.enabled = boolean(*e);
    if (const auto s = vf.get("scale")) {
      o.velocities.scale = number(*s);
      if (!(o.velocities.scale >= 0.0 && o.velocities.scale <= 1.0))
        s->fail("must be in [0, 1], got " + s->node.Scalar());
    }
    if (const auto h = vf.get("halvings")) o.velocities.halvings = static_cast<unsigned>(unsigned_integer(*h, 0, 64));
    vf.finish();
  }
  f.finish();
}

}  // namespace

Scenario parse_scenario(const std::string& yaml, const fs::path& file) {
  const Source src{file.string(), file.parent_path().empty() ? fs::path(".") : file.parent_path()};
  const YAML::Node root = parse_yaml(yaml, src);
  const At top{root, "", &src};
  if (!root.IsMap())
    top.fail("a scenario file is a mapping with 'robot', 'world', 'start', 'goal' (and optional 'planner'), got " +
             describe(root));
  Fields f(top,
           {{"events", "obstacles injected at given times come with the reflex layer"},
            {"sensors", "simulated sensors come with the reflex layer"},
            {"reflex", "the reflex/monitor settings come with the reflex layer"},
            {"monitor", "the reflex/monitor settings come with the reflex layer"}},
           "a mapping", {"version", "name", "description", "robot", "world", "start", "goal", "planner"});
  Scenario s;
  s.file = file;
  if (const auto v = f.get("version")) {
    s.version = static_cast<int>(unsigned_integer(*v, 1, 1000));
    if (s.version != 1) v->fail("unsupported format version " + std::to_string(s.version) + " (this reader knows 1)");
  }
  s.name = file.stem().string();
  if (const auto n = f.get("name")) s.name = text(*n);
  if (const auto d = f.get("description")) s.description = text(*d);
  read_robot(f.require("robot", "the robot: urdf, optional limits and package_path"), s.robot);
  const collision::RobotModel& model = *s.robot.model;
  if (const auto w = f.get("world")) read_world(*w, s.world);
  const At start_position =
      read_state(f.require("start", "the start state: position, optional velocity and acceleration"), model, s.start);
  const At goal = f.require("goal", "the goal: position (at rest)");
  Fields gf(goal, "a mapping with 'position'", {"position"});
  const At goal_position = gf.require("position", "q in m / rad");
  s.goal = joint_vector(goal_position, model, true, 0.0, "positions in m / rad");
  gf.finish();
  check_within_limits(goal_position, model, s.goal);
  if (const auto p = f.get("planner")) read_planner(*p, model, s.planner);
  // Sampling bounds must contain start and goal (the planner would reject them later).
  if (!s.planner.bounds.empty()) {
    for (std::size_t j = 0; j < model.dof(); ++j) {
      if (continuous(model, j)) continue;
      const auto& b = s.planner.bounds[j];
      for (const auto& [q, at] : {std::pair{s.start.position[j], &start_position}, {s.goal[j], &goal_position}})
        if (q < b.lower || q > b.upper) {
          std::ostringstream m;
          m << "joint '" << model.dof_names()[j] << "' at " << q << " " << unit_of(model, j)
            << " lies outside the sampling bounds [" << b.lower << ", " << b.upper << "] of planner.bounds";
          at->fail(m.str());
        }
    }
  }
  return s;
}

Scenario load_scenario(const fs::path& file) {
  const std::string yaml = read_file(file, "scenario file", nullptr);
  return parse_scenario(yaml, file);
}

std::unique_ptr<collision::CollisionWorld> make_world(const Scenario& s, std::optional<double> padding) {
  collision::CollisionWorldOptions o;
  o.padding = padding.value_or(s.world.padding);
  o.self_padding = s.world.self_padding;
  auto world = std::make_unique<collision::CollisionWorld>(s.robot.model, o);
  if (s.world.map.tree) world->set_map(s.world.map.tree);
  for (const auto& ob : s.world.obstacles) world->add_obstacle(ob.primitive, ob.name);
  return world;
}

}  // namespace reflexplan::scenarios
