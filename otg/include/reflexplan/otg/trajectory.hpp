#pragma once
/// @file
/// The result of one `calculate`: synchronized duration, per-DOF minimum durations, blocked
/// (inoperative) intervals and the per-DOF profiles, with exact evaluation at any time.

#include <array>
#include <cstddef>
#include <vector>

#include "reflexplan/otg/profile.hpp"

namespace reflexplan::otg {

/// The set of durations a DOF cannot be synchronized to (seed: inoperative time intervals ζ).
/// A DOF has at most two; each is open at both ends (its boundaries are reachable).
struct BlockedIntervals {
  std::array<Interval, 2> intervals{};
  std::size_t count = 0;

  /// True when duration t lies strictly inside one of the intervals (more than rounding, 1e-9
  /// relative, past its begin).
  bool blocks(double t) const;
};

/// A synchronized multi-DOF trajectory.
class Trajectory {
 public:
  explicit Trajectory(std::size_t dofs = 0);

  std::size_t dofs() const { return profiles.size(); }

  /// Synchronized duration t^sync (s); for the `none` synchronization, the longest DOF duration.
  double duration = 0.0;
  /// t_i^min: each DOF's time-optimal duration alone (s). Disabled DOFs report 0.
  std::vector<double> min_durations;
  /// Per DOF, the durations it cannot reach its target in.
  std::vector<BlockedIntervals> blocked_intervals;
  /// Per DOF, the constant-jerk segments from the current state.
  std::vector<Profile> profiles;
  /// True when the `phase` synchronization applied (a straight line in position space); false when it
  /// fell back to `time` (inputs not collinear, or a state that needs recovery along the line).
  bool phase_synchronized = false;

  /// Position, velocity, acceleration and jerk of every DOF at time t (s). The outputs must have
  /// dofs() entries; nothing is allocated. Beyond `duration`, DOFs move on with constant velocity
  /// (their target velocity) and zero acceleration.
  void at_time(double t, double* position, double* velocity, double* acceleration, double* jerk = nullptr) const;
  void at_time(double t, std::vector<double>& position, std::vector<double>& velocity,
               std::vector<double>& acceleration) const;

  /// Exact position extrema of DOF `dof` over [0, duration].
  PositionExtrema position_extrema(std::size_t dof) const;
};

}  // namespace reflexplan::otg
