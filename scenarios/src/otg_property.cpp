#include "reflexplan/scenarios/otg_property.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>

#include "reflexplan/otg/calculator.hpp"
#include "reflexplan/scenarios/otg_json.hpp"

namespace reflexplan::scenarios {

namespace {

std::string num(double x) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}

bool close(double a, double b, double rel) {
  return std::abs(a - b) <= rel * std::max(1.0, std::abs(b));
}

// The state of every DOF at time t of `traj` as the current state of a copy of `in`.
otg::Input state_at(const otg::Input& in, const otg::Trajectory& traj, double t) {
  otg::Input next = in;
  traj.at_time(t, next.current_position.data(), next.current_velocity.data(), next.current_acceleration.data());
  if (in.minimum_duration) next.minimum_duration = std::max(0.0, *in.minimum_duration - t);
  return next;
}

}  // namespace

std::string check_problem(const otg::Input& in, Random& random, const PropertyOptions& o) {
  otg::Trajectory traj(in.dofs());
  std::string reason;
  const otg::Result r = otg::calculate(in, traj, &reason);
  if (otg::is_error(r)) return std::string("[calculate] ") + otg::to_string(r) + ": " + reason;
  if (std::string e = check_trajectory(in, traj, o.check); !e.empty()) return "[valid] " + e;

  if (o.determinism) {
    otg::Trajectory again(in.dofs());
    otg::calculate(in, again);
    if (!bit_identical(traj, again)) return "[determinism] two calculations of the same input differ";
  }

  const double T = traj.duration;
  // Without synchronization, a DOF that has finished moves on at its target velocity and leaves
  // its target: consistency holds until the first DOF finishes.
  double horizon = T;
  if (in.synchronization == otg::Synchronization::none) {
    for (std::size_t i = 0; i < in.dofs(); ++i) {
      // (One already on its target with a target velocity leaves it at once.)
      const bool moves_on = traj.min_durations[i] > 0 || in.target_velocity[i] != 0.0;
      if (in.enabled[i] && moves_on) horizon = std::min(horizon, traj.min_durations[i]);
    }
  }
  const double t_floor = recalculation_time_floor(in, traj);  // conditioning of the finish instant
  for (int k = 0; k < o.consistency_points && horizon > 0; ++k) {
    const double t = random.uniform(0.0, horizon);
    const otg::Input mid = state_at(in, traj, t);
    otg::Trajectory rest(in.dofs());
    const otg::Result rr = otg::calculate(mid, rest, &reason);
    if (otg::is_error(rr)) {
      return "[consistency] calculate from the state at t=" + num(t) + " failed: " + otg::to_string(rr) + ": " + reason;
    }
    if (!close(rest.duration, T - t, o.check.time_tolerance) && !close(rest.duration + t, T, o.check.time_tolerance) &&
        std::abs(rest.duration + t - T) > t_floor) {
      return "[consistency] from the state at t=" + num(t) + " the duration is " + num(rest.duration) + ", expected " +
             num(T - t) + " (drift " + num(rest.duration + t - T) + ")";
    }
    if (std::string e = check_trajectory(mid, rest, o.check); !e.empty()) {
      return "[consistency] the trajectory from the state at t=" + num(t) + " is invalid: " + e;
    }
    if (o.strict_consistency) {
      // Only the time-optimal DOFs (those that set the duration) must follow the first trajectory:
      // their remainder is the unique optimum. Slowed-down DOFs may take another valid profile of
      // the same duration.
      const std::size_t n = in.dofs();
      std::vector<double> p0(n), v0(n), a0(n), p1(n), v1(n), a1(n);
      for (int s = 0; s <= 32; ++s) {
        const double tau = rest.duration * s / 32;
        traj.at_time(t + tau, p0.data(), v0.data(), a0.data());
        rest.at_time(tau, p1.data(), v1.data(), a1.data());
        for (std::size_t i = 0; i < n; ++i) {
          if (!in.enabled[i] || !close(traj.min_durations[i], T, o.check.time_tolerance)) continue;
          const double tol = o.check.evaluation_tolerance;
          // Plus the representational floor of a time t into the motion (as in check_trajectory):
          // an instant t is known to about eps·t, so positions to eps·V·t, velocities to eps·A·t
          // and accelerations to eps·J·t, which dominates for motions of days and more (a sample
          // next to a breakpoint of either trajectory); and the two ends differ by the drift the
          // duration check above admitted.
          const double V = std::max(in.max_velocity[i], -in.min_velocity_of(i));
          const double A = std::max(in.max_acceleration[i], -in.min_acceleration_of(i));
          const double dt = 4 * std::numeric_limits<double>::epsilon() * (t + tau) + std::abs(rest.duration + t - T);
          if (std::abs(p1[i] - p0[i]) > tol * std::max(1.0, std::abs(p0[i])) + V * dt ||
              std::abs(v1[i] - v0[i]) > tol * std::max(1.0, std::abs(v0[i])) + A * dt ||
              std::abs(a1[i] - a0[i]) > tol * std::max(1.0, std::abs(a0[i])) + in.max_jerk[i] * dt) {
            return "[strict-consistency] recalculated at t=" + num(t) + ", DOF " + std::to_string(i) +
                   " at t=" + num(t + tau) + " is (" + num(p1[i]) + ", " + num(v1[i]) + ", " + num(a1[i]) +
                   "), first trajectory (" + num(p0[i]) + ", " + num(v0[i]) + ", " + num(a0[i]) + ")";
          }
        }
      }
    }
  }

  if (o.mirror) {
    const otg::Input m = mirrored(in);
    otg::Trajectory mt(in.dofs());
    const otg::Result mr = otg::calculate(m, mt, &reason);
    if (otg::is_error(mr))
      return std::string("[mirror] mirrored problem failed: ") + otg::to_string(mr) + ": " + reason;
    if (!close(mt.duration, T, o.check.time_tolerance)) {
      return "[mirror] mirrored duration " + num(mt.duration) + ", original " + num(T);
    }
    for (std::size_t i = 0; i < in.dofs(); ++i) {
      if (!close(mt.min_durations[i], traj.min_durations[i], o.check.time_tolerance)) {
        return "[mirror] DOF " + std::to_string(i) + ": mirrored min_duration " + num(mt.min_durations[i]) +
               ", original " + num(traj.min_durations[i]);
      }
    }
  }

  if (o.reversal && in.control_interface == otg::ControlInterface::position) {
    for (std::size_t i = 0; i < in.dofs(); ++i) {
      const double vmin = in.min_velocity_of(i), vmax = in.max_velocity[i];
      const double v0 = in.current_velocity[i];
      if (!in.enabled[i] || in.current_acceleration[i] != 0.0 || v0 > vmax || v0 < vmin) continue;
      otg::Input rev(1);
      rev.current_position[0] = in.target_position[i];
      rev.current_velocity[0] = -in.target_velocity[i];
      rev.current_acceleration[0] = 0.0;
      rev.target_position[0] = in.current_position[i];
      rev.target_velocity[0] = -v0;
      rev.max_velocity[0] = -vmin;
      rev.max_acceleration[0] = in.max_acceleration[i];
      rev.max_jerk[0] = in.max_jerk[i];
      if (in.min_velocity) rev.min_velocity = std::vector<double>{-vmax};
      if (in.min_acceleration) rev.min_acceleration = std::vector<double>{in.min_acceleration_of(i)};
      otg::Trajectory rt(1);
      const otg::Result rr = otg::calculate(rev, rt, &reason);
      if (otg::is_error(rr)) {
        return "[reversal] DOF " + std::to_string(i) + ": time-reversed problem failed: " + otg::to_string(rr) + ": " +
               reason + " " + otg_input_line(rev);
      }
      // Two valid solutions can differ by what the limits' tolerance buys: a velocity up to
      // tol·max(1, |V|) beyond a limit V that the motion reaches shortens it by up to that fraction
      // of |V| (seed 28 problem 112367: a reversal between limits of 0.114 m/s, whose reversed
      // problem ends with an arc 4e-10 m/s past the limit, 1.7e-9 of the duration faster than the
      // forward's cruise on the limit). Likewise for the acceleration limits.
      const double md = traj.min_durations[i];
      const otg::Profile& forward = traj.profiles[i];
      const otg::Profile& backward = rt.profiles[0];
      auto gain = [&](double limit, auto&& reached) {
        const double tol = o.check.limit_tolerance * std::max(1.0, std::abs(limit));
        for (std::size_t k = 0; k < forward.count; ++k)
          if (reached(forward.ends[k], 1.0, limit, 2.0 * tol)) return tol / std::abs(limit);
        for (std::size_t k = 0; k < backward.count; ++k)
          if (reached(backward.ends[k], -1.0, limit, 2.0 * tol)) return tol / std::abs(limit);
        return 0.0;
      };
      // The reversed motion runs backwards: its velocities are negated, its accelerations are not.
      auto velocity_at = [](const otg::State& s, double sign, double limit, double tol) {
        return std::abs(sign * s.velocity - limit) <= tol;
      };
      auto acceleration_at = [](const otg::State& s, double, double limit, double tol) {
        return std::abs(s.acceleration - limit) <= tol;
      };
      // And both durations are known only to the time the motion takes to cross its positions'
      // rounding (a target velocity of 1.1e-8 m/s at 2.13 m, reached by a dip of 1.3e-12 m:
      // 1.8e-7 s, where both problems' exact members were 2.4e-8 s apart).
      const double allowed =
          std::max(position_resolution_time(forward), position_resolution_time(backward)) +
          o.check.time_tolerance * std::max(1.0, md) +
          md * (gain(vmax, velocity_at) + gain(vmin, velocity_at) + gain(in.max_acceleration[i], acceleration_at) +
                gain(in.min_acceleration_of(i), acceleration_at));
      if (!(std::abs(rt.min_durations[0] - md) <= allowed)) {
        return "[reversal] DOF " + std::to_string(i) + ": min_duration " + num(traj.min_durations[i]) +
               ", time-reversed problem " + num(rt.min_durations[0]) + " " + otg_input_line(rev);
      }
    }
  }

  if (o.step2_probe && in.synchronization != otg::Synchronization::none) {
    // One duration beyond the optimum, and one inside a blocked interval when there is one.
    double probes[2] = {T + random.uniform(0.0, 2.0) * std::max(T, 0.01), -1.0};
    for (std::size_t i = 0; i < in.dofs() && probes[1] < 0; ++i) {
      const otg::BlockedIntervals& b = traj.blocked_intervals[i];
      if (in.enabled[i] && b.count > 0 && b.intervals[0].end > T) {
        probes[1] = std::max(T, b.intervals[0].begin) +
                    random.uniform() * (b.intervals[0].end - std::max(T, b.intervals[0].begin));
      }
    }
    for (double probe : probes) {
      if (probe < 0) continue;
      otg::Input slow = in;
      slow.minimum_duration = std::max(probe, in.minimum_duration.value_or(0.0));
      otg::Trajectory st(in.dofs());
      const otg::Result sr = otg::calculate(slow, st, &reason);
      if (otg::is_error(sr)) {
        return "[step2] with minimum_duration " + num(*slow.minimum_duration) + ": " + otg::to_string(sr) + ": " +
               reason;
      }
      if (std::string e = check_trajectory(slow, st, o.check); !e.empty()) {
        return "[step2] with minimum_duration " + num(*slow.minimum_duration) + ": " + e;
      }
    }
  }
  return {};
}

std::string failure_line(const otg::Input& input, const std::string& failure) {
  std::string line = otg_input_line(input);
  line.pop_back();
  line += ",\"failure\":" + nlohmann::json(failure).dump() + "}";
  return line;
}

}  // namespace reflexplan::scenarios
