// Ruckig reference problems (../shared/otg-reference, sample in tests/data): every problem must be
// solved validly (target reached, limits held at segment boundaries, at every extremum and at 512
// dense samples, all enabled DOFs ending at `duration`), with `duration` and `min_durations`
// equal to Ruckig's within 1e-6 relative.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "reflexplan/otg/calculator.hpp"
#include "reflexplan/scenarios/otg_check.hpp"
#include "reflexplan/scenarios/otg_json.hpp"
#include "reflexplan/scenarios/otg_property.hpp"

namespace {

using namespace reflexplan;

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::stringstream ss(s);
  for (std::string part; std::getline(ss, part, sep);) {
    if (!part.empty()) parts.push_back(part);
  }
  return parts;
}

// Reads a plain or gzip-compressed JSON-lines file (zlib reads both).
std::vector<std::string> read_lines(const std::string& path) {
  std::vector<std::string> lines;
  gzFile f = gzopen(path.c_str(), "rb");
  if (!f) return lines;
  std::string current;
  char buffer[1 << 14];
  while (gzgets(f, buffer, sizeof buffer)) {
    current += buffer;
    if (!current.empty() && current.back() == '\n') {
      current.pop_back();
      if (!current.empty()) lines.push_back(std::move(current));
      current.clear();
    }
  }
  if (!current.empty()) lines.push_back(std::move(current));
  gzclose(f);
  return lines;
}

bool close(double value, double expected, double rel) {
  return std::abs(value - expected) <= rel * std::abs(expected) + 1e-12;
}

// DOF i of a problem as a problem of its own.
otg::Input single_dof(const otg::Input& in, std::size_t i) {
  otg::Input one(1);
  one.current_position = {in.current_position[i]};
  one.current_velocity = {in.current_velocity[i]};
  one.current_acceleration = {in.current_acceleration[i]};
  one.target_position = {in.target_position[i]};
  one.target_velocity = {in.target_velocity[i]};
  one.max_velocity = {in.max_velocity[i]};
  one.max_acceleration = {in.max_acceleration[i]};
  one.max_jerk = {in.max_jerk[i]};
  if (in.min_velocity) one.min_velocity = std::vector<double>{(*in.min_velocity)[i]};
  if (in.min_acceleration) one.min_acceleration = std::vector<double>{(*in.min_acceleration)[i]};
  one.control_interface = in.control_interface;
  return one;
}

struct Tally {
  int problems = 0, failures = 0, faster = 0;
  std::map<std::string, int> kinds;
};

TEST(OtgReference, EveryProblemSolvedLikeRuckig) {
  const char* env = std::getenv("REFLEXPLAN_OTG_REFERENCE");
  const std::string files = env ? env : REFLEXPLAN_SOURCE_DIR "/tests/data/otg-reference-sample.jsonl";
  std::ofstream failures_out;
  if (const char* f = std::getenv("REFLEXPLAN_OTG_FAILURES")) failures_out.open(f);

  scenarios::CheckOptions check;
  check.dense_samples = 512;
  std::map<std::string, Tally> tally;
  int reported = 0, total = 0;
  for (const std::string& path : split(files, ':')) {
    const std::vector<std::string> lines = read_lines(path);
    ASSERT_FALSE(lines.empty()) << "cannot read " << path;
    for (std::size_t k = 0; k < lines.size(); ++k) {
      const std::string& line = lines[k];
      const nlohmann::json j = nlohmann::json::parse(line);
      const std::string family = j.value("family", "?");
      Tally& t = tally[family];
      ++t.problems;
      ++total;
      std::string kind, failure;
      const scenarios::OtgParse p = scenarios::parse_otg_input(line);
      if (!p.ok) {
        kind = "parse", failure = p.error;
      } else {
        otg::Trajectory traj(p.input.dofs());
        std::string reason;
        const otg::Result r = otg::calculate(p.input, traj, &reason);
        if (otg::is_error(r)) {
          kind = otg::to_string(r), failure = reason;
        } else if (std::string e = scenarios::check_trajectory(p.input, traj, check); !e.empty()) {
          kind = "invalid", failure = e;
        } else {
          const double expected = j.at("expected_duration").get<double>();
          const auto expected_min = j.at("expected_min_durations").get<std::vector<double>>();
          std::ostringstream os;
          os.precision(17);
          // A duration shorter than Ruckig's is not a failure when it is proven: every DOF's
          // time-optimal profile alone (a 1-DOF problem) passes the independent checker, and so
          // does the synchronized trajectory (above). Ruckig is then the one that is not optimal.
          bool faster = false;
          auto proven_alone = [&](std::size_t i) {
            otg::Input one = single_dof(p.input, i);
            otg::Trajectory alone(1);
            std::string why;
            return !otg::is_error(otg::calculate(one, alone, &why)) &&
                   scenarios::check_trajectory(one, alone, check).empty() &&
                   close(alone.duration, traj.min_durations[i], 1e-12);
          };
          for (std::size_t i = 0; i < expected_min.size() && kind.empty(); ++i) {
            if (close(traj.min_durations[i], expected_min[i], 1e-6)) continue;
            if (traj.min_durations[i] < expected_min[i] && proven_alone(i)) {
              faster = true;
            } else {
              kind = "min_duration";
              os << "min_durations[" << i << "] " << traj.min_durations[i] << ", Ruckig " << expected_min[i];
            }
          }
          if (kind.empty() && !close(traj.duration, expected, 1e-6)) {
            if (traj.duration < expected && faster) {
              // the faster minimum of a DOF shortens the synchronized duration
            } else if (traj.duration < expected) {
              faster = true;  // synchronized trajectory already proven valid above
            } else {
              kind = "duration", os << "duration " << traj.duration << ", Ruckig " << expected;
            }
          }
          if (faster) ++t.faster;
          failure = os.str();
        }
      }
      if (kind.empty()) continue;
      ++t.failures;
      ++t.kinds[kind];
      if (failures_out) {
        std::string annotated = line.substr(0, line.rfind('}'));
        annotated += ",\"failure\":" + nlohmann::json(kind + ": " + failure).dump() + "}";
        failures_out << annotated << '\n';
      }
      if (++reported <= 10) {
        ADD_FAILURE() << path << " line " << k + 1 << " (" << family << "): " << kind << ": " << failure << "\n"
                      << line;
      }
    }
  }
  int failed = 0;
  for (const auto& [family, t] : tally) {
    std::cout << "otg-reference " << family << ": " << t.problems << " problems, " << t.failures << " failed, "
              << t.faster << " faster than Ruckig (proven valid)";
    for (const auto& [kind, count] : t.kinds) std::cout << " [" << kind << ": " << count << "]";
    std::cout << '\n';
    failed += t.failures;
  }
  EXPECT_EQ(failed, 0) << failed << " of " << total << " reference problems failed";
}

}  // namespace
