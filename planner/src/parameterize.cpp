// OTG time parameterization through milestones with velocity vectors, validated leg by leg, with
// velocity shrinking down to zero (seed 9.3, 9.4).
#include <algorithm>
#include <cmath>
#include <sstream>

#include "reflexplan/planner/velocities.hpp"

namespace reflexplan::planner {
namespace {

bool all_zero(const std::vector<double>& x) {
  return std::all_of(x.begin(), x.end(), [](double v) { return v == 0.0; });
}

struct LegCheck {
  bool ok = false;
  std::string reason;
  double duration = 0.0;
};

// True when the leg moves on the straight segment from a to b without leaving it (phase-synchronized
// rest-to-rest motion); then the segment check is the exact certificate of the leg.
bool moves_on_segment(const otg::Trajectory& leg, const std::vector<double>& a, const std::vector<double>& b) {
  const std::size_t n = a.size();
  double len2 = 0.0;
  for (std::size_t j = 0; j < n; ++j) len2 += (b[j] - a[j]) * (b[j] - a[j]);
  const double len = std::sqrt(len2);
  const double tol = 1e-9 * (1.0 + len);
  for (std::size_t j = 0; j < n; ++j) {
    const otg::PositionExtrema e = leg.position_extrema(j);
    if (e.min < std::min(a[j], b[j]) - tol || e.max > std::max(a[j], b[j]) + tol) return false;
  }
  if (len == 0.0) return true;
  std::vector<double> p(n), v(n), acc(n);
  constexpr int kSamples = 64;
  for (int k = 1; k < kSamples; ++k) {
    leg.at_time(leg.duration * k / kSamples, p, v, acc);
    double s = 0.0;
    for (std::size_t j = 0; j < n; ++j) s += (p[j] - a[j]) * (b[j] - a[j]);
    s /= len2;
    double dev2 = 0.0;
    for (std::size_t j = 0; j < n; ++j) {
      const double d = p[j] - (a[j] + s * (b[j] - a[j]));
      dev2 += d * d;
    }
    if (std::sqrt(dev2) > tol) return false;
  }
  return true;
}

}  // namespace

Parameterization parameterize(collision::CollisionWorld& world, const StartState& start,
                              const std::vector<std::vector<double>>& positions, const Limits& limits,
                              const VelocityOptions& options) {
  Parameterization out;
  const collision::RobotModel& model = world.model();
  const std::size_t dofs = model.dof();
  const std::size_t n = positions.size();
  if (n < 1 || positions[0] != start.position) {
    out.error = PlanError::invalid_input;
    out.message = "parameterize: positions[0] must equal the start position";
    return out;
  }
  const std::vector<double> zero(dofs, 0.0);
  const std::vector<double> start_v = start.velocity.empty() ? zero : start.velocity;
  const std::vector<double> start_a = start.acceleration.empty() ? zero : start.acceleration;

  std::vector<std::vector<double>> nominal =
      options.enabled ? nominal_velocities(positions, start_v, limits, options.scale)
                      : std::vector<std::vector<double>>(n, zero);
  nominal[0] = start_v;
  nominal[n - 1] = zero;
  std::vector<std::vector<double>> vel = nominal;
  std::vector<unsigned> level(n, 0);
  std::vector<bool> shrunk(n, false);
  std::vector<double> durations(n > 0 ? n - 1 : 0, 0.0);

  auto shrink = [&](std::size_t h) {
    ++level[h];
    shrunk[h] = true;
    if (level[h] > options.halvings) {
      vel[h] = zero;
    } else {
      const double f = std::ldexp(1.0, -static_cast<int>(level[h]));
      for (std::size_t j = 0; j < dofs; ++j) vel[h][j] = nominal[h][j] * f;
    }
  };

  otg::Trajectory leg(dofs);
  std::vector<double> p(dofs), v(dofs), a(dofs);
  auto check_leg = [&](std::size_t h) {
    LegCheck r;
    const std::vector<double>& acc = h == 1 ? start_a : zero;
    Milestone target{positions[h], vel[h]};
    const otg::Input in = leg_input(positions[h - 1], vel[h - 1], acc, target, limits, otg::Synchronization::phase);
    ++out.otg_calculations;
    std::string reason;
    if (otg::is_error(otg::calculate(in, leg, &reason))) {
      r.reason = "OTG: " + reason;
      return r;
    }
    r.duration = leg.duration;
    for (std::size_t j = 0; j < dofs; ++j) {
      const collision::JointLimits& lim = model.limits()[j];
      if (!std::isfinite(lim.lower) && !std::isfinite(lim.upper)) continue;
      const otg::PositionExtrema e = leg.position_extrema(j);
      const double tol = 1e-9 * (1.0 + std::abs(lim.upper - lim.lower));
      if (e.min < lim.lower - tol || e.max > lim.upper + tol) {
        std::ostringstream s;
        s << "joint '" << model.dof_names()[j] << "' leaves its limits [" << lim.lower << ", " << lim.upper
          << "]: reaches [" << e.min << ", " << e.max << "]";
        r.reason = s.str();
        return r;
      }
    }
    collision::SweepReport sweep;
    if (all_zero(vel[h - 1]) && all_zero(acc) && all_zero(vel[h]) && moves_on_segment(leg, positions[h - 1], positions[h])) {
      sweep = world.check_segment(positions[h - 1], positions[h]);
    } else {
      const std::vector<double> speeds = peak_speeds(leg);
      sweep = world.check_trajectory(
          [&](double t, std::span<double> q) {
            leg.at_time(t, p.data(), v.data(), a.data());
            std::copy(p.begin(), p.end(), q.begin());
          },
          0.0, leg.duration, speeds);
    }
    if (!sweep.collision_free) {
      std::ostringstream s;
      s << "collision at t = " << sweep.time << " s of the leg: " << sweep.contact.describe(model);
      r.reason = s.str();
      return r;
    }
    r.ok = true;
    return r;
  };

  std::size_t h = 1;
  while (h < n) {
    const LegCheck r = check_leg(h);
    if (r.ok) {
      durations[h - 1] = r.duration;
      ++h;
      continue;
    }
    if (h + 1 < n && !all_zero(vel[h])) {
      shrink(h);
      continue;
    }
    if (h >= 2 && !all_zero(vel[h - 1])) {
      shrink(h - 1);
      --h;
      continue;
    }
    std::ostringstream s;
    s << "leg " << h << " of " << n - 1 << " fails with zero milestone velocities: " << r.reason;
    out.error = h == 1 && (!all_zero(start_v) || !all_zero(start_a)) ? PlanError::start_motion_unsafe
                                                                     : PlanError::parameterization_failed;
    out.message = s.str();
    return out;
  }
  for (std::size_t i = 0; i < n; ++i) out.milestones.push_back({positions[i], vel[i]});
  out.leg_durations = durations;
  out.shrunk_milestones = static_cast<std::size_t>(std::count(shrunk.begin(), shrunk.end(), true));
  return out;
}

}  // namespace reflexplan::planner
