#include "reflexplan/otg/calculator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "dof_solver.hpp"

namespace reflexplan::otg {

namespace {

using detail::DofLimits;
using detail::kEps;

DofLimits limits_of(const Input& in, std::size_t i) {
  return {in.max_velocity[i], in.min_velocity_of(i), in.max_acceleration[i], in.min_acceleration_of(i), in.max_jerk[i]};
}

State state_of(const Input& in, std::size_t i) {
  return {in.current_position[i], in.current_velocity[i], in.current_acceleration[i]};
}

// A disabled DOF keeps its acceleration: one zero-jerk segment over the whole duration.
void hold_acceleration(const State& s, double duration, Profile& p) {
  p.reset(s);
  p.push(duration, 0.0);
}

void set_reason(std::string* reason, const char* what, std::size_t dof) {
  if (reason) *reason = std::string(what) + " (DOF " + std::to_string(dof) + ")";
}

// Inside the limits, and bringing the acceleration to zero at full jerk keeps the velocity inside
// (to rounding: a state on a plateau of a profile is on its limit). Otherwise Variant B applies.
bool safe_state(double v, double a, const DofLimits& l, bool velocity_interface) {
  const double vt = 1e-9 * std::max({1.0, l.vmax, -l.vmin});
  const double at = 1e-9 * std::max({1.0, l.amax, -l.amin});
  if (a > l.amax + at || a < l.amin - at) return false;
  if (velocity_interface) return true;
  const double v_zero = v + a * std::abs(a) / (2.0 * l.jerk);
  return v <= l.vmax + vt && v >= l.vmin - vt && v_zero <= l.vmax + vt && v_zero >= l.vmin - vt;
}

// A DOF whose own minimum is the synchronized duration T to rounding keeps its time-optimal profile
// (no Step 2 for it).
bool at_own_minimum(const Trajectory& traj, std::size_t i, double T) {
  return std::abs(traj.min_durations[i] - T) <= 1e-12 * std::max(1.0, T);
}

// Whether a duration `t` strictly inside the blocked interval `iv` of a DOF whose time-optimal
// profile `fastest` goes to `target_position` may still be reachable, so that a direct Step 2
// attempt decides (a valid profile of the duration proves it is not blocked):
//
// An interval that begins at the DOF's own minimum comes from the rule that an even number of
// Step 1 solutions means an isolated fastest one; it can also mean a solution Step 1 missed near
// the minimum (e.g. a state on the last arc of a profile, whose minimum is known only to the
// square root of its rounding). Just past its begin (a duration known only to the square root of
// rounding next to a double root) the DOF may reach `t` on the member that begins it. And an
// interval narrower than what the rounding of the positions resolves may be a touching double root
// split in two: a double root of the end position in the duration, f ≈ c·(T - T*)², is split by
// the rounding δ of the positions into two roots sqrt(δ/c) apart; relative to T that is about the
// square root of δ over the motion's own extent (a 5e-11 m motion at 2.5 m: a spurious interval of
// 3e-3 of its duration, inside which a valid profile exists).
bool worth_probing(const Interval& iv, double t, const Profile& fastest, double target_position) {
  if (std::abs(iv.begin - fastest.duration()) <= 8.0 * std::sqrt(kEps) * std::max(1.0, t)) return true;
  if (t - iv.begin <= 8.0 * std::sqrt(kEps) * t) return true;
  const double extent = std::max(std::abs(target_position - fastest.start.position), detail::motion_extent(fastest));
  const double magnitude = std::max(std::abs(fastest.start.position), std::abs(target_position));
  const double resolution = 8.0 * std::sqrt(kEps * (magnitude + extent) / std::max(extent, 1e-300));
  return iv.end - iv.begin <= resolution * iv.end;
}

// Phase synchronization (seed ch. 6): when the position difference, current velocity and
// acceleration and target velocity are collinear, all DOFs move along one straight line with one
// profile shape. The 1-D problem along the line uses, per direction, the tightest of the DOFs'
// limits scaled to the line, so no DOF's limits are broken (the seed's choice of a reference DOF
// could break them). Returns false when the conditions do not hold, and also, with `trivial_line`
// set, where time synchronization computes the line: nothing moves, or one DOF moves alone.
bool phase_synchronize(const Input& in, Trajectory& traj, double t_sync, bool& trivial_line) {
  const std::size_t n = in.dofs();
  const bool velocity_interface = in.control_interface == ControlInterface::velocity;
  // Direction: the largest of the candidate vectors.
  double dir[kMaxDofs] = {};
  auto norm_of = [&](auto&& component) {
    double s = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      if (in.enabled[i]) s += component(i) * component(i);
    }
    return std::sqrt(s);
  };
  auto dp = [&](std::size_t i) { return velocity_interface ? 0.0 : in.target_position[i] - in.current_position[i]; };
  auto dv = [&](std::size_t i) { return in.target_velocity[i] - in.current_velocity[i]; };
  auto v0 = [&](std::size_t i) { return in.current_velocity[i]; };
  auto a0 = [&](std::size_t i) { return in.current_acceleration[i]; };
  auto vf = [&](std::size_t i) { return in.target_velocity[i]; };
  double best = 0.0;
  int which = -1;
  const double norms[5] = {norm_of(dp), norm_of(dv), norm_of(v0), norm_of(a0), norm_of(vf)};
  for (int k = 0; k < 5; ++k) {
    if (norms[k] > best) {
      best = norms[k];
      which = k;
    }
  }
  if (which < 0 || best == 0.0) {
    trivial_line = true;  // a point is a straight line; time synchronization computes it
    return false;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double c = which == 0 ? dp(i) : which == 1 ? dv(i) : which == 2 ? v0(i) : which == 3 ? a0(i) : vf(i);
    dir[i] = in.enabled[i] ? c / best : 0.0;
  }
  double position_scale = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (in.enabled[i] && !velocity_interface)
      position_scale = std::max({position_scale, std::abs(in.current_position[i]), std::abs(in.target_position[i])});
  }
  // Each vector must be a multiple of dir: x = λ dir. λ = x·dir; residual must vanish to the
  // rounding of the vector's components, or of the positions it is the difference of (a state fed
  // back cycle after cycle on a line far from the origin drifts off it by eps·|p| per cycle), plus
  // that of dir itself, which the other vectors inherit in proportion to λ: a displacement of 7 m
  // left at 1,100 m, fed back 198 cycles along a 309 s line, has its direction known to 6e-12, so
  // the velocities (1.6 m/s) lie on it only to 1e-11 m/s, beyond 1e-12 of themselves, and time
  // synchronization took 22 ms less than the line (`OtgGenerator` seed 109 problem 45661 at 100
  // times the suite's size).
  const double dir_scale = which == 0 ? position_scale : 0.0;
  double dir_rounding = 0.0;  // of dir's components: the direction vector's, over its norm
  for (std::size_t i = 0; i < n; ++i) {
    if (in.enabled[i]) dir_rounding = std::max(dir_rounding, std::abs(dir[i]) * best);
  }
  dir_rounding = 1e-12 * std::max({1.0, dir_scale, dir_rounding}) / best;
  auto project = [&](auto&& component, double& lambda, double rounding_scale = 0.0) {
    lambda = 0.0;
    double scale = rounding_scale;
    for (std::size_t i = 0; i < n; ++i) {
      if (!in.enabled[i]) continue;
      lambda += component(i) * dir[i];
      scale = std::max(scale, std::abs(component(i)));
    }
    const double tolerance = 1e-12 * std::max(1.0, scale) + std::abs(lambda) * dir_rounding;
    for (std::size_t i = 0; i < n; ++i) {
      if (!in.enabled[i]) continue;
      if (std::abs(component(i) - lambda * dir[i]) > tolerance) return false;
    }
    return true;
  };
  // The velocities' rounding is that of the velocities the motion passes, not of the current ones
  // alone: each DOF's first segment integrates from its own state, so a line recalculated every cycle
  // carries its DOFs' rounding off the line from cycle to cycle, and where the velocity passes zero
  // that is no rounding of its own value. Its scale: the velocities now and at the target, and what
  // the acceleration has moved the velocity by (a²/J, as the snaps count it; at least half of that
  // since the acceleration was zero). Fed back 73 cycles into a 2.8 s line of four DOFs through
  // 600 m, reversing on the way, the velocities lay 1.7e-12 m/s off the line at 0.065 m/s, and time
  // synchronization was 0.11 s faster than the line (`OtgGenerator` seed 147 problem 177088 at 100
  // times the suite's size).
  double s_dp = 0, s_v0 = 0, s_a0 = 0, s_vf = 0;
  if (!project(dp, s_dp, position_scale)) return false;
  double velocity_scale = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!in.enabled[i]) continue;
    const double a = in.current_acceleration[i];
    velocity_scale = std::max(
        velocity_scale, std::abs(in.current_velocity[i]) + std::abs(in.target_velocity[i]) + a * a / in.max_jerk[i]);
  }
  if (!project(v0, s_v0, velocity_scale) || !project(a0, s_a0) || !project(vf, s_vf)) return false;
  // One DOF moving alone (the others still, to the collinearity tolerance) moves along its own
  // axis, and its own time-optimal profile is the line's: time synchronization computes it, so that
  // phase and time synchronization agree for one DOF. (A line solved from position 0 to the
  // displacement held it to the displacement's allowances: from a state 1 ms into a 1.1 ms motion
  // at 4.9 m, the remainder its trajectory ended with, 3.7e-9 m short of the target, within the
  // allowance at 4.9 m but not at 3.7e-9 m, was refused, and the line took 1.2 ms for 75 µs.)
  {
    int moving = 0;
    for (std::size_t i = 0; i < n; ++i) moving += in.enabled[i] && dir[i] != 0.0;
    if (moving == 1) {
      trivial_line = true;
      return false;
    }
  }
  // A state that needs Variant B recovery is not phase-synchronized (where more than one DOF
  // moves): the line's own recovery would keep some DOF outside its limits longer than its
  // time-optimal recovery does.
  for (std::size_t i = 0; i < n; ++i) {
    if (!in.enabled[i]) continue;
    const DofLimits l = limits_of(in, i);
    const double v = in.current_velocity[i], a = in.current_acceleration[i];
    if (!safe_state(v, a, l, velocity_interface)) return false;
  }

  DofLimits line{INFINITY, -INFINITY, INFINITY, -INFINITY, INFINITY};
  for (std::size_t i = 0; i < n; ++i) {
    if (!in.enabled[i] || dir[i] == 0.0) continue;
    const DofLimits l = limits_of(in, i);
    const double u = dir[i];
    const double inv = 1.0 / std::abs(u);
    const double vmax = u > 0 ? l.vmax * inv : -l.vmin * inv;
    const double vmin = u > 0 ? l.vmin * inv : -l.vmax * inv;
    const double amax = u > 0 ? l.amax * inv : -l.amin * inv;
    const double amin = u > 0 ? l.amin * inv : -l.amax * inv;
    line.vmax = std::min(line.vmax, vmax);
    line.vmin = std::max(line.vmin, vmin);
    line.amax = std::min(line.amax, amax);
    line.amin = std::max(line.amin, amin);
    line.jerk = std::min(line.jerk, l.jerk * inv);
  }
  // A target velocity on a DOF's limit maps to the line's limit up to rounding.
  const double vtol = 1e-12 * std::max(1.0, std::abs(s_vf));
  if (s_vf > line.vmax + vtol || s_vf < line.vmin - vtol) return false;
  s_vf = std::clamp(s_vf, line.vmin, line.vmax);
  // The line's jerk is the tightest of the DOFs' scaled jerks, so a state every DOF could handle
  // alone may need recovery along the line; that recovery would cost some DOF its limits.
  {
    if (!safe_state(s_v0, s_a0, line, velocity_interface)) return false;
  }

  Profile line_profile;
  // The line's coordinate starts at the positions' magnitude, so that its allowances for rounding
  // are the DOFs' own: from 0, they were the displacement's (a remainder 6e-12 m off on a line of
  // 1.2e-9 m was refused for a member 8 % slower, though the DOFs at 400-740 m resolve only 1e-13).
  const double x0 = position_scale, line_target = x0 + s_dp;
  const State s0{x0, s_v0, s_a0};
  bool ok = false;
  if (velocity_interface) {
    ok = detail::time_optimal_velocity(s0, s_vf, line, line_profile);
    if (ok && in.minimum_duration && *in.minimum_duration > line_profile.duration()) {
      ok = detail::fixed_time_velocity(s0, s_vf, line, *in.minimum_duration, line_profile);
    }
  } else {
    BlockedIntervals blocked;
    ok = detail::time_optimal_position(s0, line_target, s_vf, line, line_profile, blocked);
    if (ok && in.minimum_duration && *in.minimum_duration > line_profile.duration()) {
      // As for time synchronization: a blocked duration worth probing is tried first (a state fed
      // back 1.28 s into a 4.35 s motion has its remainder an ulp inside an interval it begins,
      // and the interval's end was 0.39 s later).
      const Profile fastest = line_profile;
      double t = *in.minimum_duration;
      ok = false;
      for (std::size_t k = 0; k < blocked.count && !ok; ++k) {
        const Interval& iv = blocked.intervals[k];
        if (blocked.blocks(t) && t > iv.begin && t < iv.end) {
          ok = worth_probing(iv, t, fastest, line_target) &&
               detail::fixed_time_position(s0, line_target, s_vf, line, t, line_profile);
          if (!ok) t = iv.end;
        }
      }
      ok = ok || detail::fixed_time_position(s0, line_target, s_vf, line, t, line_profile);
    }
  }
  if (!ok) return false;
  // Nor faster than some DOF alone, beyond the 1e-9 (at least 1e-9 s) that time-optimality is
  // judged to: the line's problem is not any DOF's own, and where a motion of 1e-10 m is near the
  // 1e-12 of its position that validation allows, the line took a member ending within it which
  // the DOF's own Step 1 did not (1e-9 s before that DOF's minimum, seeds 278 and 308 of the soak).
  {
    double slowest = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      if (in.enabled[i]) slowest = std::max(slowest, traj.min_durations[i]);
    }
    if (line_profile.duration() < slowest - 1e-9 * std::max(1.0, slowest)) return false;
  }
  // Nor slower than time synchronization where that is the line already: every moving DOF on its
  // own last arc, ending at the synchronized duration (the states of last arcs that end together are
  // collinear). The line's coordinate then runs the binding DOF's arc, and the others' to their
  // times' rounding: 3.1 s before the end of a time-synchronized 310 s motion, fed back every cycle,
  // the coordinate's natural velocity lay beyond the target velocity, and the line reversed, 1.6e-5 s
  // slower than both DOFs' own minima (`OtgGenerator` seed 128 problem 102272 at 100 times the suite's
  // size; seed 105 problem 29882 alike, 4.2e-8 s).
  if (line_profile.duration() > t_sync + 1e-12 * std::max(1.0, t_sync)) {
    // Whether every enabled DOF is still (dir 0, its own profile empty) or moving as `moves` says.
    auto every_dof = [&](auto&& moves) {
      for (std::size_t i = 0; i < n; ++i) {
        if (!in.enabled[i]) continue;
        const Profile& own = traj.profiles[i];
        if (!(dir[i] == 0.0 ? own.count == 0 : moves(i, own))) return false;
      }
      return true;
    };
    const bool last_arcs = every_dof([&](std::size_t i, const Profile& own) {
      return own.count == 1 && std::abs(traj.min_durations[i] - t_sync) <= 1e-9 * std::max(1.0, t_sync);
    });
    // Or every moving DOF, at its own minimum, cruises to the rounding of its position and velocity:
    // its acceleration moves it off the cruise by less over the motion, so time synchronization is a
    // straight line to the tolerance collinearity is judged to. A state 1.6e-7 s into a 5.2e-7 s
    // line of two DOFs cruising at 0.045 and 7.86 m/s, their arcs moving them by 1e-20 m: each DOF's
    // remainder lasts its displacement over its velocity, but the line's own arcs, set by velocity
    // differences of some ten units in their last place, ended just beyond its target, where the
    // only exact member is a loop back, and the line took 250 s (soak seed 1996 problem 14231).
    const bool cruises = !last_arcs && every_dof([&](std::size_t i, const Profile& own) {
      if (!at_own_minimum(traj, i, t_sync)) return false;
      // The acceleration is linear on each segment, so its largest magnitude is at a segment's end.
      double a_max = std::abs(own.start.acceleration);
      for (std::size_t k = 0; k < own.count; ++k) a_max = std::max(a_max, std::abs(own.ends[k].acceleration));
      const double T = own.duration();
      const double p_scale = std::max({1.0, std::abs(own.start.position), std::abs(in.target_position[i])});
      const double v_scale = std::max({1.0, std::abs(own.start.velocity), std::abs(in.target_velocity[i])});
      return 0.5 * a_max * T * T <= 1e-12 * p_scale && a_max * T <= 1e-12 * v_scale;
    });
    if (last_arcs || cruises) {
      trivial_line = true;  // time synchronization computes it
      return false;
    }
  }
  // Each DOF must land on its own target to the usual accuracy, as a DOF's own profile must (1e-8
  // of its target, plus the rounding of the positions and the span passed): the line's target is
  // the displacement, whose larger scale admits members that miss a DOF's target (2e-8 m off a
  // target at 1.37 m after passing 363 m). Otherwise, and where the line problem's scale defeats
  // double precision, time synchronization is taken.
  {
    const State e = line_profile.end();
    const double T = line_profile.duration();
    double magnitude = 1.0, span = 0.0;
    double v_peak = std::abs(line_profile.start.velocity);
    // The accelerations' rounding as their segments hold it (see below): over each segment, and
    // over each for the time left after it begins.
    double held_v = 0.0, held_p = 0.0, elapsed = 0.0;
    State from = line_profile.start;
    for (std::size_t k = 0; k < line_profile.count; ++k) {
      const State& to = line_profile.ends[k];
      const double t = line_profile.segments[k].duration;
      const double a = std::max(std::abs(from.acceleration), std::abs(to.acceleration));
      magnitude = std::max(magnitude, std::abs(to.position - x0));
      v_peak = std::max(v_peak, std::abs(to.velocity));
      span += std::max(std::abs(from.velocity), std::abs(to.velocity)) * t + a * t * t;
      held_v += a * t;
      held_p += a * t * (T - elapsed);
      elapsed += t;
      from = to;
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (!in.enabled[i] || velocity_interface) continue;
      const double reached = in.current_position[i] + dir[i] * (e.position - x0);
      const double allowed = detail::target_accuracy(in.target_position[i],
                                                     std::abs(in.current_position[i]) + std::abs(dir[i]) * magnitude,
                                                     std::abs(dir[i]) * span);
      if (std::abs(reached - in.target_position[i]) > allowed) return false;
      if (std::abs(dir[i] * e.velocity - in.target_velocity[i]) >
          1e-8 * std::max(1.0, std::abs(in.target_velocity[i]))) {
        return false;
      }
    }
    // The DOFs start on the line only to the collinearity tolerance, and each DOF's profile
    // integrates from its own state: over a long motion a start velocity 1e-12 off the line would
    // miss the target by 1e-12·T. The line is taken only where that stays rounding: of the target
    // (with the velocity interface, which has none, of the positions passed: a DOF creeping 2.6e-14
    // m/s² off the line over 1,090 s left its stored states 1.6e-8 m from its own segments), or of
    // the positions the DOF passes (a state fed back 2e5 m out on a line to a target at 4 m
    // carries 1e-14 m/s of rounding, 2e-10 m over the 15,600 s left; taking time synchronization
    // from there instead broke the synchronization instant by 0.1 s). Nor beyond what the segments
    // themselves resolve: an acceleration they reach is known to eps·a, and held for a time t it
    // moves the velocity by eps·a·t and the end by eps·a·t times the time left, eps·a·T²/2 when it is
    // held throughout, whatever the start (a state fed back 4,100 s before the end with its
    // acceleration 3 ulps off the line creeps 1.8e-10 m, 1e-10 of its target plus the positions'
    // rounding was refused, and time synchronization was 0.01 s faster than the line taken before).
    // Only as long as it is held: with the peak acceleration taken as held over the whole motion, a
    // line of 4.1e6 s cruising at zero acceleration that brakes at 19 m/s² in its last 0.05 s excused
    // 3e-4 m and took DOFs 1.5e-9 of their velocity off it (5e-8 m over the motion, no rounding),
    // and its braking, slower than those DOFs' own, made a recalculation 6.2 ms late (soak seed 444,
    // problem 11261).
    for (std::size_t i = 0; i < n; ++i) {
      if (!in.enabled[i]) continue;
      const double dv0 = std::abs(in.current_velocity[i] - dir[i] * s_v0);
      const double da0 = std::abs(in.current_acceleration[i] - dir[i] * s_a0);
      const double miss_v = dv0 + da0 * T, miss_p = dv0 * T + 0.5 * da0 * T * T;
      const double resolved_v = 2.0 * kEps * std::abs(dir[i]) * held_v;
      const double resolved_p = 2.0 * kEps * std::abs(dir[i]) * (v_peak * T + held_p);
      if (miss_v > 1e-10 * std::max(1.0, std::abs(in.target_velocity[i])) + resolved_v) return false;
      const double passed = std::max(std::abs(in.current_position[i]), std::abs(dir[i]) * magnitude);
      // The velocity interface has no target position; its positions are still the segments'.
      const double position_scale = velocity_interface ? passed : std::abs(in.target_position[i]);
      // A start off the line by the rounding of its own velocity and acceleration (tens of units in
      // their last place after hours of motion) may creep up to 1e-9 of the target, a tenth of the
      // accuracy: 8,151 s into a 17,174 s line, a DOF 48 ulps of 18.9 m/s and 47 of 4.7e-3 m/s² off
      // it creeps 3.2e-9 m at 4.6 m over the 9,023 s left, and time synchronization was 0.011 s faster.
      // So is a start off the line by the direction's own rounding (above) times its velocity: two
      // DOFs cruising at constant velocities, fed back 96 cycles into a 2,431 s line, lie 1.05e-13
      // m/s (106 units in the last place) off the direction of the displacement left, which their
      // positions' rounding has turned by 2.4e-14; refused for a creep of 1.3e-10 m, the line gave
      // way to time synchronization, 1.06 s faster (`OtgGenerator` seed 118 problem 81506 at 100
      // times the suite's size).
      const double own_rounding = 64.0 * kEps + dir_rounding;
      const bool rounding_off = dv0 <= own_rounding * std::abs(in.current_velocity[i]) &&
                                da0 <= own_rounding * std::abs(in.current_acceleration[i]);
      const double creep = (rounding_off ? 1e-9 : 1e-10) * std::max(1.0, position_scale);
      if (miss_p > creep + 8.0 * kEps * passed + resolved_p) return false;
    }
  }
  traj.duration = line_profile.duration();
  for (std::size_t i = 0; i < n; ++i) {
    Profile& p = traj.profiles[i];
    if (!in.enabled[i]) continue;
    const State s0 = state_of(in, i);
    p.reset(s0);
    for (std::size_t k = 0; k < line_profile.count; ++k) {
      const State& e = line_profile.ends[k];
      p.push(line_profile.segments[k].duration, line_profile.segments[k].jerk * dir[i],
             {s0.position + dir[i] * (e.position - x0), dir[i] * e.velocity, dir[i] * e.acceleration});
    }
  }
  return true;
}

}  // namespace

