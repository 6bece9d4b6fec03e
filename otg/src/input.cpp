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

// Whether `in` passes every check of validate, in one pass over the DOFs without naming a fault:
// the common case, before the checks that name the first fault run (they accept exactly the same
// inputs; a NaN fails every comparison here as there).
bool plainly_valid(const Input& in) {
  const std::size_t n = in.dofs();
  if (n == 0 || n > kMaxDofs) return false;
  if (in.current_velocity.size() != n || in.current_acceleration.size() != n || in.target_position.size() != n ||
      in.target_velocity.size() != n || in.max_velocity.size() != n || in.max_acceleration.size() != n ||
      in.max_jerk.size() != n || in.enabled.size() != n || (in.min_velocity && in.min_velocity->size() != n) ||
      (in.min_acceleration && in.min_acceleration->size() != n))
    return false;
  if (in.minimum_duration && !(std::isfinite(*in.minimum_duration) && *in.minimum_duration >= 0)) return false;
  bool ok = true;
  for (std::size_t i = 0; i < n; ++i) {
    const double vmax = in.max_velocity[i], amax = in.max_acceleration[i], jerk = in.max_jerk[i];
    const double vmin = in.min_velocity_of(i), amin = in.min_acceleration_of(i), vt = in.target_velocity[i];
    const bool target_velocity_ok = ((vt <= vmax) & (vt >= vmin)) || !in.enabled[i];
    // Non-short-circuit: few branches per DOF.
    ok &= std::isfinite(in.current_position[i]) & std::isfinite(in.current_velocity[i]) &
          std::isfinite(in.current_acceleration[i]) & std::isfinite(in.target_position[i]) & std::isfinite(vt) &
          std::isfinite(vmax) & std::isfinite(amax) & std::isfinite(jerk) & (vmax > 0) & (amax > 0) & (jerk > 0) &
          (vmin < 0) & std::isfinite(vmin) & (amin < 0) & std::isfinite(amin) & target_velocity_ok;
  }
  return ok;
}

// validate's checks in the order that names the first fault (the rare path, kept out of line).
[[gnu::cold, gnu::noinline]] bool validate_naming_the_fault(const Input& in, char* reason, std::size_t size) {
  // Writes the reason and reports failure; snprintf into the caller's buffer allocates nothing.
  auto fail = [&](const char* fmt, auto... args) {
    if (reason && size > 0) std::snprintf(reason, size, fmt, args...);
    return false;
  };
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
  if (n == 0) return fail("%s", "current_position must have at least one entry");
  if (n > kMaxDofs) return fail("current_position has %zu DOFs, more than the %zu supported", n, kMaxDofs);
  for (const auto& f : fields) {
    if (f.values->size() != n) {
      return fail("%s has %zu entries, current_position has %zu", f.name, f.values->size(), n);
    }
  }
  if (in.enabled.size() != n) return fail("enabled has %zu entries, current_position has %zu", in.enabled.size(), n);
  if (in.min_velocity && in.min_velocity->size() != n) {
    return fail("min_velocity has %zu entries, current_position has %zu", in.min_velocity->size(), n);
  }
  if (in.min_acceleration && in.min_acceleration->size() != n) {
    return fail("min_acceleration has %zu entries, current_position has %zu", in.min_acceleration->size(), n);
  }
  for (const auto& f : fields) {
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite((*f.values)[i])) return fail("%s[%zu] must be finite, got %g", f.name, i, (*f.values)[i]);
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!(in.max_velocity[i] > 0)) return fail("max_velocity[%zu] must be > 0, got %g", i, in.max_velocity[i]);
    if (!(in.max_acceleration[i] > 0)) {
      return fail("max_acceleration[%zu] must be > 0, got %g", i, in.max_acceleration[i]);
    }
    if (!(in.max_jerk[i] > 0)) return fail("max_jerk[%zu] must be > 0, got %g", i, in.max_jerk[i]);
    const double vmin = in.min_velocity_of(i);
    const double amin = in.min_acceleration_of(i);
    if (!(vmin < 0) || !std::isfinite(vmin)) return fail("min_velocity[%zu] must be < 0 and finite, got %g", i, vmin);
    if (!(amin < 0) || !std::isfinite(amin)) {
      return fail("min_acceleration[%zu] must be < 0 and finite, got %g", i, amin);
    }
    if (in.enabled[i]) {
      const double vt = in.target_velocity[i];
      if (vt > in.max_velocity[i] || vt < vmin) {
        return fail("target_velocity[%zu] = %g lies outside [min_velocity, max_velocity] = [%g, %g]", i, vt, vmin,
                    in.max_velocity[i]);
      }
    }
  }
  if (in.minimum_duration && !(std::isfinite(*in.minimum_duration) && *in.minimum_duration >= 0)) {
    return fail("minimum_duration must be >= 0 and finite, got %g", *in.minimum_duration);
  }
  return true;
}

}  // namespace

bool validate(const Input& in, char* reason, std::size_t size) {
  return plainly_valid(in) || validate_naming_the_fault(in, reason, size);
}

std::string validate(const Input& in) {
  char reason[256];
  return validate(in, reason, sizeof reason) ? std::string() : std::string(reason);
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
