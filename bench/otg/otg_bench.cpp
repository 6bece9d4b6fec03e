// Speed of otg::calculate on the issue's `ruckig` family (Type IV problems: positions N(0, 4²),
// current v / a and target v N(0, 0.8²) with probabilities 0.9 / 0.8 / 0.7, a_max and j_max
// U(0.1, 12), v_max U(0.1, 12) + |target v|; time synchronization, position interface) at 1, 3
// and 7 DOF. Each call is timed on its own: counters mean_us and worst_us (and p99_us) over all
// calls of the run; the problems are drawn once (seed 1) and cycled. BM_CalculatePerProblem: the
// fastest of three calls per problem (below). BM_CalculateEveryOption16: the same per problem at
// 16 DOF (the generator's kMaxDofs) on each family with every option the soak draws, for the
// bound on a control cycle's recalculation.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "reflexplan/otg/calculator.hpp"
#include "reflexplan/scenarios/otg_random.hpp"

namespace {

using namespace reflexplan;

std::vector<otg::Input> problems(std::size_t dofs, std::size_t count,
                                 scenarios::Family family = scenarios::Family::ruckig,
                                 scenarios::RandomOptions options = {}) {
  std::vector<otg::Input> out;
  options.dofs = dofs;
  for (std::size_t i = 0; i < count; ++i) {
    scenarios::Random r(scenarios::problem_seed(1, i));
    out.push_back(scenarios::random_problem(family, r, options));
  }
  return out;
}

void BM_Calculate(benchmark::State& state) {
  const auto dofs = static_cast<std::size_t>(state.range(0));
  const std::vector<otg::Input> inputs = problems(dofs, 8192);
  otg::Trajectory trajectory(dofs);
  std::vector<double> times;
  times.reserve(1 << 22);
  std::size_t k = 0, errors = 0;
  for (auto _ : state) {
    const otg::Input& in = inputs[k++ % inputs.size()];
    const auto t0 = std::chrono::steady_clock::now();
    const otg::Result r = otg::calculate(in, trajectory);
    const auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(trajectory.duration);
    errors += otg::is_error(r);
    if (times.size() < times.capacity()) times.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  if (!times.empty()) {
    double sum = 0;
    for (double t : times) sum += t;
    std::vector<double> sorted = times;
    const std::size_t p99 = sorted.size() * 99 / 100;
    std::nth_element(sorted.begin(), sorted.begin() + p99, sorted.end());
    state.counters["mean_us"] = sum / static_cast<double>(times.size());
    state.counters["p99_us"] = sorted[p99];
    state.counters["worst_us"] = *std::max_element(times.begin(), times.end());
  }
  state.counters["errors"] = static_cast<double>(errors);
}

// The same problems, each calculated three times in a row and timed by its fastest call: the
// spread of the algorithm's own cost over the inputs (warm caches, timer and interrupt noise
// mostly filtered out), where BM_Calculate's worst and p99 also carry the machine's noise and the
// cache misses of cycling through 8,192 inputs. Counters: mean_us, p99_us, worst_us of those
// fastest calls, and worst_problem (the index of the slowest input, for a profiler).
void time_per_problem(benchmark::State& state, const std::vector<otg::Input>& inputs) {
  otg::Trajectory trajectory(inputs.front().dofs());
  std::vector<double> fastest(inputs.size(), 0.0);
  std::size_t errors = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      double best = 0.0;
      for (int rep = 0; rep < 3; ++rep) {
        const auto t0 = std::chrono::steady_clock::now();
        const otg::Result r = otg::calculate(inputs[i], trajectory);
        const auto t1 = std::chrono::steady_clock::now();
        benchmark::DoNotOptimize(trajectory.duration);
        errors += otg::is_error(r);
        const double t = std::chrono::duration<double, std::micro>(t1 - t0).count();
        best = rep == 0 ? t : std::min(best, t);
      }
      fastest[i] = best;
    }
  }
  double sum = 0;
  for (double t : fastest) sum += t;
  std::vector<double> sorted = fastest;
  const std::size_t p99 = sorted.size() * 99 / 100;
  std::nth_element(sorted.begin(), sorted.begin() + p99, sorted.end());
  const auto worst = std::max_element(fastest.begin(), fastest.end());
  state.counters["mean_us"] = sum / static_cast<double>(fastest.size());
  state.counters["p99_us"] = sorted[p99];
  state.counters["worst_us"] = *worst;
  state.counters["worst_problem"] = static_cast<double>(worst - fastest.begin());
  state.counters["errors"] = static_cast<double>(errors);
}

void BM_CalculatePerProblem(benchmark::State& state) {
  time_per_problem(state, problems(static_cast<std::size_t>(state.range(0)), 8192));
}

// Argument: the family (0 ruckig, 1 book, 2 edge), 16 DOF, RandomOptions::all() (phase and none
// synchronization, the velocity interface, disabled DOFs, directional limits, Variant B starts,
// minimum durations), 8,192 problems.
void BM_CalculateEveryOption16(benchmark::State& state) {
  const auto family = static_cast<scenarios::Family>(state.range(0));
  state.SetLabel(std::string(scenarios::to_string(family)));
  time_per_problem(state, problems(16, 8192, family, scenarios::RandomOptions::all()));
}

BENCHMARK(BM_Calculate)->Arg(1)->Arg(3)->Arg(7)->MinTime(2.0)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CalculatePerProblem)->Arg(1)->Arg(3)->Arg(7)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CalculateEveryOption16)->Arg(0)->Arg(1)->Arg(2)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
