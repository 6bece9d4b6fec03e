#pragma once
/// @file
/// The OTG execution of milestones (seed 9.3): target = milestone h until it is reached, then
/// milestone h+1. Each leg is one `otg::calculate` from the end state of the previous leg (exactly
/// the previous milestone's position and velocity, zero acceleration) to the next milestone.

#include <span>
#include <string>
#include <vector>

#include "reflexplan/otg/calculator.hpp"
#include "reflexplan/otg/input.hpp"
#include "reflexplan/otg/trajectory.hpp"
#include "reflexplan/planner/types.hpp"

namespace reflexplan::planner {

/// OTG limits of one robot: per DOF max velocity, acceleration, jerk (> 0).
struct Limits {
  std::vector<double> velocity, acceleration, jerk;
  std::size_t dofs() const { return velocity.size(); }
};

/// Limits from JointLimits (velocity, acceleration, jerk fields).
Limits limits_from(const std::vector<collision::JointLimits>& joint_limits);

/// The OTG input of one leg: current state (p, v, a) to target (milestone position, velocity).
otg::Input leg_input(std::span<const double> position, std::span<const double> velocity,
                     std::span<const double> acceleration, const Milestone& target, const Limits& limits,
                     otg::Synchronization synchronization);

/// The chained OTG trajectory through all milestones of a plan.
class Execution {
 public:
  Execution() = default;
  /// Rebuilds the legs of `plan` with otg::calculate. Throws std::runtime_error naming the leg if the
  /// OTG rejects one (it does not for plans returned by Planner::plan).
  explicit Execution(const Plan& plan);

  /// Appends a leg that starts at duration().
  void append(otg::Trajectory leg);

  std::size_t dofs() const { return legs_.empty() ? 0 : legs_.front().dofs(); }
  double duration() const { return start_times_.empty() ? 0.0 : start_times_.back() + legs_.back().duration; }
  const std::vector<otg::Trajectory>& legs() const { return legs_; }
  /// Start time of each leg (s).
  const std::vector<double>& start_times() const { return start_times_; }

  /// State of motion at time t (s): position, velocity, acceleration (sizes dofs()). Before 0, the
  /// start; after duration(), the goal at rest.
  void at_time(double t, std::span<double> position, std::span<double> velocity,
               std::span<double> acceleration) const;

 private:
  std::vector<otg::Trajectory> legs_;
  std::vector<double> start_times_;
};

/// Largest |velocity| of each DOF over the trajectory (exact, from the jerk segments).
std::vector<double> peak_speeds(const otg::Trajectory& trajectory);

}  // namespace reflexplan::planner
