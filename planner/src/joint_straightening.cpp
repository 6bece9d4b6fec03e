#include "joint_straightening.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "configuration_space.hpp"

namespace reflexplan::planner::detail {

using Path = std::vector<std::vector<double>>;

std::size_t joint_reversals(const Path& path, std::size_t j) {
  std::size_t count = 0;
  int dir = 0;
  for (std::size_t k = 1; k < path.size(); ++k) {
    const double d = path[k][j] - path[k - 1][j];
    if (d == 0.0) continue;
    const int s = d > 0.0 ? 1 : -1;
    if (dir != 0 && s != dir) ++count;
    dir = s;
  }
  return count;
}

std::size_t joint_reversals(const Path& path) {
  std::size_t count = 0;
  if (!path.empty())
    for (std::size_t j = 0; j < path[0].size(); ++j) count += joint_reversals(path, j);
  return count;
}

double rest_to_rest_duration(double d, double v, double a, double jerk) {
  if (!(d > 0.0)) return 0.0;
  const double jerk_only = 4.0 * std::cbrt(d / (2.0 * jerk));  // peak acceleration below a
  if (v * jerk >= a * a) {
    // The acceleration limit is reached on the way to v.
    if (d >= v * (v / a + a / jerk)) return d / v + v / a + a / jerk;
    const double c = a * a / jerk;
    const double peak = 0.5 * (-c + std::sqrt(c * c + 4.0 * a * d));  // peak velocity
    return peak >= c ? 2.0 * (peak / a + a / jerk) : jerk_only;
  }
  // v is reached before the acceleration limit.
  if (d >= 2.0 * v * std::sqrt(v / jerk)) return d / v + 2.0 * std::sqrt(v / jerk);
  return jerk_only;
}

double straightening_cost(const Path& path, const Limits& limits) {
  const std::size_t n = limits.dofs();
  double stop_and_go = 0.0;
  for (std::size_t k = 1; k < path.size(); ++k) {
    double len2 = 0.0;
    for (std::size_t j = 0; j < n; ++j) len2 += (path[k][j] - path[k - 1][j]) * (path[k][j] - path[k - 1][j]);
    if (len2 == 0.0) continue;
    const double len = std::sqrt(len2);
    double v = INFINITY, a = INFINITY, jk = INFINITY;
    for (std::size_t j = 0; j < n; ++j) {
      const double d = std::abs(path[k][j] - path[k - 1][j]);
      if (d == 0.0) continue;
      v = std::min(v, limits.velocity[j] * len / d);
      a = std::min(a, limits.acceleration[j] * len / d);
      jk = std::min(jk, limits.jerk[j] * len / d);
    }
    stop_and_go += rest_to_rest_duration(len, v, a, jk);
  }
  return stop_and_go + execution_lower_bound(path, limits);
}

double execution_lower_bound(const Path& path, const Limits& limits) {
  double bound = 0.0;
  for (std::size_t j = 0; j < limits.dofs(); ++j) {
    double total = 0.0, run = 0.0;
    int dir = 0;
    for (std::size_t k = 1; k < path.size(); ++k) {
      const double d = path[k][j] - path[k - 1][j];
      if (d == 0.0) continue;
      const int s = d > 0.0 ? 1 : -1;
      if (dir != 0 && s != dir) {
        total += rest_to_rest_duration(run, limits.velocity[j], limits.acceleration[j], limits.jerk[j]);
        run = 0.0;
      }
      dir = s;
      run += std::abs(d);
    }
    total += rest_to_rest_duration(run, limits.velocity[j], limits.acceleration[j], limits.jerk[j]);
    bound = std::max(bound, total);
  }
  return bound;
}

namespace {

// A joint-wise change must shorten the estimated execution (straightening_cost) by at least this
// fraction. Changes that only tidy joints that never limit the motion (0: also cost-neutral ones)
// need certified checks of every edge they touch: on the mobile manipulator +70 % collision checks
// per plan (about 30 ms) for about 1 % of executed duration; with 1e-4, +3 % checks.
constexpr double kMinGain = 1e-4;
constexpr double kFillFractions[] = {1.0, 0.5, 0.25};

// The monotone least-squares fit of x (non-decreasing when `up`, else non-increasing), by pool
// adjacent violators.
std::vector<double> isotonic(const std::vector<double>& x, bool up) {
  std::vector<double> mean, weight;
  for (double xi : x) {
    mean.push_back(up ? xi : -xi);
    weight.push_back(1.0);
    while (mean.size() > 1 && mean[mean.size() - 2] > mean.back()) {
      const std::size_t b = mean.size() - 1;
      mean[b - 1] = (mean[b - 1] * weight[b - 1] + mean[b] * weight[b]) / (weight[b - 1] + weight[b]);
      weight[b - 1] += weight[b];
      mean.pop_back();
      weight.pop_back();
    }
  }
  std::vector<double> out;
  for (std::size_t b = 0; b < mean.size(); ++b)
    for (int i = 0; i < static_cast<int>(weight[b] + 0.5); ++i) out.push_back(up ? mean[b] : -mean[b]);
  return out;
}

}  // namespace

JointStraighteningStats straighten_joints(collision::CollisionWorld& world, const std::vector<bool>& continuous,
                                          const Limits& limits,
                                          const std::function<bool(std::span<const double>)>& admissible, Path& path) {
  JointStraighteningStats stats;
  if (path.size() < 3) return stats;
  const std::size_t n = path[0].size();
  std::size_t reversals = joint_reversals(path);
  double cost = straightening_cost(path, limits);
  std::vector<double> scratch;
  std::vector<Segment> segments;
  std::vector<char> changed;

  // Takes `c` (same vertex count as `path`) when every changed vertex is admissible and every edge
  // touching one passes the certified check.
  auto take = [&](const Path& c, std::size_t c_reversals, double c_cost) {
    const std::size_t m = path.size();
    changed.assign(m, 0);
    for (std::size_t k = 1; k < m; ++k) {
      changed[k] = c[k] != path[k];
      if (changed[k] && !admissible(c[k])) return false;
    }
    segments.clear();
    for (std::size_t k = 1; k < m; ++k)
      if (changed[k - 1] || changed[k]) segments.push_back({c[k - 1], c[k]});
    if (segments.empty()) return false;
    if (!segments_free(world, segments, scratch)) {
      ++stats.rejected;
      return false;
    }
    path = c;
    reversals = c_reversals;
    cost = c_cost;
    ++stats.accepted;
    return true;
  };
  // No more reversals, and the estimated execution at least `gain` (relative) shorter.
  auto no_worse = [&](const Path& c, std::size_t& c_reversals, double& c_cost, double gain = kMinGain) {
    c_reversals = joint_reversals(c);
    if (c_reversals > reversals) return false;
    c_cost = straightening_cost(c, limits);
    return c_cost <= cost * (1.0 - gain);
  };

  for (int round = 0; round < 2; ++round) {
    const std::size_t accepted_before = stats.accepted, removed_before = stats.removed;
    const std::size_t m = path.size();
    // Joints by excess travel (travel beyond |goal - start|, the goal the short way round for a
    // continuous joint), largest first; joints without excess are left alone.
    std::vector<double> excess(n, 0.0);
    for (std::size_t j = 0; j < n; ++j) {
      double travel = 0.0;
      for (std::size_t k = 1; k < m; ++k) travel += std::abs(path[k][j] - path[k - 1][j]);
      double direct = path.back()[j] - path[0][j];
      if (continuous[j]) direct = wrap_angle(direct);
      excess[j] = travel - std::abs(direct);
    }
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return excess[x] > excess[y]; });

