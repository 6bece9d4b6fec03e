#include "configuration_space.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <ompl/base/ProjectionEvaluator.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SO2StateSpace.h>

namespace ob = ompl::base;

namespace reflexplan::planner::detail {

double wrap_angle(double x) {
  const double two_pi = 2.0 * std::numbers::pi;
  double r = std::fmod(x + std::numbers::pi, two_pi);
  if (r < 0.0) r += two_pi;
  return r - std::numbers::pi;
}

namespace {

// A projection onto the first (up to three) DOFs, for the KPIECE family.
class LeadingDofsProjection : public ob::ProjectionEvaluator {
 public:
  LeadingDofsProjection(const ob::StateSpace* space, const ConfigurationSpace& cs, std::vector<double> lower,
                        std::vector<double> upper)
      : ob::ProjectionEvaluator(space), cs_(cs), lower_(std::move(lower)), upper_(std::move(upper)), q_(cs.dofs()) {}
  unsigned int getDimension() const override { return static_cast<unsigned>(lower_.size()); }
  void defaultCellSizes() override {
    cellSizes_.resize(lower_.size());
    ob::RealVectorBounds b(static_cast<unsigned>(lower_.size()));
    for (std::size_t i = 0; i < lower_.size(); ++i) {
      cellSizes_[i] = (upper_[i] - lower_[i]) / 20.0;
      b.low[i] = lower_[i];
      b.high[i] = upper_[i];
    }
    bounds_ = b;
  }
  void project(const ob::State* state, Eigen::Ref<Eigen::VectorXd> projection) const override {
    cs_.from_state(state, q_);
    for (std::size_t i = 0; i < lower_.size(); ++i) projection[static_cast<Eigen::Index>(i)] = q_[i];
  }

 private:
  const ConfigurationSpace& cs_;
  std::vector<double> lower_, upper_;
  mutable std::vector<double> q_;
};

}  // namespace

ConfigurationSpace::ConfigurationSpace(const collision::RobotModel& model, const std::vector<Bounds>& bounds) {
  const std::size_t n = model.dof();
  continuous_.assign(n, false);
  subspace_.assign(n, 0);
  index_.assign(n, 0);
  std::vector<std::size_t> bounded;
  for (std::size_t j = 0; j < n; ++j) {
    const auto& l = model.limits()[j];
    continuous_[j] = !std::isfinite(l.lower) || !std::isfinite(l.upper);
    if (!continuous_[j]) bounded.push_back(j);
  }
  auto compound = std::make_shared<ob::CompoundStateSpace>();
  unsigned next = 0;
  if (!bounded.empty()) {
    auto rv = std::make_shared<ob::RealVectorStateSpace>(static_cast<unsigned>(bounded.size()));
    ob::RealVectorBounds b(static_cast<unsigned>(bounded.size()));
    for (std::size_t k = 0; k < bounded.size(); ++k) {
      const std::size_t j = bounded[k];
      const auto& l = model.limits()[j];
      b.low[k] = bounds.empty() ? l.lower : bounds[j].lower;
      b.high[k] = bounds.empty() ? l.upper : bounds[j].upper;
      index_[j] = static_cast<unsigned>(k);
    }
    rv->setBounds(b);
    compound->addSubspace(rv, 1.0);
    next = 1;
  }
  for (std::size_t j = 0; j < n; ++j) {
    if (!continuous_[j]) continue;
    compound->addSubspace(std::make_shared<ob::SO2StateSpace>(), 1.0);
    subspace_[j] = next++;
  }
  compound->lock();
  space_ = compound;
  const std::size_t pd = std::min<std::size_t>(3, n);
  std::vector<double> lo(pd), hi(pd);
  for (std::size_t i = 0; i < pd; ++i) {
    if (continuous_[i]) {
      lo[i] = -std::numbers::pi;
      hi[i] = std::numbers::pi;
    } else {
      lo[i] = bounds.empty() ? model.limits()[i].lower : bounds[i].lower;
      hi[i] = bounds.empty() ? model.limits()[i].upper : bounds[i].upper;
    }
  }
  space_->registerDefaultProjection(std::make_shared<LeadingDofsProjection>(space_.get(), *this, lo, hi));
}

void ConfigurationSpace::to_state(std::span<const double> q, ob::State* state) const {
  auto* c = state->as<ob::CompoundState>();
  for (std::size_t j = 0; j < continuous_.size(); ++j) {
    if (continuous_[j])
      c->as<ob::SO2StateSpace::StateType>(subspace_[j])->value = wrap_angle(q[j]);
    else
      c->as<ob::RealVectorStateSpace::StateType>(0)->values[index_[j]] = q[j];
  }
}

void ConfigurationSpace::from_state(const ob::State* state, std::span<double> q) const {
  const auto* c = state->as<ob::CompoundState>();
  for (std::size_t j = 0; j < continuous_.size(); ++j) {
    if (continuous_[j])
      q[j] = c->as<ob::SO2StateSpace::StateType>(subspace_[j])->value;
    else
      q[j] = c->as<ob::RealVectorStateSpace::StateType>(0)->values[index_[j]];
  }
}

WorldValidityChecker::WorldValidityChecker(const ob::SpaceInformationPtr& si, const ConfigurationSpace& cs,
                                           collision::CollisionWorld& world)
    : ob::StateValidityChecker(si), cs_(cs), world_(world), q_(cs.dofs()) {}

bool WorldValidityChecker::isValid(const ob::State* state) const {
  cs_.from_state(state, q_);
  return world_.is_valid(q_);
}

bool segment_free(collision::CollisionWorld& world, std::span<const double> a, std::span<const double> b,
                  std::vector<double>& q, unsigned coarseness) {
  // The samples of CollisionWorld::check_segment (same count, same configurations, so the same
  // certificate), visited coarse to fine so that colliding motions are rejected early.
  const auto& o = world.options();
  const double step = (o.self_padding > 0.0 ? std::min(o.padding, o.self_padding) : o.padding) *
                      static_cast<double>(std::max(1u, coarseness));
  const double d = world.model().max_displacement(a, b);
  if (!std::isfinite(d)) return false;
  const std::size_t intervals = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(d / step)));
  std::size_t top = 1;
  while (top * 2 <= intervals) top *= 2;
  q.resize(a.size());
  auto sample_free = [&](std::size_t i) {
    const double s = static_cast<double>(i) / static_cast<double>(intervals);
    for (std::size_t j = 0; j < a.size(); ++j) q[j] = a[j] + s * (b[j] - a[j]);
    return !world.check(q).collision();
  };
  // Sample 0 is `a`, valid in every use (OMPL's contract for the first state of a motion; a vertex
  // of a valid path in the simplification), so it is not checked again.
  if (!sample_free(intervals)) return false;
  for (std::size_t stride = top; stride >= 1; stride /= 2) {
    for (std::size_t i = stride; i < intervals; i += stride) {
      if (stride != top && i % (2 * stride) == 0) continue;  // visited at a coarser level
      if (!sample_free(i)) return false;
    }
  }
  return true;
}

