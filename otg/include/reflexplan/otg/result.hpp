#pragma once
/// @file
/// Result codes of `calculate` and of the per-cycle generator.

namespace reflexplan::otg {

enum class Result {
  working = 0,                   ///< the trajectory goes on after this cycle
  finished = 1,                  ///< the target has been reached in this cycle
  error_invalid_input = -100,    ///< a size, sign or finiteness check failed (see the reason)
  error_no_solution = -101,      ///< a DOF has no valid time-optimal profile (should not happen)
  error_synchronization = -102,  ///< a DOF could not be synchronized to the common duration
  error_too_many_dofs = -103,    ///< more DOFs than kMaxDofs
};

/// "working", "finished", "error_invalid_input", ...
const char* to_string(Result r);
inline bool is_error(Result r) {
  return static_cast<int>(r) < 0;
}

}  // namespace reflexplan::otg
