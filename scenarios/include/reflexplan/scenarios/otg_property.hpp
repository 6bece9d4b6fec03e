#pragma once
/// @file
/// One random OTG problem through every offline property check: validity (otg_check.hpp),
/// determinism, consistency from mid-trajectory states, mirror symmetry, time-reversal symmetry of
/// the minimum durations, and Step 2 (synchronization to a longer duration). Shared by the property
/// tests and `reflexplan otg-soak`.

#include <string>

#include "reflexplan/otg/input.hpp"
#include "reflexplan/scenarios/otg_check.hpp"
#include "reflexplan/scenarios/otg_random.hpp"

namespace reflexplan::scenarios {

struct PropertyOptions {
  CheckOptions check;
  /// Fresh calculations from states on the trajectory: the remaining duration must equal the old
  /// one minus the elapsed time (criterion iv).
  int consistency_points = 2;
  /// Also require the fresh trajectory to coincide with the rest of the old one (memorylessness).
  bool strict_consistency = false;
  bool determinism = true;
  /// The mirrored problem (through the origin, directional limits swapped) has the same durations.
  bool mirror = true;
  /// Per DOF starting at zero acceleration inside the limits: the time-reversed problem has the
  /// same minimum duration (an independent certificate against non-optimal profile choices).
  bool reversal = true;
  /// calculate with a random larger minimum_duration succeeds with exactly that duration (or the
  /// end of the blocked interval it falls into) and a valid trajectory.
  bool step2_probe = true;
};

/// Runs calculate and the checks; returns "" or "[check] description". `random` drives the choice
/// of consistency instants and probe durations.
std::string check_problem(const otg::Input& input, Random& random, const PropertyOptions& options = {});

/// The problem's JSON line with a "failure" key appended (readable by `reflexplan otg`).
std::string failure_line(const otg::Input& input, const std::string& failure);

}  // namespace reflexplan::scenarios
