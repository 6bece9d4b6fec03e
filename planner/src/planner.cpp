#include "reflexplan/planner/planner.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <sstream>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/samplers/informed/RejectionInfSampler.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/est/BiEST.h>
#include <ompl/geometric/planners/est/EST.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/kpiece/BKPIECE1.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/geometric/planners/sbl/SBL.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "configuration_space.hpp"
#include "joint_straightening.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace reflexplan::planner {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// OMPL's seed generator and log level are process-wide.
std::mutex& ompl_mutex() {
  static std::mutex m;
  return m;
}

class LogLevelGuard {
 public:
  explicit LogLevelGuard(ompl::msg::LogLevel level) : saved_(ompl::msg::getLogLevel()) {
    ompl::msg::setLogLevel(level);
  }
  ~LogLevelGuard() { ompl::msg::setLogLevel(saved_); }

 private:
  ompl::msg::LogLevel saved_;
};

// Path length, with rejection-based informed sampling: OMPL's direct informed sampler supports only
// pure R^n, SE(2) and SE(3) spaces, not R^n x SO(2)^k.
class PathLengthObjective : public ob::PathLengthOptimizationObjective {
 public:
  using ob::PathLengthOptimizationObjective::PathLengthOptimizationObjective;
  ob::InformedSamplerPtr allocInformedStateSampler(const ob::ProblemDefinitionPtr& pdef,
                                                   unsigned int max_calls) const override {
    return std::make_shared<ob::RejectionInfSampler>(pdef, max_calls);
  }
};

ob::PlannerPtr make_planner(const std::string& name, const ob::SpaceInformationPtr& si, double range) {
  auto with_range = [range](auto p) {
    if (range > 0.0) p->setRange(range);
    return p;
  };
  if (name == "RRTConnect") return with_range(std::make_shared<og::RRTConnect>(si));
  if (name == "RRT") return with_range(std::make_shared<og::RRT>(si));
  if (name == "RRTstar") return with_range(std::make_shared<og::RRTstar>(si));
  if (name == "InformedRRTstar") return with_range(std::make_shared<og::InformedRRTstar>(si));
  if (name == "PRM") return std::make_shared<og::PRM>(si);
  if (name == "LazyPRM") return with_range(std::make_shared<og::LazyPRM>(si));
  if (name == "BITstar") return std::make_shared<og::BITstar>(si);
  if (name == "KPIECE1") return with_range(std::make_shared<og::KPIECE1>(si));
  if (name == "BKPIECE1") return with_range(std::make_shared<og::BKPIECE1>(si));
  if (name == "EST") return with_range(std::make_shared<og::EST>(si));
  if (name == "BiEST") return with_range(std::make_shared<og::BiEST>(si));
  if (name == "SBL") return with_range(std::make_shared<og::SBL>(si));
  return nullptr;
}

std::string unit_of(const collision::RobotModel& model, std::size_t dof) {
  for (const auto& j : model.joints())
    if (j.dof == static_cast<int>(dof)) return j.type == collision::JointType::kPrismatic ? "m" : "rad";
  return "";
}

// "" when q is within the limits (and the optional bounds); otherwise names the joint.
std::string limit_violation(const collision::RobotModel& model, std::span<const double> q,
                            const std::vector<Bounds>& bounds, const char* what) {
  for (std::size_t j = 0; j < model.dof(); ++j) {
    const auto& l = model.limits()[j];
    if (!std::isfinite(l.lower) || !std::isfinite(l.upper)) continue;
    double lo = l.lower, hi = l.upper;
    const char* kind = "joint limits";
    if (!bounds.empty()) {
      lo = bounds[j].lower;
      hi = bounds[j].upper;
      kind = "sampling bounds";
    }
    if (q[j] < lo || q[j] > hi) {
      std::ostringstream s;
      s << what << " position of joint '" << model.dof_names()[j] << "' is " << q[j] << " " << unit_of(model, j)
        << ", outside its " << kind << " [" << lo << ", " << hi << "]";
      return s.str();
    }
  }
  return "";
}

