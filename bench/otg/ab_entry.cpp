// The entry point `otg_ab` calls in a build of the OTG library loaded as a shared library (see
// scripts/otg-ab): calculate() over `count` problems, timed as a whole. Only the public API is used,
// so the same file serves every revision whose public headers match the driver's.
#include <chrono>

#include "reflexplan/otg/calculator.hpp"

extern "C" __attribute__((visibility("default"))) double reflexplan_otg_ab_calculate(
    const reflexplan::otg::Input* problems, int count, reflexplan::otg::Trajectory* out) {
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < count; ++i) reflexplan::otg::calculate(problems[i], out[i]);
  const std::chrono::duration<double, std::micro> elapsed = std::chrono::steady_clock::now() - start;
  return elapsed.count() / count;  // µs per call
}