bool segments_free(collision::CollisionWorld& world, std::span<const Segment> segments, std::vector<double>& q) {
  const auto& o = world.options();
  const double step = o.self_padding > 0.0 ? std::min(o.padding, o.self_padding) : o.padding;
  struct Grid {
    std::size_t intervals, stride;
  };
  std::vector<Grid> grids;
  grids.reserve(segments.size());
  for (const Segment& e : segments) {
    const double d = world.model().max_displacement(e.a, e.b);
    if (!std::isfinite(d)) return false;
    const std::size_t intervals = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(d / step)));
    std::size_t top = 1;
    while (top * 2 <= intervals) top *= 2;
    grids.push_back({intervals, top});
  }
  auto sample_free = [&](const Segment& e, std::size_t i, std::size_t intervals) {
    const double s = static_cast<double>(i) / static_cast<double>(intervals);
    q.resize(e.a.size());
    for (std::size_t j = 0; j < e.a.size(); ++j) q[j] = e.a[j] + s * (e.b[j] - e.a[j]);
    return !world.check(q).collision();
  };
  for (std::size_t k = 0; k < segments.size(); ++k)
    if (!sample_free(segments[k], grids[k].intervals, grids[k].intervals)) return false;
  // Level by level: at its first level a segment visits the multiples of its top stride, then each
  // level halves the stride and visits the odd multiples.
  for (bool first = true, any = true; any; first = false) {
    any = false;
    for (std::size_t k = 0; k < segments.size(); ++k) {
      Grid& g = grids[k];
      if (g.stride == 0) continue;
      any = true;
      for (std::size_t i = g.stride; i < g.intervals; i += first ? g.stride : 2 * g.stride)
        if (!sample_free(segments[k], i, g.intervals)) return false;
      g.stride /= 2;
    }
  }
  return true;
}

CertifiedMotionValidator::CertifiedMotionValidator(const ob::SpaceInformationPtr& si, const ConfigurationSpace& cs,
                                                   collision::CollisionWorld& world, unsigned coarseness)
    : ob::MotionValidator(si),
      cs_(cs),
      world_(world),
      coarseness_(coarseness),
      a_(cs.dofs()),
      b_(cs.dofs()),
      q_(cs.dofs()) {}

void CertifiedMotionValidator::endpoints(const ob::State* s1, const ob::State* s2) const {
  cs_.from_state(s1, a_);
  cs_.from_state(s2, b_);
  for (std::size_t j = 0; j < a_.size(); ++j)
    if (cs_.continuous(j)) b_[j] = a_[j] + wrap_angle(b_[j] - a_[j]);
}

bool CertifiedMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2) const {
  endpoints(s1, s2);
  if (!world_.within_limits(b_) || !si_->satisfiesBounds(s2)) {
    ++invalid_;
    return false;
  }
  const bool ok = segment_free(world_, a_, b_, q_, coarseness_);
  ok ? ++valid_ : ++invalid_;
  return ok;
}

bool CertifiedMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2,
                                           std::pair<ob::State*, double>& last_valid) const {
  endpoints(s1, s2);
  const collision::SweepReport r = world_.check_segment(a_, b_);
  if (r.collision_free && si_->satisfiesBounds(s2)) {
    ++valid_;
    return true;
  }
  ++invalid_;
  // The sample before the first colliding one was free; step back by one sample interval.
  double s = r.collision_free ? 1.0 : r.time;
  const double d = world_.model().max_displacement(a_, b_);
  const double back = d > 0.0 && r.step_displacement > 0.0 ? r.step_displacement / d : 1.0;
  s = std::max(0.0, s - back);
  last_valid.second = s;
  if (last_valid.first) si_->getStateSpace()->interpolate(s1, s2, s, last_valid.first);
  return false;
}

}  // namespace reflexplan::planner::detail
