#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "reflexplan/collision/robot_model.hpp"
#include "support/seed.hpp"

using namespace reflexplan::collision;
namespace fs = std::filesystem;

namespace {

const fs::path kSource = REFLEXPLAN_SOURCE_DIR;

fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() /
                     ("reflexplan_urdf_" + std::to_string(::getpid()) + "_" +
                      ::testing::UnitTest::GetInstance()->current_test_info()->name());
  fs::create_directories(d);
  return d;
}

void write(const fs::path& p, const std::string& s) { std::ofstream(p, std::ios::binary) << s; }

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

const std::string kTwoLinks = R"(<robot name="r">
  <link name="a"><collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
  <link name="b"><collision><geometry>GEOMETRY</geometry></collision></link>
  <joint name="j" type="TYPE">
    <parent link="a"/><child link="b"/><axis xyz="0 0 1"/>LIMIT
  </joint>
</robot>)";

std::string two_links(const std::string& type = "revolute",
                      const std::string& limit = R"(<limit lower="-1" upper="1" velocity="1" effort="1"/>)",
                      const std::string& geometry = R"(<sphere radius="0.1"/>)") {
  std::string s = kTwoLinks;
  s.replace(s.find("TYPE"), 4, type);
  s.replace(s.find("LIMIT"), 5, limit);
  s.replace(s.find("GEOMETRY"), 8, geometry);
  return s;
}

// Loads `xml` from a file and expects an error whose message contains the file and every fragment.
template <typename Error = RobotModelError>
void expect_error(const std::string& xml, const std::vector<std::string>& fragments, const fs::path& dir,
                  const std::string& name = "robot.urdf") {
  const fs::path p = dir / name;
  write(p, xml);
  try {
    RobotModelOptions options;
    options.use_ros_package_path = false;
    RobotModel::from_urdf_file(p, options);
    ADD_FAILURE() << "no error for:\n" << xml;
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(p.string()), std::string::npos) << what;
    for (const std::string& f : fragments) EXPECT_NE(what.find(f), std::string::npos) << "'" << f << "' not in: " << what;
  }
}

}  // namespace