std::string describe_collision(collision::CollisionWorld& world, std::span<const double> q,
                               const collision::CollisionReport& c) {
  std::ostringstream s;
  s << world.describe(c);
  if (c.kind == collision::ContactKind::kMap || c.kind == collision::ContactKind::kObstacle) {
    const collision::Clearance cl = world.clearance(q);
    if (std::isfinite(cl.distance)) {
      const auto& p = cl.point_on_environment_W;
      s << " (nearest environment point (" << p.x() << ", " << p.y() << ", " << p.z() << ") m in W, clearance "
        << cl.distance << " m, padding " << world.options().padding << " m)";
    }
  }
  return s.str();
}

PlanOutcome fail(PlanError e, std::string message) {
  PlanOutcome o;
  o.error = e;
  o.message = std::move(message);
  return o;
}

std::string check_vector(std::span<const double> x, std::size_t n, const char* name, bool may_be_empty) {
  if (x.empty() && may_be_empty) return "";
  if (x.size() != n)
    return std::string(name) + " has " + std::to_string(x.size()) + " values, the robot has " + std::to_string(n) +
           " DOFs";
  for (std::size_t j = 0; j < n; ++j)
    if (!std::isfinite(x[j])) return std::string(name) + "[" + std::to_string(j) + "] is not finite";
  return "";
}

std::string check_options(const collision::RobotModel& model, const PlannerOptions& o) {
  const auto& names = planner_names();
  if (std::find(names.begin(), names.end(), o.planner) == names.end()) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    return "unknown planner '" + o.planner + "' (known: " + list + ")";
  }
  if (!(o.time_budget > 0.0) || !std::isfinite(o.time_budget))
    return "time_budget must be > 0 and finite, got " + std::to_string(o.time_budget);
  if (o.seed == 0) return "seed must be > 0 (OMPL rejects 0)";
  if (!(o.range >= 0.0) || !std::isfinite(o.range)) return "range must be >= 0 and finite";
  if (o.lazy_factor < 1) return "lazy_factor must be >= 1 (1: certified motion checks throughout)";
  if (!(o.velocities.scale >= 0.0 && o.velocities.scale <= 1.0)) return "velocities.scale must be in [0, 1]";
  const std::size_t n = model.dof();
  if (!o.bounds.empty()) {
    if (o.bounds.size() != n)
      return "bounds has " + std::to_string(o.bounds.size()) + " entries, expected " + std::to_string(n);
    for (std::size_t j = 0; j < n; ++j) {
      const auto& l = model.limits()[j];
      if (!std::isfinite(l.lower)) continue;
      const auto& b = o.bounds[j];
      if (!(b.lower < b.upper) || b.lower < l.lower || b.upper > l.upper)
        return "bounds of joint '" + model.dof_names()[j] +
               "' must satisfy limits.lower <= lower < upper <= limits.upper";
    }
  }
  if (!o.limits.empty()) {
    if (o.limits.size() != n)
      return "limits has " + std::to_string(o.limits.size()) + " entries, expected " + std::to_string(n);
    for (std::size_t j = 0; j < n; ++j) {
      const auto& l = o.limits[j];
      for (double v : {l.velocity, l.acceleration, l.jerk})
        if (!(v > 0.0) || !std::isfinite(v))
          return "limits of joint '" + model.dof_names()[j] +
                 "': velocity, acceleration and jerk must be > 0 and finite";
    }
  }
  return "";
}

double polyline_length(const std::vector<std::vector<double>>& pts) {
  double len = 0.0;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    double s = 0.0;
    for (std::size_t j = 0; j < pts[i].size(); ++j) s += (pts[i][j] - pts[i - 1][j]) * (pts[i][j] - pts[i - 1][j]);
    len += std::sqrt(s);
  }
  return len;
}

}  // namespace

