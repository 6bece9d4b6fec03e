// The single-DOF mathematics (seed ch. 4, 5 and appendix A).
//
// Method: enumerate the finite set of profile families, solve each family's equations by safeguarded
// root finding on one parameter, keep the valid solutions, take the fastest (Step 1); the remaining
// valid solutions bound the blocked intervals. Step 2 (a given duration) searches one-parameter
// families whose members all take exactly that duration and blends two members when no single
// family member hits the target: with linear dynamics and convex limits, a convex combination of
// two valid jerk functions is valid and reaches the convex combination of their end states.
//
// Families are written for the "up" direction only (the first jerk arc is positive); the "down"
// direction is the same problem mirrored (positions, velocities, accelerations and limits negated).

#include "dof_solver.hpp"
#include "polynomial.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <new>
#include <type_traits>
#include <utility>

namespace reflexplan::otg::detail {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---------------------------------------------------------------------------------------------
// Tolerances. Limits are checked to 1e-9 relative, final states as the issue demands.

double limit_tolerance(double limit) {
  return 1e-9 * std::max(1.0, std::abs(limit));
}

// ---------------------------------------------------------------------------------------------
// Mirroring.

DofLimits mirrored(const DofLimits& l, double d) {
  return d > 0 ? l : DofLimits{-l.vmin, -l.vmax, -l.amin, -l.amax, l.jerk};
}

State mirrored(const State& s, double d) {
  return {d * s.position, d * s.velocity, d * s.acceleration};
}

// Appends the segments of `m` (built in coordinates mirrored by d) to `dst` in original coordinates.
void append_mirrored(Profile& dst, const Profile& m, double d) {
  for (std::size_t k = 0; k < m.count; ++k)
    dst.push(m.segments[k].duration, d * m.segments[k].jerk, mirrored(m.ends[k], d));
}

// ---------------------------------------------------------------------------------------------
// Safeguarded root finding (seed appendix A): bracket sign changes on a grid, then Anderson–Björck
// regula falsi with bisection steps, bounded iteration count. Local minima of |f| without a sign
// change are searched for touching or close double roots.

template <class F>
double refine_root(F& f, double a, double b, double fa, double fb) {
  // Brent's method: inverse quadratic interpolation or secant steps while they shrink the bracket
  // fast enough, bisection otherwise; a NaN inside the bracket shrinks it towards the finite end.
  if (fa == 0.0) return a;
  if (fb == 0.0) return b;
  if (std::abs(fa) < std::abs(fb)) {
    std::swap(a, b);
    std::swap(fa, fb);
  }
  double c = a, fc = fa, d = b - a, e = d;
  for (int it = 0; it < 100; ++it) {
    if ((fb > 0) == (fc > 0)) {
      c = a;
      fc = fa;
      d = e = b - a;
    }
    if (std::abs(fc) < std::abs(fb)) {
      a = b;
      b = c;
      c = a;
      fa = fb;
      fb = fc;
      fc = fa;
    }
    const double tol = 2.0 * std::numeric_limits<double>::epsilon() * std::abs(b) + 1e-300;
    const double m = 0.5 * (c - b);
    if (std::abs(m) <= tol || fb == 0.0) return b;
    if (std::abs(e) >= tol && std::abs(fa) > std::abs(fb)) {
      double p, q;
      const double sr = fb / fa;
      if (a == c) {
        p = 2.0 * m * sr;
        q = 1.0 - sr;
      } else {
        const double qq = fa / fc, r = fb / fc;
        p = sr * (2.0 * m * qq * (qq - r) - (b - a) * (r - 1.0));
        q = (qq - 1.0) * (r - 1.0) * (sr - 1.0);
      }
      if (p > 0) {
        q = -q;
      } else {
        p = -p;
      }
      if (2.0 * p < std::min(3.0 * m * q - std::abs(tol * q), std::abs(e * q))) {
        e = d;
        d = p / q;
      } else {
        d = m;
        e = m;
      }
    } else {
      d = m;
      e = m;
    }
    a = b;
    fa = fb;
    b += std::abs(d) > tol ? d : (m > 0 ? tol : -tol);
    fb = f(b);
    if (std::isnan(fb)) {
      // Step into an undefined region: fall back to the midpoint of the last bracket.
      b = a + 0.5 * (c - a);
      fb = f(b);
      if (std::isnan(fb)) return std::abs(fa) < std::abs(fc) ? a : c;
      d = e = b - a;
    }
  }
  // Out of iterations (a residual that rounding makes a staircase, where the steps stall at the
  // minimum step: a velocity held for 7e4 s resolves to 1e-11): the best point seen, not the last
  // step, which can be a bisection's midpoint far off the root (seed 448 problem 194708: 6.2e-10
  // m/s off instead of 1.7e-13, and Step 2 found no profile).
  if (std::abs(fa) < std::abs(fb)) {
    b = a;
    fb = fa;
  }
  return std::abs(fc) < std::abs(fb) ? c : b;
}

// Golden-section search for the minimum of |f| on [a, b], whose ends have the sign `sign`; returns
// early at the first point of the opposite sign (a root pair is then bracketed on both sides).
template <class F>
double minimize_abs(F& f, double a, double b, bool positive) {
  const double g = 0.6180339887498949;
  double c = b - g * (b - a), d = a + g * (b - a);
  double fc = f(c), fd = f(d);
  for (int it = 0; it < 36; ++it) {
    if (!std::isnan(fc) && (fc > 0) != positive) return c;
    if (!std::isnan(fd) && (fd > 0) != positive) return d;
    if (!(std::abs(fc) < std::abs(fd))) {  // NaN-safe: prefer moving right when fc is NaN
      a = c;
      c = d;
      fc = fd;
      d = a + g * (b - a);
      fd = f(d);
    } else {
      b = d;
      d = c;
      fd = fc;
      c = b - g * (b - a);
      fc = f(c);
    }
  }
  return 0.5 * (a + b);
}

constexpr int kMaxRoots = 8;
constexpr int kGrid = 17;

// All roots of f on [lo, hi] that the grid reveals, into roots[]; returns their count.
template <class F>
int find_roots(F& f, double lo, double hi, double* roots) {
  if (!(hi >= lo) || !std::isfinite(lo) || !std::isfinite(hi)) return 0;
  int n = 0;
  auto add = [&](double x) {
    if (n < kMaxRoots) roots[n++] = x;
  };
  if (hi - lo <= 1e-300 * std::max(1.0, std::abs(lo))) {
    add(lo);
    return n;
  }
  std::array<double, kGrid> xs{}, fs{};
  for (int k = 0; k < kGrid; ++k) {
    xs[k] = k == kGrid - 1 ? hi : lo + (hi - lo) * k / (kGrid - 1);
    fs[k] = f(xs[k]);
  }
  for (int k = 0; k < kGrid; ++k) {
    if (fs[k] == 0.0) add(xs[k]);
  }
  for (int k = 0; k + 1 < kGrid; ++k) {
    const double fa = fs[k], fb = fs[k + 1];
    if (std::isnan(fa) && std::isnan(fb)) continue;
    if (std::isnan(fa) || std::isnan(fb)) {
      // A finite/NaN boundary: the root may sit right at the edge of the domain. Locate the edge.
      double a = xs[k], b = xs[k + 1];
      const bool a_finite = !std::isnan(fa);
      for (int it = 0; it < 80; ++it) {
        const double m = 0.5 * (a + b);
        if (m == a || m == b) break;
        const bool m_finite = !std::isnan(f(m));
        if (m_finite == a_finite) {
          a = m;
        } else {
          b = m;
        }
      }
      const double edge = a_finite ? a : b;
      const double fe = f(edge);
      add(edge);
      const double x_in = a_finite ? xs[k] : xs[k + 1], f_in = a_finite ? fa : fb;
      if (!std::isnan(fe) && fe != 0.0 && (fe > 0) != (f_in > 0)) {
        add(a_finite ? refine_root(f, x_in, edge, f_in, fe) : refine_root(f, edge, x_in, fe, f_in));
      }
      continue;
    }
    if (fa != 0.0 && fb != 0.0 && ((fa > 0) != (fb > 0))) add(refine_root(f, xs[k], xs[k + 1], fa, fb));
  }
  // A root on a grid point (a family's boundary member, e.g. the empty profile of a start at rest
  // relative to the target velocity on its target) gives its cells no sign to compare, and one more
  // root inside such a cell was missed: the sign is taken just inside it (seed 695 problem 189008,
  // the 0.68 s loop of a DOF at its target with vf = 5.3e-4 m/s, whose blocked interval [0, 0.68 s]
  // was then not reported and Step 2 was asked for a duration inside it).
  for (int k = 0; k < kGrid; ++k) {
    if (fs[k] != 0.0) continue;
    for (int nb : {k - 1, k + 1}) {
      if (nb < 0 || nb >= kGrid || std::isnan(fs[nb]) || fs[nb] == 0.0) continue;
      const double x_in = xs[k] + 1e-9 * (xs[nb] - xs[k]);
      const double f_in = f(x_in);
      if (std::isnan(f_in) || f_in == 0.0 || (f_in > 0) == (fs[nb] > 0)) continue;
      add(nb > k ? refine_root(f, x_in, xs[nb], f_in, fs[nb]) : refine_root(f, xs[nb], x_in, fs[nb], f_in));
    }
  }
  // A pair of roots inside the first or last cell: |f| smallest at the interval's end.
  for (int k : {0, kGrid - 1}) {
    const int nb = k == 0 ? 1 : kGrid - 2;
    if (std::isnan(fs[k]) || std::isnan(fs[nb]) || (fs[k] > 0) != (fs[nb] > 0)) continue;
    if (!(std::abs(fs[k]) < std::abs(fs[nb]))) continue;
    {
      // The parabola through the three grid points nearest to the end, on the end cell.
      const int n2 = k == 0 ? 2 : kGrid - 3;
      if (std::isnan(fs[n2])) continue;
      const double c2 = 0.5 * (fs[k] - 2.0 * fs[nb] + fs[n2]);
      const double b1 = fs[nb] - fs[k] - c2;
      const double t = c2 > 0.0 ? std::clamp(-b1 / (2.0 * c2), 0.0, 1.0) : 0.0;
      const double predicted = fs[k] + (b1 + c2 * t) * t;
      if ((predicted > 0) == (fs[k] > 0) && std::abs(predicted) > 0.05 * std::abs(fs[k])) continue;
    }
    const double x0 = std::min(xs[k], xs[nb]), x1 = std::max(xs[k], xs[nb]);
    const double xm = minimize_abs(f, x0, x1, fs[k] > 0);
    const double fx = f(xm);
    if (std::isnan(fx) || fx == 0.0 || (fx > 0) == (fs[k] > 0)) continue;
    add(refine_root(f, x0, xm, f(x0), fx));
    add(refine_root(f, xm, x1, fx, f(x1)));
  }
  // Close pairs of roots (or a touching root) between two grid points of equal sign.
  for (int k = 1; k + 1 < kGrid; ++k) {
    const double fm = fs[k];
    if (std::isnan(fm) || std::isnan(fs[k - 1]) || std::isnan(fs[k + 1])) continue;
    if (!(std::abs(fm) <= std::abs(fs[k - 1]) && std::abs(fm) <= std::abs(fs[k + 1]))) continue;
    if ((fm > 0) != (fs[k - 1] > 0) || (fm > 0) != (fs[k + 1] > 0)) continue;
    // Search only where the parabola through the three points comes close to zero or crosses it.
    {
      const double curvature = fs[k - 1] - 2.0 * fm + fs[k + 1];
      const double slope = 0.5 * (fs[k + 1] - fs[k - 1]);
      const double predicted = curvature != 0.0 ? fm - slope * slope / (2.0 * curvature) : fm;
      if ((predicted > 0) == (fm > 0) && std::abs(predicted) > 0.05 * std::abs(fm)) continue;
    }
    const double xm = minimize_abs(f, xs[k - 1], xs[k + 1], fm > 0);
    const double fx = f(xm);
    if (std::isnan(fx)) continue;
    if ((fx > 0) != (fm > 0) || fx == 0.0) {
      add(refine_root(f, xs[k - 1], xm, fs[k - 1], fx));
      add(refine_root(f, xm, xs[k + 1], fx, fs[k + 1]));
    } else {
      add(xm);  // a touching root or a near miss: validation decides
    }
  }
  // The ends of the interval (family boundaries) are candidates too, when the residual is nearly
  // zero there compared with its range.
  double range = 0.0;
  for (int k = 0; k < kGrid; ++k) {
    if (!std::isnan(fs[k])) range = std::max(range, std::abs(fs[k]));
  }
  if (!std::isnan(fs[0]) && std::abs(fs[0]) <= 1e-6 * range) add(lo);
  if (!std::isnan(fs[kGrid - 1]) && std::abs(fs[kGrid - 1]) <= 1e-6 * range) add(hi);
  return n;
}

// ---------------------------------------------------------------------------------------------
// Family domains: a parameter range narrowed by quadratic inequalities, computed exactly so that
// narrow valid ranges are not stepped over by the root-finding grid.

struct Domain {
  std::array<Interval, 4> parts{};
  int count = 0;

  static Domain of(double lo, double hi) {
    Domain d;
    if (hi >= lo) d.parts[d.count++] = {lo, hi};
    return d;
  }

  // Keeps the x with A x² + B x + C >= -slack, where slack absorbs rounding at the boundaries.
  void require(double A, double B, double C) {
    const double slack = 1e-12 * (std::abs(A) + std::abs(B) + std::abs(C));
    C += slack;
    // Roots of the quadratic (or line); the set is a union of at most two intervals.
    double r[2];
    int nr = 0;
    if (std::abs(A) <= 1e-14 * (std::abs(B) + std::abs(C))) {
      if (B != 0.0) r[nr++] = -C / B;
    } else {
      const double disc = B * B - 4.0 * A * C;
      if (disc >= 0.0) {
        const double q = -0.5 * (B + std::copysign(std::sqrt(disc), B));
        double x1 = q / A, x2 = q != 0.0 ? C / q : x1;
        if (x1 > x2) std::swap(x1, x2);
        r[nr++] = x1;
        r[nr++] = x2;
      }
    }
    auto value = [&](double x) { return (A * x + B) * x + C; };
    Domain out;
    for (int k = 0; k < count; ++k) {
      // Split the part at the roots and keep the pieces where the quadratic is non-negative.
      double cuts[4] = {parts[k].begin, 0, 0, parts[k].end};
      int nc = 1;
      for (int i = 0; i < nr; ++i) {
        if (r[i] > parts[k].begin && r[i] < parts[k].end) cuts[nc++] = r[i];
      }
      cuts[nc++] = parts[k].end;
      for (int i = 0; i + 1 < nc; ++i) {
        const double a = cuts[i], b = cuts[i + 1];
        if (value(0.5 * (a + b)) >= 0.0 || (a == b && value(a) >= 0.0)) {
          if (out.count > 0 && out.parts[out.count - 1].end == a) {
            out.parts[out.count - 1].end = b;
          } else if (out.count < 4) {
            out.parts[out.count++] = {a, b};
          }
        }
      }
    }
    *this = out;
  }
};

template <class F>
int find_roots(F& f, const Domain& domain, double* roots) {
  int n = 0;
  for (int k = 0; k < domain.count && n < kMaxRoots; ++k) {
    double part[kMaxRoots];
    const int m = find_roots(f, domain.parts[k].begin, domain.parts[k].end, part);
    for (int i = 0; i < m && n < kMaxRoots; ++i) roots[n++] = part[i];
  }
  return n;
}

// ---------------------------------------------------------------------------------------------
// Validation.

struct Target {
  double position;
  double velocity;
  bool check_position;
};

// The velocity where a segment from `s` passes zero acceleration strictly inside it (its velocity
// extremum), into `v`; false when it has none there.
bool interior_velocity_extremum(const State& s, const Segment& seg, double& v) {
  // Only an acceleration heading towards zero crosses it, at -a/j: inside when |a| < |j|·duration
  // (tested without the division, which is slow; most arcs that head there end on zero).
  const double a = s.acceleration, j = seg.jerk;
  if (!((a > 0.0 && j < 0.0) || (a < 0.0 && j > 0.0))) return false;
  if (!(std::abs(a) < std::abs(j) * seg.duration)) return false;
  v = integrate(s, seg.jerk, -a / j).velocity;
  return true;
}

// The largest acceleration and velocity magnitudes at a segment's ends, from `s` to `e`.
struct EndMagnitudes {
  double a, v;
  EndMagnitudes(const State& s, const State& e)
      : a(std::max(std::abs(s.acceleration), std::abs(e.acceleration))),
        v(std::max(std::abs(s.velocity), std::abs(e.velocity))) {}
};

// The scales a segment's stored end state is compared with, since rounding accumulates along a
// profile: the largest acceleration, velocity and position magnitudes passed so far (at least 1),
// and the time elapsed (s) to the end of the segment.
struct RoundingScales {
  double a = 1.0, v = 1.0, p = 1.0;
  double elapsed = 0.0;

