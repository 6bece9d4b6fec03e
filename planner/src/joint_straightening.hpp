#pragma once
// Internal: the joint-wise straightening of a certified path (a post-pass of the simplification).
#include <cstddef>
#include <functional>
#include <span>
#include <vector>

#include "reflexplan/collision/collision_world.hpp"
#include "reflexplan/planner/execution.hpp"

namespace reflexplan::planner::detail {

/// Number of reversals of joint j's coordinate sequence along the path (direction changes between
/// consecutive non-zero moves).
std::size_t joint_reversals(const std::vector<std::vector<double>>& path, std::size_t j);
/// Sum over all joints.
std::size_t joint_reversals(const std::vector<std::vector<double>>& path);

/// Time-optimal jerk-limited rest-to-rest duration over distance d >= 0 (closed form).
double rest_to_rest_duration(double d, double v, double a, double jerk);

/// A lower bound on the duration of any jerk-limited execution through the vertices in order, from
/// rest to rest: each joint must stop where its coordinate sequence reverses, so it needs at least
/// the sum of its rest-to-rest durations over its monotone runs; the largest of these sums (s).
double execution_lower_bound(const std::vector<std::vector<double>>& path, const Limits& limits);

/// The cost the straightening minimizes: the stop-and-go duration of the path (rest to rest on
/// every edge, phase synchronized = time-optimal along the line with the line-scaled limits) plus
/// execution_lower_bound.
double straightening_cost(const std::vector<std::vector<double>>& path, const Limits& limits);

struct JointStraighteningStats {
  std::size_t accepted = 0;  ///< accepted per-joint changes (whole joint or one vertex)
  std::size_t rejected = 0;  ///< candidates that failed a certified edge check
  std::size_t removed = 0;   ///< vertices removed afterwards
};

/// Post-pass on a path whose every edge is certified free (CollisionWorld::check_segment): per
/// joint (largest excess travel first), replace its interior coordinates by a straight run from
/// the start to the goal value (linear in the path's arc length), by holding the start or the goal
/// value, or by the monotone (isotonic) fit clamped between start and goal; for a continuous joint
/// the goal value may move by a multiple of 2π (the short way round). All joints' best choices are
/// tried at once first (one certification), then joint by joint. Then, per joint and interior
/// vertex where the joint reverses, fill the excursion up to the level of the nearer neighbouring
/// turning point (else only its tip, half or a quarter of the way); then remove vertices whose
/// neighbours see each other. A change is taken only when it does not increase the total number of
/// joint reversals, lowers `straightening_cost` by at least 0.01 % (vertex removal: does not raise
/// it), every changed vertex is `admissible` (limits, sampling bounds) and every edge it touches
/// passes the certified check (`segments_free`, the samples of check_segment) — so every edge of
/// the result is certified. No joint's travel or reversal count grows. At most two rounds.
/// Deterministic.
JointStraighteningStats straighten_joints(collision::CollisionWorld& world, const std::vector<bool>& continuous,
                                          const Limits& limits,
                                          const std::function<bool(std::span<const double>)>& admissible,
                                          std::vector<std::vector<double>>& path);

}  // namespace reflexplan::planner::detail