Planner::Planner(collision::CollisionWorld& world) : world_(world) {}

PlanOutcome Planner::plan_path(std::span<const double> from, std::span<const double> goal,
                               const PlannerOptions& options, std::vector<std::vector<double>>& path) {
  bool retry = false;
  PlanOutcome out = plan_path_once(from, goal, options, path, retry);
  if (!retry) return out;
  // A lazily found path failed its certification: plan again with certified checks throughout.
  PlannerOptions certified = options;
  certified.lazy_factor = 1;
  PlanOutcome again = plan_path_once(from, goal, certified, path, retry);
  again.plan.planning_time += out.plan.planning_time;
  again.plan.simplification_time += out.plan.simplification_time;
  again.plan.lazy_retries = 2;
  return again;
}

PlanOutcome Planner::plan_path_once(std::span<const double> from, std::span<const double> goal,
                                    const PlannerOptions& options, std::vector<std::vector<double>>& path,
                                    bool& retry) {
  retry = false;
  const collision::RobotModel& model = world_.model();
  const std::size_t n = model.dof();
  path.clear();
  PlanOutcome out;
  out.plan.planner = options.planner;
  out.plan.seed = options.seed;

  // Unwrapped goal: continuous joints continue from `from` the short way round.
  std::vector<double> goal_q(goal.begin(), goal.end());
  detail::ConfigurationSpace cs(model, options.bounds);
  for (std::size_t j = 0; j < n; ++j)
    if (cs.continuous(j)) goal_q[j] = from[j] + detail::wrap_angle(goal[j] - from[j]);
  const std::vector<double> from_q(from.begin(), from.end());

  std::lock_guard<std::mutex> lock(ompl_mutex());
  LogLevelGuard log_guard(ompl::msg::LOG_WARN);
  {
    LogLevelGuard quiet(ompl::msg::LOG_NONE);  // re-seeding after earlier plans is intended
    ompl::RNG::setSeed(options.seed);
  }
  const auto t0 = Clock::now();  // planning time: OMPL set-up and solve (or the direct segment)
  auto si = std::make_shared<ob::SpaceInformation>(cs.space());
  si->setStateValidityChecker(std::make_shared<detail::WorldValidityChecker>(si, cs, world_));
  const unsigned coarse = std::max(1u, options.lazy_factor);
  auto validator = std::make_shared<detail::CertifiedMotionValidator>(si, cs, world_, coarse);
  si->setMotionValidator(validator);
  std::string certification_failure;
  si->setup();

  std::vector<std::vector<double>> raw;
  // The straight segment first: when it is free, OMPL is not needed.
  std::vector<double> direct_scratch;
  if (options.try_direct && world_.is_valid(from_q) && detail::segment_free(world_, from_q, goal_q, direct_scratch)) {
    raw = {from_q, goal_q};
    out.plan.planning_time = seconds_since(t0);
    path = raw;
    out.plan.path_length = polyline_length(path);
    return out;
  }

  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> s(cs.space()), g(cs.space());
  cs.to_state(from_q, s.get());
  cs.to_state(goal_q, g.get());
  pdef->setStartAndGoalStates(s, g);
  // The informed planners need an objective whose informed sampler works on R^n x SO(2)^k.
  if (options.optimize_path_length || options.planner == "InformedRRTstar" || options.planner == "BITstar")
    pdef->setOptimizationObjective(std::make_shared<PathLengthObjective>(si));

  ob::PlannerPtr planner = make_planner(options.planner, si, options.range);
  planner->setProblemDefinition(pdef);
  planner->setup();
  // Optimizing planners (RRTstar, InformedRRTstar, BITstar) publish their solutions to the problem
  // definition only at the end of solve(); their intermediate-solution callback tells us earlier.
  auto found = std::make_shared<std::atomic<bool>>(false);
  pdef->setIntermediateSolutionCallback(
      [found](const ob::Planner*, const std::vector<const ob::State*>&, const ob::Cost&) { *found = true; });
  ob::PlannerTerminationCondition ptc =
      options.stop_at_first_solution
          ? ob::plannerOrTerminationCondition(
                ob::timedPlannerTerminationCondition(options.time_budget),
                ob::PlannerTerminationCondition([found, pdef] { return found->load() || pdef->hasExactSolution(); }))
          : ob::timedPlannerTerminationCondition(options.time_budget);
  ob::PlannerStatus status;
  try {
    status = planner->solve(ptc);
  } catch (const std::exception& e) {
    return fail(PlanError::invalid_input, options.planner + " failed in OMPL: " + e.what());
  }
  out.plan.planning_time = seconds_since(t0);
  if (status != ob::PlannerStatus::EXACT_SOLUTION || !pdef->hasExactSolution()) {
    std::ostringstream m;
    m << options.planner << " found no exact solution within " << options.time_budget
      << " s (status: " << status.asString() << ")";
    return fail(PlanError::no_solution, m.str());
  }
  auto* solution = pdef->getSolutionPath()->as<og::PathGeometric>();

  const auto t1 = Clock::now();
  auto to_q = [&](const ob::State* st) {
    std::vector<double> q(n);
    cs.from_state(st, q);
    return q;
  };
  // Simplifies the OMPL solution with motion checks of the given coarseness into `raw` and
  // certifies every final edge; false when an edge fails its certification.
  auto build = [&](unsigned factor) {
    validator->set_coarseness(factor);
    raw.clear();
    og::PathGeometric geo(*solution);
    if (options.simplify && geo.getStateCount() > 2) {
      og::PathSimplifier simplifier(si);
      for (int round = 0; round < 3; ++round) {
        const bool a = simplifier.reduceVertices(geo);
        const bool b = geo.getStateCount() > 2 && simplifier.shortcutPath(geo);
        if (!a && !b) break;
      }
      // Greedy: from each kept vertex, jump to the farthest vertex it sees directly.
      std::vector<ob::State*> kept;
      std::size_t i = 0;
      const std::size_t last = geo.getStateCount() - 1;
      kept.push_back(geo.getState(0));
      while (i < last) {
        std::size_t k = last;
        while (k > i + 1 && !si->checkMotion(geo.getState(i), geo.getState(k))) --k;
        kept.push_back(geo.getState(k));
        i = k;
      }
      og::PathGeometric reduced(si);
      for (ob::State* st : kept) reduced.append(st);
      geo = reduced;
    }
    for (std::size_t k = 0; k < geo.getStateCount(); ++k) raw.push_back(to_q(geo.getState(k)));

    // Unwrap continuous joints along the path and pin the exact endpoints.
    raw.front() = from_q;
    for (std::size_t k = 1; k < raw.size(); ++k)
      for (std::size_t j = 0; j < n; ++j)
        if (cs.continuous(j)) raw[k][j] = raw[k - 1][j] + detail::wrap_angle(raw[k][j] - raw[k - 1][j]);
    for (std::size_t j = 0; j < n; ++j) {
      if (!cs.continuous(j)) {
        raw.back()[j] = goal_q[j];
      } else {
        // Same angle as the goal, on the unwrapped branch the path arrived on.
        raw.back()[j] = raw.back()[j] + detail::wrap_angle(goal[j] - raw.back()[j]);
      }
    }
    // Straighten: pull each interior vertex toward the midpoint of its neighbours while both edges
    // stay free, then drop vertices whose neighbours see each other. Removes detours, overshoots
    // past the goal and motion of DOFs that did not need to move; deterministic.
    if (options.simplify && raw.size() > 2) {
      std::vector<double> scratch, cand(n);
      for (int round = 0; round < 6; ++round) {
        const double length_before = polyline_length(raw);
        for (std::size_t k = 1; k + 1 < raw.size(); ++k) {
          for (double alpha : {1.0, 0.5, 0.25}) {
            for (std::size_t j = 0; j < n; ++j)
              cand[j] = raw[k][j] + alpha * (0.5 * (raw[k - 1][j] + raw[k + 1][j]) - raw[k][j]);
            if (!world_.within_limits(cand) || !limit_violation(model, cand, options.bounds, "").empty()) continue;
            if (detail::segment_free(world_, raw[k - 1], cand, scratch, factor) &&
                detail::segment_free(world_, cand, raw[k + 1], scratch, factor)) {
              raw[k] = cand;
              break;
            }
          }
        }
        for (std::size_t k = 1; k + 1 < raw.size();) {
          if (detail::segment_free(world_, raw[k - 1], raw[k + 1], scratch, factor))
            raw.erase(raw.begin() + static_cast<std::ptrdiff_t>(k));
          else
            ++k;
        }
        // Converged: another round would shorten the path by less than 0.1 %.
        if (polyline_length(raw) > 0.999 * length_before) break;
      }
    }
    // Every edge must be certified free: the zero-velocity fallback relies on it.
    for (std::size_t k = 1; k < raw.size(); ++k) {
      const collision::SweepReport r = world_.check_segment(raw[k - 1], raw[k]);
      if (!r.collision_free) {
        certification_failure = "edge " + std::to_string(k) +
                                " of the OMPL path fails the certified segment check: " + world_.describe(r.contact);
        return false;
      }
    }
    return true;
  };
  // Lazy checks: when an edge of the lazily simplified path fails its certification, simplify the
  // same OMPL solution again with certified checks; when that fails too (an edge of the solution
  // itself), plan again with certified checks throughout.
  bool built = build(coarse);
  if (!built && coarse > 1) {
    out.plan.lazy_retries = 1;
    built = build(1);
  }
  if (!built) {
    out.plan.simplification_time = seconds_since(t1);
    if (coarse > 1) {
      retry = true;
      return out;
    }
    return fail(PlanError::no_solution, certification_failure);
  }
  // Joint-wise straightening of the certified path: fewer joint reversals, every changed edge
  // certified again (joint_straightening.hpp).
  if (options.simplify && options.straighten_joints && raw.size() > 2) {
    std::vector<bool> continuous(n);
    for (std::size_t j = 0; j < n; ++j) continuous[j] = cs.continuous(j);
    const Limits limits = limits_from(options.limits.empty() ? model.limits() : options.limits);
    detail::straighten_joints(
        world_, continuous, limits,
        [&](std::span<const double> q) {
          return world_.within_limits(q) && limit_violation(model, q, options.bounds, "").empty();
        },
        raw);
  }
  out.plan.simplification_time = seconds_since(t1);
  path = std::move(raw);
  out.plan.path_length = polyline_length(path);
  return out;
}