Result calculate(const Input& in, Trajectory& traj, std::string* reason) {
  char problem[256];
  if (!validate(in, problem, sizeof problem)) {
    if (reason) *reason = problem;
    return in.dofs() > kMaxDofs ? Result::error_too_many_dofs : Result::error_invalid_input;
  }
  const std::size_t n = in.dofs();
  if (traj.dofs() != n) traj = Trajectory(n);
  const bool velocity_interface = in.control_interface == ControlInterface::velocity;

  // Step 1: every enabled DOF's time-optimal profile, minimum duration and blocked intervals.
  double t_sync = in.minimum_duration.value_or(0.0);
  for (std::size_t i = 0; i < n; ++i) {
    traj.blocked_intervals[i] = {};
    traj.min_durations[i] = 0.0;
    if (!in.enabled[i]) continue;
    const State s = state_of(in, i);
    const DofLimits l = limits_of(in, i);
    const bool ok = velocity_interface ? detail::time_optimal_velocity(s, in.target_velocity[i], l, traj.profiles[i])
                                       : detail::time_optimal_position(s, in.target_position[i], in.target_velocity[i],
                                                                       l, traj.profiles[i], traj.blocked_intervals[i]);
    if (!ok) {
      set_reason(reason, "no valid time-optimal profile", i);
      return Result::error_no_solution;
    }
    traj.min_durations[i] = traj.profiles[i].duration();
    t_sync = std::max(t_sync, traj.min_durations[i]);
  }

  if (in.synchronization == Synchronization::none) {
    traj.duration = t_sync;
    for (std::size_t i = 0; i < n; ++i) {
      if (!in.enabled[i]) hold_acceleration(state_of(in, i), t_sync, traj.profiles[i]);
    }
    return Result::working;
  }

  // The synchronization time: the smallest duration >= every minimum that no DOF blocks, where a
  // blocked duration worth probing (see worth_probing) is blocked only if Step 2 fails there.
  // Step 2 for DOF i at duration T, into `out`. Just past a blocked interval's begin, where no
  // member of T itself exists, the begin's member and a cruise for the rest
  // (fixed_time_position_past): fed back 0.21 s before the end of a 42 s motion, recalculated every
  // cycle, two DOFs' minima (isolated) lay 4.2e-12 s past the begin of the interval of a third,
  // slowed down to its slowest members, and the synchronization went to that interval's end, 83 s
  // (OtgGenerator seed 101 problem 297740).
  auto step2 = [&](std::size_t i, double T, Profile& out) {
    const State s = state_of(in, i);
    const DofLimits l = limits_of(in, i);
    if (velocity_interface) return detail::fixed_time_velocity(s, in.target_velocity[i], l, T, out);
    if (detail::fixed_time_position(s, in.target_position[i], in.target_velocity[i], l, T, out)) return true;
    const BlockedIntervals& b = traj.blocked_intervals[i];
    if (b.blocks(T)) return false;
    for (std::size_t k = 0; k < b.count; ++k) {
      const Interval& iv = b.intervals[k];
      if (iv.begin < T && T < iv.end &&
          detail::fixed_time_position_past(s, in.target_position[i], in.target_velocity[i], l, iv.begin, T, out)) {
        return true;
      }
    }
    return false;
  };
  auto step2_reaches = [&](std::size_t i, double T) {
    Profile probe;
    return step2(i, T, probe);
  };
  for (bool moved = true; moved;) {
    moved = false;
    for (std::size_t i = 0; i < n; ++i) {
      BlockedIntervals& b = traj.blocked_intervals[i];
      for (std::size_t k = 0; k < b.count; ++k) {
        const Interval iv = b.intervals[k];
        if (!(t_sync > iv.begin && t_sync < iv.end)) continue;
        // A duration within rounding of the begin is taken as reachable (BlockedIntervals::blocks),
        // but where the begin is the DOF's own minimum, Step 2 may not reach it: 2.8e-10 s past the
        // minimum of a DOF on its last arcs, `calculate` failed with error_synchronization. It is
        // probed, and left for the interval's end only where Step 2 fails.
        const bool within_rounding = !b.blocks(t_sync);
        // traj.profiles[i] is still the time-optimal profile (Step 2 has not run yet).
        if (within_rounding && (at_own_minimum(traj, i, t_sync) || step2_reaches(i, t_sync))) continue;
        if (!within_rounding && !velocity_interface &&
            worth_probing(iv, t_sync, traj.profiles[i], in.target_position[i]) && step2_reaches(i, t_sync)) {
          b.intervals[k].begin = t_sync;  // reported as known: blocked, if at all, only after t_sync
          continue;
        }
        t_sync = iv.end;
        moved = true;
      }
    }
  }

  bool trivial_line = false;
  traj.phase_synchronized = false;
  if (in.synchronization == Synchronization::phase && phase_synchronize(in, traj, t_sync, trivial_line)) {
    traj.phase_synchronized = true;
    for (std::size_t i = 0; i < n; ++i) {
      if (!in.enabled[i]) {
        hold_acceleration(state_of(in, i), traj.duration, traj.profiles[i]);
        continue;
      }
      // Each DOF's part of the line is a valid profile of the line's duration, within its own
      // limits: an interval said to block it begins there at the earliest (as a probe reports, above).
      BlockedIntervals& b = traj.blocked_intervals[i];
      for (std::size_t k = 0; k < b.count; ++k) {
        if (traj.duration > b.intervals[k].begin && traj.duration < b.intervals[k].end) {
          b.intervals[k].begin = traj.duration;
        }
      }
    }
    return Result::working;
  }

  // Step 2: every DOF that is faster than t_sync is slowed down to reach its target exactly then.
  traj.phase_synchronized = in.synchronization == Synchronization::phase && trivial_line;
  traj.duration = t_sync;
  for (std::size_t i = 0; i < n; ++i) {
    if (!in.enabled[i]) {
      hold_acceleration(state_of(in, i), t_sync, traj.profiles[i]);
      continue;
    }
    if (at_own_minimum(traj, i, t_sync)) continue;
    if (!step2(i, t_sync, traj.profiles[i])) {
      set_reason(reason, "no profile of the synchronized duration", i);
      return Result::error_synchronization;
    }
  }
  return Result::working;
}

Trajectory calculate(const Input& input) {
  Trajectory t(input.dofs());
  std::string reason;
  const Result r = calculate(input, t, &reason);
  if (is_error(r)) throw std::runtime_error(std::string(to_string(r)) + ": " + reason);
  return t;
}

}  // namespace reflexplan::otg
