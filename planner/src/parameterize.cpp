// OTG time parameterization through milestones with velocity vectors, validated leg by leg, with
// velocity shrinking down to zero (seed 9.3, 9.4), then a coordinate descent over the milestone
// velocities that minimizes the executed duration under the same validation.
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "edge_directions.hpp"
#include "reflexplan/planner/velocities.hpp"

namespace reflexplan::planner {
namespace {

using detail::norm;

constexpr double kInf = std::numeric_limits<double>::infinity();

bool all_zero(const std::vector<double>& x) {
  return std::all_of(x.begin(), x.end(), [](double v) { return v == 0.0; });
}

// True when the leg moves on the straight segment from a to b without leaving it (phase-synchronized
// rest-to-rest motion); then the segment check is the exact certificate of the leg.
bool moves_on_segment(const otg::Trajectory& leg, const std::vector<double>& a, const std::vector<double>& b) {
  const std::size_t n = a.size();
  double len2 = 0.0;
  for (std::size_t j = 0; j < n; ++j) len2 += (b[j] - a[j]) * (b[j] - a[j]);
  const double len = std::sqrt(len2);
  const double tol = 1e-9 * (1.0 + len);
  for (std::size_t j = 0; j < n; ++j) {
    const otg::PositionExtrema e = leg.position_extrema(j);
    if (e.min < std::min(a[j], b[j]) - tol || e.max > std::max(a[j], b[j]) + tol) return false;
  }
  if (len == 0.0) return true;
  std::vector<double> p(n), v(n), acc(n);
  constexpr int kSamples = 64;
  for (int k = 1; k < kSamples; ++k) {
    leg.at_time(leg.duration * k / kSamples, p, v, acc);
    double s = 0.0;
    for (std::size_t j = 0; j < n; ++j) s += (p[j] - a[j]) * (b[j] - a[j]);
    s /= len2;
    double dev2 = 0.0;
    for (std::size_t j = 0; j < n; ++j) {
      const double d = p[j] - (a[j] + s * (b[j] - a[j]));
      dev2 += d * d;
    }
    if (std::sqrt(dev2) > tol) return false;
  }
  return true;
}

// One way to execute a leg: its synchronization and duration (kInf when the OTG rejects it or it
// leaves the joint position limits).
struct Variant {
  otg::Synchronization sync = otg::Synchronization::phase;
  double duration = kInf;
};

// The legs of one polyline: OTG computation with the joint-limit check, and the certified sweep.
class Legs {
 public:
  Legs(collision::CollisionWorld& world, const std::vector<std::vector<double>>& positions, const Limits& limits,
       const std::vector<double>& start_a, std::size_t& otg_calculations)
      : world_(world),
        model_(world.model()),
        positions_(positions),
        limits_(limits),
        start_a_(start_a),
        zero_(model_.dof(), 0.0),
        otg_calculations_(otg_calculations),
        leg_(model_.dof()),
        p_(model_.dof()),
        v_(model_.dof()),
        a_(model_.dof()) {}

  const std::vector<double>& acceleration(std::size_t h) const { return h == 1 ? start_a_ : zero_; }

  // Leg h (milestones[h-1] -> milestones[h]) into leg_: "" or why it is not executable.
  std::string compute(std::size_t h, const std::vector<double>& va, const std::vector<double>& vb,
                      otg::Synchronization sync) {
    const Milestone target{positions_[h], vb};
    const otg::Input in = leg_input(positions_[h - 1], va, acceleration(h), target, limits_, sync);
    ++otg_calculations_;
    std::string reason;
    if (otg::is_error(otg::calculate(in, leg_, &reason))) return "OTG: " + reason;
    for (std::size_t j = 0; j < model_.dof(); ++j) {
      const collision::JointLimits& lim = model_.limits()[j];
      if (!std::isfinite(lim.lower) && !std::isfinite(lim.upper)) continue;
      const otg::PositionExtrema e = leg_.position_extrema(j);
      const double tol = 1e-9 * (1.0 + std::abs(lim.upper - lim.lower));
      if (e.min < lim.lower - tol || e.max > lim.upper + tol) {
        std::ostringstream s;
        s << "joint '" << model_.dof_names()[j] << "' leaves its limits [" << lim.lower << ", " << lim.upper
          << "]: reaches [" << e.min << ", " << e.max << "]";
        return s.str();
      }
    }
    return "";
  }
  const otg::Trajectory& leg() const { return leg_; }

