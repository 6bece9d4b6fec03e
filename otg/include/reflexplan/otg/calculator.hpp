#pragma once
/// @file
/// Offline use: from the inputs of one cycle, the whole time-optimal synchronized trajectory.

#include <string>

#include "reflexplan/otg/input.hpp"
#include "reflexplan/otg/result.hpp"
#include "reflexplan/otg/trajectory.hpp"

namespace reflexplan::otg {

/// Computes the trajectory for `input` into `trajectory` (resized to input.dofs() if needed; no
/// allocation when it already has that size). On error, `reason` (if given) says why, naming the DOF.
/// Never throws. Deterministic: the same input gives a bit-identical trajectory.
Result calculate(const Input& input, Trajectory& trajectory, std::string* reason = nullptr);

/// Convenience form; throws std::runtime_error with the reason on error.
Trajectory calculate(const Input& input);

}  // namespace reflexplan::otg
