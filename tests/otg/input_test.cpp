// otg::validate: every drawn problem is accepted, and every single fault is rejected with a reason
// that names its key (and its DOF). The accepting pass and the pass that names the fault are
// written separately (input.cpp); this holds them to the same inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "reflexplan/otg/input.hpp"
#include "reflexplan/scenarios/otg_random.hpp"
#include "support/seed.hpp"

namespace {

using namespace reflexplan;

struct Fault {
  std::string what;                                     // for the failure message
  std::string named;                                    // what the reason must contain
  std::function<void(otg::Input&, std::size_t)> apply;  // corrupts DOF i
};

std::vector<Fault> faults() {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = INFINITY;
  std::vector<Fault> out;
  using Field = std::vector<double> otg::Input::*;
  const std::pair<const char*, Field> fields[] = {
      {"current_position", &otg::Input::current_position},         {"current_velocity", &otg::Input::current_velocity},
      {"current_acceleration", &otg::Input::current_acceleration}, {"target_position", &otg::Input::target_position},
      {"target_velocity", &otg::Input::target_velocity},           {"max_velocity", &otg::Input::max_velocity},
      {"max_acceleration", &otg::Input::max_acceleration},         {"max_jerk", &otg::Input::max_jerk}};
  for (const auto& entry : fields) {
    const std::string key = entry.first;
    const Field field = entry.second;
    for (double bad : {nan, inf, -inf}) {
      out.push_back(
          {key + " not finite", key + "[", [field, bad](otg::Input& in, std::size_t i) { (in.*field)[i] = bad; }});
    }
    out.push_back({key + " too short", key, [field](otg::Input& in, std::size_t) { (in.*field).pop_back(); }});
  }
  for (const auto& entry : {fields[5], fields[6], fields[7]}) {
    const std::string key = entry.first;
    const Field field = entry.second;
    for (double bad : {0.0, -1.0}) {
      out.push_back(
          {key + " not positive", key + "[", [field, bad](otg::Input& in, std::size_t i) { (in.*field)[i] = bad; }});
    }
  }
  // The directional minima as they are (their defaults where absent), one of them broken.
  auto minima = [](otg::Input& in) {
    std::vector<double> v(in.dofs()), a(in.dofs());
    for (std::size_t j = 0; j < in.dofs(); ++j) v[j] = in.min_velocity_of(j), a[j] = in.min_acceleration_of(j);
    in.min_velocity = v;
    in.min_acceleration = a;
  };
  out.push_back({"min_velocity not negative", "min_velocity[", [minima](otg::Input& in, std::size_t i) {
                   minima(in);
                   (*in.min_velocity)[i] = 0.0;
                 }});
  out.push_back({"min_acceleration not finite", "min_acceleration[", [minima](otg::Input& in, std::size_t i) {
                   minima(in);
                   (*in.min_acceleration)[i] = -INFINITY;
                 }});
  out.push_back({"target velocity beyond its limit", "target_velocity[", [](otg::Input& in, std::size_t i) {
                   in.enabled[i] = true;
                   in.target_velocity[i] = in.max_velocity[i] * 1.5;
                 }});
  out.push_back({"target velocity below its limit", "target_velocity[", [](otg::Input& in, std::size_t i) {
                   in.enabled[i] = true;
                   in.target_velocity[i] = in.min_velocity_of(i) * 1.5;
                 }});
  out.push_back({"enabled too long", "enabled", [](otg::Input& in, std::size_t) { in.enabled.push_back(true); }});
  out.push_back({"minimum_duration negative", "minimum_duration",
                 [](otg::Input& in, std::size_t) { in.minimum_duration = -1.0; }});
  out.push_back({"minimum_duration not finite", "minimum_duration",
                 [nan](otg::Input& in, std::size_t) { in.minimum_duration = nan; }});
  return out;
}

TEST(OtgInput, ValidateRejectsEachFaultAndNamesIt) {
  REFLEXPLAN_SEEDED(29);
  const std::vector<Fault> all = faults();
  scenarios::RandomOptions options = scenarios::RandomOptions::all();
  long rejected = 0;
  for (std::uint64_t k = 0; k < 3000; ++k) {
    scenarios::Random r(scenarios::problem_seed(seed, k));
    const otg::Input in = scenarios::random_problem(static_cast<scenarios::Family>(k % 3), r, options);
    ASSERT_EQ(otg::validate(in), "") << "problem " << k;
    const std::size_t dof = r.below(in.dofs());
    for (const Fault& f : all) {
      otg::Input bad = in;
      f.apply(bad, dof);
      char reason[256] = "";
      EXPECT_FALSE(otg::validate(bad, reason, sizeof reason)) << f.what << ", problem " << k << " DOF " << dof;
      const std::string text = reason;
      EXPECT_NE(text.find(f.named), std::string::npos) << f.what << ": " << text;
      if (f.named.back() == '[' && text.find(f.named) != std::string::npos) {
        EXPECT_EQ(text.find(f.named + std::to_string(dof) + "]"), text.find(f.named)) << f.what << ": " << text;
      }
      ++rejected;
    }
    // A disabled DOF's target velocity is not held to its limits.
    otg::Input disabled = in;
    disabled.enabled[dof] = false;
    disabled.target_velocity[dof] = disabled.max_velocity[dof] * 1.5;
    EXPECT_EQ(otg::validate(disabled), "") << "problem " << k << " DOF " << dof;
  }
  EXPECT_EQ(rejected, 3000L * static_cast<long>(all.size()));
  // No DOFs, and more than the supported number.
  EXPECT_NE(otg::validate(otg::Input(0)), "");
  EXPECT_NE(otg::validate(otg::Input(otg::kMaxDofs + 1)).find("DOFs"), std::string::npos);
  EXPECT_EQ(otg::validate(otg::Input(otg::kMaxDofs)), "");
}

}  // namespace
