#pragma once
/// @file
/// JSON-lines I/O of OTG problems and results (the format of `reflexplan otg` and of
/// ../shared/otg-reference). One problem per line; SI units throughout (m or rad, s).
///
/// Input keys (arrays have one entry per DOF): `current_position`, `current_velocity`,
/// `current_acceleration`, `target_position`, `target_velocity`, `max_velocity`, `max_acceleration`,
/// `max_jerk`; optional `min_velocity`, `min_acceleration`, `enabled` (booleans), `synchronization`
/// ("time" | "phase" | "none"), `control_interface` ("position" | "velocity"), `minimum_duration` (s).
/// Velocities and accelerations default to 0; `target_position` defaults to `current_position` for the
/// velocity interface. Unknown keys are ignored. The non-standard literals NaN, Infinity and
/// -Infinity are accepted as numbers so that they can be reported by key and DOF.

#include <optional>
#include <string>
#include <string_view>

#include "reflexplan/otg/input.hpp"
#include "reflexplan/otg/result.hpp"
#include "reflexplan/otg/trajectory.hpp"

namespace reflexplan::scenarios {

/// Outcome of parsing one problem line.
struct OtgParse {
  bool ok = false;
  otg::Input input;
  /// When !ok: the reason, naming the key and, where it applies, the DOF (e.g.
  /// "max_jerk[2] must be > 0, got 0", "synchronization: unknown value \"fast\"").
  std::string error;
};

/// Parses one JSON line into an otg::Input and validates it (structure here, values with
/// otg::validate). Never throws.
OtgParse parse_otg_input(std::string_view line);

/// Applies the keys present in the JSON object `line` on top of `base` (used for target switches:
/// e.g. {"target_position":[0.8,0.6],"target_velocity":[0.1,0.1]}). Sizes must match base.dofs().
/// The result is validated like parse_otg_input. Never throws.
OtgParse apply_otg_overrides(std::string_view line, const otg::Input& base);

/// The output line for a calculated problem: `result` ("ok" or the error code), `error` (when not
/// ok), `duration` (s), `min_durations` (s, per DOF), `segments` (per DOF an array of [duration s,
/// jerk] pairs from the current state, padded with a zero-jerk segment so that each DOF's durations
/// add up to `duration`), and `calc_us` (µs) when given. No trailing newline.
std::string otg_result_line(otg::Result result, const otg::Trajectory& trajectory, const std::string& error,
                            std::optional<double> calc_us = std::nullopt);

/// An error line: {"result": code, "error": reason}.
std::string otg_error_line(std::string_view code, std::string_view reason);

/// The problem as one JSON line in the input format above (full precision; round-trips through
/// parse_otg_input). Used to report failing problems.
std::string otg_input_line(const otg::Input& input);

}  // namespace reflexplan::scenarios
