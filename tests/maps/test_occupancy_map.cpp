#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "reflexplan/maps/occupancy_map.hpp"
#include "support/seed.hpp"

using namespace reflexplan::maps;
namespace fs = std::filesystem;

namespace {

const fs::path kSource = REFLEXPLAN_SOURCE_DIR;

fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() /
                     ("reflexplan_maps_" + std::to_string(::getpid()) + "_" +
                      ::testing::UnitTest::GetInstance()->current_test_info()->name());
  fs::create_directories(d);
  return d;
}

void write_file(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary);
  out << bytes;
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Every leaf of `a` has the same occupancy classification in `b` and vice versa.
void expect_same_occupancy(const octomap::OcTree& a, const octomap::OcTree& b) {
  for (auto it = a.begin_leafs(); it != a.end_leafs(); ++it) {
    const octomap::OcTreeNode* n = b.search(it.getKey(), it.getDepth());
    ASSERT_NE(n, nullptr) << "leaf at " << it.getCoordinate() << " missing";
    ASSERT_EQ(a.isNodeOccupied(*it), b.isNodeOccupied(n)) << "leaf at " << it.getCoordinate();
  }
  EXPECT_EQ(count_occupied_leaves(a), count_occupied_leaves(b));
}

OccupancyMap small_scene() {
  const std::vector<Primitive> prims = {
      {Box{{0.4, 0.2, 0.2}}, Pose::translation(0.2, 0.1, 0.1)},
      {Sphere{0.15}, Pose::translation(1.0, 0.0, 0.5)},
      {Cylinder{0.1, 0.6}, {{-0.5, 0.5, 0.3}, Quaternion::from_rpy(0.3, 0.2, 0.1)}}};
  return OccupancyMap::from_primitives(prims, 0.05);
}

}  // namespace

TEST(OccupancyMap, BoxOnTheGridGivesExactVoxelCountAndBounds) {
  // Voxel centres lie at (k + 1/2) * 0.1; this box covers 4 x 2 x 2 centres exactly.
  const std::vector<Primitive> prims = {{Box{{0.4, 0.2, 0.2}}, Pose::translation(0.2, 0.1, 0.1)}};
  const OccupancyMap map = OccupancyMap::from_primitives(prims, 0.1, Voxelization::kCentreInside);
  EXPECT_EQ(map.occupied_voxel_count(), 16u);
  const Aabb b = map.occupied_bounds();
  EXPECT_NEAR(b.min.x, 0.0, 1e-6);
  EXPECT_NEAR(b.max.x, 0.4, 1e-6);
  EXPECT_NEAR(b.max.y, 0.2, 1e-6);
  EXPECT_NEAR(b.max.z, 0.2, 1e-6);
  EXPECT_TRUE(map.is_occupied({0.05, 0.05, 0.05}));
  EXPECT_FALSE(map.is_occupied({0.45, 0.05, 0.05}));
  EXPECT_TRUE(map.is_unknown({0.45, 0.05, 0.05}));
  EXPECT_DOUBLE_EQ(map.resolution(), 0.1);
}

TEST(OccupancyMap, TouchingVoxelizationCoversTheSolid) {
  REFLEXPLAN_SEEDED(21);
  std::mt19937_64 rng(seed);
  const Primitive cyl{Cylinder{0.12, 0.5}, {{0.31, -0.2, 0.4}, Quaternion::from_rpy(0.7, -0.4, 1.1)}};
  const OccupancyMap map = OccupancyMap::from_primitives(std::vector<Primitive>{cyl}, 0.05);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  int inside = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vec3 p = cyl.pose.position + Vec3{u(rng), u(rng), u(rng)};
    if (signed_distance(cyl, p) <= 0.0) {
      ++inside;
      ASSERT_TRUE(map.is_occupied(p)) << "solid point " << p.x << " " << p.y << " " << p.z;
    }
    if (signed_distance(cyl, p) > 0.05 * std::sqrt(3.0)) {
      ASSERT_FALSE(map.is_occupied(p));  // farther than a voxel diagonal from the solid
    }
  }
  EXPECT_GT(inside, 100);
}

TEST(OccupancyMap, RoundTripThroughBtAndOt) {
  const OccupancyMap map = small_scene();
  const fs::path dir = temp_dir();
  for (const char* name : {"scene.bt", "scene.ot", "SCENE.BT"}) {
    map.save(dir / name);
    const OccupancyMap back = OccupancyMap::load(dir / name);
    EXPECT_DOUBLE_EQ(back.resolution(), map.resolution()) << name;
    EXPECT_EQ(back.occupied_voxel_count(), map.occupied_voxel_count()) << name;
    expect_same_occupancy(map.tree(), back.tree());
    expect_same_occupancy(back.tree(), map.tree());
  }
  fs::remove_all(dir);
}