PlanOutcome Planner::plan(const StartState& start, std::span<const double> goal, const PlannerOptions& options) {
  const collision::RobotModel& model = world_.model();
  const std::size_t n = model.dof();
  for (const std::string& e : {check_vector(start.position, n, "start.position", false),
                               check_vector(start.velocity, n, "start.velocity", true),
                               check_vector(start.acceleration, n, "start.acceleration", true),
                               check_vector(goal, n, "goal", false), check_options(model, options)})
    if (!e.empty()) return fail(PlanError::invalid_input, e);
  if (!(world_.options().padding > 0.0))
    return fail(PlanError::invalid_input, "the collision world needs padding > 0 for certified sweeps");

  if (std::string e = limit_violation(model, start.position, options.bounds, "start"); !e.empty())
    return fail(PlanError::start_outside_limits, e);
  if (std::string e = limit_violation(model, goal, options.bounds, "goal"); !e.empty())
    return fail(PlanError::goal_outside_limits, e);
  if (const auto c = world_.check(start.position); c.collision())
    return fail(PlanError::start_in_collision,
                "start configuration in collision: " + describe_collision(world_, start.position, c));
  if (const auto c = world_.check(goal); c.collision())
    return fail(PlanError::goal_in_collision,
                "goal configuration in collision: " + describe_collision(world_, goal, c));

  const Limits limits = limits_from(options.limits.empty() ? model.limits() : options.limits);
  StartState s0 = start;
  if (s0.velocity.empty()) s0.velocity.assign(n, 0.0);
  if (s0.acceleration.empty()) s0.acceleration.assign(n, 0.0);
  const bool moving = std::any_of(s0.velocity.begin(), s0.velocity.end(), [](double v) { return v != 0.0; }) ||
                      std::any_of(s0.acceleration.begin(), s0.acceleration.end(), [](double v) { return v != 0.0; });

  // A moving start: plan from where the robot can stop (each DOF braking time-optimally).
  std::vector<double> from = s0.position;
  if (moving) {
    otg::Input brake(n);
    brake.current_position = s0.position;
    brake.current_velocity = s0.velocity;
    brake.current_acceleration = s0.acceleration;
    brake.target_position = s0.position;
    brake.max_velocity = limits.velocity;
    brake.max_acceleration = limits.acceleration;
    brake.max_jerk = limits.jerk;
    brake.control_interface = otg::ControlInterface::velocity;
    brake.synchronization = otg::Synchronization::none;
    otg::Trajectory tr(n);
    std::string reason;
    if (otg::is_error(otg::calculate(brake, tr, &reason)))
      return fail(PlanError::start_motion_unsafe, "the OTG cannot brake from the start state: " + reason);
    std::vector<double> v(n), a(n);
    tr.at_time(tr.duration, from, v, a);
    for (std::size_t j = 0; j < n; ++j) {
      const auto& l = model.limits()[j];
      if (!std::isfinite(l.lower) || !std::isfinite(l.upper)) continue;
      const otg::PositionExtrema e = tr.position_extrema(j);
      if (e.min < l.lower || e.max > l.upper) {
        std::ostringstream m;
        m << "from the moving start, joint '" << model.dof_names()[j] << "' cannot stop within its limits [" << l.lower
          << ", " << l.upper << "] (braking reaches [" << e.min << ", " << e.max << "])";
        return fail(PlanError::start_motion_unsafe, m.str());
      }
    }
    if (std::string e = limit_violation(model, from, options.bounds, "stopping"); !e.empty())
      return fail(PlanError::start_motion_unsafe, "from the moving start, " + e);
    if (const auto c = world_.check(from); c.collision())
      return fail(PlanError::start_motion_unsafe,
                  "braking from the moving start ends in collision: " + describe_collision(world_, from, c));
  }

  std::vector<std::vector<double>> path;
  PlanOutcome out = plan_path(from, goal, options, path);
  if (!out.ok()) return out;
  if (moving) path.insert(path.begin(), s0.position);

  const auto t0 = Clock::now();
  const Parameterization par = parameterize(world_, s0, path, limits, options.velocities);
  out.plan.parameterization_time = seconds_since(t0);
  if (!par.ok()) return fail(par.error, par.message);

  Plan& p = out.plan;
  p.joint_names = model.dof_names();
  p.start = s0;
  p.milestones = par.milestones;
  p.max_velocity = limits.velocity;
  p.max_acceleration = limits.acceleration;
  p.max_jerk = limits.jerk;
  p.synchronization = otg::Synchronization::phase;
  p.leg_durations = par.leg_durations;
  p.leg_synchronizations = par.leg_synchronizations;
  p.executed_duration = 0.0;
  for (double d : p.leg_durations) p.executed_duration += d;
  p.path_length = polyline_length(path);
  p.shrunk_milestones = par.shrunk_milestones;
  p.otg_calculations = par.otg_calculations;
  return out;
}

}  // namespace reflexplan::planner