    struct Candidate {
      Path path;
      std::size_t reversals;
      double cost;
    };
    std::vector<std::pair<std::size_t, std::vector<Candidate>>> per_joint;
    for (std::size_t j : order) {
      if (!(excess[j] > 1e-9)) break;
      const double s = path[0][j], g = path.back()[j];
      std::vector<double> goals;
      if (continuous[j] && std::abs(s + wrap_angle(g - s) - g) > 1e-9) goals.push_back(s + wrap_angle(g - s));
      goals.push_back(g);
      // Arc-length fractions of the interior vertices.
      std::vector<double> f(m, 0.0);
      for (std::size_t k = 1; k < m; ++k) {
        double l2 = 0.0;
        for (std::size_t i = 0; i < n; ++i) l2 += (path[k][i] - path[k - 1][i]) * (path[k][i] - path[k - 1][i]);
        f[k] = f[k - 1] + std::sqrt(l2);
      }
      for (std::size_t k = 1; k < m; ++k) f[k] = f.back() > 0.0 ? f[k] / f.back() : 0.0;
      std::vector<double> interior;
      for (std::size_t k = 1; k + 1 < m; ++k) interior.push_back(path[k][j]);

      std::vector<Candidate> candidates;
      for (double goal : goals) {
        const std::vector<double> fit = isotonic(interior, goal >= s);
        for (int kind = 0; kind < 4; ++kind) {
          Candidate c{path, 0, 0.0};
          c.path.back()[j] = goal;
          for (std::size_t k = 1; k + 1 < m; ++k) {
            double& x = c.path[k][j];
            switch (kind) {
              case 0:
                x = s + f[k] * (goal - s);
                break;  // straight run
              case 1:
                x = s;
                break;  // hold the start value
              case 2:
                x = goal;
                break;  // hold the goal value
              default:
                x = std::clamp(fit[k - 1], std::min(s, goal), std::max(s, goal));
                break;  // monotone fit
            }
          }
          if (c.path != path && no_worse(c.path, c.reversals, c.cost)) candidates.push_back(std::move(c));
        }
      }
      // Cheapest first.
      std::stable_sort(candidates.begin(), candidates.end(),
                       [](const Candidate& x, const Candidate& y) { return x.cost < y.cost; });
      if (!candidates.empty()) per_joint.push_back({j, std::move(candidates)});
    }
    // All joints' best candidates at once (one certification when it passes), else joint by joint,
    // the certified checks only for each joint's few best.
    bool all_at_once = false;
    if (per_joint.size() > 1) {
      Path c = path;
      for (const auto& [j, candidates] : per_joint)
        for (std::size_t k = 0; k < m; ++k) c[k][j] = candidates.front().path[k][j];
      std::size_t r;
      double co;
      all_at_once = no_worse(c, r, co) && take(c, r, co);
    }
    if (!all_at_once) {
      for (const auto& [j, candidates] : per_joint) {
        for (std::size_t c = 0; c < std::min<std::size_t>(candidates.size(), 3); ++c) {
          // Re-apply the joint's column to the current path (earlier joints may have changed it).
          Path cand = path;
          for (std::size_t k = 0; k < m; ++k) cand[k][j] = candidates[c].path[k][j];
          std::size_t r;
          double co;
          if (no_worse(cand, r, co) && take(cand, r, co)) break;
        }
      }
    }