TEST(UrdfErrors, EachProblemNamesFileAndElement) {
  const fs::path dir = temp_dir();
  // sanity: the template itself loads
  write(dir / "ok.urdf", two_links());
  EXPECT_EQ(RobotModel::from_urdf_file(dir / "ok.urdf").dof(), 1u);

  try {
    RobotModel::from_urdf_file(dir / "missing.urdf");
    FAIL();
  } catch (const RobotModelError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.urdf"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("not found"), std::string::npos);
  }
  expect_error("", {"empty"}, dir);
  expect_error("<robot name='r'><link name='a'></robot>", {"malformed XML", "line"}, dir);
  expect_error(two_links("hinge"), {"joint 'j'", "unknown type 'hinge'"}, dir);
  expect_error(two_links("floating"), {"joint 'j'", "floating", "not supported"}, dir);
  expect_error(two_links("revolute", ""), {"joint 'j'", "no <limit>"}, dir);
  expect_error(two_links("prismatic", ""), {"joint 'j'", "no <limit>"}, dir);
  expect_error(two_links("revolute", R"(<limit lower="1" upper="-1" velocity="1" effort="1"/>)"), {"joint 'j'", "lower > upper"}, dir);
  expect_error(two_links("revolute", R"(<limit lower="-1" upper="1" velocity="1" effort="1"/>)", R"(<capsule radius="0.1" length="0.2"/>)"),
               {"link 'b' collision 0", "unknown geometry <capsule>"}, dir);
  expect_error(two_links("revolute", R"(<limit lower="-1" upper="1" velocity="1" effort="1"/>)", R"(<box size="0.1 0.1"/>)"),
               {"link 'b' collision 0", "size", "3 numbers"}, dir);
  expect_error(two_links("revolute", R"(<limit lower="-1" upper="1" velocity="1" effort="1"/>)", R"(<sphere radius="-2"/>)"),
               {"link 'b' collision 0", "radius"}, dir);
  expect_error(two_links("revolute", R"(<limit lower="x" upper="1" velocity="1" effort="1"/>)"), {"joint 'j'", "lower", "non-number 'x'"}, dir);
  // a link defined twice, and a link that is the child of two joints
  std::string twice = two_links();
  twice.insert(twice.find("<joint"), "<link name=\"b\"/>\n");
  expect_error(twice, {"link 'b' is defined twice"}, dir);
  std::string two_parents = two_links();
  two_parents.insert(two_parents.find("</robot>"),
                     R"(<link name="c"/><joint name="k" type="fixed"><parent link="c"/><child link="b"/></joint>)");
  expect_error(two_parents, {"link 'b'", "joint 'j'", "joint 'k'"}, dir);
  std::string bad_parent = two_links();
  bad_parent.replace(bad_parent.find("<parent link=\"a\"/>"), 18, "<parent link=\"zz\"/>");
  expect_error(bad_parent, {"joint 'j'", "parent link 'zz'"}, dir);
  std::string bad_mimic = two_links();
  bad_mimic.insert(bad_mimic.find("</joint>"), R"(<mimic joint="ghost"/>)");
  expect_error(bad_mimic, {"joint 'j'", "mimic", "'ghost'"}, dir);
  // leftover xacro
  expect_error(two_links("revolute", R"(<limit lower="${-pi}" upper="1" velocity="1" effort="1"/>)"), {"<limit", "lower", "xacro"}, dir);
  expect_error(two_links("revolute", R"(<limit lower="-1" upper="1" velocity="1" effort="1"/>)",
                         R"(<mesh filename="$(find my_pkg)/m.stl"/>)"),
               {"<mesh", "filename", "xacro"}, dir);
  std::string include = two_links();
  include.insert(include.find("<link"), R"(<xacro:include filename="arm.xacro"/>)");
  expect_error(include, {"xacro:include", "xacro"}, dir);
  // unresolvable package:// and broken meshes
  const auto mesh = [&](const std::string& uri) {
    return two_links("revolute", R"(<limit lower="-1" upper="1" velocity="1" effort="1"/>)", "<mesh filename=\"" + uri + "\"/>");
  };
  expect_error(mesh("package://nowhere_pkg/meshes/m.stl"), {"link 'b' collision 0", "package://nowhere_pkg/meshes/m.stl"}, dir);
  expect_error(mesh("meshes/absent.stl"), {"link 'b' collision 0", "absent.stl", "does not exist"}, dir);
  write(dir / "empty.stl", "");
  expect_error<MeshError>(mesh("empty.stl"), {"link 'b' collision 0", "empty.stl", "empty"}, dir);
  write(dir / "garbage.stl", std::string(300, '\x07'));
  expect_error<MeshError>(mesh("garbage.stl"), {"link 'b' collision 0", "garbage.stl"}, dir);
  write(dir / "no_triangles.stl", "solid nothing\nendsolid nothing\n");
  expect_error<MeshError>(mesh("no_triangles.stl"), {"link 'b' collision 0", "no_triangles.stl"}, dir);
  fs::remove_all(dir);
}

