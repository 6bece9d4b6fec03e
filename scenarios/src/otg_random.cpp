#include "reflexplan/scenarios/otg_random.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace reflexplan::scenarios {

namespace {

std::uint64_t mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace

std::string_view to_string(Family f) {
  switch (f) {
    case Family::ruckig:
      return "ruckig";
    case Family::book:
      return "book";
    case Family::edge:
      return "edge";
  }
  return "?";
}

std::optional<Family> family_from_string(std::string_view name) {
  if (name == "ruckig") return Family::ruckig;
  if (name == "book") return Family::book;
  if (name == "edge") return Family::edge;
  return std::nullopt;
}

RandomOptions RandomOptions::all() {
  RandomOptions o;
  o.p_phase = 0.25;
  o.p_none = 0.15;
  o.p_collinear = 0.5;
  o.p_velocity_interface = 0.2;
  o.p_disabled = 0.15;
  o.p_directional = 0.15;
  o.p_out_of_limits = 0.15;
  o.p_minimum_duration = 0.1;
  return o;
}

std::uint64_t problem_seed(std::uint64_t seed, std::uint64_t index) {
  return mix(mix(seed + 0x9e3779b97f4a7c15ULL) ^ (index * 0xd1b54a32d192ed03ULL + 0x632be59bd9b4e019ULL));
}

std::uint64_t Random::next() {
  return mix(state_ += 0x9e3779b97f4a7c15ULL);
}

double Random::uniform() {
  return static_cast<double>(next() >> 11) * 0x1.0p-53;
}

double Random::uniform(double lo, double hi) {
  return lo + (hi - lo) * uniform();
}

double Random::normal(double mean, double sigma) {
  const double u1 = 1.0 - uniform(), u2 = uniform();
  return mean + sigma * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

std::size_t Random::below(std::size_t n) {
  return static_cast<std::size_t>(uniform() * static_cast<double>(n)) % n;
}

otg::Input random_problem(Family family, Random& r, const RandomOptions& o) {
  std::size_t n = 0;
  switch (family) {
    case Family::ruckig:
      n = r.chance(0.5) ? 3 : 7;
      break;
    case Family::book:
    case Family::edge:
      n = 1 + r.below(6);
      break;
  }
  if (o.dofs) n = *o.dofs;
  otg::Input in(n);
  for (std::size_t i = 0; i < n; ++i) {
    switch (family) {
      case Family::ruckig: {
        in.current_position[i] = r.normal(0, 4);
        in.target_position[i] = r.normal(0, 4);
        in.current_velocity[i] = r.chance(0.9) ? r.normal(0, 0.8) : 0.0;
        in.current_acceleration[i] = r.chance(0.8) ? r.normal(0, 0.8) : 0.0;
        in.target_velocity[i] = r.chance(0.7) ? r.normal(0, 0.8) : 0.0;
        in.max_acceleration[i] = r.uniform(0.1, 12);
        in.max_jerk[i] = r.uniform(0.1, 12);
        in.max_velocity[i] = r.uniform(0.1, 12) + std::abs(in.target_velocity[i]);
        break;
      }
      case Family::book: {
        in.current_position[i] = r.uniform(-1000, 1000);
        in.current_velocity[i] = r.uniform(-1000, 1000);
        in.current_acceleration[i] = r.uniform(-1000, 1000);
        in.target_position[i] = r.uniform(-1000, 1000);
        in.max_velocity[i] = r.uniform(1, 1000);
        in.max_acceleration[i] = r.uniform(1, 1000);
        in.max_jerk[i] = r.uniform(1, 1000);
        in.target_velocity[i] = r.uniform(-in.max_velocity[i], in.max_velocity[i]);
        break;
      }
      case Family::edge: {
        in.max_velocity[i] = std::pow(10.0, r.uniform(-2, 2));
        in.max_acceleration[i] = std::pow(10.0, r.uniform(-2, 2));
        in.max_jerk[i] = std::pow(10.0, r.uniform(-2, 2));
        in.current_position[i] = r.normal(0, 4);
        in.target_position[i] = r.chance(0.25)
                                    ? in.current_position[i]
                                    : in.current_position[i] + r.normal(0, 4) * std::pow(10.0, r.uniform(-3, 1));
        auto pick = [&r](double limit) {
          switch (r.below(4)) {
            case 0:
              return limit;
            case 1:
              return -limit;
            case 2:
              return 0.0;
            default:
              return r.uniform(-limit, limit);
          }
        };
        in.current_velocity[i] = pick(in.max_velocity[i]);
        in.current_acceleration[i] = pick(in.max_acceleration[i]);
        in.target_velocity[i] = pick(in.max_velocity[i]);
        break;
      }
    }
  }

  // Directional minima: the negative limits differ from the positive ones.
  if (r.chance(o.p_directional)) {
    in.min_velocity.emplace(n);
    in.min_acceleration.emplace(n);
    for (std::size_t i = 0; i < n; ++i) {
      (*in.min_velocity)[i] = -in.max_velocity[i] * std::pow(10.0, r.uniform(-1, 0.5));
      (*in.min_acceleration)[i] = -in.max_acceleration[i] * std::pow(10.0, r.uniform(-1, 0.5));
      const double vmin = (*in.min_velocity)[i];
      if (in.target_velocity[i] < vmin) in.target_velocity[i] = r.chance(0.3) ? vmin : r.uniform(vmin, 0.0);
      if (family == Family::edge && in.current_velocity[i] == -in.max_velocity[i]) in.current_velocity[i] = vmin;
      if (family == Family::edge && in.current_acceleration[i] == -in.max_acceleration[i])
        in.current_acceleration[i] = (*in.min_acceleration)[i];
    }
  }

  const double u = r.uniform();
  if (u < o.p_phase) {
    in.synchronization = otg::Synchronization::phase;
  } else if (u < o.p_phase + o.p_none) {
    in.synchronization = otg::Synchronization::none;
  }
  if (r.chance(o.p_velocity_interface)) in.control_interface = otg::ControlInterface::velocity;

  // Collinear inputs (phase synchronization possible): every vector along one direction.
  if (in.synchronization == otg::Synchronization::phase && r.chance(o.p_collinear)) {
    std::vector<double> d(n);
    double norm = 0;
    for (double& c : d) c = r.normal(0, 1), norm += c * c;
    norm = std::sqrt(norm);
    double sp = 0, sv = 0, sa = 0, sf = 0;
    for (std::size_t i = 0; i < n; ++i) {
      d[i] /= norm;
      sp += (in.target_position[i] - in.current_position[i]) * d[i];
      sv += in.current_velocity[i] * d[i];
      sa += in.current_acceleration[i] * d[i];
      sf += in.target_velocity[i] * d[i];
    }
    if (r.chance(0.3)) sv = 0;
    if (r.chance(0.3)) sa = 0;
    if (r.chance(0.3)) sf = 0;
    // The target velocity must lie within every DOF's limits.
    for (std::size_t i = 0; i < n; ++i) {
      const double c = sf * d[i];
      const double lim = c > 0 ? in.max_velocity[i] : -in.min_velocity_of(i);
      if (std::abs(c) > lim) sf *= lim / std::abs(c);
    }
    for (std::size_t i = 0; i < n; ++i) {
      in.target_position[i] = in.current_position[i] + sp * d[i];
      in.current_velocity[i] = sv * d[i];
      in.current_acceleration[i] = sa * d[i];
      in.target_velocity[i] = std::clamp(sf * d[i], in.min_velocity_of(i), in.max_velocity[i]);
    }
  }

  // Variant B: a current velocity or acceleration beyond its limit.
  if (r.chance(o.p_out_of_limits)) {
    const std::size_t i = r.below(n);
    const double factor = r.uniform(1.0, 2.0);
    const bool up = r.chance(0.5);
    if (r.chance(0.5)) {
      in.current_velocity[i] = factor * (up ? in.max_velocity[i] : in.min_velocity_of(i));
    } else {
      in.current_acceleration[i] = factor * (up ? in.max_acceleration[i] : in.min_acceleration_of(i));
    }
  }

  if (r.chance(o.p_disabled)) {
    for (std::size_t i = 0; i < n; ++i) in.enabled[i] = !r.chance(0.3);
  }
  if (r.chance(o.p_minimum_duration)) in.minimum_duration = r.uniform(0, 10);
  return in;
}

}  // namespace reflexplan::scenarios
