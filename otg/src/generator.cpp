#include "reflexplan/otg/generator.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>

#include "reflexplan/otg/calculator.hpp"

namespace reflexplan::otg {

Output::Output(std::size_t dofs)
    : new_position(dofs, 0.0),
      new_velocity(dofs, 0.0),
      new_acceleration(dofs, 0.0),
      new_jerk(dofs, 0.0),
      trajectory(dofs) {}

void Output::pass_to_input(Input& input) const {
  input.current_position = new_position;
  input.current_velocity = new_velocity;
  input.current_acceleration = new_acceleration;
}

Generator::Generator(std::size_t dofs, double cycle)
    : dofs_(dofs), cycle_(cycle), last_input_(dofs), trajectory_(dofs) {}

namespace {

// The input is the one predicted when everything but the current state equals the last input and
// the current state equals the state the stored trajectory gives at `time`.
bool same_problem(const Input& a, const Input& b) {
  return a.target_position == b.target_position && a.target_velocity == b.target_velocity &&
         a.max_velocity == b.max_velocity && a.max_acceleration == b.max_acceleration && a.max_jerk == b.max_jerk &&
         a.min_velocity == b.min_velocity && a.min_acceleration == b.min_acceleration && a.enabled == b.enabled &&
         a.synchronization == b.synchronization && a.control_interface == b.control_interface &&
         a.minimum_duration == b.minimum_duration;
}

}  // namespace

Result Generator::update(const Input& input, Output& output) {
  output.error = "";
  if (input.dofs() != dofs_ || output.new_position.size() != dofs_) {
    std::snprintf(reason_, sizeof reason_, "input has %zu DOFs, output %zu, generator %zu", input.dofs(),
                  output.new_position.size(), dofs_);
    output.error = reason_;
    return Result::error_invalid_input;
  }

  bool predicted = have_last_ && same_problem(input, last_input_);
  if (predicted) {
    // Compare against the state we handed out last cycle: exact equality, since the usual
    // feedback copies our outputs.
    for (std::size_t i = 0; i < dofs_ && predicted; ++i) {
      predicted = input.current_position[i] == output.new_position[i] &&
                  input.current_velocity[i] == output.new_velocity[i] &&
                  input.current_acceleration[i] == output.new_acceleration[i];
    }
  }

  output.new_calculation = !predicted;
  if (!predicted) {
    if (!validate(input, reason_, sizeof reason_)) {
      output.error = reason_;
      have_last_ = false;
      return input.dofs() > kMaxDofs ? Result::error_too_many_dofs : Result::error_invalid_input;
    }
    const Result r = calculate(input, trajectory_, nullptr);
    if (is_error(r)) {
      std::snprintf(reason_, sizeof reason_, "calculate failed: %s", to_string(r));
      output.error = reason_;
      have_last_ = false;
      return r;
    }
    last_input_ = input;
    have_last_ = true;
    cycles_ = 0;
  }

  // Counting cycles rather than summing Δt keeps the time free of accumulated rounding.
  const double time = static_cast<double>(++cycles_) * cycle_;
  trajectory_.at_time(time, output.new_position.data(), output.new_velocity.data(), output.new_acceleration.data(),
                      output.new_jerk.data());
  output.time = time;
  if (output.new_calculation) output.trajectory = trajectory_;
  if (time >= trajectory_.duration) {
    return Result::finished;
  }
  return Result::working;
}

}  // namespace reflexplan::otg
