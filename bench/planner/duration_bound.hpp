#pragma once
// A lower bound on the executed duration of a polyline (benchmark figures, docs/planner.md).
#include <algorithm>
#include <cmath>
#include <vector>

#include "reflexplan/otg/otg.hpp"
#include "reflexplan/planner/execution.hpp"

namespace reflexplan::test {

// A lower bound on the duration of any jerk-limited execution through the vertices in order,
// from rest to rest: each DOF must stop where its coordinate sequence reverses (at or beyond the
// vertex), so it needs at least the sum of its time-optimal rest-to-rest durations over its
// monotone runs; the execution takes at least the largest of these sums.
inline double duration_lower_bound(const std::vector<std::vector<double>>& path, const planner::Limits& limits) {
  double best = 0.0;
  for (std::size_t j = 0; j < limits.dofs(); ++j) {
    double total = 0.0, run = 0.0;
    int dir = 0;
    auto rest_to_rest = [&](double d) {
      if (d <= 0.0) return 0.0;
      otg::Input in(1);
      in.target_position = {d};
      in.max_velocity = {limits.velocity[j]};
      in.max_acceleration = {limits.acceleration[j]};
      in.max_jerk = {limits.jerk[j]};
      otg::Trajectory t(1);
      otg::calculate(in, t);
      return t.duration;
    };
    for (std::size_t k = 1; k < path.size(); ++k) {
      const double d = path[k][j] - path[k - 1][j];
      if (d == 0.0) continue;
      const int s = d > 0 ? 1 : -1;
      if (dir != 0 && s != dir) {
        total += rest_to_rest(run);
        run = 0.0;
      }
      dir = s;
      run += std::abs(d);
    }
    total += rest_to_rest(run);
    best = std::max(best, total);
  }
  return best;
}


}  // namespace reflexplan::test
