#pragma once
/// @file
/// JSON form of plans and outcomes (for `reflexplan plan` and logs). Keys use SI units; see
/// docs/planner.md for the schema.

#include <string>

#include "reflexplan/planner/types.hpp"

namespace reflexplan::planner {

/// The outcome as JSON text: {"ok": true, "plan": {...}} or {"ok": false, "error": "...",
/// "message": "..."}. `indent` < 0 gives one line.
std::string plan_to_json(const PlanOutcome& outcome, int indent = 2);
/// The plan alone as JSON text.
std::string plan_to_json(const Plan& plan, int indent = 2);
/// Reads a plan written by plan_to_json(const Plan&). Throws std::invalid_argument naming the key
/// at fault.
Plan plan_from_json(const std::string& text);

}  // namespace reflexplan::planner