  // The executable variants of leg h, shortest first: phase synchronization and, where it applied
  // (collinear states) and `time` is allowed, time synchronization. OTG only, no sweep.
  std::size_t variants(std::size_t h, const std::vector<double>& va, const std::vector<double>& vb, bool time,
                       Variant out[2]) {
    std::size_t k = 0;
    if (compute(h, va, vb, otg::Synchronization::phase).empty()) {
      out[k++] = {otg::Synchronization::phase, leg_.duration};
      if (time && leg_.phase_synchronized && compute(h, va, vb, otg::Synchronization::time).empty())
        out[k++] = {otg::Synchronization::time, leg_.duration};
    }
    if (k == 2 && out[1].duration < out[0].duration) std::swap(out[0], out[1]);
    return k;
  }
  double shortest(std::size_t h, const std::vector<double>& va, const std::vector<double>& vb, bool time) {
    Variant v[2];
    return variants(h, va, vb, time, v) ? v[0].duration : kInf;
  }

  // Certified sweep of leg_ (computed for leg h from va to vb): "" or the collision.
  std::string sweep(std::size_t h, const std::vector<double>& va, const std::vector<double>& vb) {
    collision::SweepReport sweep;
    if (all_zero(va) && all_zero(acceleration(h)) && all_zero(vb) &&
        moves_on_segment(leg_, positions_[h - 1], positions_[h])) {
      sweep = world_.check_segment(positions_[h - 1], positions_[h]);
    } else if (!coarse_to_fine) {
      const std::vector<double> speeds = peak_speeds(leg_);
      sweep = world_.check_trajectory(
          [&](double t, std::span<double> q) {
            leg_.at_time(t, p_.data(), v_.data(), a_.data());
            std::copy(p_.begin(), p_.end(), q.begin());
          },
          0.0, leg_.duration, speeds);
    } else {
      ++sweeps;
      double t = 0.0;
      collision::CollisionReport c;
      if (trajectory_free(t, c)) return "";
      std::ostringstream s;
      s << "collision at t = " << t << " s of the leg: " << world_.describe(c);
      return s.str();
    }
    ++sweeps;
    if (sweep.collision_free) return "";
    std::ostringstream s;
    s << "collision at t = " << sweep.time << " s of the leg: " << world_.describe(sweep.contact);
    return s.str();
  }

  // Validates leg h from va to vb: the shortest variant that passes (computed and swept), or none.
  Variant validate(std::size_t h, const std::vector<double>& va, const std::vector<double>& vb, bool time,
                   std::string* reason = nullptr) {
    Variant v[2];
    const std::size_t k = variants(h, va, vb, time, v);
    if (k == 0 && reason) *reason = compute(h, va, vb, otg::Synchronization::phase);
    for (std::size_t i = 0; i < k; ++i) {
      compute(h, va, vb, v[i].sync);
      std::string why = sweep(h, va, vb);
      if (why.empty()) return {v[i].sync, leg_.duration};
      if (reason) *reason = std::move(why);
    }
    return {};
  }

  std::size_t sweeps = 0;
  /// Leg sweeps take the samples of CollisionWorld::check_trajectory (same times, same
  /// certificate) in coarse-to-fine order, so that colliding candidates are rejected early.
  bool coarse_to_fine = true;

