#pragma once
// Seeds for randomized tests: fixed by default (reproducible CI), overridable with the
// environment variable REFLEXPLAN_TEST_SEED. Every randomized test reports its seed on failure.
#include <cstdint>
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

namespace reflexplan::test {

inline std::uint64_t test_seed(std::uint64_t fallback) {
  if (const char* s = std::getenv("REFLEXPLAN_TEST_SEED")) return std::strtoull(s, nullptr, 10);
  return fallback;
}

#ifndef REFLEXPLAN_LONG_TESTS
#define REFLEXPLAN_LONG_TESTS 0
#endif
/// `fast` in the CI build, `long_run` in the executables built with REFLEXPLAN_LONG_TESTS=1.
inline int scaled(int fast, int long_run) {
  return REFLEXPLAN_LONG_TESTS ? long_run : fast;
}

}  // namespace reflexplan::test

// Declares `seed` and attaches it to every failure message of the enclosing scope.
#define REFLEXPLAN_SEEDED(fallback)                                   \
  const std::uint64_t seed = ::reflexplan::test::test_seed(fallback); \
  SCOPED_TRACE("seed = " + std::to_string(seed) + " (set REFLEXPLAN_TEST_SEED to reproduce)")
