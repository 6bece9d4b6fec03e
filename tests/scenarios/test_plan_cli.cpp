// `reflexplan plan` as a user runs it: summary, JSON, CSV and SVG outputs, overrides, and the exit
// codes 2 (bad scenario or option) and 3 (planning failure).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kSource = REFLEXPLAN_SOURCE_DIR;
const fs::path kArm = kSource / "scenarios/planning/arm6-table.yaml";

fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() / ("reflexplan-plan-cli-test-" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

struct CliRun {
  int exit_code = -1;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

CliRun run(const std::string& args) {
  const fs::path out = temp_dir() / "stdout.txt", err = temp_dir() / "stderr.txt";
  const std::string command =
      std::string("'") + REFLEXPLAN_CLI + "' " + args + " > '" + out.string() + "' 2> '" + err.string() + "'";
  const int status = std::system(command.c_str());
  CliRun r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

std::string q(const fs::path& p) {
  return "'" + p.string() + "'";
}

TEST(PlanCli, PlansAShippedScenarioAndWritesJsonCsvAndSvg) {
  const fs::path dir = temp_dir();
  const CliRun r = run("plan " + q(kArm) + " --json " + q(dir / "plan.json") + " --csv " + q(dir / "plan.csv") +
                       " --plot " + q(dir / "plan.svg") + " --sample 0.01");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("arm6 over a table"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("milestones"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("planning"), std::string::npos) << r.out;

  const json j = json::parse(slurp(dir / "plan.json"));
  ASSERT_EQ(j.at("ok"), true);
  const json& plan = j.at("plan");
  EXPECT_EQ(plan.at("planner"), "RRTConnect");
  EXPECT_EQ(plan.at("seed"), 1);
  EXPECT_GE(plan.at("milestones").size(), 2u);
  EXPECT_EQ(plan.at("joint_names").size(), 6u);
  const double duration = plan.at("executed_duration_s");
  EXPECT_GT(duration, 0.0);

  // CSV: a header naming the joints, samples every 10 ms, the last at the executed duration.
  std::istringstream csv(slurp(dir / "plan.csv"));
  std::string header, line, last;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("t,shoulder_pan.p,shoulder_pan.v,shoulder_pan.a,shoulder_pan.j,", 0), 0u) << header;
  std::size_t rows = 0;
  while (std::getline(csv, line)) {
    ++rows;
    last = line;
  }
  EXPECT_EQ(rows, static_cast<std::size_t>(std::floor(duration / 0.01)) + 1 + (std::fmod(duration, 0.01) > 0 ? 1 : 0));
  EXPECT_NEAR(std::stod(last.substr(0, last.find(','))), duration, 1e-12);
  EXPECT_NE(slurp(dir / "plan.svg").find("<svg"), std::string::npos);
}

TEST(PlanCli, OverridesReachThePlanAndJsonGoesToStdout) {
  const CliRun r = run("plan " + q(kArm) + " --json - --seed 5 --planner BiEST --time-budget 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);  // stdout holds only the JSON; the summary went to stderr
  EXPECT_EQ(j.at("ok"), true);
  EXPECT_EQ(j.at("plan").at("seed"), 5);
  EXPECT_EQ(j.at("plan").at("planner"), "BiEST");
  EXPECT_NE(r.err.find("BiEST, seed 5, time budget 2 s"), std::string::npos) << r.err;
}

TEST(PlanCli, BadScenarioExitsTwoNamingFileAndKey) {
  const fs::path bad = temp_dir() / "bad.yaml";
  std::string text = slurp(kArm);
  text.replace(text.find("../robots/arm6.urdf"), 19, (kSource / "scenarios/robots/arm6.urdf").string());
  const std::string good = text;
  text.replace(text.find("time_budget: 1.0"), 16, "time_budget: -1");
  std::ofstream(bad) << text;
  CliRun r = run("plan " + q(bad));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(bad.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("planner.time_budget"), std::string::npos) << r.err;

  r = run("plan " + q(kSource / "scenarios/planning/no-such.yaml"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no-such.yaml"), std::string::npos) << r.err;

  r = run("plan " + q(kArm) + " --planner NoSuchPlanner");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown planner 'NoSuchPlanner'"), std::string::npos) << r.err;

  r = run("plan " + q(kArm) + " --seed 0");
  EXPECT_EQ(r.exit_code, 2);
}

TEST(PlanCli, PlanningFailureExitsThreeWithTheErrorInJson) {
  // The arm's goal turned into the wall on the table: goal_in_collision.
  const fs::path file = temp_dir() / "into-table.yaml";
  std::string text = slurp(kArm);
  text.replace(text.find("../robots/arm6.urdf"), 19, (kSource / "scenarios/robots/arm6.urdf").string());
  const std::string goal = "{shoulder_pan: -0.5,";
  text.replace(text.find(goal), goal.size(), "{shoulder_pan: 0.0,");  // the arm in the wall
  std::ofstream(file) << text;
  const fs::path out = temp_dir() / "failed.json";
  const CliRun r = run("plan " + q(file) + " --json " + q(out));
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  EXPECT_NE(r.err.find("goal_in_collision"), std::string::npos) << r.err;
  const json j = json::parse(slurp(out));
  EXPECT_EQ(j.at("ok"), false);
  EXPECT_EQ(j.at("error"), "goal_in_collision");
  EXPECT_NE(j.at("message").get<std::string>().find("obstacle 1 'wall'"), std::string::npos) << j.at("message");
}

}  // namespace
