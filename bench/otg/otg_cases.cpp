// Where calculate's time goes, by the path Step 1 takes: each DOF of the issue's `ruckig` family at
// 7 DOF (seed 1) is sorted by its direction bound's verdict per direction (excluded, one member,
// solved in full) and by whether its time-optimal profile cruises at the velocity limit; then
// Step 1 (detail::time_optimal_position) is timed over each group's DOFs, warm, many times in a
// row, and Step 2 (detail::fixed_time_position at the synchronized duration) over the DOFs it
// synchronizes. Prints, per group, its share of the DOFs, the mean time per call and its share of
// the total. For speed work: which inputs a change has to make cheaper (docs/otg.md, Speed).
// Usage: otg_cases [PROBLEMS [ROUNDS]] (defaults 3000 and 50).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "dof_solver.hpp"
#include "reflexplan/otg/calculator.hpp"
#include "reflexplan/scenarios/otg_random.hpp"

namespace {

using namespace reflexplan;

struct Dof {
  otg::State start;
  double pf, vf, T;
  otg::detail::DofLimits limits;
};

// Mean time (ns) of `call` over `dofs`, each called once per round.
template <class Call>
double mean_ns(const std::vector<Dof>& dofs, int rounds, Call&& call) {
  if (dofs.empty()) return 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int r = 0; r < rounds; ++r)
    for (const Dof& d : dofs) call(d);
  const auto t1 = std::chrono::steady_clock::now();
  return std::chrono::duration<double, std::nano>(t1 - t0).count() / (static_cast<double>(rounds) * dofs.size());
}

}  // namespace

int main(int argc, char** argv) {
  const int problems = argc > 1 ? std::atoi(argv[1]) : 3000;
  const int rounds = argc > 2 ? std::atoi(argv[2]) : 50;
  if (problems <= 0 || rounds <= 0) {
    std::fprintf(stderr, "usage: otg_cases [PROBLEMS [ROUNDS]] (both positive)\n");
    return 2;
  }
  constexpr std::size_t kDofs = 7;
  scenarios::RandomOptions options;
  options.dofs = kDofs;
  // Groups: the verdicts of both directions (excluded / one member / full), the one-member cases
  // split by a cruise at the velocity limit, and the DOFs with blocked intervals on their own.
  const char* verdict[3] = {"excluded", "one member", "full"};
  std::vector<std::vector<Dof>> groups(11);
  std::vector<std::string> names(11);
  for (int g = 0; g < 9; ++g) names[g] = std::string(verdict[g / 3]) + " / " + verdict[g % 3];
  names[1] = "one direction, one member, no cruise";
  names[9] = "one direction, one member, cruise";
  names[10] = "with blocked intervals";
  std::vector<Dof> synchronized;
  otg::Trajectory trajectory(kDofs);
  otg::Profile profile;
  otg::BlockedIntervals blocked;
  for (int i = 0; i < problems; ++i) {
    scenarios::Random random(scenarios::problem_seed(1, static_cast<std::size_t>(i)));
    const otg::Input in = scenarios::random_problem(scenarios::Family::ruckig, random, options);
    if (otg::is_error(otg::calculate(in, trajectory))) continue;
    for (std::size_t k = 0; k < kDofs; ++k) {
      const Dof d{{in.current_position[k], in.current_velocity[k], in.current_acceleration[k]},
                  in.target_position[k],
                  in.target_velocity[k],
                  trajectory.duration,
                  {in.max_velocity[k], in.min_velocity_of(k), in.max_acceleration[k], in.min_acceleration_of(k),
                   in.max_jerk[k]}};
      int g = 0;
      for (double dir : {+1.0, -1.0}) {
        const bool excluded = otg::detail::direction_excluded(d.start, d.pf, d.vf, d.limits, dir);
        const bool one = !excluded && otg::detail::one_member_in_direction(d.start, d.pf, d.vf, d.limits, dir);
        g = g * 3 + (excluded ? 0 : one ? 1 : 2);
      }
      otg::detail::time_optimal_position(d.start, d.pf, d.vf, d.limits, profile, blocked);
      bool cruise = false;
      for (std::size_t s = 0; s < profile.count; ++s) {
        const otg::State& e = profile.ends[s];
        cruise = cruise || (profile.segments[s].jerk == 0.0 && e.acceleration == 0.0 &&
                            (e.velocity == d.limits.vmax || e.velocity == d.limits.vmin));
      }
      if (blocked.count > 0) {
        g = 10;
      } else if ((g == 1 || g == 3) && cruise) {
        g = 9;
      } else if (g == 3) {
        g = 1;  // one member in -1 instead of +1: the same path
      }
      groups[static_cast<std::size_t>(g)].push_back(d);
      if (trajectory.min_durations[k] < trajectory.duration) synchronized.push_back(d);
    }
  }
  std::size_t total_dofs = 0;
  std::vector<double> ns(groups.size());
  double step1 = 0.0;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    total_dofs += groups[g].size();
    ns[g] = mean_ns(groups[g], rounds, [&](const Dof& d) {
      otg::detail::time_optimal_position(d.start, d.pf, d.vf, d.limits, profile, blocked);
    });
    step1 += ns[g] * static_cast<double>(groups[g].size());
  }
  const double step2_ns = mean_ns(synchronized, rounds, [&](const Dof& d) {
    otg::detail::fixed_time_position(d.start, d.pf, d.vf, d.limits, d.T, profile);
  });
  const double step2 = step2_ns * static_cast<double>(synchronized.size());
  std::printf("%d problems of the ruckig family at %zu DOF, %zu DOFs, %d rounds (warm)\n", problems, kDofs, total_dofs,
              rounds);
  std::printf("Step 1 %.0f %%, Step 2 %.0f %% of their sum\n", 100.0 * step1 / (step1 + step2),
              100.0 * step2 / (step1 + step2));
  std::printf("%-40s %8s %10s %12s\n", "Step 1 by directions (+1 / -1)", "DOFs", "ns/call", "Step 1 time");
  for (std::size_t g = 0; g < groups.size(); ++g) {
    if (groups[g].empty() || g == 3) continue;
    std::printf("%-40s %7.1f%% %10.0f %11.1f%%\n", names[g].c_str(), 100.0 * groups[g].size() / total_dofs, ns[g],
                100.0 * ns[g] * static_cast<double>(groups[g].size()) / step1);
  }
  std::printf("%-40s %7.1f%% %10.0f\n", "Step 2, synchronized DOFs", 100.0 * synchronized.size() / total_dofs,
              step2_ns);
  return 0;
}
