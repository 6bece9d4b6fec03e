#include "reflexplan/scenarios/plan_output.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "reflexplan/maps/occupancy_map.hpp"
#include "reflexplan/planner/execution.hpp"

namespace reflexplan::scenarios {

Samples sample_execution(const planner::Plan& plan, double dt, std::size_t max_samples) {
  const planner::Execution ex(plan);
  const std::size_t n = plan.start.position.size();
  const double duration = ex.duration();
  if (!(dt > 0.0) || !std::isfinite(dt)) throw std::invalid_argument("sampling interval must be > 0 s");
  if (duration / dt > static_cast<double>(max_samples))
    throw std::invalid_argument("sampling " + std::to_string(duration) + " s every " + std::to_string(dt) +
                                " s gives more than " + std::to_string(max_samples) + " samples");
  otg::Input limits(n);
  limits.max_velocity = plan.max_velocity;
  limits.max_acceleration = plan.max_acceleration;
  limits.max_jerk = plan.max_jerk;
  Samples s(n);
  std::vector<double> p(n), v(n), a(n), j(n), lp(n), lv(n), la(n);
  const auto& legs = ex.legs();
  const auto& starts = ex.start_times();
  const auto add = [&](double t) {
    ex.at_time(t, p, v, a);
    // Jerk from the leg that is active at t (at_time gives p, v, a only).
    std::fill(j.begin(), j.end(), 0.0);
    if (!legs.empty() && t < duration) {
      const std::size_t leg =
          static_cast<std::size_t>(std::upper_bound(starts.begin(), starts.end(), t) - starts.begin()) - 1;
      legs[leg].at_time(t - starts[leg], lp.data(), lv.data(), la.data(), j.data());
    }
    s.add(t, p.data(), v.data(), a.data(), j.data(), limits);
  };
  const auto steps = static_cast<long long>(std::floor(duration / dt));
  for (long long k = 0; k <= steps; ++k) add(static_cast<double>(k) * dt);
  if (s.time.back() < duration) add(duration);
  for (std::size_t h = 1; h < starts.size(); ++h) s.events.push_back(starts[h]);
  return s;
}

void write_execution_csv(std::ostream& out, const Samples& s, const std::vector<std::string>& names) {
  out << "t";
  for (std::size_t i = 0; i < s.dofs(); ++i) {
    const std::string name = i < names.size() ? names[i] : "q" + std::to_string(i);
    out << ',' << name << ".p," << name << ".v," << name << ".a," << name << ".j";
  }
  out << '\n';
  char b[32];
  for (std::size_t k = 0; k < s.size(); ++k) {
    std::snprintf(b, sizeof b, "%.17g", s.time[k]);
    out << b;
    for (std::size_t i = 0; i < s.dofs(); ++i)
      for (const auto* series : {&s.position, &s.velocity, &s.acceleration, &s.jerk}) {
        std::snprintf(b, sizeof b, ",%.17g", (*series)[i][k]);
        out << b;
      }
    out << '\n';
  }
}

namespace {

std::string ms(double seconds) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f ms", 1e3 * seconds);
  return b;
}

}  // namespace

std::string plan_summary(const Scenario& sc, const planner::PlannerOptions& o, const planner::PlanOutcome& out) {
  std::ostringstream s;
  const auto& model = sc.model();
  s << "scenario    " << sc.name << " (" << sc.file.string() << ")\n";
  s << "robot       " << model.name() << ", " << model.dof() << " DOFs:";
  for (const auto& n : model.dof_names()) s << ' ' << n;
  s << '\n';
  s << "world       ";
  switch (sc.world.map.source) {
    case MapSection::Source::none:
      s << "no map";
      break;
    case MapSection::Source::file:
      s << "map " << sc.world.map.file.filename().string();
      break;
    case MapSection::Source::primitives:
      s << "map of " << sc.world.map.primitives.size() << " primitives";
      break;
  }
  if (sc.world.map.tree)
    s << " (" << sc.world.map.tree->getResolution() << " m, " << maps::count_occupied_leaves(*sc.world.map.tree)
      << " occupied leaves)";
  s << ", " << sc.world.obstacles.size()
    << (sc.world.obstacles.size() == 1 ? " explicit obstacle" : " explicit obstacles") << ", padding "
    << sc.world.padding << " m\n";
  s << "planner     " << o.planner << ", seed " << o.seed << ", time budget " << o.time_budget << " s"
    << (o.optimize_path_length ? ", optimizing path length" : "") << '\n';
  if (!out.ok()) {
    s << "FAILED      " << planner::to_string(out.error) << ": " << out.message << '\n';
    return s.str();
  }
  const planner::Plan& p = out.plan;
  char b[160];
  std::snprintf(b, sizeof b, "%zu milestones, path length %.4g (Euclidean in q, m and rad mixed)", p.milestones.size(),
                p.path_length);
  s << "plan        " << b << '\n';
  std::snprintf(b, sizeof b, "%.4f s over %zu OTG legs", p.executed_duration, p.leg_durations.size());
  s << "executed    " << b << '\n';
  s << "times       planning " << ms(p.planning_time) << ", simplification " << ms(p.simplification_time)
    << ", parameterization " << ms(p.parameterization_time) << '\n';
  s << "shrunk      " << p.shrunk_milestones << " milestone velocities reduced (" << p.otg_calculations
    << " OTG calculations)\n";
  return s.str();
}

}  // namespace reflexplan::scenarios