  // Takes in the segment `seg` from `s`, which integrates to `e`.
  void add(const State& s, const Segment& seg, const State& e) {
    const double t = seg.duration;
    const auto [amag, vmag] = EndMagnitudes(s, e);
    const double jt = std::abs(seg.jerk) * t;
    a = std::max(std::max(a, amag), jt);
    v = std::max(std::max(v, vmag), std::max(amag * t, jt * t));
    p = std::max(std::max(std::max(p, std::abs(s.position)), std::abs(e.position)), std::max(vmag * t, amag * t * t));
    elapsed += t;
  }
  // Whether the stored end `stored` of a segment that integrates to `e` only corrects rounding. An
  // acceleration reached by an arc is known only to the rounding of the accelerations the arc passed
  // (eps·a): held until here, that moves the velocity by up to eps·a·elapsed, which no choice of
  // durations avoids (a plateau of 3e-6 m/s² reached from -7.8 m/s² and held for 1.4e5 s:
  // 9e-11 m/s). A hold's own scale has no jerk in it: with the jerk limit's J·t, an acceleration
  // error of 1e-7 m/s² passed after a hold of 1.5e8 s.
  bool admits(const State& e, const State& stored) const {
    const double v_error = std::abs(e.velocity - stored.velocity);
    return !(std::abs(e.acceleration - stored.acceleration) > 1e-12 * a ||
             (v_error > 1e-11 * v && v_error > 1e-11 * v + 8.0 * kEps * a * elapsed) ||
             std::abs(e.position - stored.position) > 1e-11 * p);
  }
};

// The scales through segment `last` of `p`, from its start.
RoundingScales rounding_scales(const Profile& p, std::size_t last) {
  RoundingScales scales;
  for (std::size_t k = 0; k <= last; ++k) {
    const State& s = k ? p.ends[k - 1] : p.start;
    scales.add(s, p.segments[k], integrate(s, p.segments[k].jerk, p.segments[k].duration));
  }
  return scales;
}

// Whether the end position of `p` is on `position`: within 1e-8 of the largest position magnitude
// along the profile (what doubles resolve), and no more than rounding of the profile's own scale
// (its span) and of the positions it passes (16 units in their last place), so that a near miss of
// a tiny motion is not taken for a solution. (It was 1e-12 of the positions: members of motions of
// 1e-11 m at metres ending 4.5e-12 m off were taken from some states of a motion and not from
// others, 0.3 ms faster.) What a start state carries from a longer motion before it is admitted for
// the velocity change alone (final_velocity_change). And never beyond the issue's 1e-8 of the target
// itself plus the rounding of the magnitudes passed: a long motion's span (1e-11 of 5e5 m) would
// otherwise admit a member 2e-6 off.
bool ends_on(double miss, double position, double magnitude, double span) {
  return !(miss > 1e-8 * std::max(1.0, magnitude) || miss > 1e-11 * span + 16.0 * kEps * magnitude + 1e-300 ||
           miss > target_accuracy(position, magnitude, span));
}

// True when `p` (already in original coordinates) stays within the limits from its first segment on
// and ends at the target. Segment durations must be finite and non-negative.
// With `on_target` given, the end position is not a condition of the result but reported there.
//
// Stored end states may only correct rounding of the integrated ones, relative to the scales the
// motion has had so far (RoundingScales), and the end position is judged by the magnitudes and the
// span the profile passes (ends_on). Every tolerance grows with those scales, so each is first
// checked at its smallest (unit scales, the start's and target's magnitude, no span): most profiles
// pass there, and the scales are only computed for one that does not.
bool valid_profile(const Profile& p, const Target& target, const DofLimits& l, bool* on_target = nullptr) {
  const double vtol_hi = limit_tolerance(l.vmax), vtol_lo = limit_tolerance(l.vmin);
  const double atol_hi = limit_tolerance(l.amax), atol_lo = limit_tolerance(l.amin);
  // A profile that starts after a brake may begin slightly outside the velocity limits, heading
  // back inside (the brake stops early so as not to overshoot the opposite limit). Until it is
  // inside, the velocity must only move towards the limits.
  State s = p.start;
  bool returning = s.velocity > l.vmax + vtol_hi || s.velocity < l.vmin - vtol_lo;
  double worst = s.velocity;
  auto velocity_ok = [&](double v) {
    if (v <= l.vmax + vtol_hi && v >= l.vmin - vtol_lo) {
      returning = false;
      return true;
    }
    if (!returning) return false;
    // Still outside on the side it started on, and no farther out than before.
    const bool toward = worst > l.vmax ? (v > l.vmax && v <= worst) : (v < l.vmin && v >= worst);
    worst = v;
    return toward;
  };
  if (s.acceleration > l.amax + atol_hi || s.acceleration < l.amin - atol_lo) return false;
  const double jerk_most = l.jerk * (1.0 + 1e-12);
  constexpr RoundingScales kUnitScales;
  RoundingScales scales;  // the profile's own, once a stored end is beyond rounding at unit scales
  bool scaled = false;
  for (std::size_t k = 0; k < p.count; ++k) {
    const Segment& seg = p.segments[k];
    if (!(seg.duration >= 0.0) || !std::isfinite(seg.duration)) return false;
    if (std::abs(seg.jerk) > jerk_most) return false;
    // Velocity extremum inside the segment, where the acceleration crosses zero.
    double v_extremum;
    if (interior_velocity_extremum(s, seg, v_extremum) && !velocity_ok(v_extremum)) return false;
    const State e = integrate(s, seg.jerk, seg.duration);
    const State& stored = p.ends[k];
    if (scaled) {
      scales.add(s, seg, e);
      if (!scales.admits(e, stored)) return false;
    } else if (!kUnitScales.admits(e, stored)) {
      scales = rounding_scales(p, k);
      scaled = true;
      if (!scales.admits(e, stored)) return false;
    }
    s = stored;
    if (!velocity_ok(s.velocity) || s.acceleration > l.amax + atol_hi || s.acceleration < l.amin - atol_lo) {
      return false;
    }
  }
  if (std::abs(s.acceleration) > 1e-10) return false;
  if (std::abs(s.velocity - target.velocity) > 1e-8 * std::max(1.0, std::abs(target.velocity))) return false;
  if (target.check_position || on_target) {
    const double miss = std::abs(s.position - target.position);
    double magnitude = std::max(std::abs(p.start.position), std::abs(target.position));
    bool hit = ends_on(miss, target.position, magnitude, 0.0);
    if (!hit) {
      // The magnitudes of the stored positions and the span of the displacement itself.
      double span = 0.0;
      for (std::size_t k = 0; k < p.count; ++k) {
        const State& from = k ? p.ends[k - 1] : p.start;
        const State e = integrate(from, p.segments[k].jerk, p.segments[k].duration);
        const double t = p.segments[k].duration;
        const auto [amag, vmag] = EndMagnitudes(from, e);
        magnitude = std::max(magnitude, std::abs(p.ends[k].position));
        span += vmag * t + amag * t * t;
      }
      hit = ends_on(miss, target.position, magnitude, span);
    }
    if (on_target) {
      *on_target = hit;
    } else if (!hit) {
      return false;
    }
  }
  return true;
}

// How far (m/s, >= 0) segments [first, p.count) of a valid profile take the velocity beyond the
// limits themselves and their rounding, within their tolerance (points beyond it, a start outside
// the limits on its way back, do not count): at the segments' ends and their interior extrema, as
// valid_profile checks. An end on a limit that is off by an ulp is not beyond it.
double velocity_excess(const Profile& p, std::size_t first, const DofLimits& l) {
  const double vtol_hi = limit_tolerance(l.vmax), vtol_lo = limit_tolerance(l.vmin);
  const double hi = l.vmax + 4.0 * kEps * std::abs(l.vmax), lo = l.vmin - 4.0 * kEps * std::abs(l.vmin);
  double beyond = 0.0;
  auto consider = [&](double v) {
    if (v <= l.vmax + vtol_hi && v >= l.vmin - vtol_lo) beyond = std::max(beyond, std::max(v - hi, lo - v));
  };
  for (std::size_t k = first; k < p.count; ++k) {
    double v_extremum;
    if (interior_velocity_extremum(k ? p.ends[k - 1] : p.start, p.segments[k], v_extremum)) consider(v_extremum);
    consider(p.ends[k].velocity);
  }
  return beyond;
}

// A velocity difference from a state fed back from a longer motion to a target it is meant to reach
// exactly (from v with acceleration a to vt): rounding when it is within 1e-12 of the velocities
// that motion can have had (the velocity limits, and what a full acceleration arc adds, e.g. the
// overshoot of a Variant B start at a limit), but never more than 1e-9 of the target (a tenth of
// the issue's accuracy), so that a small, real velocity change under a large acceleration limit and
// a small jerk is not taken for it — except for the rounding of those velocities themselves, 4·eps
// of them, where that is larger, up to 4e-9 of the target: a Variant B brake from amin = -265 m/s²
// at a jerk of 0.02 m/s³ (amin²/J = 3.5e6 m/s) swings through 1.8e6 m/s over hours, and its last
// arcs carry 1.6e-9 m/s of it, which a recalculation took for a change of 0.6 ms (soak seeds 287
// and 299).
//
// `relative` is that 1e-12, or a snap's tighter share of it (snaps_to_single_arc).
double past_velocity_rounding(double v, double vt, double a, const DofLimits& l, double relative = 1e-12) {
  const double past = std::max({l.vmax, -l.vmin, l.amax * l.amax / l.jerk, l.amin * l.amin / l.jerk});
  const double scale = std::abs(v) + std::abs(vt) + a * a / l.jerk + past;
  const double target = std::max(1.0, std::abs(vt));
  const double cap = std::max(1e-9 * target, std::min(4.0 * kEps * past, 4e-9 * target));
  return std::min(relative * scale, cap);
}
bool within_past_rounding(double difference, double v, double vt, double a, const DofLimits& l) {
  return std::abs(difference) <= past_velocity_rounding(v, vt, a, l);
}

// What a snap to the single arc takes for a past's rounding where the arc falls short of the target
// velocity: 256 units in the last place of the velocities the motion can have had (5.7e-14 of them
// instead of 1e-12), capped as above. There the change the difference really needs goes on with the
// arc for about difference / (2|a|) and comes back, so at a small acceleration a snap moves the
// finish instant by far more than rounding: a DOF at -vmax (-37.1 m/s) with 2.4e-6 m/s² inside its
// limits, target velocity -vmax, dips by 1.5e-10 m/s and returns over 0.30 ms; fed back 0.20 ms in,
// its difference, 5.5e-11 m/s (1,600 units of its velocity), was within 1e-12 of its velocities and
// snapped: 0.071 ms for the 0.107 ms left (soak seed 898 problem 110042; seeds 600 and 725 alike).
// Beyond the target velocity the whole 1e-12 stays: there the change is a reversal (twice
// sqrt(difference / J), 13 µs for 5e-13 m/s at 0.013 m/s³), and a last arc whose velocity was solved
// for its position (velocity_change_on_target, up to 1e-12 off) would be left from every state on
// it (the tiny motions' suite: 14 more of 60,000 with the snap's share on both sides).
constexpr double kSnapRelative = 256.0 * kEps;

// ---------------------------------------------------------------------------------------------
// Time-optimal velocity change (seed 7.3), up-normalized limits: from (v, a) with a within limits to
// (vt, 0). Appends its (at most three) segments to `p`; returns the duration. Also gives the position
// gained when `gain` is set.

struct VelocityChange {
  double t1, t2, t3;  // arc to the peak, plateau, arc back to zero
  double j1, peak, j3;
  double duration() const { return t1 + t2 + t3; }
};

// The velocity when a is brought to zero at once, from a2_J = a²/J: halving it is exact, so this is
// bit for bit v + a|a|/(2J).
[[gnu::always_inline]] inline double natural_velocity(double v, double a, double a2_J) {
  return v + (a < 0.0 ? -0.5 : 0.5) * a2_J;
}

// At vt = v_natural a change's durations depend on the square root of the difference: a difference
// at the level of rounding is snapped to the single arc that brings a to zero. Rounding of the
// state's own scale, or with `past_rounding` of its past's.
[[gnu::always_inline]] inline bool snaps_to_single_arc(double v, double a, double vt, const DofLimits& l,
                                                       bool past_rounding) {
  const double a2_J = a * a / l.jerk;
  const double difference = vt - natural_velocity(v, a, a2_J);
  if (!past_rounding) return std::abs(difference) <= 1e-14 * (std::abs(v) + std::abs(vt) + a2_J);
  // Short of the target velocity (the arc would have to go on): the snap's own share.
  const bool short_of_it = difference * a > 0.0;
  return std::abs(difference) <= past_velocity_rounding(v, vt, a, l, short_of_it ? kSnapRelative : 1e-12);
}

// The snapped change: the single arc that brings a to zero.
VelocityChange single_arc_change(double a, double J) {
  return {0.0, 0.0, std::abs(a) / J, a > 0 ? J : -J, 0.0, a > 0 ? -J : J};
}

// The change when it is not snapped.
[[gnu::always_inline]] inline VelocityChange velocity_change_unsnapped(double v, double a, double vt,
                                                                       const DofLimits& l) {
  const double J = l.jerk;
  const double v_natural = natural_velocity(v, a, a * a / J);
  VelocityChange c{};
  if (vt >= v_natural) {
    double peak = std::sqrt(std::max(0.0, J * (vt - v) + a * a / 2.0));
    if (peak > l.amax) {
      c = {
          (l.amax - a) / J, (vt - v - (2.0 * l.amax * l.amax - a * a) / (2.0 * J)) / l.amax, l.amax / J, J, l.amax, -J};
    } else {
      c = {(peak - a) / J, 0.0, peak / J, J, peak, -J};
    }
  } else {
    double peak = -std::sqrt(std::max(0.0, J * (v - vt) + a * a / 2.0));
    if (peak < l.amin) {
      c = {(a - l.amin) / J, (vt - v + (2.0 * l.amin * l.amin - a * a) / (2.0 * J)) / l.amin,
           -l.amin / J,      -J,
           l.amin,           J};
    } else {
      c = {(a - peak) / J, 0.0, -peak / J, -J, peak, J};
    }
  }
  c.t1 = std::max(c.t1, 0.0);
  c.t2 = std::max(c.t2, 0.0);
  c.t3 = std::max(c.t3, 0.0);
  return c;
}

VelocityChange velocity_change(double v, double a, double vt, const DofLimits& l, bool past_rounding = false) {
  if (snaps_to_single_arc(v, a, vt, l, past_rounding)) return single_arc_change(a, l.jerk);
  return velocity_change_unsnapped(v, a, vt, l);
}

// An arc of jerk j for t that is meant to end on the acceleration limit `limit`, where a plateau
// holds it (the families' and the velocity changes' plateaus, the brakes'): that end is kept
// exactly. The arc reaches the limit only to the rounding of the accelerations it passes (eps of
// the arc's range and of its start), many units in the last place of a small limit reached from a
// large one (0.0015 m/s² from 0.0119 m/s²: 19 units), and a plateau holding that error turns it into
// a velocity error (5.4e-13 m/s over 1.3e5 s; 6.5e-12 m/s over 5,400 s after a brake from
// 13.8 m/s²), which the tail's snap hides. A state fed back from the plateau, on the limit itself,
// then reaches the target velocity sooner or later and misses the target (by 2.7e-8 m at 97 m/s:
// soak seed 896; by 2e-8 m after the brake).
State arc_to(const State& s, double j, double t, double limit) {
  State e = integrate(s, j, t);
  if (t > 0.0) e.acceleration = limit;
  return e;
}

State apply(const State& s, const VelocityChange& c) {
  if (c.t2 > 0.0) return integrate(integrate(arc_to(s, c.j1, c.t1, c.peak), 0.0, c.t2), c.j3, c.t3);
  State r = integrate(s, c.j1, c.t1);  // most changes have no plateau
  return integrate(r, c.j3, c.t3);
}

// The time-optimal velocity change from a start to the target velocity, and where it ends, under
// both snapping rules (as velocity_change gives them): Step 1's direction bound takes the plain one,
// the remainder candidate the one snapped by the past's rounding first (final_velocity_change).
// They differ only where exactly one rule snaps; else it is computed once.
struct ChangeToTarget {
  VelocityChange plain, past;
  State plain_end, past_end;
  bool rules_differ;  // exactly one rule snaps
  ChangeToTarget(const State& s, double vf, const DofLimits& l) {
    const bool snap_plain = snaps_to_single_arc(s.velocity, s.acceleration, vf, l, false);
    const bool snap_past = snaps_to_single_arc(s.velocity, s.acceleration, vf, l, true);
    auto change = [&](bool snapped) {
      return snapped ? single_arc_change(s.acceleration, l.jerk)
                     : velocity_change_unsnapped(s.velocity, s.acceleration, vf, l);
    };
    plain = change(snap_plain);
    plain_end = apply(s, plain);
    rules_differ = snap_plain != snap_past;
    if (!rules_differ) {
      past = plain;
      past_end = plain_end;
    } else {
      past = change(snap_past);
      past_end = apply(s, past);
    }
  }
};

// Appends a velocity change that is meant to end at (vt, 0): that end state is kept exactly.
void push(Profile& p, const VelocityChange& c, double vt) {
  const std::size_t before = p.count;
  if (c.t2 > 0.0) {
    p.push(c.t1, c.j1, arc_to(p.end(), c.j1, c.t1, c.peak));  // the plateau holds the limit exactly
  } else {
    p.push(c.t1, c.j1);
  }
  p.push(c.t2, 0.0);
  p.push(c.t3, c.j3);
  if (p.count > before) p.snap_end({p.end().position, vt, 0.0});
}

// The last segment of a position profile ends at the target velocity with zero acceleration.
void snap_tail(Profile& p, double vf) {
  p.snap_end({p.end().position, vf, 0.0});
}

// ---------------------------------------------------------------------------------------------
// Variant B: bring a state that is, or will unavoidably be, outside the limits back inside, as fast
// as the jerk allows. Appends at most two segments; returns the state afterwards.

// Appends a hold of the acceleration of `q` for t2 (> 0) that is meant to end at velocity v_end and
// returns the state after it. The end velocity is kept exactly when the integrated one agrees to the
// rounding of the swing behind it: a brake from an acceleration far outside its limits at a small
// jerk passes velocities of 1e5 while the hold is meant to end next to a limit of 1e-2, where an
// error of 1e-9 from those magnitudes would already break the limit.
State push_hold(Profile& p, const State& q, double t2, double v_end) {
  State e = integrate(q, 0.0, t2);
  const double scale = std::abs(q.velocity) + std::abs(q.acceleration * t2) + std::abs(v_end);
  if (t2 > 0.0 && std::abs(e.velocity - v_end) <= 1e-12 * scale) e.velocity = v_end;
  p.push(t2, 0.0, e);
  return e;
}

// The limits a brake restores: the acceleration limits only (the velocity interface), or the
// velocity limits as well. With `velocity`, a state whose acceleration runs out beyond a velocity
// limit by no more than the tolerance the limits are held to counts as inside (see below); with
// `velocity_exact` it is braked: the retry for the rare state from which no unbraked profile is
// valid.
enum class BrakeFor { acceleration, velocity, velocity_exact };

State brake(const State& s0, const DofLimits& l, Profile& p, BrakeFor what) {
  const bool velocity_limits = what != BrakeFor::acceleration;
  const double J = l.jerk;
  const double v = s0.velocity, a = s0.acceleration;
  // Velocity when the acceleration is brought to zero with maximum jerk.
  const double v_zero = v + a * std::abs(a) / (2.0 * J);
  auto velocity_brake = [&](const State& s, double d) -> State {
    // Mirror so that the violation is above vmax: apply -J until v is back at vmax or the
    // acceleration reaches amin; then hold amin until v is back at vmax. Never undershoot vmin.
    const DofLimits m = mirrored(l, d);
    const double vm = d * s.velocity, am = d * s.acceleration;
    const double t_to_vmax = (am + std::sqrt(std::max(0.0, am * am + 2.0 * J * (vm - m.vmax)))) / J;
    // Latest switch to +J that still avoids undershooting vmin.
    const double t_to_vmin = (am + std::sqrt(std::max(0.0, am * am / 2.0 + J * (vm - m.vmin)))) / J;
    const double t_to_amin = (am - m.amin) / J;
    const double t1 = std::min(t_to_vmax, t_to_vmin);
    if (t_to_amin < t1) {
      // Ends exactly on amin (as arc_to; also from a start on it, t_to_amin = 0).
      State q = integrate(s, -d * J, std::max(t_to_amin, 0.0));
      q.acceleration = d * m.amin;
      const double vq = d * q.velocity;
      const double hold_to_vmax = (vq - m.vmax) / -m.amin;
      const double hold_to_vmin = (vq - m.vmin) / -m.amin - (-m.amin) / (2.0 * J);
      p.push(std::max(t_to_amin, 0.0), -d * J, q);
      const double t2 = std::max(0.0, std::min(hold_to_vmax, hold_to_vmin));
      const double v_end = hold_to_vmax <= hold_to_vmin ? m.vmax : m.vmin + m.amin * m.amin / (2.0 * J);
      return push_hold(p, q, t2, d * v_end);
    }
    p.push(std::max(t1, 0.0), -d * J);
    return integrate(s, -d * J, std::max(t1, 0.0));
  };
  auto acceleration_brake = [&](double d) -> State {
    // Mirrored so that a > amax: apply -J down to amax; if v is below vmin then, hold amax until it is
    // back (but not so long that v would overshoot vmax when a returns to zero).
    const DofLimits m = mirrored(l, d);
    const State sm = mirrored(s0, d);
    const double vz = sm.velocity + sm.acceleration * sm.acceleration / (2.0 * J);
    if (velocity_limits && vz > m.vmax) return velocity_brake(s0, d);
    // The arc ends exactly on amax (arc_to; a > amax, so t1 > 0).
    const double t1 = (sm.acceleration - m.amax) / J;
    const State q = arc_to(s0, -d * J, t1, d * m.amax);
    p.push(t1, -d * J, q);
    const double vq = d * q.velocity;
    if (velocity_limits && vq < m.vmin) {
      const double hold_to_vmin = (m.vmin - vq) / m.amax;
      const double hold_to_vmax = (m.vmax - vq) / m.amax - m.amax / (2.0 * J);
      const double t2 = std::max(0.0, std::min(hold_to_vmin, hold_to_vmax));
      const double v_end = hold_to_vmin <= hold_to_vmax ? m.vmin : m.vmax - m.amax * m.amax / (2.0 * J);
      return push_hold(p, q, t2, d * v_end);
    }
    return q;
  };
  if (a > l.amax) return acceleration_brake(+1.0);
  if (a < l.amin) return acceleration_brake(-1.0);
  if (!velocity_limits) return s0;
  // A state whose acceleration runs out exactly on a velocity limit (a point of a time-optimal
  // profile, e.g. fed back from the previous cycle) must not brake because of rounding in v_zero;
  // nor one that will pass the limit by no more than the tolerance the limits are held to: its
  // profiles are valid without a brake, and a brake would make a recalculation from a state on a
  // profile that ends on the limit (a 1.7 s remainder, 2.5e-11 beyond it) take 161 s. Nor one
  // already beyond it by less than that, a state on such a pass: braked back onto the limit, the
  // target its profile was about to reach can be behind every profile within the limits (a 20 µs
  // remainder took 33,058 s). The whole tolerance, as validation allows it: with half of it, a state
  // on a reversal to -vmax whose last arcs dip 6.2e-10 m/s past it (of a tolerance of 1e-9) was
  // braked onto the limit and took another reversal, 1.13 s instead of the 78 ms left. The exact
  // brake (BrakeFor::velocity_exact) is tried when no profile from the unbraked state is valid;
  // it has no allowance for rounding either (a state at -vmax whose acceleration runs out 1e-12 m/s
  // beyond it, within 1e-12 of v, was not braked by it, and no profile was found: seed 925).
  const double slack = what == BrakeFor::velocity ? 1.0 : 0.0;
  const double rounding = slack * 1e-12 * (std::abs(v) + a * a / (2.0 * J));
  const double beyond_hi = slack * limit_tolerance(l.vmax), beyond_lo = slack * limit_tolerance(l.vmin);
  const bool over = v > l.vmax + beyond_hi || (a > 0 && v_zero > l.vmax + std::max(rounding, beyond_hi));
  const bool under = v < l.vmin - beyond_lo || (a < 0 && v_zero < l.vmin - std::max(rounding, beyond_lo));
  // When both hold (above vmax but heading below vmin), the downward violation is the one to fight:
  // the velocity comes back below vmax by itself.
  if (under && (a < 0 || !over)) return velocity_brake(s0, -1.0);
  if (over) return velocity_brake(s0, +1.0);
  return s0;
}

// True when `start` is braked for its velocity limits only without the tolerance (see BrakeFor).
bool braked_only_exactly(const State& start, const DofLimits& l) {
  Profile tolerant, exact;
  tolerant.reset(start);
  exact.reset(start);
  brake(start, l, tolerant, BrakeFor::velocity);
  brake(start, l, exact, BrakeFor::velocity_exact);
  return tolerant.count == 0 && exact.count > 0;
}

// ---------------------------------------------------------------------------------------------
// Candidate bookkeeping.

// The brake (Variant B) segments that every Step 1 candidate begins with. They lead the output
// profile; each candidate's member is appended after them.
struct Prefix {
  std::size_t count;  // segments
  double duration;    // s, summed in the order Profile::duration() sums
};

// Storage for a Profile that is not cleared: a Profile is an aggregate (an implicit-lifetime type),
// so the byte array's storage holds one from its start, with indeterminate values until written.
// Clearing its 640 bytes took two `rep stos`, a twentieth of Step 1's time in every DOF; reset() and
// push() write what is read (segments [0, count)).
class UnclearedProfile {
 public:
  UnclearedProfile() = default;
  UnclearedProfile(const UnclearedProfile&) = delete;
  UnclearedProfile& operator=(const UnclearedProfile&) = delete;
  Profile& get() { return *std::launder(reinterpret_cast<Profile*>(bytes_)); }

