#include "reflexplan/scenarios/otg_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <limits>
#include <vector>

namespace reflexplan::scenarios {

namespace {

using LD = long double;

struct LState {
  LD p = 0, v = 0, a = 0;
};

LState advance(const LState& s, LD jerk, LD t) {
  return {s.p + t * (s.v + t * (s.a / 2 + t * jerk / 6)), s.v + t * (s.a + t * jerk / 2), s.a + t * jerk};
}

struct Point {
  LD t;      // from the profile start (s)
  LState s;  // state at t
  std::size_t segment;
};

std::string fmt(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string fmt(const char* format, ...) {
  char buffer[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buffer, sizeof buffer, format, args);
  va_end(args);
  return buffer;
}

double scale(double x) {
  return std::max(1.0, std::abs(x));
}

// Interior points of a segment where the velocity has an extremum (a = 0) or the position has one
// (v = 0); the caller adds the boundaries.
void interior_points(const LState& s, LD jerk, LD duration, LD offset, std::size_t k, std::vector<Point>& out) {
  LD roots[3];
  int n = 0;
  if (jerk != 0) roots[n++] = -s.a / jerk;  // a(τ) = 0
  // v(τ) = v + a τ + j τ²/2 = 0
  const LD qa = jerk / 2, qb = s.a, qc = s.v;
  if (qa != 0) {
    const LD disc = qb * qb - 4 * qa * qc;
    if (disc >= 0) {
      const LD sq = std::sqrt(disc);
      const LD q = -(qb + (qb >= 0 ? sq : -sq)) / 2;
      if (q != 0) {
        roots[n++] = q / qa;
        roots[n++] = qc / q;
      }
    }
  } else if (qb != 0) {
    roots[n++] = -qc / qb;
  }
  std::sort(roots, roots + n);
  for (int r = 0; r < n; ++r) {
    if (roots[r] > 0 && roots[r] < duration) out.push_back({offset + roots[r], advance(s, jerk, roots[r]), k});
  }
}

struct DofLimits {
  double vmax, vmin, amax, amin, jmax;
};

}  // namespace

double first_unblocked_duration(const otg::Input& in, const otg::Trajectory& traj, double lower, bool strict) {
  double t = lower;
  for (bool moved = true; moved;) {
    moved = false;
    for (std::size_t i = 0; i < traj.dofs(); ++i) {
      if (!in.enabled[i]) continue;
      const otg::BlockedIntervals& b = traj.blocked_intervals[i];
      for (std::size_t k = 0; k < b.count && k < b.intervals.size(); ++k) {
        // BlockedIntervals::blocks: a duration within rounding of a begin is not blocked.
        if ((strict || b.blocks(t)) && t > b.intervals[k].begin && t < b.intervals[k].end) {
          t = b.intervals[k].end;
          moved = true;
        }
      }
    }
  }
  return t;
}

bool inputs_collinear(const otg::Input& in, std::vector<double>* direction, double tolerance) {
  const std::size_t n = in.dofs();
  const bool velocity = in.control_interface == otg::ControlInterface::velocity;
  std::vector<std::vector<double>> vectors(4, std::vector<double>(n, 0.0));
  for (std::size_t i = 0; i < n; ++i) {
    if (!in.enabled[i]) continue;
    vectors[0][i] = velocity ? 0.0 : in.target_position[i] - in.current_position[i];
    vectors[1][i] = in.current_velocity[i];
    vectors[2][i] = in.current_acceleration[i];
    vectors[3][i] = in.target_velocity[i];
  }
  auto norm = [](const std::vector<double>& x) {
    double s = 0;
    for (double c : x) s += c * c;
    return std::sqrt(s);
  };
  std::size_t best = 0;
  double best_norm = 0.0;
  for (std::size_t k = 0; k < vectors.size(); ++k) {
    const double nk = norm(vectors[k]);
    if (nk > best_norm) best_norm = nk, best = k;
  }
  std::vector<double> d(n, 0.0);
  if (best_norm > 0) {
    for (std::size_t i = 0; i < n; ++i) d[i] = vectors[best][i] / best_norm;
  }
  if (direction) *direction = d;
  for (const auto& x : vectors) {
    double lambda = 0;
    for (std::size_t i = 0; i < n; ++i) lambda += x[i] * d[i];
    double residual = 0;
    for (std::size_t i = 0; i < n; ++i) residual = std::max(residual, std::abs(x[i] - lambda * d[i]));
    if (residual > tolerance * std::max(1.0, norm(x))) return false;
  }
  return true;
}

std::string check_straight(const otg::Input& in, const otg::Trajectory& traj, int samples, double tolerance) {
  std::vector<double> d;
  inputs_collinear(in, &d, 1.0);
  const std::size_t n = in.dofs();
  std::vector<double> p(n), v(n), a(n), j(n);
  for (int k = 0; k <= samples; ++k) {
    const double t = traj.duration * k / std::max(1, samples);
    traj.at_time(t, p.data(), v.data(), a.data(), j.data());
    double lambda = 0, size = 1.0;
    for (std::size_t i = 0; i < n; ++i) {
      if (!in.enabled[i]) continue;
      lambda += (p[i] - in.current_position[i]) * d[i];
      size = std::max({size, std::abs(p[i]), std::abs(in.current_position[i])});
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (!in.enabled[i]) continue;
      const double off = p[i] - in.current_position[i] - lambda * d[i];
      if (std::abs(off) > tolerance * size) {
        return fmt("path not straight: DOF %zu deviates by %.3g from the line at t=%.17g", i, off, t);
      }
    }
  }
  return {};
}

std::string check_trajectory(const otg::Input& in, const otg::Trajectory& traj, const CheckOptions& o) {
  const std::size_t n = in.dofs();
  if (traj.dofs() != n || traj.min_durations.size() != n || traj.blocked_intervals.size() != n) {
    return fmt("trajectory has %zu DOFs, input %zu", traj.dofs(), n);
  }
  if (!std::isfinite(traj.duration) || traj.duration < 0)
    return fmt("duration %.17g is not finite and >= 0", traj.duration);
  const bool velocity_interface = in.control_interface == otg::ControlInterface::velocity;
  const double dur = traj.duration;
  const double t_tol = o.time_tolerance * std::max(1.0, dur);
  double lower = in.minimum_duration.value_or(0.0);
  std::vector<std::vector<Point>> points(n);
  std::vector<LD> totals(n, 0);
  // Per DOF, the rounding floor of the segment representation (see "Target reached").
  std::vector<double> p_floors(n, 0.0), v_floors(n, 0.0), v_maxima(n, 0.0), a_maxima(n, 0.0);

  // Phase synchronization moves along one line with the tightest of the DOFs' jerk limits scaled
  // to the line, so a DOF brakes an out-of-limit state with that jerk, not its own: the Variant B
  // rules below use the effective jerk wherever calculate phase-synchronized the trajectory. (Judging
  // collinearity again here, more tightly than calculate's 1e-12, held a state fed back 2e-13 off its
  // line, and still synchronized along it, to its own jerk: seed 206 problem 161008 of the soak.)
  std::vector<double> brake_jerk(in.max_jerk);
  std::vector<double> line;
  const bool phase_line = in.synchronization == otg::Synchronization::phase && traj.phase_synchronized &&
                          inputs_collinear(in, &line, 1e-10);
  if (phase_line) {
    double line_jerk = INFINITY;
    for (std::size_t i = 0; i < n; ++i) {
      if (in.enabled[i] && line[i] != 0) line_jerk = std::min(line_jerk, in.max_jerk[i] / std::abs(line[i]));
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (in.enabled[i] && line[i] != 0) brake_jerk[i] = std::min(in.max_jerk[i], line_jerk * std::abs(line[i]));
    }
  }

  for (std::size_t i = 0; i < n; ++i) {
    const otg::Profile& prof = traj.profiles[i];
    const DofLimits l{in.max_velocity[i], in.min_velocity_of(i), in.max_acceleration[i], in.min_acceleration_of(i),
                      in.max_jerk[i]};
    const double md = traj.min_durations[i];
    if (!std::isfinite(md) || md < 0) return fmt("min_durations[%zu] = %.17g is not finite and >= 0", i, md);
    if (prof.start.position != in.current_position[i] || prof.start.velocity != in.current_velocity[i] ||
        prof.start.acceleration != in.current_acceleration[i]) {
      return fmt("DOF %zu: profile does not start at the current state", i);
    }
    if (prof.count > otg::Profile::kMaxSegments) return fmt("DOF %zu: %zu segments", i, prof.count);

    // Segment boundaries and interior extrema, integrated in long double.
    LState s{prof.start.position, prof.start.velocity, prof.start.acceleration};
    LD t = 0;
    std::vector<Point>& pts = points[i];
    pts.reserve(3 * prof.count + 2);
    for (std::size_t k = 0; k < prof.count; ++k) {
      const otg::Segment& seg = prof.segments[k];
      if (!std::isfinite(seg.duration) || seg.duration < 0 || !std::isfinite(seg.jerk)) {
        return fmt("DOF %zu segment %zu: duration %.17g, jerk %.17g", i, k, seg.duration, seg.jerk);
      }
      if (!in.enabled[i] && seg.jerk != 0) return fmt("disabled DOF %zu has jerk %.17g", i, seg.jerk);
      if (std::abs(seg.jerk) > l.jmax + o.limit_tolerance * scale(l.jmax)) {
        return fmt("DOF %zu segment %zu: jerk %.17g beyond max_jerk %.17g", i, k, seg.jerk, l.jmax);
      }
      pts.push_back({t, s, k});
      interior_points(s, seg.jerk, seg.duration, t, k, pts);
      s = advance(s, seg.jerk, seg.duration);
      t += seg.duration;
    }
    pts.push_back({t, s, prof.count});
    totals[i] = t;

    if (!in.enabled[i]) {
      if (md != 0) return fmt("disabled DOF %zu reports min_duration %.17g", i, md);
      if (static_cast<double>(t) > dur + t_tol) return fmt("disabled DOF %zu: profile longer than duration", i);
      continue;
    }
    lower = std::max(lower, md);

    // Synchronized end.
    if (in.synchronization == otg::Synchronization::none) {
      if (std::abs(static_cast<double>(t) - md) > o.time_tolerance * std::max(1.0, md)) {
        return fmt("DOF %zu: profile lasts %.17g s, min_duration %.17g s (synchronization none)", i,
                   static_cast<double>(t), md);
      }
    } else if (std::abs(static_cast<double>(t) - dur) > t_tol) {
      return fmt("DOF %zu: profile ends at %.17g s, not at the synchronized duration %.17g s", i,
                 static_cast<double>(t), dur);
    }
    if (md > dur + t_tol) return fmt("DOF %zu: min_duration %.17g exceeds duration %.17g", i, md, dur);

    // Target reached. Besides the tolerance relative to the target, the segments as
    // (duration, jerk) pairs cannot do better than the rounding of their own scale: an acceleration
    // A known to one ulp, held over a cruise of length T, moves the end by ~eps·A·T²/2; a velocity V
    // by ~eps·V·T. That representational floor is added (4 ulp of each term).
    LD p_max = 0, v_max = 0, a_max = 0;
    for (const Point& q : pts) {
      p_max = std::max(p_max, std::abs(q.s.p));
      v_max = std::max(v_max, std::abs(q.s.v));
      a_max = std::max(a_max, std::abs(q.s.a));
    }
    constexpr double kEps = std::numeric_limits<double>::epsilon();
    const double T_end = static_cast<double>(t);
    const double p_floor = 4 * kEps * static_cast<double>(p_max + v_max * T_end + a_max * T_end * T_end / 2);
    const double v_floor = 4 * kEps * static_cast<double>(v_max + a_max * T_end);
    p_floors[i] = p_floor;
    v_floors[i] = v_floor;
    v_maxima[i] = static_cast<double>(v_max);
    a_maxima[i] = static_cast<double>(a_max);
    const double pe = static_cast<double>(s.p), ve = static_cast<double>(s.v), ae = static_cast<double>(s.a);
    if (!velocity_interface &&
        std::abs(pe - in.target_position[i]) > o.position_tolerance * scale(in.target_position[i]) + p_floor) {
      return fmt("DOF %zu: final position %.17g, target %.17g (error %.3g)", i, pe, in.target_position[i],
                 pe - in.target_position[i]);
    }
    if (std::abs(ve - in.target_velocity[i]) > o.velocity_tolerance * scale(in.target_velocity[i]) + v_floor) {
      return fmt("DOF %zu: final velocity %.17g, target %.17g (error %.3g)", i, ve, in.target_velocity[i],
                 ve - in.target_velocity[i]);
    }
    if (std::abs(ae) > o.acceleration_tolerance) return fmt("DOF %zu: final acceleration %.3g, target 0", i, ae);

    // Limits. A state is safe when it is inside the limits and braking the acceleration to zero at
    // full jerk keeps the velocity inside; from a safe state on, the limits must hold. Before that
    // (Variant B) the velocity may only overshoot as far as is unavoidable, the acceleration must
    // return at full jerk, and nothing may leave the limits again once it has been brought inside.
    const double vtol_hi = o.limit_tolerance * scale(l.vmax) + v_floor,
                 vtol_lo = o.limit_tolerance * scale(l.vmin) + v_floor;
    const double atol_hi = o.limit_tolerance * scale(l.amax), atol_lo = o.limit_tolerance * scale(l.amin);
    const LD a0 = prof.start.acceleration, v0 = prof.start.velocity;
    const LD jb = brake_jerk[i];
    const LD v_peak_hi = std::max<LD>(l.vmax, v0 + (a0 > 0 ? a0 * a0 / (2 * jb) : 0)) + vtol_hi;
    const LD v_peak_lo = std::min<LD>(l.vmin, v0 - (a0 < 0 ? a0 * a0 / (2 * jb) : 0)) - vtol_lo;
    const LD a_peak_hi = std::max<LD>(l.amax, a0) + atol_hi, a_peak_lo = std::min<LD>(l.amin, a0) - atol_lo;
    bool safe = false;
    for (const Point& pt : pts) {
      const LState& q = pt.s;
      const bool v_in = q.v <= l.vmax + vtol_hi && q.v >= l.vmin - vtol_lo;
      const bool a_in = q.a <= l.amax + atol_hi && q.a >= l.amin - atol_lo;
      if (safe && !(v_in && a_in)) {
        return fmt("DOF %zu: limits left at t=%.17g (v=%.17g in [%.17g, %.17g], a=%.17g in [%.17g, %.17g])", i,
                   static_cast<double>(pt.t), static_cast<double>(q.v), l.vmin, l.vmax, static_cast<double>(q.a),
                   l.amin, l.amax);
      }
      if (q.v > v_peak_hi || q.v < v_peak_lo) {
        return fmt("DOF %zu: velocity %.17g at t=%.17g beyond the limits [%.17g, %.17g] more than unavoidable", i,
                   static_cast<double>(q.v), static_cast<double>(pt.t), l.vmin, l.vmax);
      }
      if (q.a > a_peak_hi || q.a < a_peak_lo) {
        return fmt("DOF %zu: acceleration %.17g at t=%.17g beyond the limits [%.17g, %.17g] more than unavoidable", i,
                   static_cast<double>(q.a), static_cast<double>(pt.t), l.amin, l.amax);
      }
      if (pt.segment < prof.count) {
        const double j = prof.segments[pt.segment].jerk;
        const double jt = o.limit_tolerance * scale(l.jmax);
        if ((q.a > l.amax + atol_hi && j > -brake_jerk[i] + jt) || (q.a < l.amin - atol_lo && j < brake_jerk[i] - jt)) {
          return fmt(
              "DOF %zu: acceleration %.17g outside its limits at t=%.17g returns with jerk %.17g, not at full jerk", i,
              static_cast<double>(q.a), static_cast<double>(pt.t), j);
        }
      }
      if (!safe && v_in && a_in) {
        const LD brake = q.a * std::abs(q.a) / (2 * jb);
        safe = q.v + brake <= l.vmax + vtol_hi && q.v + brake >= l.vmin - vtol_lo;
      }
    }

    // Blocked intervals: at most two, ordered, beyond the minimum.
    const otg::BlockedIntervals& b = traj.blocked_intervals[i];
    if (b.count > b.intervals.size()) return fmt("DOF %zu: %zu blocked intervals", i, b.count);
    for (std::size_t k = 0; k < b.count; ++k) {
      const otg::Interval& iv = b.intervals[k];
      if (!(std::isfinite(iv.begin) && std::isfinite(iv.end) && iv.begin <= iv.end &&
            iv.begin >= md - o.time_tolerance * std::max(1.0, md))) {
        return fmt("DOF %zu: blocked interval [%.17g, %.17g] invalid (min_duration %.17g)", i, iv.begin, iv.end, md);
      }
    }
  }

  // Criterion (i): time-optimal synchronization.
  if (o.check_time_optimal) {
    const double best = first_unblocked_duration(in, traj, lower);
    const double tol = o.time_tolerance * std::max(1.0, best);
    // Or the strict one, where rounding of a begin decided (first_unblocked_duration).
    const double strict = first_unblocked_duration(in, traj, lower, true);
    const bool neither = std::abs(dur - best) > tol && std::abs(dur - strict) > o.time_tolerance * scale(strict);
    switch (in.synchronization) {
      case otg::Synchronization::time:
        if (neither) {
          return fmt("duration %.17g is not the time-optimal synchronized duration %.17g", dur, best);
        }
        break;
      case otg::Synchronization::phase:
        if (dur < best - tol) return fmt("phase-synchronized duration %.17g beats the time-optimal %.17g", dur, best);
        if (!inputs_collinear(in, nullptr, 1e-6) && neither) {
          return fmt("phase synchronization not possible, but the duration %.17g is not the time-synchronized %.17g",
                     dur, best);
        }
        break;
      case otg::Synchronization::none:
        if (dur < lower - tol || (!in.minimum_duration && std::abs(dur - lower) > tol)) {
          return fmt("duration %.17g is not the longest minimum duration %.17g", dur, lower);
        }
        break;
    }
  }

  // Trajectory::at_time against the checker's integration: dense samples, every point above, and
  // one second after the end.
  std::vector<double> p(n), v(n), a(n), j(n);
  auto compare_at = [&](double t) -> std::string {
    traj.at_time(t, p.data(), v.data(), a.data(), j.data());
    for (std::size_t i = 0; i < n; ++i) {
      const otg::Profile& prof = traj.profiles[i];
      LState s{prof.start.position, prof.start.velocity, prof.start.acceleration};
      LD elapsed = 0;
      std::size_t k = 0;
      for (; k < prof.count && elapsed + prof.segments[k].duration < t; ++k) {
        s = advance(s, prof.segments[k].jerk, prof.segments[k].duration);
        elapsed += prof.segments[k].duration;
      }
      const LD jerk = k < prof.count ? prof.segments[k].jerk : 0;
      const LState e = advance(s, jerk, std::max<LD>(0, t - elapsed));
      const double ep = static_cast<double>(e.p), ev = static_cast<double>(e.v), ea = static_cast<double>(e.a);
      const double tol = o.evaluation_tolerance * std::max(1.0, t);
      // Past the profile's end the segments' own rounding (an end acceleration of an ulp) keeps
      // acting in the integration while at_time holds the exact end state: the floor grows with t.
      double p_floor = p_floors[i], v_floor = v_floors[i];
      if (t > static_cast<double>(totals[i])) {
        constexpr double kEps = std::numeric_limits<double>::epsilon();
        p_floor += 4 * kEps * (v_maxima[i] * t + a_maxima[i] * t * t / 2);
        v_floor += 4 * kEps * a_maxima[i] * t;
      }
      if (std::abs(p[i] - ep) > tol * scale(ep) + p_floor || std::abs(v[i] - ev) > tol * scale(ev) + v_floor ||
          std::abs(a[i] - ea) > tol * scale(ea)) {
        return fmt("at_time(%.17g) DOF %zu gives (%.17g, %.17g, %.17g), the segments give (%.17g, %.17g, %.17g)", t, i,
                   p[i], v[i], a[i], ep, ev, ea);
      }
      if (in.enabled[i] && t <= static_cast<double>(totals[i])) {
        const DofLimits l{in.max_velocity[i], in.min_velocity_of(i), in.max_acceleration[i], in.min_acceleration_of(i),
                          in.max_jerk[i]};
        const double a0 = in.current_acceleration[i], v0 = in.current_velocity[i];
        const bool start_safe = v0 <= l.vmax && v0 >= l.vmin && a0 <= l.amax && a0 >= l.amin &&
                                v0 + a0 * std::abs(a0) / (2 * brake_jerk[i]) <= l.vmax &&
                                v0 + a0 * std::abs(a0) / (2 * brake_jerk[i]) >= l.vmin;
        if (start_safe &&
            (v[i] > l.vmax + o.limit_tolerance * scale(l.vmax) || v[i] < l.vmin - o.limit_tolerance * scale(l.vmin) ||
             a[i] > l.amax + o.limit_tolerance * scale(l.amax) || a[i] < l.amin - o.limit_tolerance * scale(l.amin))) {
          return fmt("at_time(%.17g) DOF %zu: v=%.17g a=%.17g outside the limits", t, i, v[i], a[i]);
        }
      }
    }
    return {};
  };
  for (int k = 0; k <= o.dense_samples; ++k) {
    const double t = o.dense_samples > 0 ? dur * k / o.dense_samples : dur;
    if (std::string e = compare_at(t); !e.empty()) return e;
  }
  if (o.dense_samples > 0) {
    for (std::size_t i = 0; i < n; ++i) {
      for (const Point& pt : points[i]) {
        if (std::string e = compare_at(static_cast<double>(pt.t)); !e.empty()) return e;
      }
    }
  }
  // After the end: constant target velocity, zero acceleration.
  const double after = dur + 1.0;
  traj.at_time(after, p.data(), v.data(), a.data(), j.data());
  for (std::size_t i = 0; i < n; ++i) {
    if (!in.enabled[i]) continue;
    const double vf = in.target_velocity[i];
    if (std::abs(v[i] - vf) > 2 * o.velocity_tolerance * scale(vf) || std::abs(a[i]) > 2 * o.acceleration_tolerance) {
      return fmt("after the end, DOF %zu has v=%.17g a=%.17g, not the target velocity %.17g and zero acceleration", i,
                 v[i], a[i], vf);
    }
    if (!velocity_interface) {
      const double pf = in.target_position[i] + vf * (after - static_cast<double>(totals[i]));
      if (std::abs(p[i] - pf) >
          2 * o.position_tolerance * scale(pf) * (1.0 + after - static_cast<double>(totals[i])) + p_floors[i]) {
        return fmt("after the end, DOF %zu is at %.17g, expected %.17g", i, p[i], pf);
      }
    }
  }

  // Exact position extrema.
  for (std::size_t i = 0; i < n; ++i) {
    if (points[i].empty()) continue;
    LD lo = points[i][0].s.p, hi = lo;
    for (const Point& pt : points[i]) lo = std::min(lo, pt.s.p), hi = std::max(hi, pt.s.p);
    const otg::PositionExtrema e = traj.position_extrema(i);
    // Evaluation round-off grows with the magnitudes along the path: an absolute tolerance
    // relative to the largest |p| of the DOF.
    const double tol =
        o.position_tolerance * std::max(scale(static_cast<double>(lo)), scale(static_cast<double>(hi))) + p_floors[i];
    if (std::abs(e.max - static_cast<double>(hi)) > tol || std::abs(e.min - static_cast<double>(lo)) > tol) {
      return fmt("position_extrema(%zu) = [%.17g, %.17g], the segments give [%.17g, %.17g]", i, e.min, e.max,
                 static_cast<double>(lo), static_cast<double>(hi));
    }
    double jerk = 0;
    const otg::Profile& prof = traj.profiles[i];
    const double p_at_min = prof.at_time(e.t_min, &jerk).position, p_at_max = prof.at_time(e.t_max, &jerk).position;
    const double t_end = static_cast<double>(totals[i]) + t_tol;
    if (std::abs(p_at_min - e.min) > tol || std::abs(p_at_max - e.max) > tol || e.t_min < 0 || e.t_max < 0 ||
        e.t_min > t_end || e.t_max > t_end) {
      return fmt("position_extrema(%zu): the times %.17g / %.17g do not give the extrema", i, e.t_min, e.t_max);
    }
  }
  return {};
}

bool bit_identical(const otg::Trajectory& a, const otg::Trajectory& b) {
  auto same = [](double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0; };
  if (a.dofs() != b.dofs() || !same(a.duration, b.duration)) return false;
  for (std::size_t i = 0; i < a.dofs(); ++i) {
    if (!same(a.min_durations[i], b.min_durations[i])) return false;
    const auto &ba = a.blocked_intervals[i], &bb = b.blocked_intervals[i];
    if (ba.count != bb.count) return false;
    for (std::size_t k = 0; k < ba.count && k < ba.intervals.size(); ++k) {
      if (!same(ba.intervals[k].begin, bb.intervals[k].begin) || !same(ba.intervals[k].end, bb.intervals[k].end))
        return false;
    }
    const auto &pa = a.profiles[i], &pb = b.profiles[i];
    if (pa.count != pb.count || !same(pa.start.position, pb.start.position) ||
        !same(pa.start.velocity, pb.start.velocity) || !same(pa.start.acceleration, pb.start.acceleration))
      return false;
    for (std::size_t k = 0; k < pa.count; ++k) {
      if (!same(pa.segments[k].duration, pb.segments[k].duration) || !same(pa.segments[k].jerk, pb.segments[k].jerk))
        return false;
    }
  }
  return true;
}

otg::Input mirrored(const otg::Input& in) {
  otg::Input m = in;
  const std::size_t n = in.dofs();
  for (std::size_t i = 0; i < n; ++i) {
    m.current_position[i] = -in.current_position[i];
    m.current_velocity[i] = -in.current_velocity[i];
    m.current_acceleration[i] = -in.current_acceleration[i];
    m.target_position[i] = -in.target_position[i];
    m.target_velocity[i] = -in.target_velocity[i];
  }
  if (in.min_velocity) {
    for (std::size_t i = 0; i < n; ++i) {
      m.max_velocity[i] = -(*in.min_velocity)[i];
      (*m.min_velocity)[i] = -in.max_velocity[i];
    }
  }
  if (in.min_acceleration) {
    for (std::size_t i = 0; i < n; ++i) {
      m.max_acceleration[i] = -(*in.min_acceleration)[i];
      (*m.min_acceleration)[i] = -in.max_acceleration[i];
    }
  }
  return m;
}

double position_resolution_time(const otg::Profile& p) {
  double v_peak = std::abs(p.start.velocity), magnitude = scale(p.start.position);
  for (std::size_t k = 0; k < p.count; ++k) {
    const otg::State& from = k ? p.ends[k - 1] : p.start;
    const otg::Segment& seg = p.segments[k];
    // The velocity extremum inside the segment, where the acceleration crosses zero.
    if (seg.jerk != 0.0) {
      const double t = -from.acceleration / seg.jerk;
      if (t > 0.0 && t < seg.duration) {
        v_peak = std::max(v_peak, std::abs(from.velocity - from.acceleration * from.acceleration / (2.0 * seg.jerk)));
      }
    }
    v_peak = std::max(v_peak, std::abs(p.ends[k].velocity));
    magnitude = std::max(magnitude, std::abs(p.ends[k].position));
  }
  return v_peak > 0.0 ? 4.0 * std::numeric_limits<double>::epsilon() * magnitude / v_peak : 0.0;
}

double recalculation_time_floor(const otg::Input& in, const otg::Trajectory& traj) {
  constexpr double eps = std::numeric_limits<double>::epsilon();
  const double T = traj.duration;
  double floor = 0.0;
  for (std::size_t i = 0; i < in.dofs(); ++i) {
    if (!in.enabled[i]) continue;
    const double V = std::max(in.max_velocity[i], -in.min_velocity_of(i));
    floor = std::max(floor, std::sqrt(8 * eps * V / in.max_jerk[i]));
    // The position term, for the DOFs that set the duration (their minimum or a blocked interval
    // ends there): the DOF's peak speed and largest position magnitude along its profile.
    bool sets_duration = std::abs(traj.min_durations[i] - T) <= 1e-9 * std::max(1.0, T);
    const otg::BlockedIntervals& blocked = traj.blocked_intervals[i];
    for (std::size_t k = 0; k < blocked.count; ++k) {
      sets_duration = sets_duration || std::abs(blocked.intervals[k].end - T) <= 1e-9 * std::max(1.0, T);
    }
    if (!sets_duration) continue;
    floor = std::max(floor, position_resolution_time(traj.profiles[i]));
  }
  return floor;
}

}  // namespace reflexplan::scenarios
