#pragma once
// Shared helpers of the OTG test executables: the seed (fixed default, REFLEXPLAN_SEED overrides),
// the problem-count scale (REFLEXPLAN_PROPERTY_SCALE) and a runner that reports failures with the
// seed, the problem index and the problem's JSON line.

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <functional>
#include <string>

#include "reflexplan/scenarios/otg_json.hpp"
#include "reflexplan/scenarios/otg_property.hpp"
#include "reflexplan/scenarios/otg_random.hpp"

namespace reflexplan::testing {

inline std::uint64_t test_seed() {
  if (const char* s = std::getenv("REFLEXPLAN_SEED")) return std::strtoull(s, nullptr, 0);
  return 20240611;
}

/// Number of problems for a test: `base` times REFLEXPLAN_PROPERTY_SCALE (default 1).
inline std::uint64_t problem_count(std::uint64_t base) {
  double scale = 1.0;
  if (const char* s = std::getenv("REFLEXPLAN_PROPERTY_SCALE")) scale = std::strtod(s, nullptr);
  return std::max<std::uint64_t>(1, static_cast<std::uint64_t>(static_cast<double>(base) * scale));
}

/// Runs `check(index, random)` for `count` problems; `check` returns "" or a failure (with the
/// problem line). Reports at most 10 failures in detail, then the total, with the seed.
inline void run_problems(const char* name, std::uint64_t stream, std::uint64_t count,
                         const std::function<std::string(std::uint64_t, scenarios::Random&)>& check) {
  const std::uint64_t seed = test_seed();
  std::uint64_t failures = 0;
  for (std::uint64_t i = 0; i < count; ++i) {
    scenarios::Random random(scenarios::problem_seed(seed ^ (stream * 0x9e3779b97f4a7c15ULL), i));
    const std::string failure = check(i, random);
    if (!failure.empty()) {
      if (++failures <= 10) {
        ADD_FAILURE() << name << ": REFLEXPLAN_SEED=" << seed << " problem " << i << ":\n" << failure;
      }
    }
  }
  EXPECT_EQ(failures, 0u) << name << ": " << failures << " of " << count
                          << " problems failed (REFLEXPLAN_SEED=" << seed << " reproduces them)";
}

}  // namespace reflexplan::testing
