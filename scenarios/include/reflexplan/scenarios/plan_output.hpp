#pragma once
/// @file
/// Output of `reflexplan plan`: a human-readable summary of an outcome and the executed trajectory
/// of a plan sampled for CSV files and figures. SI units (s, m or rad and their derivatives).

#include <iosfwd>
#include <string>

#include "reflexplan/planner/types.hpp"
#include "reflexplan/scenarios/otg_plot.hpp"
#include "reflexplan/scenarios/scenario.hpp"

namespace reflexplan::scenarios {

/// The plan's OTG execution (`planner::Execution`) sampled every `dt` seconds from 0 to its
/// duration (the end included exactly): position, velocity, acceleration and jerk per DOF, with the
/// plan's limits; `events` holds the instants milestones 1, 2, ... are reached.
/// Throws std::invalid_argument when dt is not > 0 or would give more than `max_samples` samples.
Samples sample_execution(const planner::Plan& plan, double dt, std::size_t max_samples = 10'000'000);

/// Header "t,<joint>.p,<joint>.v,<joint>.a,<joint>.j,..." (joint names in q order), then one row
/// per sample, full precision.
void write_execution_csv(std::ostream& out, const Samples& samples, const std::vector<std::string>& joint_names);

/// Several lines: scenario, robot, world, planner; then either the plan (milestones, path length,
/// executed duration, planning / simplification / parameterization times, shrunk milestones) or the
/// error name and message.
std::string plan_summary(const Scenario& scenario, const planner::PlannerOptions& options,
                         const planner::PlanOutcome& outcome);

}  // namespace reflexplan::scenarios
