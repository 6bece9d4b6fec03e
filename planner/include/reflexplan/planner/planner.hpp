#pragma once
/// @file
/// Planner: OMPL in the robot's configuration space, milestones with velocity vectors, OTG time
/// parameterization and validation (seed 9.3, Fig. 9.1).

#include <span>

#include "reflexplan/collision/collision_world.hpp"
#include "reflexplan/planner/execution.hpp"
#include "reflexplan/planner/types.hpp"
#include "reflexplan/planner/velocities.hpp"

namespace reflexplan::planner {

/// Plans for the robot of a CollisionWorld against its sensed map and obstacles.
///
/// Configuration space: one R^n subspace for the bounded joints (bounds = joint limits or
/// PlannerOptions::bounds) and one SO(2) subspace per continuous joint, so yaw has no seam.
/// Validity = CollisionWorld::is_valid (limits + collision with the world's padding); motions are
/// checked with the certified CollisionWorld::check_segment (samples no farther apart than the
/// padding moves any point), the same check the parameterization falls back to.
///
/// Not thread-safe per instance (the world's queries mutate buffers); OMPL's global seeding is
/// guarded, so plans of different Planner instances in different threads serialize their OMPL
/// phase.
class Planner {
 public:
  /// `world` must outlive the planner and have padding > 0.
  explicit Planner(collision::CollisionWorld& world);

  /// Plans from `start` (possibly moving) to `goal` (at rest). Never throws for bad input: the
  /// outcome carries the error and a message naming the item at fault.
  PlanOutcome plan(const StartState& start, std::span<const double> goal, const PlannerOptions& options = {});

  /// Only the geometric part: the simplified, edge-validated OMPL polyline from `from` (at rest)
  /// to `goal`, unwrapped (continuous joints continue from `from`). Used by `plan` and by the
  /// benchmark to compare parameterizations on the same path. Times go into the plan fields.
  PlanOutcome plan_path(std::span<const double> from, std::span<const double> goal, const PlannerOptions& options,
                        std::vector<std::vector<double>>& path);

  collision::CollisionWorld& world() { return world_; }

 private:
  PlanOutcome plan_path_once(std::span<const double> from, std::span<const double> goal, const PlannerOptions& options,
                             std::vector<std::vector<double>>& path, bool& retry);
  collision::CollisionWorld& world_;
};

}  // namespace reflexplan::planner
