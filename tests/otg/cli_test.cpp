// `reflexplan otg` and `reflexplan otg-soak` as a user runs them: result lines in input order,
// error lines naming the key and DOF while the run goes on, exit codes, --time, CSV and SVG
// outputs, target switches.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct Outcome {
  int exit_code = -1;
  std::vector<std::string> lines;  // stdout
};

fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() / ("reflexplan-cli-test-" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

Outcome run(const std::string& args, const std::string& input = "") {
  const fs::path in = temp_dir() / "stdin.jsonl";
  std::ofstream(in) << input;
  const std::string command = std::string("'") + REFLEXPLAN_CLI + "' " + args + " < '" + in.string() + "' 2>/dev/null";
  Outcome o;
  FILE* p = popen(command.c_str(), "r");
  if (!p) return o;
  std::string current;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, p)) {
    current += buffer;
    if (current.back() == '\n') {
      current.pop_back();
      o.lines.push_back(current);
      current.clear();
    }
  }
  const int status = pclose(p);
  o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return o;
}

const std::string kGood =
    R"({"current_position":[0.1,-0.2,0.4,-0.8],"current_velocity":[0.3,-0.2,-0.05,0.2],"current_acceleration":[-0.35,-0.3,-0.05,0.35],"target_position":[-0.8,-0.5,-0.3,-0.4],"target_velocity":[-0.05,-0.05,-0.1,-0.4],"max_velocity":[0.8,0.75,0.15,0.6],"max_acceleration":[0.4,0.4,0.1,0.3],"max_jerk":[0.2,0.4,0.1,0.6],"comment":"unknown keys are ignored"})";

// A two-DOF line with one field replaced by `replacement` (raw JSON text for the key's value).
std::string line_with(const std::string& key, const std::string& replacement) {
  json j = json::parse(R"({"current_position":[0.0,1.0],"current_velocity":[0.1,0.0],"target_position":[1.0,0.0],
    "target_velocity":[0.0,0.2],"max_velocity":[1.0,1.0],"max_acceleration":[2.0,2.0],"max_jerk":[3.0,3.0]})");
  std::string text = j.dump();
  const std::string needle = "\"" + key + "\":";
  const auto at = text.find(needle);
  if (at == std::string::npos) {
    text.pop_back();
    return text + ",\"" + key + "\":" + replacement + "}";
  }
  const auto start = at + needle.size();
  auto end = start;
  int depth = 0;
  for (; end < text.size(); ++end) {
    if (text[end] == '[') ++depth;
    if (text[end] == ']' && --depth == 0) {
      ++end;
      break;
    }
    if (depth == 0 && (text[end] == ',' || text[end] == '}')) break;
  }
  return text.substr(0, start) + replacement + text.substr(end);
}

void expect_error(const std::string& line, const std::vector<std::string>& mentions) {
  const Outcome o = run("otg", line + "\n" + kGood + "\n");
  EXPECT_EQ(o.exit_code, 1) << line;
  ASSERT_EQ(o.lines.size(), 2u) << "one output line per input line, the run goes on: " << line;
  const json bad = json::parse(o.lines[0]);
  EXPECT_NE(bad.at("result").get<std::string>(), "ok") << line;
  const std::string error = bad.at("error").get<std::string>();
  for (const std::string& m : mentions)
    EXPECT_NE(error.find(m), std::string::npos) << "\"" << error << "\" should name " << m;
  EXPECT_EQ(json::parse(o.lines[1]).at("result"), "ok");
}

TEST(OtgCli, SolvesAGoodLine) {
  const Outcome o = run("otg", kGood + "\n");
  EXPECT_EQ(o.exit_code, 0);
  ASSERT_EQ(o.lines.size(), 1u);
  const json r = json::parse(o.lines[0]);
  EXPECT_EQ(r.at("result"), "ok");
  const double duration = r.at("duration").get<double>();
  EXPECT_NEAR(duration, 5.34, 0.003);
  EXPECT_EQ(r.at("min_durations").size(), 4u);
  EXPECT_FALSE(r.contains("calc_us"));
  ASSERT_EQ(r.at("segments").size(), 4u);
  for (const json& dof : r.at("segments")) {
    double sum = 0;
    for (const json& seg : dof) sum += seg.at(0).get<double>();
    EXPECT_NEAR(sum, duration, 1e-9 * duration);
  }
}

