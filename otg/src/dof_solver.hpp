#pragma once
// Internal: the single-DOF problems every synchronized trajectory is made of (seed ch. 4, 5).

#include <algorithm>
#include <cmath>
#include <limits>

#include "reflexplan/otg/profile.hpp"
#include "reflexplan/otg/trajectory.hpp"

namespace reflexplan::otg::detail {

/// The spacing of doubles at 1: rounding of a value x is about kEps·|x|.
inline constexpr double kEps = std::numeric_limits<double>::epsilon();

/// How far (m or rad) a profile's end may miss its target position: the 1e-8 of the target,
/// plus the rounding of the position magnitudes (`magnitude`) and of the displacement (`span`) the
/// motion passes on the way.
inline double target_accuracy(double target, double magnitude, double span) {
  return 1e-8 * std::max(1.0, std::abs(target)) + 8.0 * kEps * (span + magnitude);
}

/// How far (m or rad) a profile's segment ends lie from its start position: the extent of its motion.
inline double motion_extent(const Profile& p) {
  double extent = 0.0;
  for (std::size_t k = 0; k < p.count; ++k) extent = std::max(extent, std::abs(p.ends[k].position - p.start.position));
  return extent;
}

/// Kinematic limits of one DOF: vmin < 0 < vmax, amin < 0 < amax, jerk > 0.
struct DofLimits {
  double vmax, vmin, amax, amin, jerk;
};

/// Step 1, position interface: the time-optimal profile from `start` to (pf, vf, 0), including a
/// Variant B recovery prefix when `start` is, or will unavoidably be, outside the limits; and the
/// blocked intervals of durations. False only when no valid profile was found.
bool time_optimal_position(const State& start, double pf, double vf, const DofLimits& limits, Profile& profile,
                           BlockedIntervals& blocked);

/// Step 1 as above by the safeguarded grid search alone (seed appendix A), without the closed forms:
/// the independent reference the closed forms are tested against (slower; not used by calculate).
bool time_optimal_position_by_search(const State& start, double pf, double vf, const DofLimits& limits,
                                     Profile& profile, BlockedIntervals& blocked);

/// Step 2, position interface: a profile reaching (pf, vf, 0) at exactly `duration` within the limits.
bool fixed_time_position(const State& start, double pf, double vf, const DofLimits& limits, double duration,
                         Profile& profile);

/// Step 1, velocity interface: the time-optimal profile to (vf, 0), position free.
bool time_optimal_velocity(const State& start, double vf, const DofLimits& limits, Profile& profile);

/// Step 2, velocity interface: reach (vf, 0) at exactly `duration`.
bool fixed_time_velocity(const State& start, double vf, const DofLimits& limits, double duration, Profile& profile);

}  // namespace reflexplan::otg::detail
