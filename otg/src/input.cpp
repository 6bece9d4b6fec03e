#include "reflexplan/otg/input.hpp"

#include <cmath>
#include <cstdio>

#include "reflexplan/otg/result.hpp"

namespace reflexplan::otg {

Input::Input(std::size_t dofs)
    : current_position(dofs, 0.0),
      current_velocity(dofs, 0.0),
      current_acceleration(dofs, 0.0),
      target_position(dofs, 0.0),
      target_velocity(dofs, 0.0),
      max_velocity(dofs, 1.0),
      max_acceleration(dofs, 1.0),
      max_jerk(dofs, 1.0),
      enabled(dofs, true) {}

namespace {

std::string format(const char* fmt, const char* field, std::size_t dof, double value) {
  char buffer[256];
  std::snprintf(buffer, sizeof buffer, fmt, field, dof, value);
  return buffer;
}

}  // namespace

std::string validate(const Input& in) {
  const std::size_t n = in.dofs();
  struct Field {
    const char* name;
    const std::vector<double>* values;
  };
  const Field fields[] = {
      {"current_position", &in.current_position},         {"current_velocity", &in.current_velocity},
      {"current_acceleration", &in.current_acceleration}, {"target_position", &in.target_position},
      {"target_velocity", &in.target_velocity},           {"max_velocity", &in.max_velocity},
      {"max_acceleration", &in.max_acceleration},         {"max_jerk", &in.max_jerk}};
  if (n == 0) return "current_position must have at least one entry";
  if (n > kMaxDofs) {
    return "current_position has " + std::to_string(n) + " DOFs, more than the " + std::to_string(kMaxDofs) +
           " supported";
  }
  for (const auto& f : fields) {
    if (f.values->size() != n) {
      return std::string(f.name) + " has " + std::to_string(f.values->size()) + " entries, current_position has " +
             std::to_string(n);
    }
  }
  if (in.enabled.size() != n) {
    return "enabled has " + std::to_string(in.enabled.size()) + " entries, current_position has " + std::to_string(n);
  }
  if (in.min_velocity && in.min_velocity->size() != n) {
    return "min_velocity has " + std::to_string(in.min_velocity->size()) + " entries, current_position has " +
           std::to_string(n);
  }
  if (in.min_acceleration && in.min_acceleration->size() != n) {
    return "min_acceleration has " + std::to_string(in.min_acceleration->size()) + " entries, current_position has " +
           std::to_string(n);
  }
  for (const auto& f : fields) {
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite((*f.values)[i])) return format("%s[%zu] must be finite, got %g", f.name, i, (*f.values)[i]);
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!(in.max_velocity[i] > 0)) return format("%s[%zu] must be > 0, got %g", "max_velocity", i, in.max_velocity[i]);
    if (!(in.max_acceleration[i] > 0))
      return format("%s[%zu] must be > 0, got %g", "max_acceleration", i, in.max_acceleration[i]);
    if (!(in.max_jerk[i] > 0)) return format("%s[%zu] must be > 0, got %g", "max_jerk", i, in.max_jerk[i]);
    const double vmin = in.min_velocity_of(i);
    const double amin = in.min_acceleration_of(i);
    if (!(vmin < 0) || !std::isfinite(vmin))
      return format("%s[%zu] must be < 0 and finite, got %g", "min_velocity", i, vmin);
    if (!(amin < 0) || !std::isfinite(amin))
      return format("%s[%zu] must be < 0 and finite, got %g", "min_acceleration", i, amin);
    if (in.enabled[i] && in.control_interface == ControlInterface::position) {
      const double vt = in.target_velocity[i];
      if (vt > in.max_velocity[i] || vt < vmin) {
        return format("%s[%zu] = %g lies outside [min_velocity, max_velocity]", "target_velocity", i, vt);
      }
    }
    if (in.enabled[i] && in.control_interface == ControlInterface::velocity) {
      const double vt = in.target_velocity[i];
      if (vt > in.max_velocity[i] || vt < vmin) {
        return format("%s[%zu] = %g lies outside [min_velocity, max_velocity]", "target_velocity", i, vt);
      }
    }
  }
  if (in.minimum_duration && !(std::isfinite(*in.minimum_duration) && *in.minimum_duration >= 0)) {
    return "minimum_duration must be >= 0 and finite, got " + std::to_string(*in.minimum_duration);
  }
  return {};
}

const char* to_string(Synchronization s) {
  switch (s) {
    case Synchronization::time:
      return "time";
    case Synchronization::phase:
      return "phase";
    case Synchronization::none:
      return "none";
  }
  return "?";
}

const char* to_string(ControlInterface c) {
  switch (c) {
    case ControlInterface::position:
      return "position";
    case ControlInterface::velocity:
      return "velocity";
  }
  return "?";
}

const char* to_string(Result r) {
  switch (r) {
    case Result::working:
      return "working";
    case Result::finished:
      return "finished";
    case Result::error_invalid_input:
      return "error_invalid_input";
    case Result::error_no_solution:
      return "error_no_solution";
    case Result::error_synchronization:
      return "error_synchronization";
    case Result::error_too_many_dofs:
      return "error_too_many_dofs";
  }
  return "?";
}

}  // namespace reflexplan::otg
