#pragma once
/// @file
/// Value types of the planner: the start state, milestones (position AND velocity vector), the
/// plan, options, and the explicit failures.
///
/// Units and frames: SI (m, rad, s). Every configuration-space vector has one entry per actuated
/// joint of the RobotModel, in its q order (`RobotModel::dof_names()`); the world frame is the
/// robot model frame W (the map's frame). Mixed units (m and rad) are summed as plain numbers where
/// a configuration-space length is reported (`Plan::path_length`).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "reflexplan/collision/robot_model.hpp"
#include "reflexplan/otg/input.hpp"

namespace reflexplan::planner {

/// A state of motion of the whole robot (seed: M_i). `velocity` and `acceleration` may be left
/// empty, meaning all zero; otherwise they have one entry per DOF.
struct StartState {
  std::vector<double> position;      ///< q (m or rad)
  std::vector<double> velocity;      ///< q̇ (m/s or rad/s)
  std::vector<double> acceleration;  ///< q̈ (m/s² or rad/s²)
};

/// A milestone of seed 9.3: the OTG target position and the velocity the robot should have when it
/// gets there (acceleration zero). One entry per DOF.
struct Milestone {
  std::vector<double> position;  ///< m or rad
  std::vector<double> velocity;  ///< m/s or rad/s
};

/// The explicit failures of `Planner::plan`. Each comes with a message that names the item at fault.
enum class PlanError {
  none = 0,
  invalid_input,            ///< sizes, non-finite values, unknown planner name, bad option
  start_outside_limits,     ///< a start position beyond its joint's limits (or the sampling bounds)
  goal_outside_limits,      ///< a goal position beyond its joint's limits (or the sampling bounds)
  start_in_collision,       ///< the start configuration collides (names link and obstacle/map)
  goal_in_collision,        ///< the goal configuration collides (names link and obstacle/map)
  start_motion_unsafe,      ///< from the moving start the robot cannot stop / follow the plan safely
  no_solution,              ///< OMPL found no exact solution within the time budget
  parameterization_failed,  ///< the OTG could not execute the path even with zero velocities (bug)
};

/// "none", "invalid_input", "start_outside_limits", ...
const char* to_string(PlanError e);

/// OMPL planners available by name (`PlannerOptions::planner`).
const std::vector<std::string>& planner_names();

/// Optional narrowing of one DOF's position range for sampling (e.g. the map's extent for the
/// virtual joints of a mobile base). Must lie within the joint limits.
struct Bounds {
  double lower = 0.0;
  double upper = 0.0;
};

/// How milestone velocity vectors are chosen (seed 9.3, 9.4).
struct VelocityOptions {
  /// false: stop-and-go — zero velocity at every milestone (phase-synchronized straight edges).
  bool enabled = true;
  /// Multiplier on the heuristic speed (0..1].
  double scale = 1.0;
  /// How often a failing milestone's velocity is halved before it is set to zero.
  unsigned halvings = 3;
  /// After the validated heuristic: coordinate descent over each interior milestone's velocity
  /// vector (a few directions between the incoming and outgoing edge, speeds up to the velocity
  /// limit along them), minimizing the executed durations of its two legs; a candidate is taken
  /// only when both legs pass the same certified validation. Never longer than the heuristic.
  bool optimize = true;
  /// Coordinate-descent sweeps over the milestones (each visits every interior milestone once).
  unsigned optimization_passes = 2;
  /// Per leg, time synchronization where it is shorter than phase synchronization and the leg
  /// passes validation (Plan::leg_synchronizations); false (default: on the shipped scenes it
  /// shortened nothing and doubled the OTG work): phase for every leg.
  bool per_leg_synchronization = false;
};

/// Options of one planning request.
struct PlannerOptions {
  /// One of planner_names(): RRTConnect (default), RRT, RRTstar, InformedRRTstar, PRM, LazyPRM,
  /// BITstar, KPIECE1, BKPIECE1, EST, BiEST, SBL.
  std::string planner = "RRTConnect";
  /// Wall-clock budget of the OMPL solve (s, > 0).
  double time_budget = 1.0;
  /// Seed of OMPL's random numbers (> 0). The same seed and inputs give the same plan when the
  /// planner stops at its first solution and is single-threaded (all listed planners except PRM,
  /// which grows its roadmap in a second thread).
  std::uint32_t seed = 1;
  /// Sets OMPL's path-length optimization objective (always set for InformedRRTstar and BITstar,
  /// which need one; the optimizing planners use it, the others ignore it).
  bool optimize_path_length = false;
  /// Stop as soon as an exact solution exists (repeatable). false: anytime planners refine for the
  /// whole budget (better paths, not repeatable).
  bool stop_at_first_solution = true;
  /// Path simplification (OMPL vertex reduction + shortcutting with fixed step counts, then a
  /// greedy farthest-visible-vertex pass). Deterministic for a given seed.
  bool simplify = true;
  /// After the simplification and the certification of the final edges: joint-wise straightening
  /// (per joint, a straight run from start to goal, holding its start or goal value, or its
  /// monotone fit; then filling single excursions where a joint reverses; then vertex removal),
  /// each change taken only when it adds no joint reversal, shortens the estimated execution by at
  /// least 0.01 % and every edge it touches passes the certified segment check. No joint's travel
  /// or reversal count grows. Needs `simplify`. Deterministic.
  bool straighten_joints = true;
  /// Try the straight segment start -> goal first (certified check); when it is free, OMPL is not
  /// called and the path has two vertices.
  bool try_direct = true;
  /// Lazy motion checks: during the OMPL solve and the simplification, motions are checked at
  /// samples `lazy_factor` times farther apart than the certified spacing (still coarse to fine).
  /// That is not a certificate; every edge of the final path is then certified with the full
  /// check (CollisionWorld::check_segment), and when one fails the whole request is planned again
  /// with certified checks throughout (the time of both attempts is reported). 1: certified checks
  /// throughout.
  unsigned lazy_factor = 4;
  /// Planner step size in OMPL's state-space distance (0: OMPL's default, 20% of the extent).
  double range = 0.0;
  /// Empty, or one entry per DOF: sampling bounds inside the joint limits. Continuous joints ignore
  /// their entry.
  std::vector<Bounds> bounds;
  /// Limits the OTG uses (velocity, acceleration, jerk per DOF); empty: the robot model's.
  std::vector<collision::JointLimits> limits;
  VelocityOptions velocities;
};

/// The result of a successful plan. Executing it: from `start`, set the OTG target to
/// milestones[1]; when it is reached, to milestones[2]; ... (position interface, `synchronization`,
/// the limits below). `Execution` (execution.hpp) rebuilds exactly that trajectory.
struct Plan {
  std::vector<std::string> joint_names;  ///< DOF names in q order
  StartState start;                      ///< full state of motion at t = 0
  /// milestones[0] is the start (position, start velocity); the last is the goal with zero
  /// velocity. For a moving start, milestones[1] is where the robot could stop (the OMPL start).
  /// Continuous joints are unwrapped along the path: the last milestone equals the goal modulo 2π.
  std::vector<Milestone> milestones;
  /// OTG limits used per DOF (m/s or rad/s, m/s² or rad/s², m/s³ or rad/s³).
  std::vector<double> max_velocity, max_acceleration, max_jerk;
  otg::Synchronization synchronization = otg::Synchronization::phase;
  /// Empty (every leg uses `synchronization`) or one entry per leg h = 1..: the synchronization of
  /// the OTG leg milestones[h-1] -> milestones[h].
  std::vector<otg::Synchronization> leg_synchronizations;
  /// Synchronization of leg h (1-based, as leg_durations[h-1]).
  otg::Synchronization leg_synchronization(std::size_t h) const {
    return leg_synchronizations.empty() ? synchronization : leg_synchronizations[h - 1];
  }
  /// Duration of each OTG leg milestones[h-1] -> milestones[h], h = 1.. (s).
  std::vector<double> leg_durations;
  double executed_duration = 0.0;  ///< sum of leg durations (s)
  double path_length = 0.0;        ///< Euclidean length of the milestone polyline in q (m, rad)
  double planning_time = 0.0;      ///< OMPL set-up and solve, or the direct-segment check (s, wall clock)
  /// Path simplification, the certification of every final edge and the joint-wise straightening (s).
  double simplification_time = 0.0;
  /// Lazy-check fallbacks (PlannerOptions::lazy_factor): 0 none; 1 the lazily simplified path
  /// failed its certification and the OMPL solution was simplified again with certified checks;
  /// 2 that failed too and the request was planned again with certified checks (all attempts are
  /// in the times).
  std::size_t lazy_retries = 0;
  double parameterization_time = 0.0;  ///< velocity assignment, optimization + OTG validation (s)
  std::size_t shrunk_milestones = 0;   ///< milestones whose heuristic velocity had to be reduced
  std::size_t otg_calculations = 0;    ///< OTG legs computed during validation (incl. retries)
  std::string planner;                 ///< planner name used
  std::uint32_t seed = 0;
};

/// A plan or an explicit failure.
struct PlanOutcome {
  PlanError error = PlanError::none;
  std::string message;  ///< empty on success; otherwise names the joint, link or obstacle at fault
  Plan plan;            ///< valid only when ok()
  bool ok() const { return error == PlanError::none; }
};

}  // namespace reflexplan::planner