    // Per joint and interior vertex where it reverses: fill the excursion — the vertices between
    // the neighbouring turning points (or path ends) beyond the nearer one's level are clamped to
    // that level, which removes the reversal.
    for (std::size_t j = 0; j < n; ++j) {
      for (std::size_t k = 1; k + 1 < path.size(); ++k) {
        const std::size_t mm = path.size();
        const double b = path[k][j];
        const double dl = b - path[k - 1][j], dr = b - path[k + 1][j];
        if (!(dl * dr > 0.0)) continue;           // not a strict local extremum
        const double up = dl > 0.0 ? 1.0 : -1.0;  // +1: a peak, -1: a trough
        std::size_t l = k, r = k;
        while (l > 0 && up * (path[l][j] - path[l - 1][j]) >= 0.0) --l;
        while (r + 1 < mm && up * (path[r][j] - path[r + 1][j]) >= 0.0) ++r;
        const double level = up > 0.0 ? std::max(path[l][j], path[r][j]) : std::min(path[l][j], path[r][j]);
        // The whole excursion, else its tip (half, a quarter of the way to the level).
        for (double alpha : kFillFractions) {
          const double h = b + alpha * (level - b);
          Path cand = path;
          for (std::size_t i = l + 1; i < r; ++i)
            if (up * (cand[i][j] - h) > 0.0) cand[i][j] = h;
          std::size_t rv;
          double co;
          if (no_worse(cand, rv, co) && take(cand, rv, co)) break;
        }
      }
    }

    // Vertices whose neighbours see each other.
    for (std::size_t k = 1; k + 1 < path.size();) {
      Path cand = path;
      cand.erase(cand.begin() + static_cast<std::ptrdiff_t>(k));
      std::size_t r;
      double co;
      const Segment e{path[k - 1], path[k + 1]};
      if (no_worse(cand, r, co, 0.0) && segments_free(world, std::span<const Segment>(&e, 1), scratch)) {
        path = std::move(cand);
        reversals = r;
        cost = co;
        ++stats.removed;
      } else {
        ++k;
      }
    }
    if (stats.accepted == accepted_before && stats.removed == removed_before) break;
    if (path.size() < 3) break;
  }
  return stats;
}

}  // namespace reflexplan::planner::detail
