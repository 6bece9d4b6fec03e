#include "reflexplan/planner/execution.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace reflexplan::planner {

Limits limits_from(const std::vector<collision::JointLimits>& joint_limits) {
  Limits l;
  for (const auto& j : joint_limits) {
    l.velocity.push_back(j.velocity);
    l.acceleration.push_back(j.acceleration);
    l.jerk.push_back(j.jerk);
  }
  return l;
}

otg::Input leg_input(std::span<const double> position, std::span<const double> velocity,
                     std::span<const double> acceleration, const Milestone& target, const Limits& limits,
                     otg::Synchronization synchronization) {
  const std::size_t n = position.size();
  otg::Input in(n);
  for (std::size_t j = 0; j < n; ++j) {
    in.current_position[j] = position[j];
    in.current_velocity[j] = velocity.empty() ? 0.0 : velocity[j];
    in.current_acceleration[j] = acceleration.empty() ? 0.0 : acceleration[j];
    in.target_position[j] = target.position[j];
    in.target_velocity[j] = target.velocity.empty() ? 0.0 : target.velocity[j];
    in.max_velocity[j] = limits.velocity[j];
    in.max_acceleration[j] = limits.acceleration[j];
    in.max_jerk[j] = limits.jerk[j];
  }
  in.synchronization = synchronization;
  in.control_interface = otg::ControlInterface::position;
  return in;
}

Execution::Execution(const Plan& plan) {
  Limits limits{plan.max_velocity, plan.max_acceleration, plan.max_jerk};
  std::vector<double> p = plan.start.position, v = plan.start.velocity, a = plan.start.acceleration;
  for (std::size_t h = 1; h < plan.milestones.size(); ++h) {
    const otg::Input in = leg_input(p, v, a, plan.milestones[h], limits, plan.leg_synchronization(h));
    otg::Trajectory leg(in.dofs());
    std::string reason;
    if (otg::is_error(otg::calculate(in, leg, &reason)))
      throw std::runtime_error("Execution: the OTG rejects leg " + std::to_string(h) + ": " + reason);
    append(std::move(leg));
    p = plan.milestones[h].position;
    v = plan.milestones[h].velocity;
    a.assign(p.size(), 0.0);
  }
}

void Execution::append(otg::Trajectory leg) {
  start_times_.push_back(duration());
  legs_.push_back(std::move(leg));
}

void Execution::at_time(double t, std::span<double> position, std::span<double> velocity,
                        std::span<double> acceleration) const {
  if (legs_.empty()) return;
  // Leg containing t: the last leg whose start time is <= t.
  const auto it = std::upper_bound(start_times_.begin(), start_times_.end(), t);
  std::size_t k = it == start_times_.begin() ? 0 : static_cast<std::size_t>(it - start_times_.begin()) - 1;
  const otg::Trajectory& leg = legs_[k];
  double local = std::clamp(t - start_times_[k], 0.0, leg.duration);
  leg.at_time(local, position.data(), velocity.data(), acceleration.data());
}

std::vector<double> peak_speeds(const otg::Trajectory& trajectory) {
  std::vector<double> peak(trajectory.dofs(), 0.0);
  for (std::size_t d = 0; d < trajectory.dofs(); ++d) {
    const otg::Profile& pr = trajectory.profiles[d];
    double m = std::abs(pr.start.velocity);
    otg::State s = pr.start;
    for (std::size_t k = 0; k < pr.count; ++k) {
      const double j = pr.segments[k].jerk, T = pr.segments[k].duration;
      if (j != 0.0) {
        const double ts = -s.acceleration / j;  // where the acceleration crosses zero
        if (ts > 0.0 && ts < T) m = std::max(m, std::abs(otg::integrate(s, j, ts).velocity));
      }
      s = pr.ends[k];
      m = std::max(m, std::abs(s.velocity));
    }
    peak[d] = m;
  }
  return peak;
}

}  // namespace reflexplan::planner
