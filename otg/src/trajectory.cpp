#include "reflexplan/otg/trajectory.hpp"

namespace reflexplan::otg {

bool BlockedIntervals::blocks(double t) const {
  for (std::size_t k = 0; k < count; ++k) {
    // A duration within rounding of the begin is reachable: it is the end of the branch before.
    const double tol = 1e-9 * std::max(1.0, intervals[k].begin);
    if (t > intervals[k].begin + tol && t < intervals[k].end) return true;
  }
  return false;
}

Trajectory::Trajectory(std::size_t dofs) : min_durations(dofs, 0.0), blocked_intervals(dofs), profiles(dofs) {}

void Trajectory::at_time(double t, double* position, double* velocity, double* acceleration, double* jerk) const {
  for (std::size_t i = 0; i < profiles.size(); ++i) {
    double j = 0.0;
    const State s = profiles[i].at_time(t, &j);
    position[i] = s.position;
    velocity[i] = s.velocity;
    acceleration[i] = s.acceleration;
    if (jerk) jerk[i] = j;
  }
}

void Trajectory::at_time(double t, std::vector<double>& position, std::vector<double>& velocity,
                         std::vector<double>& acceleration) const {
  position.resize(dofs());
  velocity.resize(dofs());
  acceleration.resize(dofs());
  at_time(t, position.data(), velocity.data(), acceleration.data());
}

PositionExtrema Trajectory::position_extrema(std::size_t dof) const {
  return profiles[dof].position_extrema();
}

}  // namespace reflexplan::otg