 private:
  bool trajectory_free(double& t_hit, collision::CollisionReport& hit) {
    const std::vector<double> speeds = peak_speeds(leg_);
    const auto& o = world_.options();
    const double step = o.self_padding > 0.0 ? std::min(o.padding, o.self_padding) : o.padding;
    double rate = 0.0;
    for (std::size_t l = 0; l < model_.link_count(); ++l) {
      double r = 0.0;
      for (std::size_t j = 0; j < speeds.size(); ++j) r += model_.motion_bound(l, j) * std::abs(speeds[j]);
      rate = std::max(rate, r);
    }
    const double duration = leg_.duration;
    if (!std::isfinite(rate)) return false;
    const std::size_t intervals =
        rate == 0.0 ? 1 : std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(duration * rate / step)));
    auto free_at = [&](std::size_t i) {
      const double t = i == intervals ? duration : duration * static_cast<double>(i) / static_cast<double>(intervals);
      leg_.at_time(t, p_.data(), v_.data(), a_.data());
      hit = world_.check(p_);
      t_hit = t;
      return !hit.collision();
    };
    if (!free_at(0) || !free_at(intervals)) return false;
    std::size_t top = 1;
    while (top * 2 <= intervals) top *= 2;
    for (std::size_t stride = top; stride >= 1; stride /= 2)
      for (std::size_t i = stride; i < intervals; i += stride) {
        if (stride != top && i % (2 * stride) == 0) continue;  // visited at a coarser level
        if (!free_at(i)) return false;
      }
    return true;
  }

  collision::CollisionWorld& world_;
  const collision::RobotModel& model_;
  const std::vector<std::vector<double>>& positions_;
  const Limits& limits_;
  const std::vector<double>& start_a_;
  const std::vector<double> zero_;
  std::size_t& otg_calculations_;
  otg::Trajectory leg_;
  std::vector<double> p_, v_, a_;
};

// Velocity-limited top speed along the unit direction d: min_j V_j / |d_j|.
double top_speed(const std::vector<double>& d, const Limits& limits) {
  double s = kInf;
  for (std::size_t j = 0; j < d.size(); ++j)
    if (std::abs(d[j]) > 1e-12) s = std::min(s, limits.velocity[j] / std::abs(d[j]));
  return std::isfinite(s) ? s : 0.0;
}

}  // namespace