TEST(OtgCli, ReadsAFileAndKeepsTheOrder) {
  const fs::path f = temp_dir() / "three.jsonl";
  std::ofstream(f) << kGood << "\n\n" << line_with("max_jerk", "[3.0,0]") << "\n" << kGood << "\n";
  const Outcome o = run("otg '" + f.string() + "' --time");
  EXPECT_EQ(o.exit_code, 1);
  ASSERT_EQ(o.lines.size(), 3u);
  EXPECT_EQ(json::parse(o.lines[0]).at("result"), "ok");
  EXPECT_NE(json::parse(o.lines[1]).at("result"), "ok");
  EXPECT_EQ(json::parse(o.lines[2]).at("result"), "ok");
  EXPECT_GT(json::parse(o.lines[0]).at("calc_us").get<double>(), 0.0);
}

TEST(OtgCli, ErrorLinesNameKeyAndDof) {
  expect_error(line_with("current_velocity", "[0.1,NaN]"), {"current_velocity[1]"});
  expect_error(line_with("target_position", "[Infinity,0.0]"), {"target_position[0]"});
  expect_error(line_with("max_jerk", "[3.0,0]"), {"max_jerk[1]"});
  expect_error(line_with("max_acceleration", "[-2.0,2.0]"), {"max_acceleration[0]"});
  expect_error(line_with("max_velocity", "[1.0,\"fast\"]"), {"max_velocity[1]"});
  expect_error(line_with("target_velocity", "[0.0,1.5]"), {"target_velocity[1]"});
  expect_error(line_with("min_velocity", "[-1.0,0.5]"), {"min_velocity[1]"});
  expect_error(line_with("target_position", "[1.0,0.0,2.0]"), {"target_position", "3"});
  expect_error(line_with("enabled", "[true]"), {"enabled"});
  expect_error(line_with("synchronization", "\"fast\""), {"synchronization", "fast"});
  expect_error(line_with("control_interface", "\"torque\""), {"control_interface", "torque"});
  expect_error(line_with("minimum_duration", "-1"), {"minimum_duration"});
  expect_error(R"({"current_position":[0.0],"target_position":[1.0],"max_velocity":[1],"max_acceleration":[1]})",
               {"max_jerk"});
  expect_error(R"({"current_position":[0.0], "max_velocity": [1,)", {"unparsable"});
  expect_error("[1, 2, 3]", {"object"});
}

TEST(OtgCli, VelocityInterfaceNeedsNoTargetPosition) {
  const Outcome o = run(
      "otg",
      R"({"control_interface":"velocity","current_position":[0.0],"current_velocity":[1.0],"target_velocity":[0.0],"max_velocity":[2],"max_acceleration":[1],"max_jerk":[1]})"
      "\n");
  EXPECT_EQ(o.exit_code, 0);
  ASSERT_EQ(o.lines.size(), 1u);
  const json r = json::parse(o.lines[0]);
  EXPECT_EQ(r.at("result"), "ok");
  EXPECT_NEAR(r.at("duration").get<double>(), 2.0, 1e-9);  // |Δv| = 1 = a²/j: 2 sqrt(1/1)
}

