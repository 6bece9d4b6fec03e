#pragma once
/// @file
/// Milestone velocity vectors (seed 9.3) and the validated OTG time parameterization of a path.

#include <cstddef>
#include <string>
#include <vector>

#include "reflexplan/collision/collision_world.hpp"
#include "reflexplan/planner/execution.hpp"
#include "reflexplan/planner/types.hpp"

namespace reflexplan::planner {

/// Heuristic velocity vector at each vertex of a polyline `positions` (one q per vertex).
/// Vertex 0 gets `start_velocity` (empty = zero), the last vertex zero. At an interior vertex with
/// incoming and outgoing unit directions d_in, d_out the direction is the bisector
/// (d_in + d_out)/|d_in + d_out| and the speed s is the smallest of
///  - the velocity limits scaled to that direction: min_j V_j / |b_j|;
///  - the speed a jerk-limited motion along the line (limits scaled to the line) reaches from rest
///    over half the shorter adjacent edge;
/// times the turn factor (1 + d_in·d_out)/2 (1 straight on, 1/2 at a right angle, 0 reversing) and
/// `scale`. Lengths are Euclidean in q.
std::vector<std::vector<double>> nominal_velocities(const std::vector<std::vector<double>>& positions,
                                                    const std::vector<double>& start_velocity,
                                                    const Limits& limits, double scale = 1.0);

/// Result of `parameterize`.
struct Parameterization {
  PlanError error = PlanError::none;
  std::string message;
  std::vector<Milestone> milestones;  ///< positions as given, validated velocities
  std::vector<double> leg_durations;  ///< s
  /// Synchronization of each leg (phase, or time where that is shorter and validated).
  std::vector<otg::Synchronization> leg_synchronizations;
  std::size_t shrunk_milestones = 0;
  std::size_t otg_calculations = 0;
  std::size_t sweeps = 0;  ///< certified leg sweeps run (incl. rejected candidates)
  bool ok() const { return error == PlanError::none; }
};

/// Time-parameterizes the polyline by the OTG through milestones with velocity vectors
/// (phase synchronization, which falls back to time synchronization where the states are not
/// collinear) and validates every leg as executed:
///  - certified sweep of the leg against the world (CollisionWorld::check_trajectory with the
///    leg's exact peak joint speeds); a leg that starts and ends at rest on a straight line is
///    checked as the segment itself (CollisionWorld::check_segment, the check OMPL used);
///  - joint position limits from the OTG's exact position extrema.
/// A failing leg first halves its target milestone's velocity (`options.halvings` times, then
/// zero), then the previous milestone's, re-validating from there. Zero velocities everywhere give
/// straight phase-synchronized edges, so this succeeds whenever every edge of the polyline is
/// collision-free — except that the first leg from a moving start may be unsafe
/// (PlanError::start_motion_unsafe). With options.enabled == false every milestone gets zero
/// velocity (stop-and-go).
/// positions[0] must equal start.position. Requires world padding > 0.
Parameterization parameterize(collision::CollisionWorld& world, const StartState& start,
                              const std::vector<std::vector<double>>& positions, const Limits& limits,
                              const VelocityOptions& options = {});

}  // namespace reflexplan::planner
