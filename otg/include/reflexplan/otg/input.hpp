#pragma once
/// @file
/// The inputs of one control cycle (the seed's W_i): state of motion M_i, target, limits B_i,
/// selection S_i and the global options. SI units: positions in m or rad, velocities in m/s or rad/s,
/// accelerations in m/s² or rad/s², jerks in m/s³ or rad/s³, times in s. One entry per DOF.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace reflexplan::otg {

/// The most DOFs one generator serves; the per-cycle path uses fixed-size storage up to this.
inline constexpr std::size_t kMaxDofs = 16;

/// How the enabled DOFs are coordinated in time (seed ch. 5 and 6).
enum class Synchronization {
  time,   ///< all enabled DOFs reach their targets at the same instant (default)
  phase,  ///< homothetic: one profile shape for all DOFs, a straight line in position space when
          ///< the seed's conditions hold; otherwise falls back to `time`
  none,   ///< every DOF moves time-optimally on its own
};

/// What the target prescribes (seed ch. 7.3).
enum class ControlInterface {
  position,  ///< reach target position and target velocity with zero acceleration
  velocity,  ///< reach target velocity with zero acceleration; position is free (open-loop velocity
             ///< control; with target velocity 0 this is the time-optimal stop)
};

/// All inputs of one cycle. Construct with the number of DOFs; then set the fields.
struct Input {
  explicit Input(std::size_t dofs = 0);

  std::size_t dofs() const { return current_position.size(); }

  std::vector<double> current_position;      ///< p_i
  std::vector<double> current_velocity;      ///< v_i (default 0)
  std::vector<double> current_acceleration;  ///< a_i (default 0)
  std::vector<double> target_position;       ///< P_i^trgt (ignored by the velocity interface)
  std::vector<double> target_velocity;       ///< V_i^trgt (default 0)
  std::vector<double> max_velocity;          ///< V_i^max > 0
  std::vector<double> max_acceleration;      ///< A_i^max > 0
  std::vector<double> max_jerk;              ///< J_i^max > 0, finite
  /// Optional directional minima (< 0); when absent, -max_velocity / -max_acceleration.
  std::optional<std::vector<double>> min_velocity;
  std::optional<std::vector<double>> min_acceleration;
  /// The selection vector S_i. A disabled DOF is not synchronized: it keeps its acceleration
  /// (zero jerk) and its position and velocity are integrated.
  std::vector<bool> enabled;

  Synchronization synchronization = Synchronization::time;
  ControlInterface control_interface = ControlInterface::position;
  /// Optional lower bound on the synchronized duration (s).
  std::optional<double> minimum_duration;

  double min_velocity_of(std::size_t dof) const { return min_velocity ? (*min_velocity)[dof] : -max_velocity[dof]; }
  double min_acceleration_of(std::size_t dof) const {
    return min_acceleration ? (*min_acceleration)[dof] : -max_acceleration[dof];
  }

  bool operator==(const Input&) const = default;
};

/// Checks sizes, finiteness and signs. Returns true when valid; otherwise writes a reason that names
/// the field and DOF at fault (e.g. "max_jerk[2] must be > 0, got 0") into `reason` (at most `size`
/// bytes, NUL-terminated). Allocates nothing: usable in the per-cycle path.
bool validate(const Input& input, char* reason, std::size_t size);

/// The same check; returns an empty string when valid, otherwise the reason.
std::string validate(const Input& input);

const char* to_string(Synchronization s);
const char* to_string(ControlInterface c);

}  // namespace reflexplan::otg
