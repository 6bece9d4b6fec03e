#include "reflexplan/otg/profile.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

namespace reflexplan::otg {

namespace {

// std::nextafter towards +inf and towards 0 without the library call for positive finite x (the
// neighbouring doubles are the neighbouring bit patterns there); the call itself otherwise.
double next_up(double x) {
  if (!(x > 0.0) || !std::isfinite(x)) return std::nextafter(x, INFINITY);
  return std::bit_cast<double>(std::bit_cast<std::uint64_t>(x) + 1);
}
double next_down(double x) {
  if (!(x > 0.0) || !std::isfinite(x)) return std::nextafter(x, 0.0);
  return std::bit_cast<double>(std::bit_cast<std::uint64_t>(x) - 1);
}

}  // namespace

void Profile::snap_end(const State& exact) {
  if (count == 0) return;
  ends[count - 1] = exact;
  Segment& last = segments[count - 1];
  if (exact.acceleration != 0.0 || last.jerk == 0.0) return;
  double a = start.acceleration;
  for (std::size_t k = 0; k + 1 < count; ++k) a = a + segments[k].jerk * segments[k].duration;
  const double j = last.jerk;
  double best = last.duration;
  const double s0 = a + j * last.duration;
  double best_residual = std::abs(s0);
  double up = last.duration, down = last.duration;
  // Rounding is monotone, so a + j·t as computed is monotone in t: once a side's residual has the
  // sign it moves towards (j's going up, the other going down), that side only moves away from zero
  // and can no longer improve on the best (which only a strictly smaller residual replaces).
  bool up_open = (s0 > 0.0) != (j > 0.0), down_open = (s0 < 0.0) != (j > 0.0);
  for (int i = 0; i < 8 && best_residual != 0.0 && (up_open || down_open); ++i) {
    if (up_open) {
      up = next_up(up);
      const double s = a + j * up;
      if (std::abs(s) < best_residual) {
        best_residual = std::abs(s);
        best = up;
      }
      up_open = (s > 0.0) != (j > 0.0) && s != 0.0;
    }
    if (down_open && best_residual != 0.0) {
      down = next_down(down);
      const double s = a + j * down;
      if (std::abs(s) < best_residual) {
        best_residual = std::abs(s);
        best = down;
      }
      down_open = (s < 0.0) != (j > 0.0) && s != 0.0;
    }
  }
  last.duration = best;
}

State Profile::at_time(double t, double* jerk) const {
  double elapsed = 0.0;
  for (std::size_t k = 0; k < count; ++k) {
    const Segment& seg = segments[k];
    if (t <= elapsed + seg.duration) {
      if (jerk) *jerk = seg.jerk;
      // Far from the start, t - elapsed carries the rounding of large times; multiplied by a large
      // jerk it could push the acceleration past the segment's end values, which bound it exactly.
      const State& from = k ? ends[k - 1] : start;
      State s = integrate(from, seg.jerk, std::clamp(t - elapsed, 0.0, seg.duration));
      s.acceleration = std::clamp(s.acceleration, std::min(from.acceleration, ends[k].acceleration),
                                  std::max(from.acceleration, ends[k].acceleration));
      return s;
    }
    elapsed += seg.duration;
  }
  if (jerk) *jerk = 0.0;
  return integrate(end(), 0.0, std::max(0.0, t - elapsed));
}

PositionExtrema Profile::position_extrema() const {
  PositionExtrema e{start.position, start.position, 0.0, 0.0};
  auto consider = [&e](double p, double t) {
    if (p < e.min) {
      e.min = p;
      e.t_min = t;
    }
    if (p > e.max) {
      e.max = p;
      e.t_max = t;
    }
  };
  State s = start;
  double elapsed = 0.0;
  for (std::size_t k = 0; k < count; ++k) {
    const Segment& seg = segments[k];
    // Velocity on the segment: v + a τ + j τ²/2; its roots in (0, duration) are position extrema.
    const double qa = seg.jerk / 2.0, qb = s.acceleration, qc = s.velocity;
    double roots[2];
    int n = 0;
    if (std::abs(qa) < 1e-300) {
      if (std::abs(qb) > 1e-300) roots[n++] = -qc / qb;
    } else {
      const double disc = qb * qb - 4.0 * qa * qc;
      if (disc >= 0.0) {
        const double sq = std::sqrt(disc);
        const double q = -0.5 * (qb + std::copysign(sq, qb));
        if (q != 0.0) {
          roots[n++] = q / qa;
          roots[n++] = qc / q;
        } else {
          roots[n++] = 0.0;
        }
      }
    }
    for (int r = 0; r < n; ++r) {
      if (roots[r] > 0.0 && roots[r] < seg.duration) {
        consider(integrate(s, seg.jerk, roots[r]).position, elapsed + roots[r]);
      }
    }
    s = ends[k];
    elapsed += seg.duration;
    consider(s.position, elapsed);
  }
  return e;
}

}  // namespace reflexplan::otg