Parameterization parameterize(collision::CollisionWorld& world, const StartState& start,
                              const std::vector<std::vector<double>>& positions, const Limits& limits,
                              const VelocityOptions& options) {
  Parameterization out;
  const collision::RobotModel& model = world.model();
  const std::size_t dofs = model.dof();
  const std::size_t n = positions.size();
  if (n < 1 || positions[0] != start.position) {
    out.error = PlanError::invalid_input;
    out.message = "parameterize: positions[0] must equal the start position";
    return out;
  }
  const std::vector<double> zero(dofs, 0.0);
  const std::vector<double> start_v = start.velocity.empty() ? zero : start.velocity;
  const std::vector<double> start_a = start.acceleration.empty() ? zero : start.acceleration;
  Legs legs(world, positions, limits, start_a, out.otg_calculations);

  std::vector<std::vector<double>> nominal = options.enabled
                                                 ? nominal_velocities(positions, start_v, limits, options.scale)
                                                 : std::vector<std::vector<double>>(n, zero);
  nominal[0] = start_v;
  nominal[n - 1] = zero;
  std::vector<std::vector<double>> vel = nominal;
  std::vector<unsigned> level(n, 0);
  std::vector<bool> shrunk(n, false);
  std::vector<double> durations(n > 0 ? n - 1 : 0, 0.0);
  std::vector<otg::Synchronization> syncs(durations.size(), otg::Synchronization::phase);

  auto shrink = [&](std::size_t h) {
    ++level[h];
    shrunk[h] = true;
    if (level[h] > options.halvings) {
      vel[h] = zero;
    } else {
      const double f = std::ldexp(1.0, -static_cast<int>(level[h]));
      for (std::size_t j = 0; j < dofs; ++j) vel[h][j] = nominal[h][j] * f;
    }
  };

  // 1. The heuristic velocities, phase synchronized, shrunk where a leg fails.
  std::size_t h = 1;
  while (h < n) {
    std::string reason = legs.compute(h, vel[h - 1], vel[h], otg::Synchronization::phase);
    if (reason.empty()) reason = legs.sweep(h, vel[h - 1], vel[h]);
    if (reason.empty()) {
      durations[h - 1] = legs.leg().duration;
      ++h;
      continue;
    }
    if (h + 1 < n && !all_zero(vel[h])) {
      shrink(h);
      continue;
    }
    if (h >= 2 && !all_zero(vel[h - 1])) {
      shrink(h - 1);
      --h;
      continue;
    }
    std::ostringstream s;
    s << "leg " << h << " of " << n - 1 << " fails with zero milestone velocities: " << reason;
    out.error = h == 1 && (!all_zero(start_v) || !all_zero(start_a)) ? PlanError::start_motion_unsafe
                                                                     : PlanError::parameterization_failed;
    out.message = s.str();
    return out;
  }

  // 2. Coordinate descent over the interior milestones' velocities. The legs adjacent to milestone
  // i are i (from i-1) and i+1 (to i+1); only their durations depend on vel[i]. Candidates: speeds
  // up to the velocity limit along directions between the incoming and the outgoing edge (and the
  // current direction), ranked by the OTG durations of the two legs (joint limits included), then
  // validated in that order by the certified sweeps. A candidate replaces the current velocity only
  // when both validated legs are shorter in sum, so the duration never increases.
  if (options.enabled && options.optimize && n >= 3) {
    const bool time = options.per_leg_synchronization;
    constexpr double kFractions[] = {0.25, 0.5, 0.75, 1.0};
    constexpr double kWeights[] = {0.0, 0.25, 0.5, 0.75, 1.0};
    constexpr std::size_t kMaxValidations = 6;
    struct Candidate {
      double cost;
      std::size_t direction;
      double fraction;
    };
    std::vector<std::vector<double>> dirs;
    std::vector<double> tops;
    std::vector<Candidate> cands;
    std::vector<double> c(dofs), d(dofs);
    std::vector<char> dirty(n, 1);
    for (unsigned pass = 0; pass < options.optimization_passes; ++pass) {
      bool improved = false;
      for (std::size_t i = 1; i + 1 < n; ++i) {
        if (!dirty[i]) continue;
        dirty[i] = 0;
        const double current = durations[i - 1] + durations[i];
        // Directions: normalized blends of the unit edge directions, and the current direction.
        dirs.clear();
        std::vector<double> din, dout;
        if (!detail::unit_edge_directions(positions, i, din, dout)) continue;
        for (double w : kWeights) {
          for (std::size_t j = 0; j < dofs; ++j) d[j] = (1.0 - w) * din[j] + w * dout[j];
          const double l = norm(d);
          if (l < 1e-6) continue;
          for (double& x : d) x /= l;
          dirs.push_back(d);
        }
        if (const double l = norm(vel[i]); l > 0.0) {
          for (std::size_t j = 0; j < dofs; ++j) d[j] = vel[i][j] / l;
          dirs.push_back(d);
        }
        tops.clear();
        for (const auto& dir : dirs) tops.push_back(top_speed(dir, limits));
        auto velocity_of = [&](std::size_t k, double f, std::vector<double>& v) {
          for (std::size_t j = 0; j < dofs; ++j) v[j] = f * tops[k] * dirs[k][j];
        };
        auto cost_of = [&](const std::vector<double>& v) {
          const double a = legs.shortest(i, vel[i - 1], v, time);
          if (!std::isfinite(a) || a >= current) return kInf;
          return a + legs.shortest(i + 1, v, vel[i + 1], time);
        };
        cands.clear();
        cands.push_back({cost_of(zero), 0, 0.0});
        if (const double l = norm(vel[i]); l > 0.0) {  // the current velocity (other synchronizations)
          const std::size_t k = dirs.size() - 1;
          cands.push_back({cost_of(vel[i]), k, l / tops[k]});
        }
        for (std::size_t k = 0; k < dirs.size(); ++k)
          for (double f : kFractions) {
            velocity_of(k, f, c);
            cands.push_back({cost_of(c), k, f});
          }
        // Refine the best direction's speed by golden-section search around the best grid point.
        std::sort(cands.begin(), cands.end(), [](const Candidate& x, const Candidate& y) {
          return x.cost < y.cost || (x.cost == y.cost && (x.direction < y.direction ||
                                                          (x.direction == y.direction && x.fraction < y.fraction)));
        });
        if (std::isfinite(cands[0].cost) && cands[0].fraction > 0.0) {
          const std::size_t k = cands[0].direction;
          double lo = std::max(0.0, cands[0].fraction - 0.25), hi = std::min(1.0, cands[0].fraction + 0.25);
          constexpr double g = 0.6180339887498949;
          double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
          velocity_of(k, x1, c);
          double f1 = cost_of(c);
          velocity_of(k, x2, c);
          double f2 = cost_of(c);
          for (int it = 0; it < 5; ++it) {
            if (f1 <= f2) {
              hi = x2, x2 = x1, f2 = f1, x1 = hi - g * (hi - lo);
              velocity_of(k, x1, c);
              f1 = cost_of(c);
            } else {
              lo = x1, x1 = x2, f1 = f2, x2 = lo + g * (hi - lo);
              velocity_of(k, x2, c);
              f2 = cost_of(c);
            }
          }
          const double fb = f1 <= f2 ? x1 : x2, cb = std::min(f1, f2);
          if (cb < cands[0].cost) cands.insert(cands.begin(), {cb, k, fb});
        }
        // Validate in order of predicted cost; after a failure, skip faster candidates along the
        // same direction (they bulge further).
        std::vector<double> failed_fraction(dirs.size(), kInf);
        std::size_t validations = 0;
        for (const Candidate& cand : cands) {
          if (!(cand.cost < current * (1.0 - 1e-9)) || validations >= kMaxValidations) break;
          if (cand.fraction > 0.0 && cand.fraction >= failed_fraction[cand.direction]) continue;
          if (cand.fraction > 0.0)
            velocity_of(cand.direction, cand.fraction, c);
          else
            c = zero;
          ++validations;
          const Variant a = legs.validate(i, vel[i - 1], c, time);
          const Variant b = std::isfinite(a.duration) ? legs.validate(i + 1, c, vel[i + 1], time) : Variant{};
          if (std::isfinite(b.duration) && a.duration + b.duration < current * (1.0 - 1e-9)) {
            vel[i] = c;
            durations[i - 1] = a.duration;
            durations[i] = b.duration;
            syncs[i - 1] = a.sync;
            syncs[i] = b.sync;
            improved = true;
            dirty[i - 1] = dirty[i + 1] = 1;
            break;
          }
          if (cand.fraction > 0.0)
            failed_fraction[cand.direction] = std::min(failed_fraction[cand.direction], cand.fraction);
        }
      }
      if (!improved) break;
    }
  }
  // Never slower than stop-and-go on the same path (zero velocities, phase-synchronized straight
  // edges): when the result is, take stop-and-go (validated like every assignment).
  if (options.enabled && n >= 3) {
    double total = 0.0, stop = 0.0;
    for (double t : durations) total += t;
    for (std::size_t k = 1; k < n && std::isfinite(stop); ++k) {
      const std::vector<double>& va = k == 1 ? start_v : zero;
      stop += legs.compute(k, va, zero, otg::Synchronization::phase).empty() ? legs.leg().duration : kInf;
    }
    if (stop < total * (1.0 - 1e-12)) {
      std::vector<double> d2(durations.size());
      bool ok = true;
      for (std::size_t k = 1; k < n && ok; ++k) {
        const std::vector<double>& va = k == 1 ? start_v : zero;
        ok = legs.compute(k, va, zero, otg::Synchronization::phase).empty() && legs.sweep(k, va, zero).empty();
        if (ok) d2[k - 1] = legs.leg().duration;
      }
      if (ok) {
        for (std::size_t k = 1; k + 1 < n; ++k) vel[k] = zero;
        durations = d2;
        std::fill(syncs.begin(), syncs.end(), otg::Synchronization::phase);
      }
    }
  }

  for (std::size_t i = 0; i < n; ++i) out.milestones.push_back({positions[i], vel[i]});
  out.leg_durations = durations;
  out.leg_synchronizations = syncs;
  out.shrunk_milestones = static_cast<std::size_t>(std::count(shrunk.begin(), shrunk.end(), true));
  out.sweeps = legs.sweeps;
  return out;
}

}  // namespace reflexplan::planner