 private:
  static_assert(std::is_aggregate_v<Profile> && std::is_trivially_copyable_v<Profile> &&
                std::is_trivially_destructible_v<Profile>);
  alignas(Profile) std::byte bytes_[sizeof(Profile)];
};

// The valid Step 1 solutions: the fastest profile, and every duration (for the blocked intervals).
struct Candidates {
  static constexpr int kMax = 48;
  explicit Candidates(Profile& out) : best(out), scratch(scratch_storage.get()) {}
  Candidates(const Candidates&) = delete;
  Candidates& operator=(const Candidates&) = delete;
  Profile& best;                // the caller's output (a Profile is large to clear and to copy)
  std::size_t best_prefix = 0;  // segments of `best` before its member (the brake)
  std::array<double, kMax> durations;
  int count = 0;
  int tails_solved = 0;  // members recorded with their tails solved for the position (tail_on_target)

 private:
  UnclearedProfile scratch_storage;

 public:
  Profile& scratch;  // the member being built (reused; reset before each use)
};

// Whether a valid candidate of `duration` with `segments` segments becomes the fastest. Candidates
// equally fast to rounding are the same optimum in different families (a cruise on the velocity
// limit, or a velocity dip of 1e-5 s whose position loss is below rounding): the one with fewer
// segments is kept, since a recalculation from its states can reproduce it (a dip's arcs hang on
// the square root of a velocity difference of 1e-11, resolved only to 1e-4 of itself). Of equally
// many segments, the one that stays within the limits themselves is kept: a reversal from +vmax to
// -vmax whose last arc dips 8e-12 m/s past -vmax (within the tolerance) is as fast as the velocity
// change with a cruise of 4e-6 s on -vmax, but from its states, on the limit, no member dips past
// it again, and a recalculation took 19 s instead of 2 s; the cruise is reproduced.
//
// Nor is a member faster only by what its excess over the limits buys, at most the duration times
// the excess over the smaller velocity limit: from a state cruising on -vmin 8.5e-5 s before a
// reversal, a member dipping 3.4e-10 m/s past -vmin (within the tolerance) was 2.9e-8 s faster than
// the cruise on the limit that the trajectory had taken from its start, where no member dips past
// it. The cruise is kept, and the dip is not a solution either (no blocked interval between both).
// Such near-equal pairs are told apart only within 1e-6 of the duration, where `member_excess`
// (the member's velocity_excess) is computed; elsewhere the faster candidate is taken.
enum class Pick { keep, take, take_dropping_best, drop };

template <class Excess>
Pick pick_candidate(const Candidates& found, double duration, std::size_t segments, const DofLimits& l,
                    Excess&& member_excess) {
  if (found.count == 0) return Pick::take;
  const double best = found.best.duration(), tie = std::max(1e-12 * std::max(1.0, best), 1e-9 * best);
  const double window = 1e-6 * best, speed = std::min(l.vmax, -l.vmin);
  if (duration < best - tie) {
    if (!(duration >= best - window)) return Pick::take;
    const double excess = member_excess();
    const bool bought = excess > 0.0 && best - duration <= best * excess / speed;
    return bought && velocity_excess(found.best, found.best_prefix, l) == 0.0 ? Pick::drop : Pick::take;
  }
  if (!(duration <= best + tie)) {
    if (!(duration <= best + window)) return Pick::keep;
    const double best_excess = velocity_excess(found.best, found.best_prefix, l);
    const bool bought = best_excess > 0.0 && duration - best <= duration * best_excess / speed;
    return bought && member_excess() == 0.0 ? Pick::take_dropping_best : Pick::keep;
  }
  if (segments != found.best.count) return segments < found.best.count ? Pick::take : Pick::keep;
  return member_excess() < velocity_excess(found.best, found.best_prefix, l) ? Pick::take : Pick::keep;
}

// ---- Step 1 families (up direction, mirrored coordinates) ----
// Each builds the main profile (after the brake) for one family member into `out` (mirrored
// coordinates, starting at `s`), or returns the position residual only when out == nullptr.

// The two-arc tail (-J, +J) from (v, a) ending at (vf, 0) with the bottom acceleration u >= amin.
// Returns false when it does not exist.
bool tail_down_up(double v, double a, double vf, const DofLimits& l, double& t_down, double& t_up) {
  const double J = l.jerk;
  const double u2 = (a * a + 2.0 * J * (v - vf)) / 2.0;
  if (u2 < 0.0) return false;
  const double u = -std::sqrt(u2);
  if (u < l.amin - limit_tolerance(l.amin)) return false;
  t_down = (a - u) / J;
  // On the boundary where the tail is a single +J arc, t_down is zero up to rounding: that of a
  // and u, and that of v - vf, which cancels when both are large (|δu| ≈ J·eps·(|v| + |vf|)/|u|).
  const double rounding = 1e-12 * (std::abs(a) + std::abs(u)) +
                          8.0 * kEps * J * (std::abs(v) + std::abs(vf)) / std::max(std::abs(u), 1e-300);
  if (t_down < 0.0 && t_down >= -rounding / J) t_down = 0.0;
  // From the acceleration actually reached (not from the rounded u), so that it ends at zero.
  t_up = std::max(0.0, t_down - a / J);
  return t_down >= 0.0;
}

// A duration that must be non-negative, computed with rounding: tiny negatives are zero, others NaN.
double non_negative(double t, double scale) {
  if (t >= 0.0) return t;
  return t >= -1e-12 * scale ? 0.0 : kNaN;
}

struct Step1Context {
  State s;        // start (mirrored, after the brake)
  double pf, vf;  // target (mirrored)
  DofLimits l;    // mirrored limits
};

// The first arc of ACC0, ACC0_ACC1 and Step 2's UDUD_HELD_PEAKS: +J from the start up to amax,
// ending on it (arc_to; none from a start at or above it).
struct RiseToAmax {
  double t1;
  State end;
  RiseToAmax(const State& s, const DofLimits& l)
      : t1(std::max(0.0, (l.amax - s.acceleration) / l.jerk)), end(arc_to(s, l.jerk, t1, l.amax)) {}
  explicit RiseToAmax(const Step1Context& c) : RiseToAmax(c.s, c.l) {}
};

// The member +J t1, [hold t2,] -J td, +J tu (NONE without the hold; ACC0 with it, t1 up to amax):
// its end position residual, and its segments into `out` when given.
double arcs_member(const Step1Context& c, double t1, bool hold, double t2, double td, double tu, Profile* out) {
  const double J = c.l.jerk;
  const State s1 = hold ? arc_to(c.s, J, t1, c.l.amax) : integrate(c.s, J, t1);
  const State e = integrate(integrate(hold ? integrate(s1, 0.0, t2) : s1, -J, td), J, tu);
  if (out) {
    out->push(t1, J, s1);
    if (hold) out->push(t2, 0.0);
    out->push(td, -J);
    out->push(tu, J);
    snap_tail(*out, c.vf);
  }
  return e.position - c.pf;
}

// Family NONE: +J t1, -J t35, +J t7.
double family_none(const Step1Context& c, double t1, Profile* out) {
  const State s1 = integrate(c.s, c.l.jerk, t1);
  double td, tu;
  if (!tail_down_up(s1.velocity, s1.acceleration, c.vf, c.l, td, tu)) return kNaN;
  return arcs_member(c, t1, false, 0.0, td, tu, out);
}

// Family ACC0: +J up to amax, plateau t2, -J, +J.
double family_acc0(const Step1Context& c, double t2, Profile* out) {
  const RiseToAmax rise(c);
  const State s2 = integrate(rise.end, 0.0, t2);
  double td, tu;
  if (!tail_down_up(s2.velocity, s2.acceleration, c.vf, c.l, td, tu)) return kNaN;
  return arcs_member(c, rise.t1, true, t2, td, tu, out);
}

// Family ACC1: +J t1, -J down to amin, plateau t6, +J to zero.
double family_acc1(const Step1Context& c, double t1, Profile* out) {
  const double J = c.l.jerk, amin = c.l.amin;
  const State s1 = integrate(c.s, J, t1);
  const double a1 = s1.acceleration;
  const double t35 = non_negative((a1 - amin) / J, (std::abs(a1) + std::abs(amin)) / J);
  const double t7 = -amin / J;
  const double t6 = non_negative((c.vf - s1.velocity - (a1 * a1 - 2.0 * amin * amin) / (2.0 * J)) / amin,
                                 (std::abs(c.vf) + std::abs(s1.velocity) + (a1 * a1 + amin * amin) / J) / -amin);
  if (std::isnan(t35) || std::isnan(t6)) return kNaN;
  const State s3 = arc_to(s1, -J, t35, amin);
  const State e = integrate(integrate(s3, 0.0, t6), J, t7);
  if (out) {
    out->push(t1, J);
    out->push(t35, -J, s3);
    out->push(t6, 0.0);
    out->push(t7, J);
    snap_tail(*out, c.vf);
  }
  return e.position - c.pf;
}

// Family ACC0_ACC1: +J to amax, plateau t2, -J to amin, plateau t6, +J to zero.
double family_acc0_acc1(const Step1Context& c, double t2, Profile* out) {
  const double J = c.l.jerk, amax = c.l.amax, amin = c.l.amin;
  const RiseToAmax rise(c);
  const State s2 = integrate(rise.end, 0.0, t2);
  const double t35 = (amax - amin) / J;
  const double t7 = -amin / J;
  const double t6 = non_negative((c.vf - s2.velocity - (amax * amax - 2.0 * amin * amin) / (2.0 * J)) / amin,
                                 (std::abs(c.vf) + std::abs(s2.velocity) + (amax * amax + amin * amin) / J) / -amin);
  if (std::isnan(t6)) return kNaN;
  const State s3 = arc_to(s2, -J, t35, amin);
  const State e = integrate(integrate(s3, 0.0, t6), J, t7);
  if (out) {
    out->push(rise.t1, J, rise.end);
    out->push(t2, 0.0);
    out->push(t35, -J, s3);
    out->push(t6, 0.0);
    out->push(t7, J);
    snap_tail(*out, c.vf);
  }
  return e.position - c.pf;
}

// VEL's member without its cruise: the velocity change to vmax, then the one from there to vf.
struct VelBoundary {
  VelocityChange up, down;
  State top;        // where `up` ends
  double residual;  // where `down` ends, relative to pf (m)
  // Whether VEL has a member: a cruise at vmax closes -residual >= 0, and from vmax down to vf >= 0
  // the motion goes on forward, so it must not start past the target already.
  bool has_cruise(const Step1Context& c) const { return residual <= 0.0 && !(c.vf >= 0.0 && top.position > c.pf); }
};

VelBoundary vel_boundary(const Step1Context& c) {
  const double vmax = c.l.vmax;
  VelBoundary b{
      velocity_change(c.s.velocity, c.s.acceleration, vmax, c.l), velocity_change(vmax, 0.0, c.vf, c.l), {}, 0.0};
  b.top = apply(c.s, b.up);
  b.residual = apply({b.top.position, vmax, 0.0}, b.down).position - c.pf;
  return b;
}

// Appends VEL's member (b.has_cruise(c)): the boundary with the cruise that closes its residual.
void push_vel(Profile& out, const Step1Context& c, const VelBoundary& b) {
  push(out, b.up, c.l.vmax);
  out.push(-b.residual / c.l.vmax, 0.0);
  push(out, b.down, c.vf);
}

// Family VEL (with or without acceleration plateaus): velocity change to vmax, cruise, velocity
// change to vf. Closed form.
bool family_vel(const Step1Context& c, Profile& out, double* cruise_distance = nullptr) {
  const VelBoundary b = vel_boundary(c);
  if (!b.has_cruise(c)) return false;
  if (cruise_distance) *cruise_distance = -b.residual;
  push_vel(out, c, b);
  return true;
}

// The step to take from a residual f with its slope and curvature: Halley's where the curvature is
// finite and the step's denominator positive (cubic convergence), else Newton's. One division
// either way, its operands selected first.
double halley_step(double f, double slope, double curvature) {
  const double denominator = 2.0 * slope * slope - f * curvature;
  const bool halley = std::isfinite(curvature) && denominator > 0.0;
  return (halley ? 2.0 * f * slope : f) / (halley ? denominator : slope);
}

// The rounding of a member's end position relative to the target: that of the positions themselves.
double end_rounding(const Step1Context& c) {
  return 2.0 * kEps * (std::abs(c.pf) + std::abs(c.s.position));
}

// The chain of a direction with one member, by its velocity peak. Every member of NONE, ACC0, ACC1
// and ACC0_ACC1 whose acceleration comes back to zero at its velocity peak vp is the time-optimal
// velocity change to (vp, 0) followed by the one from there to (vf, 0), vp in [max(v_natural, vf),
// vmax] (see DirectionBound::one_member); at vmax it is VEL's without the cruise. Its end E(vp) has
// the slope vp·(1/P1 + 1/P2) + (P1 + P2)/(2J), P1 and P2 the changes' peak accelerations (their
// limits where they hold one), and where the direction has one member E rises through the target
// once. So that member is the root of E(vp) = pf: Halley steps from vmax on E in closed form
// (PeakChainEnd), kept in a bracket, take 4.0 evaluations after the one at vmax in the `ruckig`
// family, and replace the families' searches there (the cruise's test, NONE's chain search, the
// fits with plateaus where NONE has no member; docs/otg.md, Speed, session 17). VEL's boundary is
// built from its velocity changes only where E(vmax) puts the target beyond it (session 18).

enum class PeakChain {
  member,  // the chain's member, built into `out` (not yet validated)
  cruise,  // VEL's member (as family_vel builds it) in `out`: the target lies beyond the chain's end
  other,   // next to its end, before the chain (a first arc that stays below zero acceleration,
           // from a0 < 0), or a member vp cannot place on the target: the families decide
};

// `residual_lo` is where the time-optimal change to vf ends relative to the target (in the direction's
// coordinates); the cruise's distance goes to `cruise` with PeakChain::cruise.
PeakChain peak_chain(const Step1Context& c, double near, double residual_lo, Profile& out, double& cruise) {
  const double J = c.l.jerk, a0 = c.s.acceleration;
  double lo = std::max(natural_velocity(c.s.velocity, a0, a0 * a0 / J), c.vf), hi = c.l.vmax;
  if (!(lo < hi)) return PeakChain::other;
  double vp = hi;
  // At vmax, VEL's boundary (in closed form): where the target lies beyond, VEL's member is it with
  // its cruise, decided and built as family_vel does.
  const PeakChainEnd end(c.s, c.pf, c.vf, c.l);
  PeakChainEnd::Point e = end.at(vp);
  if (!std::isfinite(e.residual)) return PeakChain::other;
  if (e.residual <= 0.0) {
    const VelBoundary vel = vel_boundary(c);
    if (vel.has_cruise(c)) {
      cruise = -vel.residual;
      out.reset(c.s);
      push_vel(out, c, vel);
      return PeakChain::cruise;
    }
    if (!std::isfinite(vel.residual) || vel.residual <= near) return PeakChain::other;
    e.residual = vel.residual;
  } else if (e.residual <= near) {
    return PeakChain::other;
  }
  // The chain begins with the time-optimal change to vf itself (the rise to vf alone, or the arc to
  // zero acceleration and the descent), except from a0 < 0 with vf below v_natural, where it begins
  // with NONE's member whose peak is zero: a target at or before its start is not on it.
  if (a0 < 0.0 && lo > c.vf) residual_lo = end.at(lo).residual;
  if (!(residual_lo < -near)) return PeakChain::other;
  const double exact = end_rounding(c);
  // Halley steps from vmax, kept in [lo, hi]. From a residual within 1e-6 of the positions, one
  // Halley step lands at their rounding (the error cubes; in the `ruckig` family, 99.5 % of such
  // steps end within 2 units in their last place): the member there is built at once and confirmed
  // by its own end, without evaluating E again (where it is not, the families decide).
  const double converging = 1e-6 * (1.0 + std::abs(c.pf) + std::abs(c.s.position));
  double vp_best = vp, best = std::abs(e.residual);
  bool stepped = false;  // to vp_best from a converging residual, unevaluated
  // Up to 64 iterations: next to lo, where E goes with the square root of vp - lo, the Halley steps
  // leave the bracket and are bisected, each halving the distance to lo (24 stopped a member 3.3e-9 m
  // short, 1.85e-9 s faster than the exact one, which its own states then took: soak seed 931).
  for (int it = 0; it < 64 && std::abs(e.residual) > exact; ++it) {
    (e.residual > 0.0 ? hi : lo) = vp;
    double next = vp - halley_step(e.residual, e.slope, e.curvature);
    // (A change of zero duration at vp, P = 0, gives no slope: bisected.)
    const bool bisected = !(next > lo && next < hi) || !std::isfinite(e.slope);
    if (bisected) next = 0.5 * (lo + hi);
    // Converged to what vp resolves (the residual's own rounding may stay above `exact`).
    if (next == vp || !(std::abs(next - vp) > 2.0 * kEps * std::abs(vp)) || !(hi - lo > 4.0 * kEps * std::abs(hi)))
      break;
    if (!bisected && std::abs(e.residual) <= converging) {
      vp_best = next;
      stepped = true;
      break;
    }
    vp = next;
    e = end.at(vp);
    if (std::abs(e.residual) < best) best = std::abs(e.residual), vp_best = vp;
  }
  out.reset(c.s);
  push(out, velocity_change(c.s.velocity, a0, vp_best, c.l), vp_best);
  push(out, velocity_change(vp_best, 0.0, c.vf, c.l), c.vf);
  // The member is taken where it ends within a tenth of the issue's accuracy of the target (and the
  // rounding of the positions). Beyond, vp cannot place the end: where the descent is a tiny change
  // at a large speed, E's slope is vp/P2 (1.8e5 s for a change of 3.2e-7 m/s at 84.7 m/s), and one
  // unit in the last place of vp moves the end by 2.6e-9 m: the families decide (seed 492 problem
  // 113801, a member 1.5e-8 m off after a brake at vmax and a reversal to vmin over 6,630 s).
  const double placed = stepped ? 8.0 * exact : 1e-9 * std::max(1.0, std::abs(c.pf)) + 8.0 * exact;
  return std::abs(out.end().position - c.pf) <= placed ? PeakChain::member : PeakChain::other;
}

// A velocity change whose end position is ill-conditioned in its end velocity: a small peak (or
// acceleration limit) at speed, where the end moves by about |vf|/|peak| per m/s of end velocity
// (1.6e5 s for a peak of 6.9e-5 m/s² at 22 m/s). A state fed back from such a tail carries a
// velocity error of some ten units in its last place from its past, and the change exact in the
// velocity then misses the target by up to the accuracy or beyond it (2.9e-8 m at 1.5 m), while the
// families' member, the same arcs ending on the target position, sits on their boundary and is found
// from some states and not from others. Recalculated every cycle, the minimum moved by 1e-9 s from
// state to state, and a DOF held to its isolated minimum took a loop (`OtgGenerator` seed 108
// problems 13745 and 154022 at 100 times the suite's size: 201 s and 212 s instead of the 1 s
// left). The same arcs solved for the position instead end off the target velocity by what the
// state's velocity carries; where that is a past's rounding (within_past_rounding), the change is on
// the target. Elsewhere the end is well-conditioned, and the velocity it would need is far beyond.
//
// Whether the arcs of `change` (ending at `e`) could end on the target so: the miss over the end's
// slope in the velocity (about |vf|/|peak| + the duration: a peak moved to end dv higher adds dv/|peak|
// to the arcs' time, at about vf) within the largest past's rounding (4e-9 of the target velocity).
// A cheap screen before the search, without a division.
[[gnu::always_inline]] inline bool may_end_on_target_by_its_velocity(double pf, double vf, const VelocityChange& change,
                                                                     const State& e) {
  // A single arc has no peak or plateau to move.
  if (!(change.t2 > 0.0 || change.t1 > 0.0) || change.peak == 0.0) return false;
  const double peak = std::abs(change.peak);
  return std::abs(e.position - pf) * peak <=
         8e-9 * std::max(1.0, std::abs(vf)) * (std::abs(vf) + peak * change.duration());
}

// The arcs of `change` with their one free parameter moved so that they end on pf (with zero
// acceleration): the plateau's length, else the peak. Into `out` where they end on the target with
// an integrated end velocity within a past's rounding of vf (kept at vf exactly).
[[gnu::noinline, gnu::cold]] bool velocity_change_on_target(const State& s, double pf, double vf, const DofLimits& l,
                                                            const VelocityChange& change, Profile& out) {
  const bool plateau = change.t2 > 0.0;
  const double j = change.j1, limit = j > 0.0 ? l.amax : l.amin;
  auto arcs = [&](double x) {
    VelocityChange c = change;
    if (plateau) {
      c.t2 = x;
    } else {
      c.peak = x;
      c.t1 = (x - s.acceleration) / j;
      c.t3 = x / j;
    }
    return c;
  };
  auto valid = [&](double x) {
    return plateau ? x >= 0.0 : (x - s.acceleration) / j >= 0.0 && x / j >= 0.0 && std::abs(x) <= std::abs(limit);
  };
  auto residual = [&](double x) { return apply(s, arcs(x)).position - pf; };
  // Secant steps from the change itself and a point 1e-6 of it away.
  double x0 = plateau ? change.t2 : change.peak, x1 = x0 * (1.0 + 1e-6);
  double f0 = residual(x0), f1 = residual(x1);
  const double target_scale = std::max(1.0, std::abs(pf));
  for (int it = 0; it < 8 && f1 != 0.0 && f1 != f0; ++it) {
    const double x2 = x1 - f1 * (x1 - x0) / (f1 - f0);
    if (!valid(x2) || x2 == x1) break;
    x0 = x1;
    f0 = f1;
    x1 = x2;
    f1 = residual(x1);
    if (std::abs(f1) <= 4.0 * kEps * target_scale) break;
  }
  if (!valid(x1) || !(std::abs(f1) <= 1e-9 * target_scale)) return false;
  const VelocityChange c = arcs(x1);
  Profile m;
  m.reset(s);
  if (plateau) {
    m.push(c.t1, c.j1, arc_to(s, c.j1, c.t1, c.peak));  // as apply(): the plateau holds the limit exactly
  } else {
    m.push(c.t1, c.j1);
  }
  m.push(c.t2, 0.0);
  m.push(c.t3, c.j3);
  const State end = m.end();
  if (!within_past_rounding(end.velocity - vf, s.velocity, vf, s.acceleration, l) ||
      !(std::abs(end.acceleration) <= 1e-12 * std::abs(limit))) {
    return false;
  }
  // Validated as integrated; kept ending exactly at the target velocity (as the velocity change is).
  if (!valid_profile(m, {pf, vf, true}, l)) return false;
  m.snap_end({end.position, vf, 0.0});
  out = m;
  return true;
}

// A family member whose end misses the target only by what its tail's conditioning makes of the
// velocity's rounding (above): an ACC0_ACC1 member of a 9 ms motion at 25 m/s whose last plateau,
// at an acceleration limit of 0.022 m/s², moves the end 1,145 s per m/s, its length solved from
// the velocity, ended 2.3e-12 m off the target, beyond the 2e-12 its span admits, and the minimum
// was a member 1.7e-8 s slower (`OtgGenerator` seed 113 problem 288146 at 100 times the suite's
// size: a phase-synchronized line left, from a state 1 ms in, for that slower member). Its last
// velocity change (a plateau or a peak, then the last arc) is solved for the position instead.
[[gnu::noinline, gnu::cold]] bool tail_on_target(const Profile& member, const Target& target, const DofLimits& l,
                                                 Profile& out) {
  const std::size_t n = member.count;
  if (n < 2 || !(std::abs(member.end().position - target.position) <= 1e-8 * std::max(1.0, std::abs(target.position))))
    return false;
  const Segment& last = member.segments[n - 1];
  const Segment& before = member.segments[n - 2];
  const std::size_t first = n - 2;  // where the last velocity change begins
  const State& s = first ? member.ends[first - 1] : member.start;
  VelocityChange change;
  if (before.jerk == 0.0) {
    change = {0.0, before.duration, last.duration, -last.jerk, s.acceleration, last.jerk};  // plateau, arc
  } else if (before.jerk == -last.jerk) {
    change = {before.duration, 0.0, last.duration, before.jerk, member.ends[first].acceleration, last.jerk};  // peak
  } else {
    return false;
  }
  Profile tail;
  if (last.jerk == 0.0 || change.peak == 0.0 ||
      !velocity_change_on_target(s, target.position, target.velocity, l, change, tail)) {
    return false;
  }
  out = member;
  out.count = first;
  for (std::size_t k = 0; k < tail.count; ++k) out.push(tail.segments[k].duration, tail.segments[k].jerk, tail.ends[k]);
  return valid_profile(out, target, l);
}

// Records a validated member (built in coordinates mirrored by d, after `prefix`) as a candidate: the
// profile in original coordinates (the brake prefix, then the member) is assembled only when it is the
// fastest so far.
void record_candidate(const Prefix& prefix, const Profile& member, double d, const DofLimits& l, Candidates& found) {
  double duration = prefix.duration;  // then summed on in the order Profile::duration() sums
  for (std::size_t k = 0; k < member.count; ++k) duration += member.segments[k].duration;
  const Pick pick = pick_candidate(found, duration, prefix.count + member.count, l,
                                   [&] { return velocity_excess(member, 0, mirrored(l, d)); });
  if (pick == Pick::drop) return;
  if (pick == Pick::take_dropping_best) {
    const double dropped = found.best.duration();
    found.count = static_cast<int>(
        std::remove(found.durations.begin(), found.durations.begin() + found.count, dropped) - found.durations.begin());
  }
  if (pick != Pick::keep) {
    found.best_prefix = prefix.count;
    found.best.count = prefix.count;  // the brake stays; only the segments in use are copied
    append_mirrored(found.best, member, d);
  }
  if (found.count < Candidates::kMax) found.durations[found.count++] = duration;
}

// A valid member off the target (in coordinates mirrored by d), recorded with its tail on the target
// where tail_on_target gives one.
[[gnu::noinline, gnu::cold]] void record_tail_on_target(const Prefix& prefix, const Profile& member, double d,
                                                        const Target& mirrored_target, const DofLimits& l,
                                                        Candidates& found) {
  Profile on_target;
  if (tail_on_target(member, mirrored_target, mirrored(l, d), on_target)) {
    record_candidate(prefix, on_target, d, l, found);
    ++found.tails_solved;
  }
}

// Turns a family member built in mirrored coordinates into a candidate when the part after the brake
// is valid; it is validated where it was built (mirroring negates, which is exact).
void add_candidate(const Prefix& prefix, const Profile& member, double d, const Target& target, const DofLimits& limits,
                   Candidates& found) {
  const Target mirrored_target{d * target.position, d * target.velocity, target.check_position};
  bool hit = true;
  if (!valid_profile(member, mirrored_target, mirrored(limits, d), target.check_position ? &hit : nullptr)) return;
  if (hit) {
    record_candidate(prefix, member, d, limits, found);
  } else {
    record_tail_on_target(prefix, member, d, mirrored_target, limits, found);
  }
}

// Builds the member at x, adds it as a candidate when valid; true when added.
template <class Family>
bool add_member(const Step1Context& c, double d, const Prefix& prefix, Family&& family, double x, const Target& target,
                const DofLimits& limits, Candidates& found) {
  Profile& m = found.scratch;
  m.reset(c.s);
  if (std::isnan(family(x, &m))) return false;
  const int before = found.count;
  add_candidate(prefix, m, d, target, limits, found);
  return found.count > before;
}

// Family NONE parametrized by the tail's bottom acceleration u instead of t1. Near the single-arc
// boundary (u -> 0) the position depends on t1 like a square root, so a root in t1 resolves the
// end position only to about sqrt(eps); in u the dependence is smooth. With C = J(v0 - vf) - a0²/2,
// the peak is a1² = u² - C (the branch of `a1_sign`), t1 = (a1 - a0)/J, then -J to u, +J to zero:
// the member's arcs (NoneArcs), its residual integrated from them (family_none_u) or in closed form
// (family_none_u_closed).
struct NoneArcs {
  double a1, u;       // the peak and the bottom acceleration (m/s²), merged where out of order by rounding
  double t1, td, tu;  // the arcs' durations (s)
};
// The member's arcs at u, or false when one would last less than zero (no member there).
bool none_arcs(const Step1Context& c, double u, double a1_sign, NoneArcs& arcs) {
  const double J = c.l.jerk, a0 = c.s.acceleration;
  const double C = NoneEndPosition::peak_offset(c.s.velocity, a0, c.vf, J);
  double a1 = a1_sign * std::sqrt(std::max(0.0, u * u - C));
  // Accelerations out of order by rounding are merged (members on the family's boundaries), so
  // that the arcs still chain a0 -> a1 -> u -> 0 exactly.
  const double rounding = 1e-12 * (std::abs(a0) + std::abs(a1) + std::abs(u));
  if (a1 < a0 && a1 >= a0 - rounding) a1 = a0;
  if (u > a1 && u <= a1 + rounding) u = a1;
  arcs = {a1, u, (a1 - a0) / J, (a1 - u) / J, -u / J};
  return arcs.t1 >= 0.0 && arcs.td >= 0.0 && arcs.tu >= 0.0;
}

double family_none_u(const Step1Context& c, double u, double a1_sign, Profile* out) {
  NoneArcs arcs;
  if (!none_arcs(c, u, a1_sign, arcs)) return kNaN;
  return arcs_member(c, arcs.t1, false, 0.0, arcs.td, arcs.tu, out);
}

// family_none_u's residual from the closed form (NoneEndPosition of the same start and target):
// what the polish iterates on, at a tenth of the cost of integrating the arcs.
double family_none_u_closed(const Step1Context& c, const NoneEndPosition& end, double u, double a1_sign) {
  NoneArcs arcs;
  if (!none_arcs(c, u, a1_sign, arcs)) return kNaN;
  const NoneEndPosition::Parts e = end.at(arcs.u);
  return e.A + arcs.a1 * e.B;
}

// Family ACC0 parametrized by the tail's bottom acceleration u instead of the plateau t2 (the same
// square-root conditioning near the single-arc tail): with a = the plateau acceleration, the plateau
// ends at v2 = vf + (2u² - a²)/(2J), then -J to u and +J to zero.
double family_acc0_u(const Step1Context& c, double u, Profile* out) {
  const double J = c.l.jerk;
  const RiseToAmax rise(c);
  const double a = rise.end.acceleration;
  if (!(a > 0.0)) return kNaN;
  const double v2 = c.vf + (2.0 * u * u - a * a) / (2.0 * J);
  const double t2 = (v2 - rise.end.velocity) / a, td = (a - u) / J, tu = -u / J;
  if (!(t2 >= 0.0 && td >= 0.0 && tu >= 0.0)) return kNaN;
  return arcs_member(c, rise.t1, true, t2, td, tu, out);
}

// Secant iterations on g(u) from the tail's u of a member found in the family's own parameter;
// true when the polished member was valid and added.
template <class G, class Build>
bool polish_tail(const Step1Context& c, double u0, G&& g, Build&& build, double d, const Prefix& prefix,
                 const Target& target, const DofLimits& limits, Candidates& found) {
  double u1 = u0 * (1.0 - 1e-7) - 1e-12 * std::abs(c.l.amin);
  double f0 = g(u0), f1 = g(u1);
  for (int it = 0; it < 20 && std::isfinite(f0) && std::isfinite(f1) && f1 != 0.0 && f1 != f0; ++it) {
    const double u2 = std::min(0.0, u1 - f1 * (u1 - u0) / (f1 - f0));
    u0 = u1, f0 = f1, u1 = u2, f1 = g(u1);
    if (u1 == u0) break;
  }
  return add_member(c, d, prefix, build, u1, target, limits, found);
}

// The tail's bottom acceleration u from (v, a), or NaN.
double tail_u(const Step1Context& c, double v, double a) {
  double td, tu;
  if (!tail_down_up(v, a, c.vf, c.l, td, tu)) return kNaN;
  return -tu * c.l.jerk;
}

template <class Family>
void solve_family(const Step1Context& c, double d, const Prefix& prefix, Family family, const Domain& domain,
                  const Target& target, const DofLimits& limits, Candidates& found) {
  auto residual = [&](double x) { return family(c, x, nullptr); };
  double roots[kMaxRoots];
  const int n = find_roots(residual, domain, roots);
  for (int r = 0; r < n; ++r) {
    Profile m;
    m.reset(c.s);
    if (std::isnan(family(c, roots[r], &m))) continue;
    const int before = found.count;
    add_candidate(prefix, m, d, target, limits, found);
    // Only near misses are worth polishing (others are rejected for their limits or are far off).
    if (found.count != before ||
        !(std::abs(m.end().position - c.pf) <= 1e-5 * (1.0 + std::abs(c.pf) + std::abs(c.s.position))))
      continue;
    // A member rejected (typically for its end position) next to the single-arc tail: polish it in u.
    const double J = c.l.jerk;
    if (family == &family_none) {
      const State s1 = integrate(c.s, J, roots[r]);
      const double sign = s1.acceleration >= 0.0 ? 1.0 : -1.0;
      const double u = tail_u(c, s1.velocity, s1.acceleration);
      if (std::isfinite(u))
        polish_tail(
            c, u, [&](double x) { return family_none_u(c, x, sign, nullptr); },
            [&](double x, Profile* out) { return family_none_u(c, x, sign, out); }, d, prefix, target, limits, found);
    } else if (family == &family_acc0) {
      const State s2 = integrate(RiseToAmax(c).end, 0.0, roots[r]);
      const double u = tail_u(c, s2.velocity, s2.acceleration);
      if (std::isfinite(u))
        polish_tail(
            c, u, [&](double x) { return family_acc0_u(c, x, nullptr); },
            [&](double x, Profile* out) { return family_acc0_u(c, x, out); }, d, prefix, target, limits, found);
    }
  }
}

// The first +J arc's t1 range, for the safeguarded search. After +J for t1:
// a1² + 2J v1 = a0² + 2J v0 + 4 a0 J t1 + 2 J² t1² = qa t1² + qb t1 + qc.
struct FirstArc {
  double qa, qb, qc, t1_max;
  explicit FirstArc(const Step1Context& c)
      : qa(2.0 * c.l.jerk * c.l.jerk),
        qb(4.0 * c.s.acceleration * c.l.jerk),
        qc(c.s.acceleration * c.s.acceleration + 2.0 * c.l.jerk * c.s.velocity),
        t1_max(std::max(0.0, (c.l.amax - c.s.acceleration) / c.l.jerk)) {}
};

// Where the first arc ends with a1 >= 0, the following -J arc passes a velocity peak
// v1 + a1²/(2J), which must not exceed vmax. Restricting the domain keeps the grid fine where
// solutions can be.
Domain peak_limited(const Step1Context& c) {
  const FirstArc q(c);
  const double t_zero = std::clamp(-c.s.acceleration / c.l.jerk, 0.0, q.t1_max);
  Domain below = Domain::of(0.0, t_zero);
  Domain above = Domain::of(t_zero, q.t1_max);
  above.require(-q.qa, -q.qb, 2.0 * c.l.jerk * c.l.vmax - q.qc);
  for (int k = 0; k < above.count && below.count < 4; ++k) below.parts[below.count++] = above.parts[k];
  return below;
}

// NONE in t1: the tail's bottom acceleration u, u² = (a1² + 2J(v1 - vf))/2, within [amin, 0].
Domain none_domain(const Step1Context& c) {
  const FirstArc q(c);
  const double J = c.l.jerk;
  Domain dom = peak_limited(c);
  dom.require(q.qa, q.qb, q.qc - 2.0 * J * c.vf);
  dom.require(-q.qa, -q.qb, 2.0 * c.l.amin * c.l.amin - (q.qc - 2.0 * J * c.vf));
  return dom;
}

// ---- Step 1 in closed form: each family's end position is a polynomial in its parameter ----

// A polished parameter and the residual there (NaN when the family is undefined at the start).
struct Polished {
  double x, f;
};

// Secant steps on the family's own residual g from the polynomial's root x0 within [lo, hi]: the
// coefficients carry rounding (and, for NONE, come from the product of both branches), the residual
// does not. A start whose residual is within `exact` (the rounding of the end position) is kept.
template <class G>
Polished polish_root(G&& g, double x0, double lo, double hi, double exact) {
  double x_best = x0, f_best = g(x0);
  if (std::isnan(f_best) || std::abs(f_best) <= exact) return {x0, f_best};
  const double width = std::max(hi - lo, 1e-300);
  double x_prev = x0, f_prev = f_best;
  double x = std::clamp(x0 + (x0 < 0.5 * (lo + hi) ? 1.0 : -1.0) * 1e-9 * width, lo, hi);
  for (int it = 0; it < 12; ++it) {
    const double f = g(x);
    if (std::isnan(f)) break;
    if (std::abs(f) < std::abs(f_best)) x_best = x, f_best = f;
    if (f == 0.0 || f == f_prev) break;
    const double next = std::clamp(x - f * (x - x_prev) / (f - f_prev), lo, hi);
    x_prev = x, f_prev = f;
    if (next == x) break;
    x = next;
  }
  return {x_best, f_best};
}

// The root of g between a and b where g(a) = fa and g(b) = fb differ in sign, until |g| <= exact:
// Newton steps from the secant point (`g_slope(x)` gives g and its slope there), the bracket
// narrowed by each, and its midpoint where a Newton step leaves it or the last one has not halved
// |g|.
template <class GSlope>
double bracketed_root(GSlope&& g_slope, double a, double b, double fa, double fb, double exact) {
  double x = (a * fb - b * fa) / (fb - fa), f_last = INFINITY;
  for (int it = 0; it < 100; ++it) {
    if (!(x > a && x < b)) x = 0.5 * (a + b);
    if (x == a || x == b) break;
    const auto [fx, slope] = g_slope(x);
    if (std::abs(fx) <= exact) return x;
    if ((fx > 0.0) == (fa > 0.0)) {
      a = x, fa = fx;
    } else {
      b = x, fb = fx;
    }
    const double newton = x - fx / slope;
    const bool progress = std::abs(fx) <= 0.5 * f_last;
    x = progress && newton > a && newton < b ? newton : 0.5 * (a + b);
    f_last = progress ? std::abs(fx) : INFINITY;
  }
  return std::abs(fa) < std::abs(fb) ? a : b;
}

// Family NONE's member where its direction has one member (DirectionBound::one_member): along the
// direction's chain the peak a1 rises from a0 to amax, and the end position crosses the target once.
// In u (u² = a1² + C) the chain runs on the branch a1 = -sqrt(u² - C) from u = -sqrt(a0² + C) up to
// u = -sqrt(C) while a1 < 0 (only from a0 < 0, with C >= 0), then on a1 = +sqrt(u² - C) down to the
// range's end u_lo; the other parts of both branches need t1 < 0. So the member is where the
// residual changes sign between those three points, found by bracketed steps to `exact`. Returns 1
// with the root in `root`, 0 when the residual keeps its sign (no member), -1 when a point is within
// `near` of the target or the range is empty: then the fit decides.
int none_root_on_chain(const NoneEndPosition& none_end, double a0, double u_lo, double near, double exact,
                       double& root) {
  const double C = none_end.C;
  // The residual A + a1·B on the branch a1 = branch·sqrt(q), and its slope in u: A' = -(2·vf/J + 3u²/J²),
  // B' = 2u/J², sqrt(q)' = u/sqrt(q). (g below gives the residual alone: taken from g_slope, the slope
  // stays computed, 1 % of all instructions at 7 DOF.)
  auto g_slope = [&](double u, double branch) {
    const NoneEndPosition::Parts e = none_end.at(u);
    const double root_q = std::sqrt(std::max(0.0, e.q)), u_iJ2 = u * none_end.iJ2;
    const double slope = -(none_end.two_vf_iJ + 3.0 * u * u_iJ2) + branch * (u / root_q * e.B + root_q * 2.0 * u_iJ2);
    return std::pair<double, double>{e.A + branch * root_q * e.B, slope};
  };
  auto g = [&](double u, double branch) {
    const NoneEndPosition::Parts e = none_end.at(u);
    return e.A + branch * std::sqrt(std::max(0.0, e.q)) * e.B;
  };
  const double a_start = std::max(a0, 0.0);  // where the branch a1 >= 0 begins
  const double u_turn = -std::sqrt(std::max(0.0, a_start * a_start + C));
  if (!(u_lo < u_turn)) return -1;
  const double f_turn = g(u_turn, 1.0), f_end = g(u_lo, 1.0);
  if (!(std::abs(f_turn) > near && std::abs(f_end) > near)) return -1;
  const bool on_plus = (f_turn > 0.0) != (f_end > 0.0);
  bool on_minus = false;
  double u_start = 0.0, f_start = 0.0;
  if (a0 < 0.0 && C >= 0.0) {
    u_start = std::max(u_lo, -std::sqrt(a0 * a0 + C));
    if (u_start < u_turn) {
      f_start = g(u_start, -1.0);
      if (!(std::abs(f_start) > near)) return -1;
      on_minus = (f_start > 0.0) != (f_turn > 0.0);
    }
  }
  if (on_plus && on_minus) return -1;  // not monotone to rounding
  if (on_plus) {
    root = bracketed_root([&](double u) { return g_slope(u, 1.0); }, u_lo, u_turn, f_end, f_turn, exact);
  } else if (on_minus) {
    root = bracketed_root([&](double u) { return g_slope(u, -1.0); }, u_start, u_turn, f_start, f_turn, exact);
  } else {
    return 0;
  }
  return 1;
}

// A state on a profile's last arcs (a recalculation near the end of a motion) carries rounding that
// can put the exact member just outside the family (a duration of -1e-10): the members on the
// family's boundaries are candidates when they end next to the target (validation decides).
// With `ends` (the fitted end-position residuals at lo and hi and their rounding), the ends that are
// clearly off the target are not built.
template <class Family>
void add_boundary_members(const Step1Context& c, double d, const Prefix& prefix, Family&& family, double lo, double hi,
                          const Target& target, const DofLimits& limits, Candidates& found,
                          const double* ends = nullptr) {
  const double near = 1e-7 * (1.0 + std::abs(c.pf) + std::abs(c.s.position));
  for (int k = 0; k < 2; ++k) {
    const double x = k == 0 ? lo : hi;
    if (ends && std::abs(ends[k]) > 2.0 * near + ends[2]) continue;
    const double f = family(x, nullptr);
    if (std::abs(f) <= near) add_member(c, d, prefix, family, x, target, limits, found);
    if (hi == lo) break;
  }
}

// The parameters x in [lo, hi] where `raw` (the family's end-position residual continued beyond
// its validity, a polynomial of `degree` in x) vanishes; the interval is widened by rounding so
// that roots on the family's boundaries are kept. Into roots[], ascending; returns the count.
// With `ends` given, the fitted residuals at lo and hi go there (see fit_polynomial), all zero (nothing
// known: the ends are built) when the interval is a point or empty.
template <class Raw>
int polynomial_roots(Raw&& raw, int degree, double lo, double hi, double* roots, double* ends = nullptr) {
  const double mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
  if (!(hi >= lo) || half <= 1e-300 * std::max(1.0, std::abs(mid))) {
    if (ends) ends[0] = ends[1] = ends[2] = 0.0;
    if (!(hi >= lo)) return 0;
    roots[0] = mid;
    return 1;
  }
  Poly p;
  if (!fit_polynomial([&](double xi) { return raw(mid + half * xi); }, degree, p, ends)) return 0;
  // To 1e-12 of the interval: the family's residual polishes the rest.
  const int n = real_roots(p, -1.0 - 1e-9, 1.0 + 1e-9, roots, Poly::kMaxDegree, 1e-12);
  for (int k = 0; k < n; ++k) roots[k] = std::clamp(mid + half * roots[k], lo, hi);
  return n;
}

// polynomial_roots on [lo, hi], graded towards hi: a fit resolves `raw` only to the accuracy of its
// values relative to the largest of them (about 1e-8 for the product of NONE's branches, whose
// formal branch far from the solutions is evaluated from positions 1e9 times larger than itself),
// and the remainder of a motion (a member next to hi, where the family's accelerations vanish) can
// have residuals far below that: a 3e-5 m wiggle at u = -4.6e-4 on [-2.05, 0] has a product of 1e-9
// against values of 1 at u = -2. While the fitted value at hi is below 1e-3 of the largest value
// fitted, the part next to hi (1/64 of the interval) is fitted again on its own. The coarser fits' roots are
// kept as well: next to a family boundary a root that rounding misplaces can still polish into the
// valid member on the boundary, where the exact root of the product lies just outside the family.
// Ascending, at most kMaxGradedRoots.
constexpr int kMaxGradedRoots = 12;
template <class Raw>
int graded_polynomial_roots(Raw&& raw, int degree, double lo, double hi, double* roots) {
  int n = 0;
  for (int level = 0;; ++level) {
    double largest = 0.0;
    auto tracked = [&](double x) {
      const double f = raw(x);
      largest = std::max(largest, std::abs(f));
      return f;
    };
    double part[Poly::kMaxDegree], ends[3];
    const int m = polynomial_roots(tracked, degree, lo, hi, part, ends);
    for (int k = 0; k < m && n < kMaxGradedRoots; ++k) roots[n++] = part[k];
    const double split = hi - (hi - lo) / 64.0;
    // The fitted end value is accurate to far better than 1e-3 of the largest: where it is above
    // that, raw is resolved next to hi. (raw is not evaluated here: callers track its values.) An
    // interval too short to fit (nothing evaluated) is not graded.
    const bool resolved =
        level == 7 || largest == 0.0 || !(split > lo && split < hi) || std::abs(ends[1]) > 1e-3 * largest;
    if (resolved) break;
    lo = split;
  }
  poly_detail::sort_small(roots, n);
  return n;
}

// Solves one family: polynomial roots of `raw`, polished on `family`, validated and added.
template <class Raw, class Family>
void solve_polynomial(const Step1Context& c, double d, const Prefix& prefix, Raw&& raw, int degree, double lo,
                      double hi, Family&& family, const Target& target, const DofLimits& limits, Candidates& found) {
  double roots[Poly::kMaxDegree];
  double ends[3];
  const int n = polynomial_roots(raw, degree, lo, hi, roots, ends);
  auto g = [&](double x) { return family(x, nullptr); };
  for (int r = 0; r < n; ++r)
    add_member(c, d, prefix, family, polish_root(g, roots[r], lo, hi, end_rounding(c)).x, target, limits, found);
  add_boundary_members(c, d, prefix, family, lo, hi, target, limits, found, ends);
}

// A direction whose families cannot reach the target. Every member of the "up" families (first arc
// +J; past its last velocity peak, the time-optimal descent to its end velocity) keeps its velocity
// at or above that of the time-optimal velocity change from the start to its end velocity, extended
// there: until the member's peak its acceleration is at or above the change's, and two time-optimal
// descents keep their order. For a member ending at vf >= 0 (in the direction's coordinates) after
// T >= T_change, that puts its end at or beyond the change's end p_change: a target behind it has
// no member in that direction (for vf < 0, see below). The margin covers what validation lets a
// member get away with: its end velocity as integrated is vf only to the rounding allowed (dv,
// 1e-11 of the velocities per segment), and the time that buys (dv over an acceleration limit, or
// 2·sqrt(2·dv/J) where the change's duration hangs on a square root) moves its end back at up to
// the largest velocity (seed 12: 3.3e-11 m/s on a plateau at 2e-5 m/s² is 1.6 µs, 3.6e-5 m at
// 22 m/s); a velocity up to dv below the change's, for as long as the member runs without its
// cruise at vmax; limits exceeded by their tolerance; and the rounding of the positions. That alone
// excludes about a third of the directions of the issue's `ruckig` family; with the bounds for
// vf < 0 below, 46 %.
//
// The bound for both directions: the velocity change is computed once, in original coordinates (in a
// direction's coordinates it is the mirror image, bit for bit). It also says where a direction has
// at most one member (one_member), with the same margin.
class DirectionBound {
 public:
  DirectionBound(const State& s, double pf, double vf, const DofLimits& l, const ChangeToTarget& change)
      : s_(s), pf_(pf), vf_(vf), l_(l), T_(change.plain.duration()), p_change_(change.plain_end.position) {}

