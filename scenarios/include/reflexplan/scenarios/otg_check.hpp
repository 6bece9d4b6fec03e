#pragma once
/// @file
/// An independent checker of OTG results against the criteria of the seed's ch. 3.3 and issue 2:
/// target reached, limits held (Variant B rules for starts outside the limits), synchronized,
/// time-optimal with respect to the reported minimum durations and blocked intervals, exact
/// evaluation consistent with the segments. Shared by the test suites and `reflexplan otg-soak`.
///
/// The checker integrates each DOF's constant-jerk segments itself in long double and finds the
/// velocity extrema of every segment exactly, so limits are checked at segment boundaries and at
/// every interior extremum, plus optional dense samples of Trajectory::at_time.

#include <cstdint>
#include <string>

#include "reflexplan/otg/input.hpp"
#include "reflexplan/otg/trajectory.hpp"

namespace reflexplan::scenarios {

/// Tolerances (each relative to max(1, |reference value|)) and what to check.
struct CheckOptions {
  double position_tolerance = 1e-8;       ///< final position
  double velocity_tolerance = 1e-8;       ///< final velocity
  double acceleration_tolerance = 1e-10;  ///< final acceleration
  double limit_tolerance = 1e-9;          ///< velocity, acceleration and jerk limits
  double time_tolerance = 1e-9;           ///< synchronization instant and time-optimality
  double evaluation_tolerance = 1e-9;     ///< Trajectory::at_time against the checker's integration
  /// Uniform samples of Trajectory::at_time over [0, duration] per DOF (0: boundaries only).
  int dense_samples = 64;
  /// Check that `duration` is the smallest unblocked duration >= every minimum (criterion i).
  bool check_time_optimal = true;
};

/// Returns "" when `trajectory` (the result of calculate(input)) satisfies every check; otherwise
/// a description of the first violation naming the DOF and the quantity.
std::string check_trajectory(const otg::Input& input, const otg::Trajectory& trajectory,
                             const CheckOptions& options = {});

/// The smallest duration >= lower that lies in no enabled DOF's blocked interval (s). A duration
/// within rounding of an interval's begin is not blocked (BlockedIntervals::blocks) unless `strict`:
/// where the begin is an isolated solution (the DOF's own minimum, say), rounding decides whether
/// Step 2 reaches such a duration, and both answers are time-optimal to rounding.
double first_unblocked_duration(const otg::Input& input, const otg::Trajectory& trajectory, double lower,
                                bool strict = false);

/// True when the inputs allow phase synchronization (seed ch. 6): for the enabled DOFs, the
/// position difference (position interface), current velocity, current acceleration and target
/// velocity are all multiples of one direction. `direction` (if given, size dofs) receives it.
bool inputs_collinear(const otg::Input& input, std::vector<double>* direction = nullptr, double tolerance = 1e-12);

/// Checks that the enabled DOFs move on one straight line in position space (phase
/// synchronization): p(t) - p(0) parallel to the direction, sampled at `samples` instants.
std::string check_straight(const otg::Input& input, const otg::Trajectory& trajectory, int samples = 64,
                           double tolerance = 1e-9);

/// Bitwise comparison of two trajectories (durations, blocked intervals, profiles).
bool bit_identical(const otg::Trajectory& a, const otg::Trajectory& b);

/// Mirrors a problem through the origin (positions, velocities, accelerations negated; the
/// directional limits swapped). The mirrored problem has the same durations.
otg::Input mirrored(const otg::Input& input);

/// The time (s) a DOF following `profile` needs to move across the rounding of its positions: a
/// few units in their last place over its peak speed, 4·eps·P/v_peak with P the largest position
/// magnitude along the profile (at least 1); 0 for a profile that does not move. Its duration is
/// known no better than that.
double position_resolution_time(const otg::Profile& profile);

/// The conditioning floor (s) of a recalculated finish instant, the larger of two terms:
/// - a state on a trajectory is known to rounding (its velocity to about eps·V), and where arcs of
///   the remaining profile end together the remaining time depends on the square root of that
///   error: max over enabled DOFs of sqrt(8·eps·V/J), V the larger velocity limit magnitude, J the
///   jerk limit;
/// - positions are known to a few units in the last place, and a DOF that moves at speeds up to
///   v_peak needs about that rounding over v_peak to move across it, so the instant at which it
///   reaches its target is known no better: position_resolution_time over the DOFs that set the
///   duration (their minimum duration or a blocked interval ends at it). It matters only for
///   motions of a few thousand units in the last place of their positions (1e-12 m at metres); for
///   the rest it is below the first.
double recalculation_time_floor(const otg::Input& input, const otg::Trajectory& trajectory);

}  // namespace reflexplan::scenarios