TEST(OccupancyMap, RealSensedMapLoadsAndAnswersQueries) {
  const OccupancyMap map = OccupancyMap::load(kSource / "scenarios/maps/geb079.bt");
  EXPECT_NEAR(map.resolution(), 0.08, 1e-6);
  // The sample data's documented leaf count (OctoMap repository, geb079.bt).
  EXPECT_EQ(map.occupied_leaf_count(), 143729u);
  const Aabb b = map.occupied_bounds();
  EXPECT_NEAR(b.max.x - b.min.x, 39.0, 2.0);
  EXPECT_NEAR(b.max.y - b.min.y, 15.0, 2.0);
  EXPECT_NEAR(b.max.z - b.min.z, 3.1, 0.5);
  // Every occupied leaf answers is_occupied at its centre; free leaves do not.
  std::size_t checked_occ = 0, checked_free = 0;
  for (auto it = map.tree().begin_leafs(); it != map.tree().end_leafs(); ++it) {
    const octomap::point3d c = it.getCoordinate();
    const bool occ = map.tree().isNodeOccupied(*it);
    ASSERT_EQ(map.is_occupied({c.x(), c.y(), c.z()}), occ);
    (occ ? checked_occ : checked_free)++;
  }
  EXPECT_EQ(checked_occ, 143729u);
  EXPECT_GT(checked_free, 0u);
}

TEST(OccupancyMapErrors, MissingEmptyAndWrongFilesNameTheFile) {
  const fs::path dir = temp_dir();
  const auto expect_error = [](const fs::path& p, const std::string& fragment) {
    try {
      OccupancyMap::load(p);
      ADD_FAILURE() << "no error for " << p;
    } catch (const MapError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(p.string()), std::string::npos) << what;
      EXPECT_NE(what.find(fragment), std::string::npos) << what;
    }
  };
  expect_error(dir / "nope.bt", "not found");
  write_file(dir / "empty.bt", "");
  expect_error(dir / "empty.bt", "empty");
  write_file(dir / "text.bt", "hello world\n");
  expect_error(dir / "text.bt", "first line");
  write_file(dir / "map.png", "x");
  expect_error(dir / "map.png", "extension");
  write_file(dir / "nores.bt", "# Octomap OcTree binary file\nid OcTree\nsize 3\ndata\n\x01\x02");
  expect_error(dir / "nores.bt", "res");
  write_file(dir / "badres.bt", "# Octomap OcTree binary file\nid OcTree\nsize 3\nres -1\ndata\n");
  expect_error(dir / "badres.bt", "res");
  write_file(dir / "color.ot", "# Octomap OcTree file\nid ColorOcTree\nsize 1\nres 0.1\ndata\n");
  expect_error(dir / "color.ot", "ColorOcTree");
  // a truncated copy of a real map
  const std::string real = read_file(kSource / "scenarios/maps/geb079.bt");
  write_file(dir / "truncated.bt", real.substr(0, real.size() / 2));
  expect_error(dir / "truncated.bt", "truncated");
  fs::remove_all(dir);
}

TEST(OccupancyMapErrors, RandomlyCorruptedFilesNeverCrash) {
  REFLEXPLAN_SEEDED(23);
  std::mt19937_64 rng(seed);
  const fs::path dir = temp_dir();
  const OccupancyMap map = small_scene();
  map.save(dir / "good.bt");
  map.save(dir / "good.ot");
  int errors = 0, loaded = 0;
  for (const char* ext : {".bt", ".ot"}) {
    const std::string good = read_file(dir / (std::string("good") + ext));
    for (int i = 0; i < reflexplan::test::scaled(150, 5000); ++i) {
      std::string bad = good;
      std::uniform_int_distribution<std::size_t> pos(0, bad.size() - 1);
      const int mutations = 1 + static_cast<int>(rng() % 8);
      for (int m = 0; m < mutations; ++m) {
        switch (rng() % 3) {
          case 0: bad[pos(rng)] = static_cast<char>(rng()); break;  // overwrite a byte
          case 1: bad.erase(pos(rng) % bad.size(), 1 + rng() % 16); break;  // delete bytes
          default: {
            const std::size_t at = pos(rng) % bad.size();
            bad = bad.substr(0, at) + std::string(1 + rng() % 4, static_cast<char>(rng())) +
                  bad.substr(at);
          }
        }
        if (bad.empty()) bad.push_back(static_cast<char>(rng()));
      }
      const fs::path p = dir / (std::string("bad") + ext);
      write_file(p, bad);
      try {
        const OccupancyMap m = OccupancyMap::load(p);
        ++loaded;
        (void)m.occupied_leaf_count();
      } catch (const MapError& e) {
        ++errors;
        ASSERT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
      }
    }
  }
  EXPECT_GT(errors, 0);
  fs::remove_all(dir);
}

TEST(OccupancyMap, ClearFreesABoxOnly) {
  OccupancyMap map = small_scene();
  const std::size_t before = map.occupied_voxel_count();
  map.clear({{0.0, 0.0, 0.0}, {0.2, 0.2, 0.2}});
  EXPECT_FALSE(map.is_occupied({0.1, 0.1, 0.1}));
  EXPECT_TRUE(map.is_occupied({0.3, 0.1, 0.1}));
  EXPECT_LT(map.occupied_voxel_count(), before);
  EXPECT_TRUE(map.is_occupied({1.0, 0.0, 0.5}));
}

TEST(OccupancyMap, InvalidConstructionIsRejected) {
  EXPECT_THROW(OccupancyMap(0.0), std::invalid_argument);
  EXPECT_THROW(OccupancyMap(-0.1), std::invalid_argument);
  const std::vector<Primitive> bad = {{Sphere{0.1}, {}}, {Box{{1, 1, -1}}, {}}};
  try {
    OccupancyMap::from_primitives(bad, 0.1);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("primitive 1"), std::string::npos) << e.what();
  }
}