  bool excludes(double d) const {
    if (!(d * pf_ < d * p_change_)) return false;  // not behind at all (at most one direction is)
    const DofLimits m = mirrored(l_, d);
    const double vf = d * vf_, v0 = d * s_.velocity, a0 = d * s_.acceleration;
    // With vf < 0 a member may end behind p_change by what it runs backward after the change has
    // ended: its velocity stays at or above the change's, extended at vf, so up to T_change it is
    // ahead, and after it runs backward at no more than |vf|. That takes no longer than its three
    // arcs, a plateau at amax rising from vf towards zero and one at amin falling from zero to vf
    // (a cruise is at vmax > 0).
    // From a state that moves forward until its acceleration is back at zero (v and v_natural >= 0),
    // a member moves forward until its last descent passes zero velocity, and so does the change
    // (its velocity is below the member's): both are ahead of the start and of the change's zero
    // crossing then, so at or beyond max(p_start, p_change) until then. From there the member
    // runs backward on what is left of its descent, the time-optimal change from (0, a), a <= 0,
    // to vf, and no such change runs back farther than the one from (0, 0): with V = |vf|, J and
    // the acceleration limit A taken as 1, its length from acceleration -x is P³ - P·x² + x³/3,
    // P = sqrt(V + x²/2), without a plateau and falls with x (by x(P - x)²/(2P)), as it does with
    // the plateau at A (by x(A - x)²/(2A)).
    double ahead = d * p_change_;  // where every member ends, less `backward` and the margin
    double backward = 0.0;
    if (vf < 0.0) {
      const double v_natural = natural_velocity(v0, a0, a0 * a0 / m.jerk);
      if (v0 >= 0.0 && v_natural >= 0.0) {
        backward = -apply(State{0.0, 0.0, 0.0}, velocity_change(0.0, 0.0, vf, m)).position;
        ahead = std::max(ahead, d * s_.position);
      } else {
        backward = -vf * (3.0 * (m.amax - m.amin) / m.jerk + -vf / m.amax + -vf / -m.amin);
      }
    }
    return d * pf_ < ahead - (backward + margin(v0, a0, vf, m));
  }

