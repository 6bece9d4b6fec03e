#pragma once
// Internal: the OMPL state space of a RobotModel and the conversions q <-> OMPL state.
#include <algorithm>
#include <memory>
#include <span>
#include <vector>

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSpace.h>

#include "reflexplan/collision/collision_world.hpp"
#include "reflexplan/planner/types.hpp"

namespace reflexplan::planner::detail {

/// Bounded joints in one RealVectorStateSpace (subspace 0, if any), each continuous joint in its
/// own SO2StateSpace.
class ConfigurationSpace {
 public:
  /// `bounds`: empty or one per DOF (already validated against the joint limits).
  ConfigurationSpace(const collision::RobotModel& model, const std::vector<Bounds>& bounds);

  const ompl::base::StateSpacePtr& space() const { return space_; }
  std::size_t dofs() const { return continuous_.size(); }
  bool continuous(std::size_t j) const { return continuous_[j]; }

  void to_state(std::span<const double> q, ompl::base::State* state) const;
  /// Continuous joints come out wrapped to [-pi, pi).
  void from_state(const ompl::base::State* state, std::span<double> q) const;

 private:
  ompl::base::StateSpacePtr space_;
  std::vector<bool> continuous_;
  std::vector<unsigned> subspace_;  // per DOF: subspace index
  std::vector<unsigned> index_;     // per DOF: index inside the real-vector subspace
};

/// OMPL validity = CollisionWorld::is_valid.
class WorldValidityChecker : public ompl::base::StateValidityChecker {
 public:
  WorldValidityChecker(const ompl::base::SpaceInformationPtr& si, const ConfigurationSpace& cs,
                       collision::CollisionWorld& world);
  bool isValid(const ompl::base::State* state) const override;

 private:
  const ConfigurationSpace& cs_;
  collision::CollisionWorld& world_;
  mutable std::vector<double> q_;
};

/// OMPL motion validation = CollisionWorld::check_segment (certified at the padding). With
/// `coarseness` k > 1 the 2-argument check visits only every sample of a k times coarser grid
/// (lazy planning: not certified; the planner certifies the final path).
class CertifiedMotionValidator : public ompl::base::MotionValidator {
 public:
  CertifiedMotionValidator(const ompl::base::SpaceInformationPtr& si, const ConfigurationSpace& cs,
                           collision::CollisionWorld& world, unsigned coarseness = 1);
  void set_coarseness(unsigned coarseness) { coarseness_ = std::max(1u, coarseness); }
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const override;
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                   std::pair<ompl::base::State*, double>& last_valid) const override;

 private:
  /// The segment in unwrapped coordinates (continuous joints take the short way round).
  void endpoints(const ompl::base::State* s1, const ompl::base::State* s2) const;
  const ConfigurationSpace& cs_;
  collision::CollisionWorld& world_;
  unsigned coarseness_;
  mutable std::vector<double> a_, b_, q_;
};

/// The certified straight-segment check of CollisionWorld::check_segment (the same samples),
/// visited coarse to fine; `q` is scratch space; `a` must be valid (it is not checked again, as in
/// OMPL's motion validators). True when free. `coarseness` k > 1: samples k
/// times farther apart (a fast, uncertified pre-check for lazy planning).
bool segment_free(collision::CollisionWorld& world, std::span<const double> a, std::span<const double> b,
                  std::vector<double>& q, unsigned coarseness = 1);

/// One straight segment a -> b of a path (views into the caller's vertices).
struct Segment {
  std::span<const double> a, b;
};

/// The certified check of several segments at once: exactly the samples of
/// CollisionWorld::check_segment of each (the same certificate), the end samples b of all segments
/// first, then all segments together level by level coarse to fine, so that a colliding sample on
/// any of them rejects early. Each `a` must be valid (not checked again); each `b` is checked. True
/// when all are free.
bool segments_free(collision::CollisionWorld& world, std::span<const Segment> segments, std::vector<double>& q);

/// Wraps an angle to [-pi, pi).
double wrap_angle(double x);

}  // namespace reflexplan::planner::detail
