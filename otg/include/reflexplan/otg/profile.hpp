#pragma once
/// @file
/// One DOF's motion: a start state and a short sequence of constant-jerk segments.

#include <array>
#include <cstddef>

namespace reflexplan::otg {

/// State of motion of one DOF (seed: one row of M_i): position, velocity, acceleration.
struct State {
  double position = 0.0;
  double velocity = 0.0;
  double acceleration = 0.0;
};

/// The state after applying constant jerk `jerk` for `duration` seconds from `s` (exact cubic).
/// Multiplies by 1/6 rather than dividing: a division here sits on every profile's dependency chain.
inline State integrate(const State& s, double jerk, double duration) {
  const double t = duration;
  return {s.position + t * (s.velocity + t * (s.acceleration / 2.0 + t * jerk * (1.0 / 6.0))),
          s.velocity + t * (s.acceleration + t * jerk / 2.0), s.acceleration + t * jerk};
}

/// A time interval [begin, end] in seconds.
struct Interval {
  double begin = 0.0;
  double end = 0.0;
};

/// Constant jerk (m/s³ or rad/s³) applied for a duration (s).
struct Segment {
  double duration = 0.0;
  double jerk = 0.0;
};

/// The extreme value of the position over a profile and when it is attained.
struct PositionExtrema {
  double min = 0.0;
  double max = 0.0;
  double t_min = 0.0;  ///< time of the minimum (s from the profile's start)
  double t_max = 0.0;  ///< time of the maximum
};

/// A per-DOF profile: `count` constant-jerk segments applied one after another from `start`.
/// Time-optimal profiles have at most 2 recovery (Variant B) segments plus 7; blended
/// time-synchronized profiles have at most 2 + 14, hence the headroom.
///
/// The state at the end of every segment is stored, not re-derived by summing: where a segment is
/// meant to end exactly at zero acceleration or at a limit velocity, that exact state is kept, so
/// that rounding in the segment durations does not grow quadratically over a long cruise.
struct Profile {
  static constexpr std::size_t kMaxSegments = 16;

  State start;  ///< set before pushing segments (or use reset)
  std::array<Segment, kMaxSegments> segments{};
  std::array<State, kMaxSegments> ends{};  ///< state at the end of segment k
  std::size_t count = 0;

  /// Clears the segments and sets the start state.
  void reset(const State& s) {
    start = s;
    count = 0;
  }
  /// Sum of the segment durations (s).
  double duration() const {
    double t = 0.0;
    for (std::size_t k = 0; k < count; ++k) t += segments[k].duration;
    return t;
  }
  /// Appends a segment, integrating its end state; segments of zero duration are dropped.
  /// Returns false when full.
  bool push(double duration, double jerk) {
    if (!(duration > 0.0)) return true;
    return push(duration, jerk, integrate(end(), jerk, duration));
  }
  /// Appends a segment with a given exact end state.
  bool push(double duration, double jerk, const State& exact_end) {
    if (!(duration > 0.0)) return true;
    if (count == kMaxSegments) return false;
    segments[count] = {duration, jerk};
    ends[count] = exact_end;
    ++count;
    return true;
  }
  /// Replaces the end state of the last segment by the exact state it is meant to reach. When that
  /// state has zero acceleration, the last duration is also nudged by a few units in the last place
  /// so that summing `acceleration += jerk * duration` over the segments gives exactly zero: then
  /// whoever integrates the segments alone sees no spurious acceleration over a long cruise.
  void snap_end(const State& exact);
  /// State at time t (s from the start); beyond the end, the motion continues with zero jerk.
  State at_time(double t, double* jerk = nullptr) const;
  /// The state at the end of the last segment.
  State end() const { return count ? ends[count - 1] : start; }
  /// Exact position extrema over [0, duration()] (from the roots of the velocity per segment).
  PositionExtrema position_extrema() const;
};

}  // namespace reflexplan::otg