  // Whether the direction has at most one member: where direction_has_one_member says so, and from
  // a state with a0 >= 0 (in the direction's coordinates) also where vf < 0 and v_natural < 0
  // when the target lies beyond the end of the member with the lowest velocity peak by more than
  // the margin. Each member's first arc ends at a >= a0 >= 0, so each has a velocity peak vp at zero
  // acceleration, vp in [max(v_natural, vf), vmax]: its rise is the time-optimal change to (vp, 0),
  // its descent the one from there to (vf, 0) (a cruise at vmax only adds). Their end E(vp) has the
  // slope vp·(1/P1 + 1/P2) + (P1 + P2)/(2J), P1 and P2 the changes' peak accelerations (the cruise
  // family's slope, see cruise_member, with no time left to cruise): positive for vp >= 0, and
  // increasing below, where both terms grow with vp. So E falls to its lowest value and then only
  // rises: a target beyond E at the lowest peak is reached once, on the rising side.
  bool one_member(double d) const {
    const DofLimits m = mirrored(l_, d);
    const double vf = d * vf_, v0 = d * s_.velocity, a0 = d * s_.acceleration, J = m.jerk;
    if (direction_has_one_member(v0, a0, vf, J)) return true;
    if (!(a0 >= 0.0)) return false;
    const double v_lowest = std::max(natural_velocity(v0, a0, a0 * a0 / J), vf);
    const State top = apply(State{d * s_.position, v0, a0}, velocity_change(v0, a0, v_lowest, m));
    const double e_lowest = apply(State{top.position, v_lowest, 0.0}, velocity_change(v_lowest, 0.0, vf, m)).position;
    return d * pf_ > e_lowest + margin(v0, a0, vf, m);
  }

 private:
  // What validation lets a member get away with and the rounding of the positions (class comment),
  // in the direction's coordinates.
  double margin(double v0, double a0, double vf, const DofLimits& m) const {
    const double T = T_;
    const double v_range = std::abs(v0) + std::abs(vf) + m.vmax - m.vmin;
    const double dv = 1e-9 * (1.0 + v_range);
    // (A margin, not a solution: reciprocals instead of five divisions.)
    const double ia = 1.0 / std::min(m.amax, -m.amin), iJ = 1.0 / m.jerk;
    const double time_gained =
        dv * ia + 2.0 * std::sqrt(2.0 * dv * iJ) + T * std::max(limit_tolerance(m.amax), limit_tolerance(m.amin)) * ia;
    const double t_without_cruise = 3.0 * (m.amax - m.amin) * iJ + (v_range + 1.0) * 2.0 * ia;
    const double rounding = 1e-6 * (1.0 + std::abs(pf_) + std::abs(s_.position) + (std::abs(v0) + std::abs(vf)) * T +
                                    (std::abs(a0) + m.amax - m.amin) * T * T);
    return v_range * time_gained + dv * t_without_cruise + rounding;
  }

  State s_;
  double pf_, vf_;
  DofLimits l_;
  double T_, p_change_;  // the velocity change's duration (s) and end position (m)
};

}  // namespace

bool direction_excluded(const State& s, double pf, double vf, const DofLimits& l, double d) {
  return DirectionBound(s, pf, vf, l, ChangeToTarget(s, vf, l)).excludes(d);
}

bool one_member_in_direction(const State& s, double pf, double vf, const DofLimits& l, double d) {
  return DirectionBound(s, pf, vf, l, ChangeToTarget(s, vf, l)).one_member(d);
}

