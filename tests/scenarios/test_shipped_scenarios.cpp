// The shipped planning scenarios (scenarios/planning/*.yaml): each loads with the content its
// comments describe and plans successfully; the execution sampled every 10 ms is collision-free
// against the unpadded world, and the JSON of the outcome says ok.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <numbers>
#include <ostream>
#include <string>

#include "reflexplan/planner/execution.hpp"
#include "reflexplan/planner/json.hpp"
#include "reflexplan/planner/planner.hpp"
#include "reflexplan/scenarios/scenario.hpp"

namespace {

using namespace reflexplan;
namespace fs = std::filesystem;

const fs::path kPlanning = fs::path(REFLEXPLAN_SOURCE_DIR) / "scenarios/planning";

struct Shipped {
  const char* file;
  std::size_t dofs;
  double padding;
  scenarios::MapSection::Source map;
  std::size_t obstacles;
};

// Test names show the file, not the bytes of the parameter.
void PrintTo(const Shipped& s, std::ostream* os) {
  *os << s.file;
}

class ShippedScenario : public ::testing::TestWithParam<Shipped> {};

double angle_distance(double a, double b) {
  const double d = std::remainder(a - b, 2.0 * std::numbers::pi);
  return std::abs(d);
}

TEST_P(ShippedScenario, LoadsAndPlans) {
  const Shipped& e = GetParam();
  const scenarios::Scenario s = scenarios::load_scenario(kPlanning / e.file);
  SCOPED_TRACE(s.name);
  EXPECT_EQ(s.model().dof(), e.dofs);
  EXPECT_DOUBLE_EQ(s.world.padding, e.padding);
  EXPECT_EQ(s.world.map.source, e.map);
  EXPECT_EQ(s.world.obstacles.size(), e.obstacles);
  EXPECT_EQ(s.world.map.tree != nullptr, e.map != scenarios::MapSection::Source::none);

  auto world = scenarios::make_world(s);
  planner::Planner p(*world);
  const planner::PlanOutcome out = p.plan(s.start, s.goal, s.planner);
  ASSERT_TRUE(out.ok()) << planner::to_string(out.error) << ": " << out.message;
  const planner::Plan& plan = out.plan;
  ASSERT_GE(plan.milestones.size(), 2u);
  EXPECT_EQ(plan.milestones.front().position, s.start.position);
  for (std::size_t j = 0; j < s.goal.size(); ++j) {
    const auto& l = s.model().limits()[j];
    if (std::isfinite(l.lower))
      EXPECT_EQ(plan.milestones.back().position[j], s.goal[j]);
    else
      EXPECT_LT(angle_distance(plan.milestones.back().position[j], s.goal[j]), 1e-9);
  }
  EXPECT_EQ(plan.planner, s.planner.planner);
  EXPECT_EQ(plan.seed, s.planner.seed);
  EXPECT_GT(plan.executed_duration, 0.0);

  // The execution every 10 ms stays clear of the true (unpadded) geometry and inside the limits.
  auto truth = scenarios::make_world(s, 0.0);
  const planner::Execution ex(plan);
  std::vector<double> q(s.goal.size()), v(q.size()), a(q.size());
  for (double t = 0.0; t <= ex.duration(); t += 0.01) {
    ex.at_time(t, q, v, a);
    ASSERT_FALSE(truth->check(q).collision()) << "t = " << t << " s: " << truth->check(q).describe(s.model());
    ASSERT_TRUE(truth->within_limits(q)) << "t = " << t << " s";
  }

  const auto json = nlohmann::json::parse(planner::plan_to_json(out));
  EXPECT_EQ(json.at("ok"), true);
  EXPECT_EQ(json.at("plan").at("milestones").size(), plan.milestones.size());
}

INSTANTIATE_TEST_SUITE_P(
    Scenarios, ShippedScenario,
    ::testing::Values(Shipped{"arm6-table.yaml", 6, 0.01, scenarios::MapSection::Source::none, 2},
                      Shipped{"base-room.yaml", 3, 0.02, scenarios::MapSection::Source::primitives, 0},
                      Shipped{"drone-geb079.yaml", 4, 0.03, scenarios::MapSection::Source::file, 0},
                      Shipped{"mobile-manipulator-reach.yaml", 9, 0.02, scenarios::MapSection::Source::primitives, 1}),
    [](const ::testing::TestParamInfo<Shipped>& info) {
      std::string name = fs::path(info.param.file).stem().string();
      for (char& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      return name;
    });

// Every YAML file in the folder is a loadable scenario (a broken file cannot be shipped).
TEST(ShippedScenarios, EveryFileInTheFolderLoads) {
  std::size_t n = 0;
  for (const auto& entry : fs::directory_iterator(kPlanning)) {
    if (entry.path().extension() != ".yaml") continue;
    ++n;
    EXPECT_NO_THROW(scenarios::load_scenario(entry.path())) << entry.path();
  }
  EXPECT_GE(n, 4u);
}

// The room of the base and mobile-manipulator scenarios is one primitives file, voxelized at 5 cm.
TEST(ShippedScenarios, TheRoomIsSharedAndVoxelized) {
  const auto base = scenarios::load_scenario(kPlanning / "base-room.yaml");
  const auto mm = scenarios::load_scenario(kPlanning / "mobile-manipulator-reach.yaml");
  EXPECT_EQ(base.world.map.primitives_file, mm.world.map.primitives_file);
  ASSERT_EQ(base.world.map.primitives.size(), 12u);
  EXPECT_EQ(base.world.map.primitives[0].name, "south wall");
  EXPECT_DOUBLE_EQ(base.world.map.resolution, 0.05);
  const auto& tree = *base.world.map.tree;
  const auto occupied = [&](double x, double y, double z) {
    const auto* n = tree.search(x, y, z);
    return n && tree.isNodeOccupied(n);
  };
  EXPECT_TRUE(occupied(3.0, 2.0, 0.5));                  // partition from the south
  EXPECT_TRUE(occupied(4.6, 1.5, 0.4));                  // box 1
  EXPECT_FALSE(occupied(1.0, 1.0, 0.5));                 // the start of the base
  EXPECT_DOUBLE_EQ(base.goal[2], std::numbers::pi / 2);  // written "pi/2"
}

}  // namespace