TEST(OtgCli, WritesCsvAndPlot) {
  const fs::path csv = temp_dir() / "out.csv", svg = temp_dir() / "out.svg";
  const Outcome o = run("otg --sample 0.01 --csv '" + csv.string() + "' --plot '" + svg.string() + "'", kGood + "\n");
  EXPECT_EQ(o.exit_code, 0);
  ASSERT_EQ(o.lines.size(), 1u);
  const double duration = json::parse(o.lines[0]).at("duration").get<double>();
  std::ifstream c(csv);
  std::string header, row, last;
  ASSERT_TRUE(std::getline(c, header));
  EXPECT_EQ(header, "t,p0,v0,a0,j0,p1,v1,a1,j1,p2,v2,a2,j2,p3,v3,a3,j3");
  int rows = 0;
  while (std::getline(c, row)) last = row, ++rows;
  EXPECT_EQ(rows, static_cast<int>(std::floor(duration / 0.01)) + 2);
  std::vector<double> values;
  std::stringstream ss(last);
  for (std::string cell; std::getline(ss, cell, ',');) values.push_back(std::stod(cell));
  ASSERT_EQ(values.size(), 17u);
  EXPECT_DOUBLE_EQ(values[0], duration);
  EXPECT_NEAR(values[1], -0.8, 1e-8);   // p0 at the end
  EXPECT_NEAR(values[14], -0.4, 1e-8);  // v3 at the end
  std::ifstream s(svg);
  const std::string text((std::istreambuf_iterator<char>(s)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text.rfind("<svg", 0), 0u);
  for (const char* panel : {"position", "velocity", "acceleration", "jerk", "time (s)"}) {
    EXPECT_NE(text.find(panel), std::string::npos) << panel;
  }
  std::size_t polylines = 0, dashed = 0;
  for (std::size_t at = 0; (at = text.find("<polyline", at)) != std::string::npos; ++at) ++polylines;
  for (std::size_t at = 0; (at = text.find("stroke-dasharray=\"6,4\"", at)) != std::string::npos; ++at) ++dashed;
  EXPECT_EQ(polylines, 4u * 4u + 3u * 2u * 4u);  // a line per DOF and panel, two dashed limits in three
  EXPECT_GE(dashed, 3u * 2u * 4u);
}

TEST(OtgCli, SingleProblemOptionsRejectSeveralProblems) {
  const Outcome o = run("otg --csv /dev/null", kGood + "\n" + kGood + "\n");
  EXPECT_EQ(o.exit_code, 2);
}

// The seed's eqn (8.3) demo through the CLI: switch at 1.674 s, back when reached; done at 6 s.
TEST(OtgCli, TargetSwitches) {
  const std::string line =
      R"({"current_position":[0.1,0.2],"target_position":[0.8,0.85],"max_velocity":[0.3,0.2],"max_acceleration":[0.2,0.3],"max_jerk":[0.4,0.5]})";
  const fs::path svg = temp_dir() / "switch.svg";
  const Outcome o =
      run("otg --plot '" + svg.string() +
              R"(' --switch-at 1.674 --switch-target '{"target_position":[0.8,0.6],"target_velocity":[0.1,0.1]}')"
              R"( --switch-at reached --switch-target '{"target_position":[0.8,0.85],"target_velocity":[0,0]}')",
          line + "\n");
  EXPECT_EQ(o.exit_code, 0);
  ASSERT_EQ(o.lines.size(), 1u);
  const json r = json::parse(o.lines[0]);
  EXPECT_NEAR(r.at("duration").get<double>(), 4.518, 0.003);
  EXPECT_NEAR(r.at("simulation").at("finished_at").get<double>(), 6.0, 0.003 + 0.001);
  EXPECT_TRUE(fs::exists(svg));
}

TEST(OtgCli, SoakReportsNoFailuresOnASmallRun) {
  const std::string command = std::string("'") + REFLEXPLAN_CLI + "' otg-soak 300 --seed 5 --threads 2 > '" +
                              (temp_dir() / "soak.out").string() + "' 2>&1";
  const int status = std::system(command.c_str());
  std::ifstream out(temp_dir() / "soak.out");
  const std::string text((std::istreambuf_iterator<char>(out)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("otg-soak: 300 problems"), std::string::npos) << text;
  EXPECT_EQ(WEXITSTATUS(status), 0) << text.substr(0, 4000);
}

}  // namespace

// The JSON-lines writer used for failure reports round-trips through the parser bit for bit.
#include "reflexplan/scenarios/otg_json.hpp"
#include "reflexplan/scenarios/otg_random.hpp"

namespace {

TEST(OtgJson, InputLinesRoundTrip) {
  using namespace reflexplan;
  for (std::uint64_t i = 0; i < 3000; ++i) {
    scenarios::Random r(scenarios::problem_seed(99, i));
    const auto family = static_cast<scenarios::Family>(i % 3);
    const otg::Input in = scenarios::random_problem(family, r, scenarios::RandomOptions::all());
    const std::string line = scenarios::otg_input_line(in);
    const scenarios::OtgParse p = scenarios::parse_otg_input(line);
    ASSERT_TRUE(p.ok) << p.error << "\n" << line;
    ASSERT_TRUE(p.input == in) << line;
  }
}

}  // namespace