namespace {

// (Called once; inlined by hand, as GCC did before it grew.)
[[gnu::always_inline]] inline void step1_polynomial(const Prefix& prefix, const State& s, double pf, double vf,
                                                    const DofLimits& l, const ChangeToTarget& change,
                                                    Candidates& found) {
  const Target target{pf, vf, true};
  const DirectionBound bound(s, pf, vf, l, change);
  for (double d : {+1.0, -1.0}) {
    if (bound.excludes(d)) continue;
    const Step1Context c{mirrored(s, d), d * pf, d * vf, mirrored(l, d)};
    // Where the direction has at most one member (DirectionBound::one_member), it is looked for on
    // the chain by velocity peak first (peak_chain), then in its families from the cheapest and most
    // often the solution; the first member found ends the direction.
    const bool unique = bound.one_member(d);
    const int direction_start = found.count;
    auto member_found = [&] { return unique && found.count > direction_start; };
    Profile& m = found.scratch;
    // VEL (closed form); true when its member was added, with the cruise's distance (m) in `cruise`.
    auto solve_vel = [&](double* cruise) {
      m.reset(c.s);
      const int before = found.count;
      if (family_vel(c, m, cruise)) add_candidate(prefix, m, d, target, l, found);
      return found.count > before;
    };
    if (unique) {
      // The member on the chain by its velocity peak (peak_chain); the families where it is not there.
      const double near = 1e-7 * (1.0 + std::abs(c.pf) + std::abs(c.s.position));
      double cruise = 0.0;
      const PeakChain chain = peak_chain(c, near, d * (change.plain_end.position - pf), m, cruise);
      if (chain != PeakChain::other) add_candidate(prefix, m, d, target, l, found);
      if (chain == PeakChain::member && member_found()) continue;
      // A cruise first: a member of any other family ends short of the cruise's start, so a cruise
      // well beyond the validation's tolerance leaves them none.
      if (chain == PeakChain::cruise) {
        if (member_found() && cruise > near) continue;
      } else if (solve_vel(&cruise) && cruise > near) {
        continue;
      }
    }
    const double J = c.l.jerk, a0 = c.s.acceleration, v0 = c.s.velocity, vfm = c.vf;
    struct Branch {
      double u, sign;
    };
    Branch other_branch[kMaxGradedRoots];
    int other_branches = 0;
    const double amax = c.l.amax, amin = c.l.amin;
    // Positions relative to the start, for the conditioning of the coefficients.
    const double dp = c.pf - c.s.position;
    const State start{0.0, v0, a0};
    const double t1_max = std::max(0.0, (amax - a0) / J);
    const State at_amax = integrate(start, J, t1_max);
    // The tail's +J arc from u < 0 to zero loses u²/(2J) of velocity, so its start vf + u²/(2J) <=
    // vmax bounds u from below, often far inside [amin, 0]; a short interval keeps the fitted
    // polynomials accurate where the solutions are.
    const double u_lowest =
        std::max(amin, -std::sqrt(std::max(0.0, 2.0 * J * (c.l.vmax - vfm))) * (1.0 + 1e-9) - 1e-300);
    auto solve_none = [&] {
      // NONE in the tail's bottom acceleration u ∈ [u_lowest, 0]: +J to the peak a1 = ±s, s² = u² - C,
      // -J to u, +J to zero; its end position A + s·B in closed form (NoneEndPosition).
      const NoneEndPosition none_end(v0, a0, vfm, dp, J);
      const double C = none_end.C;
      double largest_product = 0.0, largest_term = 0.0;
      auto raw = [&](double u) {
        // Both branches' residuals multiplied where s is real, A² + |q|·B² where it is imaginary.
        const NoneEndPosition::Parts e = none_end.at(u);
        double product, term;
        if (e.q >= 0.0) {
          const double sB = std::sqrt(e.q) * e.B, f_plus = e.A + sB, f_minus = e.A - sB;
          product = f_plus * f_minus;
          term = 0.5 * (f_plus * f_plus + f_minus * f_minus);
        } else {
          term = product = e.A * e.A - e.q * e.B * e.B;
        }
        largest_product = std::max(largest_product, std::abs(product));
        largest_term = std::max(largest_term, term);
        return product;
      };
      // The member without the first arc (t1 = 0, a boundary inside the u range).
      add_boundary_members(
          c, d, prefix, [&](double t, Profile* out) { return family_none(c, t, out); }, 0.0, 0.0, target, l, found);
      // A member has a real peak, a1² = u² - C >= 0, and one within the limits: |a1| <= amax, or
      // <= |a0| for a negative peak (t1 >= 0); the u range is narrowed to those. It reaches a little
      // into the imaginary peaks (u² < C): a member with a1 = 0 sits where the product changes sign
      // from the real to the imaginary side, which is then inside the range, not on its end, where
      // rounding would decide whether the sign change is seen.
      const double a1_most = std::max(amax + limit_tolerance(amax), std::abs(a0));
      const double u_hi = C > 0.0 ? -0.95 * std::sqrt(C) : 0.0;
      const double u_lo = std::max(u_lowest, -std::sqrt(std::max(0.0, a1_most * a1_most + C)) * (1.0 + 1e-9) - 1e-300);
      double roots[kMaxGradedRoots];
      bool continue_none = u_lo <= u_hi;
      other_branches = 0;
      int n = -1;
      if (continue_none && unique)
        n = none_root_on_chain(none_end, a0, u_lo, 1e-6 * (1.0 + std::abs(c.pf) + std::abs(c.s.position)),
                               end_rounding(c), roots[0]);
      const bool fitted = n < 0;
      if (fitted) n = continue_none ? graded_polynomial_roots(raw, 4, u_lo, u_hi, roots) : 0;
      // Near the target at rest relative to vf, the other branch is the formal path that undoes its
      // first arc (t1 < 0): it ends on target for every u and the product carries no information.
      if (continue_none && fitted && largest_product <= 1e-9 * largest_term) {
        solve_family(c, d, prefix, family_none, none_domain(c), target, l, found);
        continue_none = false;
      }
      for (int r = 0; r < n && continue_none; ++r) {
        const double u0 = roots[r];
        const NoneEndPosition::Parts e = none_end.at(u0);
        const double s0 = std::sqrt(std::max(0.0, e.q));
        for (double sign : {1.0, -1.0}) {
          // Only the branch on which A + s·B vanishes (both when s is about zero).
          if (s0 != 0.0 && std::abs(e.A + sign * s0 * e.B) > std::abs(e.A - sign * s0 * e.B)) continue;
          if (s0 == 0.0 && sign < 0.0) continue;
          auto family = [&](double u, Profile* out) { return family_none_u(c, u, sign, out); };
          // Polished on the closed form; the member is then built (and validated) from its arcs.
          auto closed = [&](double u) { return family_none_u_closed(c, none_end, u, sign); };
          const Polished in_u = polish_root(closed, u0, u_lowest, 0.0, end_rounding(c));
          if (std::isnan(in_u.f)) {
            // No member on this branch (a first arc of negative duration). Next to the target the
            // formal branch's residual (the displacement, 8.7e-6 m) can be smaller than the member's
            // at the fitted root (1e-4 m: the root of a product resolved to 1e-8 of its largest
            // values), so the other branch may hold the member: seed 113 problem 105446, a reversal
            // from -vmax to +vmax and back in 277 s, which then bounded no blocked interval, and
            // Step 2 found no profile inside it. Tried once the families are done, for durations
            // not found otherwise, and only where the other branch's residual is that small (else
            // the root is the formal branch's own and the other has none there).
            const double f_other = std::abs(e.A - sign * s0 * e.B);
            if (s0 != 0.0 && f_other <= 1e-6 * std::sqrt(largest_term) && other_branches < kMaxGradedRoots)
              other_branch[other_branches++] = {u0, -sign};
            continue;
          }
          const double u = in_u.x, f_u = std::abs(in_u.f);
          // Next to a1 = 0 the residual is not smooth in u: unless u resolved the end to rounding,
          // polish in t1 as well and keep the more accurate member first.
          const double t1_0 = non_negative((sign * s0 - a0) / J, (s0 + std::abs(a0)) / J);
          auto in_t1 = [&](double t, Profile* out) { return family_none(c, t, out); };
          double t = kNaN, f_t = kNaN;
          auto polish_in_t1 = [&] {
            if (!(t1_0 >= 0.0)) return;
            const Polished p =
                polish_root([&](double x) { return in_t1(x, nullptr); }, t1_0, 0.0, t1_max, end_rounding(c));
            t = p.x;
            f_t = std::abs(p.f);
          };
          if (!(f_u <= 1e-14 * (1.0 + std::abs(c.pf) + std::abs(c.s.position)))) polish_in_t1();
          if (f_t < f_u) {
            if (!add_member(c, d, prefix, in_t1, t, target, l, found))
              add_member(c, d, prefix, family, u, target, l, found);
          } else if (!add_member(c, d, prefix, family, u, target, l, found)) {
            // Resolved in u to rounding, yet invalid: next to a1 = 0 the residual's infinite slope in
            // u lets u drift off the member (1.8e-6 for a first arc of 9e-8 s, from a state cruising
            // below its limit, whose Step 1 minimum was then 2e-6 relative too long). Polish in t1.
            if (std::isnan(t)) polish_in_t1();
            if (std::isfinite(t)) add_member(c, d, prefix, in_t1, t, target, l, found);
          }
          break;  // the branch had a member to polish
        }
      }
    };
    auto solve_acc1 = [&] {
      // ACC1 in t1: +J t1, -J to amin, plateau (quadratic in t1), +J to zero: degree 4.
      auto raw = [&](double t1) {
        const State s1 = integrate(start, J, t1);
        const double a1 = s1.acceleration;
        const double t6 = (vfm - s1.velocity - (a1 * a1 - 2.0 * amin * amin) / (2.0 * J)) / amin;
        State s3 = integrate(s1, -J, (a1 - amin) / J);
        s3.acceleration = amin;
        return integrate(integrate(s3, 0.0, t6), J, -amin / J).position - dp;
      };
      // Over the first arcs whose velocity peak stays within the limit and whose peak leaves room for
      // the plateau at amin, v1 + a1²/(2J) >= vf + amin²/J (hull of those t1). Rarely the solution:
      // an empty range saves the fit.
      // a1² + 2J·v1 is convex in t1: where it is below that bound at both ends of the first arc, the
      // family is empty without computing the domain.
      const double room = 2.0 * J * vfm + 2.0 * amin * amin;
      const double q_start = a0 * a0 + 2.0 * J * v0,
                   q_end = at_amax.acceleration * at_amax.acceleration + 2.0 * J * at_amax.velocity;
      const bool possible =
          std::max(q_start, q_end) >= room - 1e-9 * (std::abs(room) + std::abs(q_start) + std::abs(q_end));
      Domain dom;
      if (possible) {
        dom = peak_limited(c);
        const FirstArc q(c);
        dom.require(q.qa, q.qb, q.qc - room);
      }
      if (dom.count > 0)
        solve_polynomial(
            c, d, prefix, raw, 4, dom.parts[0].begin, dom.parts[dom.count - 1].end,
            [&](double t, Profile* out) { return family_acc1(c, t, out); }, target, l, found);
    };
    auto solve_acc0 = [&] {
      const double a_top = at_amax.acceleration;
      if (a_top > 0.0) {
        // ACC0 in u ∈ [u_lowest, 0]: the plateau at a_top ends at v2 = vf + (2u² - a²)/(2J), then -J to u
        // and +J to zero: degree 4.
        auto raw_acc0 = [&](double u) {
          const double v2 = vfm + (2.0 * u * u - a_top * a_top) / (2.0 * J);
          const double t2 = (v2 - at_amax.velocity) / a_top;
          const State s2{at_amax.position + t2 * (at_amax.velocity + 0.5 * a_top * t2), v2, a_top};
          return integrate(integrate(s2, -J, (a_top - u) / J), J, -u / J).position - dp;
        };
        // The plateau's duration is non-negative where u² >= J(v(amax) - vf) + a²/2, and the velocity
        // peak after it, vf + u²/J, stays within the limit; the bounds are widened by rounding.
        const double w = J * (at_amax.velocity - vfm) + 0.5 * a_top * a_top;
        const double u_hi = w > 0.0 ? -std::sqrt(w) * (1.0 - 1e-9) : 0.0;
        const double u_peak =
            -std::sqrt(std::max(0.0, J * (c.l.vmax + limit_tolerance(c.l.vmax) - vfm))) * (1.0 + 1e-9) - 1e-300;
        const double u_lo = std::max(u_lowest, u_peak);
        if (u_lo <= u_hi)
          solve_polynomial(
              c, d, prefix, raw_acc0, 4, u_lo, u_hi, [&](double u, Profile* out) { return family_acc0_u(c, u, out); },
              target, l, found);
        // ACC0_ACC1 in the plateau t2 (up to the velocity peak's limit): quadratic.
        auto raw_acc0_acc1 = [&](double t2) {
          const State s2 = integrate(at_amax, 0.0, t2);
          const double t6 = (vfm - s2.velocity - (amax * amax - 2.0 * amin * amin) / (2.0 * J)) / amin;
          State s3 = integrate(s2, -J, (amax - amin) / J);
          s3.acceleration = amin;
          return integrate(integrate(s3, 0.0, t6), J, -amin / J).position - dp;
        };
        const double t2_max = std::max(0.0, (c.l.vmax - amax * amax / (2.0 * J) - at_amax.velocity) / amax);
        // The plateau at amin is non-negative where v2 = v(amax) + a·t2 >= vf - amax²/(2J) + amin²/J.
        const double v2_min = vfm - amax * amax / (2.0 * J) + amin * amin / J;
        const double v2_scale = std::abs(vfm) + std::abs(at_amax.velocity) + (amax * amax + amin * amin) / J;
        const double t2_lo = std::max(0.0, (v2_min - at_amax.velocity - 1e-9 * v2_scale) / a_top);
        // The velocity peak v(amax) + a·t2 + a²/(2J) is lowest without the plateau: where it is beyond
        // the limit even there (by more than the validation's tolerance and rounding), the family is
        // empty and t2_max above is only its clamp.
        const bool peak_room =
            at_amax.velocity + amax * amax / (2.0 * J) <= c.l.vmax + limit_tolerance(c.l.vmax) + 1e-9 * v2_scale;
        if (peak_room && t2_lo <= t2_max && !member_found())
          solve_polynomial(
              c, d, prefix, raw_acc0_acc1, 2, t2_lo, t2_max,
              [&](double t, Profile* out) { return family_acc0_acc1(c, t, out); }, target, l, found);
      }
    };
    if (unique) {
      // NONE, then the plateau at amax (ACC0 and ACC0_ACC1), then ACC1: 55 %, 26 % and 2 % of the
      // `ruckig` family's DOFs (trying the plateaus first, where the member between both sides of
      // the chain says so, saved nothing: NONE's fit is cheap where it has no member).
      solve_none();
      if (!member_found()) solve_acc0();
      if (!member_found()) solve_acc1();
    } else {
      solve_none();
      solve_acc1();
      solve_acc0();
      solve_vel(nullptr);
    }
    for (int k = 0; k < other_branches && !member_found(); ++k) {
      const double sign = other_branch[k].sign;
      auto family = [&](double u, Profile* out) { return family_none_u(c, u, sign, out); };
      const Polished in_u =
          polish_root([&](double x) { return family(x, nullptr); }, other_branch[k].u, u_lowest, 0.0, end_rounding(c));
      if (std::isnan(in_u.f)) continue;
      m.reset(c.s);
      if (std::isnan(family(in_u.x, &m))) continue;
      const double duration = prefix.duration + m.duration();
      bool known = false;
      for (int i = 0; i < found.count && !known; ++i)
        known = std::abs(found.durations[i] - duration) <= 1e-9 * std::max(1.0, duration);
      // And only a member whose motion is far above the rounding of the positions: for a motion of
      // 1e-14 m the branches' residuals are rounding, and the extra solution split a blocked
      // interval off durations a phase-synchronized line reached (seed 6 problem 171675).
      const bool resolved = motion_extent(m) >= 1e6 * kEps * (std::abs(c.pf) + std::abs(c.s.position));
      if (!known && resolved) add_candidate(prefix, m, d, target, l, found);
    }
  }
}

void step1_candidates(const Prefix& prefix, const State& s, double pf, double vf, const DofLimits& l,
                      Candidates& found) {
  const Target target{pf, vf, true};
  for (double d : {+1.0, -1.0}) {
    const Step1Context c{mirrored(s, d), d * pf, d * vf, mirrored(l, d)};
    const double J = c.l.jerk;
    // Upper bound of the amax plateau: beyond it the velocity peak would exceed vmax.
    const State at_amax = RiseToAmax(c).end;
    const double t2_max = std::max(0.0, (c.l.vmax - c.l.amax * c.l.amax / (2.0 * J) - at_amax.velocity) / c.l.amax);
    const double vf_m = c.vf, amax = c.l.amax, amin = c.l.amin;
    solve_family(c, d, prefix, family_none, none_domain(c), target, l, found);
    {
      // ACC1: the plateau at amin must have non-negative duration: v1 + a1²/(2J) >= vf + amin²/J.
      const FirstArc q(c);
      Domain dom = peak_limited(c);
      dom.require(q.qa, q.qb, q.qc - 2.0 * J * vf_m - 2.0 * amin * amin);
      solve_family(c, d, prefix, family_acc1, dom, target, l, found);
    }
    {
      // ACC0 / ACC0_ACC1: v2 = v(amax) + amax t2 selects which tail is possible.
      const double v_at = at_amax.velocity;
      const double lo_none = (vf_m - amax * amax / (2.0 * J) - v_at) / amax;
      const double hi_none = (vf_m - amax * amax / (2.0 * J) + amin * amin / J - v_at) / amax;
      Domain dom = Domain::of(std::max(0.0, lo_none), std::min(t2_max, hi_none));
      solve_family(c, d, prefix, family_acc0, dom, target, l, found);
      Domain dom2 = Domain::of(std::max(0.0, hi_none), t2_max);
      solve_family(c, d, prefix, family_acc0_acc1, dom2, target, l, found);
    }
    Profile m;
    m.reset(c.s);
    if (family_vel(c, m)) add_candidate(prefix, m, d, target, l, found);
  }
}

// A state on the last arcs of a profile (a recalculation near the end of a motion, seed criterion
// (iv)): often what remains is the time-optimal velocity change to the target velocity (the last
// arc; or a plateau at the acceleration limit and the last arc), and it ends on the target up to
// the rounding the state carries from its past. The families cannot take it: its parameters sit on
// their boundaries, where that rounding puts the exact member just outside (a square root of
// -1e-17, a position off by more than the remainder's own rounding), and their nearest valid
// members are far slower (seconds instead of milliseconds). No profile can be faster than the
// velocity change alone, so it is a candidate when it ends within the rounding a past motion
// leaves: the velocity as the velocity interface's snap, the position to 1e-9 of the target (the
// issue allows 1e-8) plus the rounding of the positions the change passes.
//
// A change that misses by more than its own rounding and by more than 1e-3 of its own motion may be
// a near miss instead: a tiny motion that only comes close to the target (a state 0.85 ms into a
// 2 ms motion at 3.7 m whose velocity change moves 2.6e-9 m and ends 3.1e-9 m short; the exact
// remainder took 1.13 ms, the change 0.89 ms). What a past leaves is rounding of the motion that
// led there, small against a remainder's own motion except at its end. A miss within 1,024 units in
// the last place of the target beyond the change's own rounding is no near miss, and for a change
// that is (to 1 %) its own last descent, a state on the last arcs of a motion, none within 1e-12 of
// the target. Nothing in a state tells a past's rounding from a near miss, so the floors sit
// between two kinds of motion that the soak finds: the last arcs of motions of minutes, fed back
// milliseconds before their ends, whose changes miss by hundreds and thousands of units (64 units
// broke five in 36 million problems, 1,024 one more, a last arc 2,300 units off: refused, it took
// a wiggle 5 % slower and the synchronization 30 s instead of 2.4 ms); and motions of 1e-11 m at
// metres, at rest at their targets with an acceleration, whose changes from states along their
// exact members rise to their peaks first (at 1e-12 of the target, 4,500 units, six in 82 million
// were taken from some of their states and not from others: a state 0.33 ms into such a motion
// took 0.37 ms for the 0.42 ms left).
enum class ChangeFit { refused, on_target, near_miss };

// Builds one rule's velocity change (`change`, ending at `e`) into `m` (from `s`) and judges it as
// above.
[[gnu::always_inline]] inline ChangeFit judge_velocity_change(const State& s, double pf, double vf, const DofLimits& l,
                                                              const VelocityChange& change, const State& e,
                                                              bool past_rounding, Profile& m) {
  const double T = change.duration();
  const double rounding =
      4.0 * kEps * (std::abs(s.position) + std::abs(s.velocity) * T + std::abs(s.acceleration) * T * T + std::abs(pf));
  const double miss = std::abs(e.position - pf), target_scale = std::max(1.0, std::abs(pf));
  if (!(miss <= 1e-8 * target_scale)) return ChangeFit::refused;  // never beyond the issue's accuracy
  // Past rounding: 1e-9 of the target, the same all along a trajectory. Tighter allowances, or ones
  // bounded by the change's own motion, each broke a recalculation (docs/otg.md, Known limits).
  const double past = 1e-9 * target_scale;
  double own = rounding;  // what the state's own rounding explains
  if (miss > rounding) {
    // The change's end position hangs on the square root of the velocity difference (the duration
    // of its arcs): the rounding a state's velocity carries from its past (a few units in the last
    // place; also from the projection onto a phase-synchronized line) moves it by more than 1e-9
    // when that difference is small (4 ulps of 28.57 m/s on a 4e-7 m/s change: 4e-9 m).
    const double dv = 4.0 * kEps * std::max(std::abs(s.velocity), std::abs(vf));
    const State moved = {s.position, s.velocity + dv, s.acceleration};
    const State e2 = apply(moved, velocity_change(moved.velocity, moved.acceleration, vf, l, past_rounding));
    own += std::abs(e2.position - e.position);
  }
  if (!(miss <= past + own)) return ChangeFit::refused;
  m.reset(s);
  m.push(change.t1, change.j1);
  m.push(change.t2, 0.0);
  m.push(change.t3, change.j3);
  if (!valid_profile(m, {pf, vf, false}, l)) return ChangeFit::refused;
  // Validated as integrated; kept ending exactly at the target velocity.
  if (m.count > 0) m.snap_end({m.end().position, vf, 0.0});
  const double floor = change.t1 < 0.01 * T ? 1e-12 * target_scale : 1024.0 * kEps * target_scale;
  return miss > own + floor && miss > 1e-3 * motion_extent(m) ? ChangeFit::near_miss : ChangeFit::on_target;
}

// The plain rule's change, out of line and cold: it is rare, and the past's change is judged in
// line (the two as calls cost 42 instructions per DOF; not marked cold, the build ran 1-3 % slower).
[[gnu::noinline, gnu::cold]] ChangeFit judge_plain_change(const State& s, double pf, double vf, const DofLimits& l,
                                                          const ChangeToTarget& to_target, Profile& m) {
  return judge_velocity_change(s, pf, vf, l, to_target.plain, to_target.plain_end, false, m);
}

// The change snapped by the past's rounding; where that one is refused and the plain rule gives
// another, the plain change. A velocity difference within the past's rounding is not always
// rounding: where the jerk is small against the acceleration limit (amax²/J of 3.8e5 m/s against
// 1.2 m/s), the allowance reaches 1e-9 m/s, and the arc that difference needs still lasts 8 µs.
// Snapped, the change missed by 1.9e-5 m; the plain one, 2.5 ms long, ended 3.5e-12 m off, and
// without it the families' next member took 39 s (seed 717: 165 s instead of 2.5 ms). Last, the
// change's arcs solved for the position (velocity_change_on_target).
ChangeFit final_velocity_change(const State& s, double pf, double vf, const DofLimits& l,
                                const ChangeToTarget& to_target, Profile& m) {
  ChangeFit fit = judge_velocity_change(s, pf, vf, l, to_target.past, to_target.past_end, true, m);
  const VelocityChange* change = &to_target.past;
  const State* end = &to_target.past_end;
  if (fit == ChangeFit::refused && to_target.rules_differ) {
    fit = judge_plain_change(s, pf, vf, l, to_target, m);
    change = &to_target.plain;
    end = &to_target.plain_end;
  }
  // Beyond what a past's positions leave, the miss is the end's conditioning in the velocity, and
  // the same arcs ending on the position are the change (where their velocity is rounding). Not
  // beyond 1e-6 of the target: that would take a velocity off by thousands of units in its last
  // place (and most first calculations' changes miss by far more).
  const double miss = std::abs(end->position - pf), target_scale = std::max(1.0, std::abs(pf));
  if (miss > 1e-9 * target_scale && miss <= 1e-6 * target_scale && fit != ChangeFit::near_miss &&
      may_end_on_target_by_its_velocity(pf, vf, *change, *end) && velocity_change_on_target(s, pf, vf, l, *change, m)) {
    return ChangeFit::on_target;
  }
  return fit;
}

// Sorted distinct durations of the candidates (near-equal ones merged).
int distinct_durations(const Candidates& c, double* out) {
  std::array<double, Candidates::kMax> sorted;
  std::copy(c.durations.begin(), c.durations.begin() + c.count, sorted.begin());
  std::sort(sorted.begin(), sorted.begin() + c.count);
  int n = 0;
  for (int k = 0; k < c.count; ++k) {
    const double t = sorted[k];
    // Solutions found at a family boundary by two families, or a double root found twice, agree
    // only to the accuracy of the root (about the square root of the rounding for a double root).
    if (n > 0 && t - out[n - 1] <= 1e-8 * std::max(1.0, t)) continue;
    out[n++] = t;
  }
  return n;
}

// ---- Step 2 families (fixed duration T) ----

struct Step2Context {
  Step2Context(const State& s, double pf, double vf, double T, const DofLimits& l)
      : s(s),
        pf(pf),
        vf(vf),
        T(T),
        l(l),
        rise(s, l.jerk, 1.0),
        fall(s, l.jerk, -1.0),
        v_natural(natural_velocity(s.velocity, s.acceleration, s.acceleration * s.acceleration / l.jerk)),
        iJ(1.0 / l.jerk),
        i_amax(1.0 / l.amax),
        i_amin(-1.0 / l.amin) {}
  State s;
  double pf, vf, T;
  DofLimits l;
  StartArc rise, fall;        // the start arcs of changes that go up first and down first
  double v_natural;           // where a change from s goes up first (at or above) or down first
  double iJ, i_amax, i_amin;  // 1/J, 1/amax, 1/|amin|
};

// A member of the cruise family, evaluated: its velocity changes, the cruise and the end position
// residual (NaN when the changes leave no time to cruise).
struct Cruise {
  VelocityChange first, second;
  double vc, t4, residual;
};

// Cruise family: velocity change to vc, cruise, velocity change to vf; the cruise fills the time.
// Its end position in closed form: the first change's start arc and its symmetric rest (StartArc),
// of duration d1s from the arc's v_zero; the cruise, t4; and the second change between zero
// accelerations, (vc + vf)/2 times its duration d2. Relative to pf.
double cruise_residual(const Step2Context& c, const StartArc& arc, double vc, double d1s, double t4, double d2) {
  return (c.s.position - c.pf) + arc.x_arc + 0.5 * (arc.v_zero + vc) * d1s + vc * t4 + 0.5 * (vc + c.vf) * d2;
}

// The member at vc, from its velocity changes.
Cruise cruise_member(const Step2Context& c, double vc) {
  Cruise m{velocity_change(c.s.velocity, c.s.acceleration, vc, c.l), velocity_change(vc, 0.0, c.vf, c.l), vc, 0.0,
           kNaN};
  const double d1 = m.first.duration(), d2 = m.second.duration();
  m.t4 = c.T - d1 - d2;
  if (m.t4 < 0.0) return m;
  const StartArc& arc = m.first.j1 > 0.0 ? c.rise : c.fall;
  m.residual = cruise_residual(c, arc, vc, d1 + arc.lead, m.t4, d2);
  return m;
}

// The cruise family's end position residual at vc (NaN without time to cruise), its slope and its
// curvature in vc, from the changes' peaks alone: what Step 2's Halley steps need, without building
// the velocity changes (cruise_member builds them for the member found). Each change is a
// SymmetricChange from its start (the first from its start arc's v_zero, up where vc is at or above
// the natural velocity).
// The slope: writing the end position as p0 + vc·T + the two changes' ∫(v − vc) dt, each change of
// duration D and peak P contributes P/(2J) − D to it (a plateau's or a peak's growth with vc), so
// the slope is t4 + (P1 + P2)/(2J) > 0: the family's end position increases with vc. Its derivative,
// the curvature: each change contributes (P/(2J) − D)' = −D' + P'/(2J), ∓3/(4P) without a plateau
// (P = sqrt(J|Δv|), D = 2P/J) and ∓1/A with one (D = |Δv|/A + const): negative for the first change
// when it goes up, positive for the second when it goes up; infinite next to a change of zero time,
// where the family has a kink.
struct CruisePoint {
  double residual, slope, curvature;
};
CruisePoint cruise_end(const Step2Context& c, double vc) {
  const double J = c.l.jerk;
  const bool up1 = vc >= c.v_natural, up2 = c.vf >= vc;
  const StartArc& arc = up1 ? c.rise : c.fall;
  const double A1 = up1 ? c.l.amax : -c.l.amin, iA1 = up1 ? c.i_amax : c.i_amin;
  const double A2 = up2 ? c.l.amax : -c.l.amin, iA2 = up2 ? c.i_amax : c.i_amin;
  const SymmetricChange first(std::abs(vc - arc.v_zero), A1, iA1, J, c.iJ);  // from v_zero
  const SymmetricChange second(std::abs(c.vf - vc), A2, iA2, J, c.iJ);
  const double P1 = first.peak, P2 = second.peak, d1 = first.duration, d2 = second.duration;
  const double t4 = c.T - (d1 - arc.lead) - d2;
  if (t4 < 0.0) return {kNaN, 0.0, 0.0};
  const double k1 = (first.plateau ? 1.0 : 0.75) / P1, k2 = (second.plateau ? 1.0 : 0.75) / P2;
  return {cruise_residual(c, arc, vc, d1, t4, d2), t4 + (P1 + P2) * (0.5 * c.iJ), (up1 ? -k1 : k1) + (up2 ? k2 : -k2)};
}

// Appends the segments of an evaluated member (residual not NaN) to `out`.
void push_cruise(Profile& out, const Step2Context& c, const Cruise& m) {
  push(out, m.first, m.vc);
  out.push(m.t4, 0.0);
  push(out, m.second, c.vf);
}

// The cruise family's end position residual at vc, and its segments into `out` when given.
double family_cruise(const Step2Context& c, double vc, Profile* out) {
  const Cruise m = cruise_member(c, vc);
  if (out && !std::isnan(m.residual)) push_cruise(*out, c, m);
  return m.residual;
}

// The cruise velocities with a cruise of non-negative duration: D(vc) <= T, D = the durations of
// both velocity changes. Each change's duration is concave in vc on either side of its zero-time
// point (v_natural, resp. vf), so D is concave on the pieces between those breakpoints and
// {D <= T} is, per piece, a neighbourhood of each feasible end: a golden-section search for the
// piece's maximum and a bisection on each monotone side find it. For short durations this is a
// sliver of [vmin, vmax] that the root-finding grid over the whole range steps over.
Domain cruise_domain(const Step2Context& c) {
  auto D = [&](double vc) {
    return velocity_change(c.s.velocity, c.s.acceleration, vc, c.l).duration() +
           velocity_change(vc, 0.0, c.vf, c.l).duration();
  };
  const double J = c.l.jerk, a = c.s.acceleration;
  const double vn = std::clamp(c.s.velocity + a * std::abs(a) / (2.0 * J), c.l.vmin, c.l.vmax);
  const double vf = std::clamp(c.vf, c.l.vmin, c.l.vmax);
  const double b[4] = {c.l.vmin, std::min(vn, vf), std::max(vn, vf), c.l.vmax};
  Domain out;
  auto add = [&](double lo, double hi) {
    if (out.count > 0 && out.parts[out.count - 1].end >= lo) {
      out.parts[out.count - 1].end = std::max(out.parts[out.count - 1].end, hi);
    } else if (out.count < 4) {
      out.parts[out.count++] = {lo, hi};
    }
  };
  // The crossing of D = T between x_in (D <= T) and x_out (D > T), on the feasible side.
  auto crossing = [&](double x_in, double x_out) {
    for (int it = 0; it < 100; ++it) {
      const double m = 0.5 * (x_in + x_out);
      if (m == x_in || m == x_out) break;
      (D(m) <= c.T ? x_in : x_out) = m;
    }
    return x_in;
  };
  for (int k = 0; k < 3; ++k) {
    const double p = b[k], q = b[k + 1];
    if (!(q > p)) continue;
    const bool p_in = D(p) <= c.T, q_in = D(q) <= c.T;
    if (!p_in && !q_in) continue;  // concave: the interior is above min(D(p), D(q)) > T
    // Golden-section search for the maximum of the concave D on [p, q].
    double lo = p, hi = q;
    constexpr double kInvPhi = 0.6180339887498949;
    double x1 = hi - kInvPhi * (hi - lo), x2 = lo + kInvPhi * (hi - lo);
    double f1 = D(x1), f2 = D(x2);
    for (int it = 0; it < 80 && hi - lo > 1e-13 * (std::abs(lo) + std::abs(hi)); ++it) {
      if (f1 < f2) {
        lo = x1, x1 = x2, f1 = f2, x2 = lo + kInvPhi * (hi - lo), f2 = D(x2);
      } else {
        hi = x2, x2 = x1, f2 = f1, x1 = hi - kInvPhi * (hi - lo), f1 = D(x1);
      }
    }
    const double m = 0.5 * (lo + hi);
    if (D(m) <= c.T) {
      add(p, q);
      continue;
    }
    if (p_in) add(p, crossing(p, m));
    if (q_in) add(crossing(q, m), q);
  }
  return out;
}

// Four arcs +J x, -J y, +J z, -J w with x + y + z + w = T and zero final acceleration; the split
// of y and w follows from the final velocity (the larger-y root when `late` is false).
double family_udud(const Step2Context& c, double x, bool late, Profile* out) {
  const double J = c.l.jerk;
  const double R = c.T - x;
  if (R < 0.0) return kNaN;
  const State s1 = integrate(c.s, J, x);
  const double a1 = s1.acceleration;
  // Final acceleration: a1 - J y + J z - J w = 0  =>  z - (y + w) = -a1/J.  With y + z + w = R:
  const double z = (R - a1 / J) / 2.0;
  const double yw = R - z;
  if (z < 0.0 || yw < 0.0) return kNaN;
  // Velocity as a function of y (w = yw - y) is quadratic: solve v_end(y) = vf.
  auto v_end = [&](double y) {
    const State e = integrate(integrate(integrate(s1, -J, y), J, z), -J, yw - y);
    return e.velocity;
  };
  const double f0 = v_end(0.0), fh = v_end(0.5 * yw), f1 = v_end(yw);
  // Interpolating quadratic in y through three points.
  const double h = 0.5 * yw;
  double y = kNaN;
  if (yw == 0.0) {
    y = 0.0;
  } else {
    const double A = (f0 - 2.0 * fh + f1) / (2.0 * h * h);
    const double B = (fh - f0) / h - A * h;
    const double C = f0 - c.vf;
    double r1 = kNaN, r2 = kNaN;
    if (std::abs(A) < 1e-300) {
      if (B != 0.0) r1 = -C / B;
    } else {
      const double disc = B * B - 4.0 * A * C;
      if (disc >= 0.0) {
        const double q = -0.5 * (B + std::copysign(std::sqrt(disc), B));
        r1 = q / A;
        r2 = q != 0.0 ? C / q : kNaN;
      }
    }
    // A root may lie beyond [0, yw] by its own rounding, and is then clamped onto the family's
    // boundary (y or w of zero length); by no more. Clamped from 1e-12 of yw, the member's end
    // velocity was off by 3e-11 m/s, which the tail's snap hid, and its position 1.3e-9 m, within
    // the accuracy: a DOF slowed down to it carried that miss into its states, and recalculated
    // every cycle, was left with a last arc 2.3e-9 m off that no rule admits, and took a loop of
    // 346 s for the 2.1 s left (OtgGenerator seed 101 problem 19307). Clamped from its rounding,
    // that member ends 3e-12 m off.
    const double tol = 16.0 * kEps * std::max(1.0, yw);
    auto in = [&](double r) { return std::isfinite(r) && r >= -tol && r <= yw + tol; };
    const bool i1 = in(r1), i2 = in(r2);
    if (i1 && i2) {
      y = late ? std::min(r1, r2) : std::max(r1, r2);
    } else if (i1) {
      y = late ? kNaN : r1;
    } else if (i2) {
      y = late ? kNaN : r2;
    }
    if (std::isnan(y)) return kNaN;
    y = std::clamp(y, 0.0, yw);
  }
  const double w = yw - y;
  const State e = integrate(integrate(integrate(s1, -J, y), J, z), -J, w);
  if (out) {
    out->push(x, J);
    out->push(y, -J);
    out->push(z, J);
    out->push(w, -J);
    snap_tail(*out, c.vf);
  }
  return e.position - c.pf;
}

// UDUD with the trough held at amin: +J x, -J down to amin, hold, +J up to a3, -J to zero. The
// hold and a3 follow from the duration and the final velocity (a quadratic in a3).
double family_udud_trough(const Step2Context& c, double x, Profile* out) {
  const double J = c.l.jerk, amin = c.l.amin;
  const State s1 = integrate(c.s, J, x);
  const double a1 = s1.acceleration, Tm = c.T;
  if (a1 < amin) return kNaN;
  const double D = s1.velocity + a1 * a1 / (2.0 * J) - amin * amin / J + amin * (Tm - x) - amin * (a1 - 2.0 * amin) / J;
  const double disc = amin * amin - J * (D - c.vf);
  if (disc < 0.0) return kNaN;
  const double a3 = amin + std::sqrt(disc);
  if (a3 < 0.0 || a3 > c.l.amax) return kNaN;
  const double y = (a1 - amin) / J, z = (a3 - amin) / J, w = a3 / J;
  const double h2 = Tm - x - y - z - w;
  if (h2 < 0.0) return kNaN;
  const State e = integrate(integrate(integrate(integrate(s1, -J, y), 0.0, h2), J, z), -J, w);
  if (out) {
    out->push(x, J);
    out->push(y, -J);
    out->push(h2, 0.0);
    out->push(z, J);
    out->push(w, -J);
    snap_tail(*out, c.vf);
  }
  return e.position - c.pf;
}

// The arcs of UDUD_PEAK after its first peak s1, lasting R in all: -J y down to a2, +J z up to
// amax, hold h3, -J w to zero, ending at vf (a2 from a quadratic). The end position's residual (NaN
// where there are none), and the arcs appended to `out` when given (after the caller's first peak).
double udud_peak_tail(const Step2Context& c, const State& s1, double R, Profile* out) {
  const double J = c.l.jerk, amax = c.l.amax;
  const double a1 = s1.acceleration;
  const double C = s1.velocity + a1 * a1 / (2.0 * J) + amax * amax / J + amax * R - amax * (a1 + 2.0 * amax) / J;
  const double disc = amax * amax - J * (c.vf - C);
  if (disc < 0.0) return kNaN;
  const double a2 = amax - std::sqrt(disc);
  if (a2 > a1 || a2 < c.l.amin) return kNaN;
  const double y = (a1 - a2) / J, z = (amax - a2) / J, w = amax / J;
  const double h3 = R - y - z - w;
  if (h3 < 0.0) return kNaN;
  const State e = integrate(integrate(integrate(integrate(s1, -J, y), J, z), 0.0, h3), -J, w);
  if (out) {
    out->push(y, -J);
    out->push(z, J);
    out->push(h3, 0.0);
    out->push(w, -J);
    snap_tail(*out, c.vf);
  }
  return e.position - c.pf;
}

// UDUD with the second peak held at amax: +J x, -J down to a2, +J up to amax, hold, -J to zero.
double family_udud_peak(const Step2Context& c, double x, Profile* out) {
  if (out) out->push(x, c.l.jerk);
  return udud_peak_tail(c, integrate(c.s, c.l.jerk, x), c.T - x, out);
}

// UDUD_PEAK with its first peak held at amax too, for h1: +J up to amax, hold, -J down to a2, +J
// back to amax, hold, -J to zero. Where the DOF must gain nearly amax·T of velocity, every member
// holds amax for most of T; between UDUD_PEAK (h1 = 0), whose members end short of the target,
// and the cruise family's members whose cruise has zero length (a2 = 0), only these reach it (seed
// 1139 problem 181608: a `ruckig` DOF gaining 1.09 m/s at amax = 0.179 m/s² in 7.09 s had no
// member there, and calculate failed with error_synchronization).
double family_udud_held_peaks(const Step2Context& c, double h1, Profile* out) {
  const RiseToAmax rise(c.s, c.l);
  if (out) {
    out->push(rise.t1, c.l.jerk, rise.end);
    out->push(h1, 0.0);
  }
  return udud_peak_tail(c, integrate(rise.end, 0.0, h1), c.T - rise.t1 - h1, out);
}

// A profile of exactly T with end position p (in original coordinates), for blending.
struct Member {
  Profile profile;
  double end_position;
};

// Storage for a value constructed only when first needed. Unlike std::optional, which GCC clears in
// full when it is constructed, it costs nothing until then: Step 2 keeps three Profiles in reserve
// (640 bytes each) that most calls never use.
template <class T>
class Deferred {
 public:
  Deferred() {}
  Deferred(const Deferred&) = delete;
  Deferred& operator=(const Deferred&) = delete;
  ~Deferred() {
    if (engaged_) value_.~T();
  }
  explicit operator bool() const { return engaged_; }
  T& operator*() { return value_; }
  T* operator->() { return &value_; }
  /// Constructs the value (value-initialized) when there is none yet; returns it.
  T& get() {
    if (!engaged_) {
      new (&value_) T();
      engaged_ = true;
    }
    return value_;
  }
  void set(const T& v) {
    if (engaged_) {
      value_ = v;
    } else {
      new (&value_) T(v);
      engaged_ = true;
    }
  }