TEST(UrdfErrors, SidecarProblemsNameFileJointAndKey) {
  const fs::path dir = temp_dir();
  write(dir / "r.urdf", two_links());
  const auto expect_sidecar_error = [&](const std::string& yaml, const std::vector<std::string>& fragments) {
    write(dir / "r.limits.yaml", yaml);
    try {
      RobotModel::from_urdf_file(dir / "r.urdf");
      ADD_FAILURE() << "no error for " << yaml;
    } catch (const RobotModelError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("r.limits.yaml"), std::string::npos) << what;
      for (const auto& f : fragments) EXPECT_NE(what.find(f), std::string::npos) << "'" << f << "' not in: " << what;
    }
  };
  expect_sidecar_error("joints:\n  nope: {acceleration: 1}\n", {"joint 'nope'"});
  expect_sidecar_error("joints:\n  j: {acceleration: -1}\n", {"joint 'j'", "acceleration", "> 0"});
  expect_sidecar_error("joints:\n  j: {jerk: fast}\n", {"joint 'j'", "jerk", "not a number"});
  expect_sidecar_error("joints:\n  j: {accel: 1}\n", {"joint 'j'", "unknown key 'accel'"});
  expect_sidecar_error("joints: [1, 2\n", {"malformed YAML"});
  expect_sidecar_error("limits: {}\n", {"unknown top-level key 'limits'"});
  write(dir / "r.limits.yaml", "defaults: {acceleration: 3, jerk: 30}\njoints:\n  j: {velocity: 0.5}\n");
  const RobotModel m = RobotModel::from_urdf_file(dir / "r.urdf");
  EXPECT_DOUBLE_EQ(m.limits()[0].velocity, 0.5);
  EXPECT_DOUBLE_EQ(m.limits()[0].acceleration, 3.0);
  EXPECT_DOUBLE_EQ(m.limits()[0].jerk, 30.0);
  fs::remove_all(dir);
}

// Cheap fuzzing: random byte-level and token-level mutations of the shipped arm (and of the
// real-world-style bot). Each mutant either loads into a sane model or raises one of the
// documented errors; anything else (crash, other exception type) fails the test.
TEST(UrdfFuzz, RandomMutationsNeverCrash) {
  REFLEXPLAN_SEEDED(51);
  std::mt19937_64 rng(seed);
  const fs::path dir = temp_dir();
  const std::vector<std::string> tokens = {"<", ">", "/>", "\"", "${x}", "$(find p)", "<link name=\"base_link\"/>",
                                           "type=\"planar\"", "<mesh filename=\"package://x/y.stl\"/>", "-1e308", "nan",
                                           "<joint name=\"j\" type=\"fixed\"><parent link=\"a\"/><child link=\"base_link\"/></joint>",
                                           "<mimic joint=\"elbow\"/>", "&amp;", "&bogus;", "0 0", "\n", "<!--", "-->"};
  const std::string original = read(kSource / "scenarios/robots/arm6.urdf");
  int loaded = 0, rejected = 0;
  const int n = reflexplan::test::scaled(400, 20000);
  for (int i = 0; i < n; ++i) {
    std::string s = original;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits; ++e) {
      const std::size_t at = rng() % s.size();
      switch (rng() % 4) {
        case 0: s[at] = static_cast<char>(32 + rng() % 95); break;
        case 1: s.erase(at, 1 + rng() % 40); break;
        case 2: s.insert(at, tokens[rng() % tokens.size()]); break;
        default: {
          const std::size_t from = rng() % s.size();
          s.insert(at, s.substr(from, 1 + rng() % 120));
        }
      }
      if (s.empty()) s = "x";
    }
    const fs::path p = dir / "mutant.urdf";
    write(p, s);
    try {
      RobotModelOptions options;
      options.use_ros_package_path = false;
      const RobotModel m = RobotModel::from_urdf_file(p, options);
      ++loaded;
      std::vector<double> q(m.dof(), 0.0);
      for (std::size_t j = 0; j < m.dof(); ++j)
        if (std::isfinite(m.limits()[j].lower)) q[j] = m.limits()[j].lower;
      for (const auto& X : m.forward_kinematics(q)) ASSERT_TRUE(X.matrix().allFinite()) << "mutant " << i << ":\n" << s;
    } catch (const RobotModelError& e) {
      ++rejected;
      ASSERT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
    } catch (const MeshError& e) {
      ++rejected;
    } catch (const std::exception& e) {
      FAIL() << "mutant " << i << " raised an undocumented error: " << e.what() << "\n" << s;
    }
  }
  EXPECT_GT(loaded, 0);
  EXPECT_GT(rejected, 0);
  fs::remove_all(dir);
}
