#include "reflexplan/planner/velocities.hpp"

#include "edge_directions.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace reflexplan::planner {
namespace {

using detail::norm;

// Distance a jerk-limited motion (jerk j, acceleration a) covers from rest to speed s along a line
// with a symmetric acceleration profile: the mean speed is s/2.
double distance_to_speed(double s, double a, double j) {
  const double t = s <= a * a / j ? 2.0 * std::sqrt(s / j) : s / a + a / j;
  return 0.5 * s * t;
}

}  // namespace

std::vector<std::vector<double>> nominal_velocities(const std::vector<std::vector<double>>& positions,
                                                    const std::vector<double>& start_velocity, const Limits& limits,
                                                    double scale) {
  const std::size_t n = positions.size();
  std::vector<std::vector<double>> out(n);
  if (n == 0) return out;
  const std::size_t dofs = positions.front().size();
  for (auto& v : out) v.assign(dofs, 0.0);
  if (!start_velocity.empty()) out[0] = start_velocity;
  for (std::size_t i = 1; i + 1 < n; ++i) {
    std::vector<double> din, dout;
    double lengths[2];
    if (!detail::unit_edge_directions(positions, i, din, dout, lengths)) continue;
    double cosine = 0.0;
    std::vector<double> b(dofs);
    for (std::size_t j = 0; j < dofs; ++j) {
      cosine += din[j] * dout[j];
      b[j] = din[j] + dout[j];
    }
    const double lb = norm(b);
    if (lb < 1e-9) continue;  // reversal
    for (double& x : b) x /= lb;
    // Limits scaled to the bisector line.
    double v_line = std::numeric_limits<double>::infinity(), a_line = v_line, j_line = v_line;
    for (std::size_t j = 0; j < dofs; ++j) {
      const double c = std::abs(b[j]);
      if (c < 1e-12) continue;
      v_line = std::min(v_line, limits.velocity[j] / c);
      a_line = std::min(a_line, limits.acceleration[j] / c);
      j_line = std::min(j_line, limits.jerk[j] / c);
    }
    if (!std::isfinite(v_line)) continue;
    // Speed reachable from rest over half the shorter edge (bisection on the monotone distance).
    const double half = std::min(lengths[0], lengths[1]);
    double lo = 0.0, hi = v_line;
    if (distance_to_speed(hi, a_line, j_line) > half) {
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        (distance_to_speed(mid, a_line, j_line) <= half ? lo : hi) = mid;
      }
    } else {
      lo = hi;
    }
    const double turn = std::sqrt(0.5 * (1.0 + cosine));
    const double speed = scale * turn * lo;
    for (std::size_t j = 0; j < dofs; ++j) out[i][j] = speed * b[j];
  }
  return out;
}

}  // namespace reflexplan::planner
