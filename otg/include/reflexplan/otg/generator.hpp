#pragma once
/// @file
/// The per-cycle on-line trajectory generator (seed ch. 4.1): call `update` once per control cycle.

#include <cstddef>
#include <vector>

#include "reflexplan/otg/input.hpp"
#include "reflexplan/otg/result.hpp"
#include "reflexplan/otg/trajectory.hpp"

namespace reflexplan::otg {

/// The next state of motion, one entry per DOF.
struct Output {
  explicit Output(std::size_t dofs = 0);

  std::vector<double> new_position;
  std::vector<double> new_velocity;
  std::vector<double> new_acceleration;
  std::vector<double> new_jerk;
  /// Time since the stored trajectory was calculated, at the new state (s).
  double time = 0.0;
  /// True when this cycle recomputed the trajectory (the input was not the predicted one).
  bool new_calculation = false;
  /// The trajectory the new state lies on.
  Trajectory trajectory;
  /// Reason text when update returned an error; points to static or generator-owned storage.
  const char* error = "";

  /// Copies the new state into the input's current state (the usual feedback of the outputs).
  void pass_to_input(Input& input) const;
};

/// Memoryless in the seed's sense: the output depends only on the input. Internally it keeps the last
/// trajectory and steps along it while the input equals the state it predicted.
class Generator {
 public:
  /// `cycle` is the control cycle time Δt in seconds (> 0, default 1 ms).
  explicit Generator(std::size_t dofs, double cycle = 0.001);

  /// One control cycle. No heap allocation, no exception, bounded time for up to kMaxDofs DOFs.
  Result update(const Input& input, Output& output);

  double cycle() const { return cycle_; }
  std::size_t dofs() const { return dofs_; }

 private:
  std::size_t dofs_;
  double cycle_;
  Input last_input_;
  bool have_last_ = false;
  std::size_t cycles_ = 0;  // cycles since the stored trajectory was calculated; time = cycles_ * cycle_
  Trajectory trajectory_;
  char reason_[256] = {};
};

}  // namespace reflexplan::otg