 private:
  union {
    T value_;
  };
  bool engaged_ = false;
};

// A walk along one member of a blend, by the time left in its current segment and the time into
// it (empty segments skipped); past its end it holds its end state's acceleration.
class BlendCursor {
 public:
  explicit BlendCursor(const Profile& p) : p_(p) { skip_empty(); }
  bool done() const { return k_ >= p_.count; }
  double left() const { return done() ? std::numeric_limits<double>::infinity() : left_; }
  double jerk() const { return done() ? 0.0 : p_.segments[k_].jerk; }
  // Moves on by d <= left(); returns the member's state there (a segment's stored end at its end).
  State advance(double d) {
    if (done()) {
      into_ += d;
      return integrate(p_.end(), 0.0, into_);
    }
    if (d >= left_) {
      const State e = p_.ends[k_];
      ++k_;
      into_ = 0.0;
      skip_empty();
      return e;
    }
    into_ += d;
    left_ -= d;
    return integrate(k_ ? p_.ends[k_ - 1] : p_.start, p_.segments[k_].jerk, into_);
  }

 private:
  void skip_empty() {
    while (k_ < p_.count && !(p_.segments[k_].duration > 0.0)) ++k_;
    if (!done()) left_ = p_.segments[k_].duration;
  }
  const Profile& p_;
  std::size_t k_ = 0;
  double left_ = 0.0, into_ = 0.0;
};

// Out of line and cold: one of Step 2's last resorts, rarely reached.
[[gnu::noinline, gnu::cold]] Profile blend(const Profile& a, const Profile& b, double lambda) {
  // Jerk λ·j_a(t) + (1-λ)·j_b(t) on the union of both breakpoint sets; the states at the
  // breakpoints are the same convex combination of both members' exact states. A piece lasts the
  // shorter of the times left in both members' segments: as a difference of instants from the
  // start it is known only to their rounding (5.8e-11 s at 5e5 s), and a ramp at J that much off
  // leaves its plateau's acceleration off by J times it, which whoever integrates the segments
  // holds for the whole plateau (seed 880: 2.6e-13 m/s² for 5,739 s, 4.3e-6 m at the end).
  Profile r;
  r.reset(a.start);
  BlendCursor ca(a), cb(b);
  while (!ca.done()) {
    const double d = std::min(ca.left(), cb.left());
    const double ja = ca.jerk(), jb = cb.jerk();
    const State sa = ca.advance(d), sb = cb.advance(d);
    const State mix{lambda * sa.position + (1.0 - lambda) * sb.position,
                    lambda * sa.velocity + (1.0 - lambda) * sb.velocity,
                    lambda * sa.acceleration + (1.0 - lambda) * sb.acceleration};
    if (!r.push(d, lambda * ja + (1.0 - lambda) * jb, mix)) break;
  }
  return r;
}

}  // namespace

// =============================================================================================

namespace {

void prefer_exact_brake(const State& start, double pf, double vf, const DofLimits& l, Profile& profile,
                        BlockedIntervals& blocked, bool closed_forms);

bool time_optimal_position(const State& start, double pf, double vf, const DofLimits& l, Profile& profile,
                           BlockedIntervals& blocked, bool closed_forms, BrakeFor brake_for = BrakeFor::velocity) {
  blocked = {};
  // The brake goes straight into the output (a Profile is large to clear).
  profile.reset(start);
  const State s = brake(start, l, profile, brake_for);
  const Prefix prefix{profile.count, profile.duration()};
  Candidates found(profile);
  const ChangeToTarget change(s, vf, l);
  const ChangeFit fit = final_velocity_change(s, pf, vf, l, change, found.scratch);
  Deferred<Profile> near_miss;
  if (fit == ChangeFit::on_target) record_candidate(prefix, found.scratch, 1.0, l, found);
  if (fit == ChangeFit::near_miss) near_miss.set(found.scratch);
  const int before = found.count;
  if (closed_forms) step1_polynomial(prefix, s, pf, vf, l, change, found);
  // The safeguarded search (seed appendix A) when the closed forms found nothing but members with
  // their tails solved for the position: those end off the target velocity by up to a past's
  // rounding, where the search may find the exact member, and faster (a tiny motion's tail 5.2e-13
  // m/s off and 3.4e-10 s slower; from states on it the velocity's error was a difference to reverse).
  if (found.count - found.tails_solved <= before) step1_candidates(prefix, s, pf, vf, l, found);
  // A near miss is taken only where no member ends on the target. Taken where the exact member was
  // more than twice as slow (a correction of 1e-10 m at a jerk of 1 m/s³ takes milliseconds where
  // a remainder may have microseconds), it was taken from states along exact trajectories, whose
  // remainders are longer than twice the change's late in them: 16 failures in 3 million problems.
  if (near_miss && found.count == 0) record_candidate(prefix, *near_miss, 1.0, l, found);
  if (found.count == 0) {
    // A state that passes a velocity limit within the tolerance is taken as inside, but the families'
    // ranges hold the limits exactly: at +vmax with a > 0 (1.2e-9 m/s to go beyond it) and 1.6e-3 m
    // to go while reversing to -vmax, only members rising 1e-9 beyond vmax fit, and none is found.
    // Braked, it is an ordinary start: back on vmax, heading inside.
    if (brake_for == BrakeFor::velocity && prefix.count == 0 && braked_only_exactly(start, l))
      return time_optimal_position(start, pf, vf, l, profile, blocked, closed_forms, BrakeFor::velocity_exact);
    return false;
  }
  double durations[Candidates::kMax];
  const int n = distinct_durations(found, durations);
  // Valid solutions beyond the fastest come in pairs bounding blocked intervals. An even count means
  // the fastest is an isolated solution (its branch ends where it starts: a double root merged with
  // it), so the first interval begins right after it.
  for (int k = n % 2 == 0 ? 0 : 1; k + 1 < n && blocked.count < blocked.intervals.size(); k += 2) {
    blocked.intervals[blocked.count++] = {durations[k], durations[k + 1]};
  }
  if (brake_for == BrakeFor::velocity && prefix.count == 0 && (start.velocity > l.vmax || start.velocity < l.vmin))
    prefer_exact_brake(start, pf, vf, l, profile, blocked, closed_forms);
  return true;
}

// A state beyond a velocity limit by no more than the tolerance, heading back inside: the last
// instants of a Variant B brake, which ends exactly on the limit (a state 0.11 µs before the end of
// a brake back onto -vmax, 2.9e-9 m/s beyond it, generator seed 120 problem 175202 at 100 times its
// size). Unbraked, its minimum turns back at once and is faster than the brake's continuation, by
// what the brake's last instants beyond the limit buy (4.8e-13 s), but its acceleration leaves the
// first trajectory's at once, by the jerk times the brake's rest (6e-6 m/s² at the next cycle).
// The continuation is kept where it is that little slower: up to four times what the excess could
// buy over the whole duration (duration × excess / speed, pick_candidate's bound for a member
// beyond the limits; here 4.4e-13 s, since the turn after the brake is shaped by it as well).
// Where the unbraked state's profile is far faster (a state on a pass that runs within the
// tolerance beyond the limit, whose target the limit itself puts out of reach), it stays.
[[gnu::noinline, gnu::cold]] void prefer_exact_brake(const State& start, double pf, double vf, const DofLimits& l,
                                                     Profile& profile, BlockedIntervals& blocked, bool closed_forms) {
  const bool above = start.velocity > l.vmax;
  const bool heading_back = above ? start.acceleration < 0.0 : start.acceleration > 0.0;
  const double excess = above ? start.velocity - l.vmax : l.vmin - start.velocity;
  // Only within the tolerance: beyond it, a state on a Variant B swing (6,950 m/s past vmax, 4.6 days
  // into a motion, coming back onto vmin) is unbraked only because its swing ends on vmin within
  // the tolerance, and the exact brake's profile ended 1.3e-7 m off the target.
  if (!heading_back || !(excess <= limit_tolerance(above ? l.vmax : l.vmin)) || !braked_only_exactly(start, l)) return;
  const double duration = profile.duration(), speed = std::min(l.vmax, -l.vmin);
  Profile braked;
  BlockedIntervals braked_blocked;
  if (!time_optimal_position(start, pf, vf, l, braked, braked_blocked, closed_forms, BrakeFor::velocity_exact)) return;
  if (!(braked.duration() <= duration + 4.0 * duration * excess / speed)) return;
  profile = braked;
  blocked = braked_blocked;
}

}  // namespace

