#pragma once
// Shared helpers of the OTG test executables: the seed (fixed default, REFLEXPLAN_TEST_SEED overrides, see
// support/seed.hpp), the problem-count scale (REFLEXPLAN_PROPERTY_SCALE) and a runner that reports failures with the
// seed, the problem index and the problem's JSON line.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include "reflexplan/otg/calculator.hpp"
#include "reflexplan/scenarios/otg_json.hpp"
#include "reflexplan/scenarios/otg_property.hpp"
#include "reflexplan/scenarios/otg_random.hpp"
#include "support/seed.hpp"

namespace reflexplan::testing {

/// The family of problem `index` in the soak and the mixed suites: the families in turn.
inline scenarios::Family family_of(std::uint64_t index) {
  return index % 3 == 0   ? scenarios::Family::ruckig
         : index % 3 == 1 ? scenarios::Family::book
                          : scenarios::Family::edge;
}

inline std::uint64_t test_seed() {
  return test::test_seed(20240611);
}

/// Number of problems for a test: `base` times REFLEXPLAN_PROPERTY_SCALE (default 1).
inline std::uint64_t problem_count(std::uint64_t base) {
  double scale = 1.0;
  if (const char* s = std::getenv("REFLEXPLAN_PROPERTY_SCALE")) scale = std::strtod(s, nullptr);
  return std::max<std::uint64_t>(1, static_cast<std::uint64_t>(static_cast<double>(base) * scale));
}

/// Runs `check(index, random)` for `count` problems; `check` returns "" or a failure (with the
/// problem line). Prints at most 10 failures in detail, then the total, with the seed.
///
/// `known_failure_rate` is a ratchet, not a tolerance: the share of problems of this suite that the
/// OTG core still gets wrong at the time of writing (issue 2 stays open until every rate is 0). The
/// test fails when more problems fail than that, so any regression shows; lower it as fixes land.
inline void run_problems(const char* name, std::uint64_t stream, std::uint64_t count,
                         const std::function<std::string(std::uint64_t, scenarios::Random&)>& check,
                         double known_failure_rate = 0.0) {
  const std::uint64_t seed = test_seed();
  const auto budget = static_cast<std::uint64_t>(std::ceil(known_failure_rate * static_cast<double>(count)));
  std::uint64_t failures = 0;
  std::vector<std::string> shown;
  for (std::uint64_t i = 0; i < count; ++i) {
    scenarios::Random random(scenarios::problem_seed(seed ^ (stream * 0x9e3779b97f4a7c15ULL), i));
    const std::string failure = check(i, random);
    if (!failure.empty() && ++failures <= 10) {
      shown.push_back(std::string(name) + ": REFLEXPLAN_TEST_SEED=" + std::to_string(seed) + " problem " +
                      std::to_string(i) + ":\n" + failure);
    }
  }
  std::cout << name << ": " << failures << " of " << count << " problems failed (known: at most " << budget
            << "; REFLEXPLAN_TEST_SEED=" << seed << " reproduces them)\n";
  for (const std::string& s : shown) {
    if (failures > budget) {
      ADD_FAILURE() << s;
    } else {
      std::cout << "known failure: " << s << '\n';
    }
  }
  EXPECT_LE(failures, budget) << name << ": " << failures << " of " << count
                              << " problems failed (REFLEXPLAN_TEST_SEED=" << seed << " reproduces them)";
}

/// A problem given as a JSON line, calculated; `ok` is false (and the test has failed, naming the
/// line) when it does not parse or calculate.
struct Solved {
  otg::Input input;
  otg::Trajectory trajectory;
  bool ok = false;
};

inline Solved solve_line(const char* line) {
  Solved r;
  const scenarios::OtgParse parsed = scenarios::parse_otg_input(line);
  if (!parsed.ok) {
    ADD_FAILURE() << parsed.error << "\n" << line;
    return r;
  }
  r.input = parsed.input;
  r.trajectory = otg::Trajectory(r.input.dofs());
  std::string reason;
  if (otg::is_error(otg::calculate(r.input, r.trajectory, &reason))) {
    ADD_FAILURE() << reason << "\n" << line;
    return r;
  }
  r.ok = true;
  return r;
}

}  // namespace reflexplan::testing
