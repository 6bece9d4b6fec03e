#include "reflexplan/planner/types.hpp"

namespace reflexplan::planner {

const char* to_string(PlanError e) {
  switch (e) {
    case PlanError::none: return "none";
    case PlanError::invalid_input: return "invalid_input";
    case PlanError::start_outside_limits: return "start_outside_limits";
    case PlanError::goal_outside_limits: return "goal_outside_limits";
    case PlanError::start_in_collision: return "start_in_collision";
    case PlanError::goal_in_collision: return "goal_in_collision";
    case PlanError::start_motion_unsafe: return "start_motion_unsafe";
    case PlanError::no_solution: return "no_solution";
    case PlanError::parameterization_failed: return "parameterization_failed";
  }
  return "?";
}

const std::vector<std::string>& planner_names() {
  static const std::vector<std::string> names = {"RRTConnect", "RRT",    "RRTstar", "InformedRRTstar",
                                                 "PRM",        "LazyPRM", "BITstar", "KPIECE1",
                                                 "BKPIECE1",   "EST",     "BiEST",   "SBL"};
  return names;
}

}  // namespace reflexplan::planner