bool time_optimal_position(const State& start, double pf, double vf, const DofLimits& l, Profile& profile,
                           BlockedIntervals& blocked) {
  return time_optimal_position(start, pf, vf, l, profile, blocked, true);
}

bool time_optimal_position_by_search(const State& start, double pf, double vf, const DofLimits& l, Profile& profile,
                                     BlockedIntervals& blocked) {
  return time_optimal_position(start, pf, vf, l, profile, blocked, false);
}

namespace {

// A Step 2 fallback: the time-optimal profile under acceleration limits scaled by λ ∈ (0, 1]. Its
// duration does not increase with λ (the feasible sets are nested), so bisection on λ finds the
// profile whose duration is T wherever that function passes T continuously. Every member is valid
// under the original limits.
bool reduced_acceleration(const Profile& prefix, double pf, double vf, const DofLimits& l, double T, Profile& profile) {
  // After the time-optimal brake (shared with Step 1), so that Variant B is the same.
  const State start = prefix.end();
  T -= prefix.duration();
  BlockedIntervals ignored;
  auto duration_at = [&](double lambda, Profile& p) {
    DofLimits m = l;
    m.amax *= lambda;
    m.amin *= lambda;
    return time_optimal_position(start, pf, vf, m, p, ignored) ? p.duration() : kNaN;
  };
  Profile p_lo, p_hi;
  double lo = 1e-4, hi = 1.0;
  const double t_lo = duration_at(lo, p_lo), t_hi = duration_at(hi, p_hi);
  if (!(t_lo >= T) || !(t_hi <= T)) return false;
  for (int it = 0; it < 56 && hi - lo > 1e-16; ++it) {
    const double mid = 0.5 * (lo + hi);
    Profile p;
    const double t = duration_at(mid, p);
    if (std::isnan(t)) return false;
    if (t > T) {
      lo = mid;
      p_lo = p;
    } else {
      hi = mid;
      p_hi = p;
    }
  }
  // Accept only a continuous passage: the bracket's durations agree with T to rounding.
  const double tol = 1e-10 * std::max(1.0, T);
  const Profile& best = std::abs(p_hi.duration() - T) <= std::abs(p_lo.duration() - T) ? p_hi : p_lo;
  if (std::abs(best.duration() - T) > tol) return false;
  if (!valid_profile(best, {pf, vf, true}, l)) return false;
  profile = prefix;
  append_mirrored(profile, best, 1.0);
  return true;
}

}  // namespace

namespace {

// The last resort of Step 2: reach (q, vf) time-optimally and cruise at vf for the time left, with
// q chosen so that the cruise ends at pf exactly at T. Every member is valid (a Step 1 profile and a
// cruise within the limits), so where the cruise time τ + t_min(pf - vf τ) = T has a root the
// synchronization succeeds. Bisection on τ, bounded.
bool arrive_then_cruise(const State& start, double pf, double vf, const DofLimits& l, double T, Profile& profile) {
  BlockedIntervals ignored;
  Profile p;
  auto excess = [&](double tau, Profile* out) {
    Profile& q = out ? *out : p;
    if (!time_optimal_position(start, pf - vf * tau, vf, l, q, ignored)) return kNaN;
    return T - tau - q.duration();
  };
  double lo = 0.0, hi = T;
  double f_lo = excess(lo, nullptr);
  if (std::isnan(f_lo) || f_lo < 0.0) return false;
  if (vf != 0.0) {
    double f_hi = excess(hi, nullptr);
    if (std::isnan(f_hi)) return false;
    for (int it = 0; it < 64 && hi - lo > 1e-15 * std::max(1.0, T); ++it) {
      const double mid = 0.5 * (lo + hi);
      const double f = excess(mid, nullptr);
      if (std::isnan(f)) return false;
      if (f >= 0.0) {
        lo = mid;
        f_lo = f;
      } else {
        hi = mid;
      }
    }
  }
  // At lo the arrival is no later than T - lo; the cruise takes up exactly the rest.
  Profile arrive;
  const double f = excess(lo, &arrive);
  if (std::isnan(f)) return false;
  const double tau = T - arrive.duration();
  // With vf != 0 the cruise takes up the excess left at lo, which is a root's rounding only where
  // the excess is continuous there. At a jump the cruise would move the end by vf times the jump:
  // a DOF on its target at vf = vmin, whose shifted targets all lie one 0.041 s loop behind it,
  // cruised the whole 15 µs and ended 1.8e-8 m off, within the end check below but not
  // reproducible from its own states (seed 849). At rest (vf = 0) the wait is exact.
  if (vf != 0.0 && f > 1e-9 * std::max(1.0, T)) return false;
  const State e = arrive.end();
  arrive.push(tau, 0.0, {e.position + vf * tau, vf, 0.0});
  // The arrival is a validated Step 1 profile and the cruise is within the limits; the end must
  // still be on target after the bisection, to the scale of the motion.
  double scale = std::max(1.0, std::abs(pf));
  for (std::size_t k = 0; k < arrive.count; ++k) scale = std::max(scale, std::abs(arrive.ends[k].position));
  if (std::abs(arrive.end().position - pf) > 1e-8 * scale) return false;
  profile = arrive;
  return true;
}

bool fixed_time_position(const State& start, double pf, double vf, const DofLimits& l, double T, Profile& profile,
                         BrakeFor brake_for) {
  // The brake goes straight into the output (a Profile is large to clear and to copy); the member
  // found is appended after it.
  profile.reset(start);
  const State s = brake(start, l, profile, brake_for);
  const std::size_t brake_segments = profile.count;
  const double t_brake = profile.duration();
  const double Tm = T - t_brake;
  if (Tm < 0.0) return false;
  const Target target{pf, vf, true};

  // Members of duration T found along the way, for blending when no member hits the target (built
  // only then: a Profile is large to clear).
  Deferred<Member> below, above;
  // Members are compared after the brake (which both share).
  auto finish = [&](const Profile& main) {
    if (&main == &profile) return;  // built in place
    profile.count = brake_segments;
    append_mirrored(profile, main, 1.0);
  };
  Deferred<Profile> mirrored_back;  // a member built in mirrored coordinates, in original ones
  auto consider = [&](const Profile& member_mirrored, double d) -> bool {
    if (d < 0.0) {
      mirrored_back.get().reset(s);
      append_mirrored(*mirrored_back, member_mirrored, d);
    }
    const Profile& main = d < 0.0 ? *mirrored_back : member_mirrored;
    bool hit = false;
    if (!valid_profile(main, target, l, &hit)) return false;
    if (hit) {
      finish(main);
      return true;
    }
    const double pe = main.end().position;
    if (pe < pf && (!below || pe > below->end_position)) below.set(Member{main, pe});
    if (pe > pf && (!above || pe < above->end_position)) above.set(Member{main, pe});
    return false;
  };

  {
    // Most synchronized DOFs cruise at about their average velocity: Halley steps on the cruise
    // family from there, on its end in closed form (cruise_end), usually end on a valid member
    // before any search, until the residual is at the rounding of the positions. A step into the
    // velocities without a cruise (NaN) is halved back towards the last member. The member is then
    // built from its velocity changes (cruise_member).
    const Step2Context c{s, pf, vf, Tm, l};
    double vc = std::clamp((pf - s.position) / std::max(Tm, 1e-300), l.vmin, l.vmax);
    CruisePoint e = cruise_end(c, vc);
    const double scale = std::max(std::abs(pf), std::abs(s.position));
    const double exact = 2.0 * kEps * scale;
    // From a residual within 1e-6 of the positions one Halley step lands at their rounding (as in
    // peak_chain; 98 % of such steps in the `ruckig` family): the member there is built at once and
    // confirmed by its own residual, without evaluating the closed form again.
    const double converging = 1e-6 * std::max(1.0, scale);
    Cruise m1{};
    bool built = false;
    for (int it = 0; it < 12 && std::isfinite(e.residual) && std::abs(e.residual) > exact && e.slope > 0.0; ++it) {
      if (std::abs(e.residual) <= 2.0 * kEps * std::abs(vc) * e.slope) break;  // a step below an ulp of vc
      double x2 = std::clamp(vc - halley_step(e.residual, e.slope, e.curvature), l.vmin, l.vmax);
      if (std::abs(e.residual) <= converging && x2 != vc) {
        m1 = cruise_member(c, x2);
        if (std::abs(m1.residual) <= exact) {
          vc = x2;
          built = true;
          break;
        }
      }
      CruisePoint e2 = cruise_end(c, x2);
      for (int back = 0; back < 8 && std::isnan(e2.residual); ++back) {
        x2 = 0.5 * (vc + x2);
        e2 = cruise_end(c, x2);
      }
      if (x2 == vc || !(std::abs(e2.residual) < std::abs(e.residual))) break;
      vc = x2, e = e2;
    }
    if (!built) m1 = cruise_member(c, vc);
    // Taken only when it hits the target to rounding: a member that only comes close (the root lies
    // just beyond the family, e.g. at a cruise of -1e-9 s) is left to the searches below, which find
    // the exact member elsewhere; a trajectory that ends off its target by more than rounding is not
    // reproduced by a recalculation from its own states (criterion iv).
    if (std::abs(m1.residual) <= 1e-13 * std::max({1.0, std::abs(pf), std::abs(s.position)})) {
      // Built in place in the usual case (no brake): the output is the member.
      Deferred<Profile> separate;
      Profile& m = brake_segments == 0 ? profile : separate.get();
      m.reset(s);
      push_cruise(m, c, m1);
      if (consider(m, 1.0)) return true;
      if (&m == &profile) profile.reset(start);
    }
  }
  for (double d : {+1.0, -1.0}) {
    const Step2Context c{mirrored(s, d), d * pf, d * vf, Tm, mirrored(l, d)};
    double roots[kMaxRoots];
    // Cruise family over the velocity range (one direction suffices; it spans both signs).
    if (d > 0) {
      auto residual = [&](double vc) { return family_cruise(c, vc, nullptr); };
      for (int pass = 0; pass < 2; ++pass) {
        // First the whole velocity range (cheap, usually enough), then the exact feasible set.
        const int n =
            pass == 0 ? find_roots(residual, c.l.vmin, c.l.vmax, roots) : find_roots(residual, cruise_domain(c), roots);
        for (int r = 0; r < n; ++r) {
          Profile m;
          m.reset(c.s);
          if (std::isnan(family_cruise(c, roots[r], &m))) continue;
          if (consider(m, d)) return true;
        }
      }
    }
    // The members at the roots of a family's residual (x -> end position - pf) on [lo, hi].
    auto search = [&](auto&& family, double lo, double hi) {
      auto residual = [&](double x) { return family(x, nullptr); };
      const int n = find_roots(residual, lo, hi, roots);
      for (int r = 0; r < n; ++r) {
        Profile m;
        m.reset(c.s);
        if (std::isnan(family(roots[r], &m))) continue;
        if (consider(m, d)) return true;
      }
      return false;
    };
    const double x_max = std::max(0.0, std::min(Tm, (c.l.amax - c.s.acceleration) / c.l.jerk));
    for (bool late : {false, true}) {
      if (search([&](double x, Profile* out) { return family_udud(c, x, late, out); }, 0.0, x_max)) return true;
    }
    for (auto family : {family_udud_trough, family_udud_peak}) {
      if (search([&](double x, Profile* out) { return family(c, x, out); }, 0.0, x_max)) return true;
    }
    // Holding both peaks: from a start below amax (else UDUD_PEAK holds them both already).
    if (c.s.acceleration < c.l.amax) {
      const double h_max = std::max(0.0, Tm - RiseToAmax(c.s, c.l).t1);
      if (search([&](double h1, Profile* out) { return family_udud_held_peaks(c, h1, out); }, 0.0, h_max)) {
        return true;
      }
    }
  }
  // No single member hit the target: sample members for a bracketing pair and blend.
  for (double d : {+1.0, -1.0}) {
    const Step2Context c{mirrored(s, d), d * pf, d * vf, Tm, mirrored(l, d)};
    constexpr int kSamples = 64;
    for (int k = 0; k <= kSamples; ++k) {
      if (d > 0) {
        const double vc = c.l.vmin + (c.l.vmax - c.l.vmin) * k / kSamples;
        Profile m;
        m.reset(c.s);
        if (!std::isnan(family_cruise(c, vc, &m)) && consider(m, d)) return true;
      }
      const double x_max = std::max(0.0, std::min(Tm, (c.l.amax - c.s.acceleration) / c.l.jerk));
      for (bool late : {false, true}) {
        Profile m;
        m.reset(c.s);
        if (!std::isnan(family_udud(c, x_max * k / kSamples, late, &m)) && consider(m, d)) return true;
      }
    }
  }
  if (below && above) {
    const double lambda = (pf - below->end_position) / (above->end_position - below->end_position);
    const Profile main = blend(above->profile, below->profile, lambda);
    if (valid_profile(main, target, l)) {
      finish(main);
      return true;
    }
  }
  profile.count = brake_segments;
  const Profile prefix = profile;
  return reduced_acceleration(prefix, pf, vf, l, T, profile) || arrive_then_cruise(start, pf, vf, l, T, profile);
}

}  // namespace

bool fixed_time_position(const State& start, double pf, double vf, const DofLimits& l, double T, Profile& profile) {
  // As in Step 1: a start taken as inside its velocity limits within the tolerance is braked when
  // no profile from it is valid.
  return fixed_time_position(start, pf, vf, l, T, profile, BrakeFor::velocity) ||
         (braked_only_exactly(start, l) && fixed_time_position(start, pf, vf, l, T, profile, BrakeFor::velocity_exact));
}

bool fixed_time_position_past(const State& start, double pf, double vf, const DofLimits& l, double reachable,
                              double duration, Profile& profile) {
  if (!(duration > reachable) || !fixed_time_position(start, pf, vf, l, reachable, profile) ||
      !profile.push(duration - reachable, 0.0)) {
    return false;
  }
  // The cruise moves the end by vf·(duration - reachable), the begin's rounding at vf: allowed up to
  // a tenth of the accuracy, as a remainder's past (it would otherwise end 1e-12 m off at 2.1 m, not
  // on its target to the rounding of a member of that motion).
  bool on_target = false;
  return valid_profile(profile, Target{pf, vf, true}, l, &on_target) &&
         (on_target || std::abs(profile.end().position - pf) <= 1e-9 * std::max(1.0, std::abs(pf)));
}

bool time_optimal_velocity(const State& start, double vf, const DofLimits& l, Profile& profile) {
  profile.reset(start);
  const State s = brake(start, l, profile, BrakeFor::acceleration);
  // The position is free, so a wider snap costs nothing but an end velocity off by 1e-12 of the
  // motion's scale, and it keeps a state fed back from a long motion (whose velocity carries the
  // rounding of the larger velocities it passed) on the single final arc instead of a sqrt-sized
  // detour (the current state alone, near its end, is far smaller).
  push(profile, velocity_change(s.velocity, s.acceleration, vf, l, true), vf);
  return true;
}

bool fixed_time_velocity(const State& start, double vf, const DofLimits& l, double T, Profile& profile) {
  Profile prefix;
  prefix.reset(start);
  const State s = brake(start, l, prefix, BrakeFor::acceleration);
  const double Tm = T - prefix.duration();
  if (Tm < 0.0) return false;
  const double J = l.jerk;
  // Peak acceleration ap: arc from a0 to ap, plateau at ap, arc back to zero, filling Tm exactly.
  // The member's end is kept at the target velocity, or with `at_target` false where it integrates.
  auto build = [&](double ap, Profile* out, bool at_target = true) -> double {
    const double t1 = std::abs(ap - s.acceleration) / J;
    const double t3 = std::abs(ap) / J;
    double t2 = Tm - t1 - t3;
    if (t2 < -1e-12 * Tm) return kNaN;  // rounding at the domain's ends gives a plateau of -ulps
    t2 = std::max(t2, 0.0);
    const double j1 = ap >= s.acceleration ? J : -J;
    const double j3 = ap >= 0.0 ? -J : J;
    const State e = integrate(integrate(integrate(s, j1, t1), 0.0, t2), j3, t3);
    if (out) {
      out->push(t1, j1);
      out->push(t2, 0.0);
      out->push(t3, j3);
      out->snap_end({out->end().position, at_target ? vf : out->end().velocity, 0.0});
    }
    return e.velocity - vf;
  };
  double roots[kMaxRoots];
  auto residual = [&](double ap) { return build(ap, nullptr); };
  // The peaks with t2 >= 0: |ap - a0| + |ap| <= J Tm (for a short Tm a sliver of [amin, amax] that
  // a grid over the whole range would miss).
  const double lo = std::max(l.amin, 0.5 * (s.acceleration - J * Tm));
  const double hi = std::min(l.amax, 0.5 * (s.acceleration + J * Tm));
  if (!(lo <= hi)) return false;
  const int n = find_roots(residual, lo, hi, roots);
  // Prefer the smallest peak magnitude: the gentlest motion of that duration.
  int best = -1;
  for (int r = 0; r < n; ++r) {
    Profile m;
    m.reset(s);
    if (std::isnan(build(roots[r], &m))) continue;
    const Target target{0.0, vf, false};
    if (!valid_profile(m, target, {INFINITY, -INFINITY, l.amax, l.amin, l.jerk})) continue;
    if (best < 0 || std::abs(roots[r]) < std::abs(roots[best])) best = r;
  }
  if (best >= 0) {
    profile = prefix;
    build(roots[best], &profile);
    return true;
  }
  // A start whose time-optimal change snaps to the single arc that brings a to zero (the target
  // velocity is that arc's end to rounding) needs the plateau's gain ap·t2 to cancel that rounding,
  // which a plateau of a few ulps cannot: two DOFs on their last arcs of one synchronized motion,
  // fed back 5,389 s in, had minima 1.3e-12 s apart, and the faster one had no root at the slower
  // one's duration.
  // The arc, then a cruise at the target velocity, is that member to rounding. It is validated
  // where it integrates to: its end is kept at the target velocity only because the difference is
  // rounding of the past (as Step 1 keeps it, time_optimal_velocity), up to 1e-9 of the target,
  // which the stored end may not correct by (seed 427 problem 34250: 2.2e-10 m/s, at a jerk of
  // 0.014 m/s³, 6.5e-12 s slower than the fastest DOF).
  if (!snaps_to_single_arc(s.velocity, s.acceleration, vf, l, true)) return false;
  Profile m;
  m.reset(s);
  if (std::isnan(build(0.0, &m, false))) return false;
  if (!valid_profile(m, {0.0, vf, false}, {INFINITY, -INFINITY, l.amax, l.amin, l.jerk})) return false;
  profile = prefix;
  build(0.0, &profile);
  return true;
}

}  // namespace reflexplan::otg::detail
