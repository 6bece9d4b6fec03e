// Compares two builds of otg::calculate on this shared, noisy machine: both are loaded as shared
// libraries (scripts/otg-ab builds them) and alternated in one process over the same problems of the
// issue's `ruckig` family (as otg_bench: seed 1, 8,192 per DOF count), in chunks of 512 calls whose
// order swaps every chunk, so that the machine's phases (±15 % between runs of otg_bench) fall on
// both alike. Prints, per DOF count, the median time per call of each build and the median and
// quartiles of the chunks' ratios (second build / first).
//
// Usage: otg_ab FIRST.so SECOND.so [ROUNDS [DOF...]]   (defaults: 20 rounds; 1 3 7 DOF)
#include <dlfcn.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "reflexplan/otg/calculator.hpp"
#include "reflexplan/scenarios/otg_random.hpp"

namespace {

using namespace reflexplan;
using Calculate = double (*)(const otg::Input*, int, otg::Trajectory*);

Calculate load(const char* path) {
  void* library = dlopen(path, RTLD_NOW | RTLD_LOCAL);
  if (!library) {
    std::fprintf(stderr, "otg_ab: cannot load %s: %s\n", path, dlerror());
    std::exit(2);
  }
  auto* entry = reinterpret_cast<Calculate>(dlsym(library, "reflexplan_otg_ab_calculate"));
  if (!entry) {
    std::fprintf(stderr, "otg_ab: %s has no reflexplan_otg_ab_calculate (build it with scripts/otg-ab)\n", path);
    std::exit(2);
  }
  return entry;
}

// The value at fraction q of the sorted values.
double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::lround(q * static_cast<double>(v.size() - 1)))];
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: otg_ab FIRST.so SECOND.so [ROUNDS [DOF...]]\n");
    return 2;
  }
  const Calculate first = load(argv[1]), second = load(argv[2]);
  const int rounds = argc > 3 ? std::atoi(argv[3]) : 20;
  std::vector<std::size_t> dof_counts;
  for (int k = 4; k < argc; ++k) dof_counts.push_back(static_cast<std::size_t>(std::atoi(argv[k])));
  if (dof_counts.empty()) dof_counts = {1, 3, 7};
  if (rounds < 1) {
    std::fprintf(stderr, "otg_ab: ROUNDS must be at least 1\n");
    return 2;
  }
  constexpr int kProblems = 8192, kChunk = 512;
  for (const std::size_t dofs : dof_counts) {
    if (dofs < 1 || dofs > 16) {
      std::fprintf(stderr, "otg_ab: DOF count %zu is outside 1..16\n", dofs);
      return 2;
    }
    scenarios::RandomOptions options;
    options.dofs = dofs;
    std::vector<otg::Input> problems;
    std::vector<otg::Trajectory> out;
    for (int i = 0; i < kProblems; ++i) {
      scenarios::Random r(scenarios::problem_seed(1, static_cast<std::size_t>(i)));
      problems.push_back(scenarios::random_problem(scenarios::Family::ruckig, r, options));
      out.emplace_back(dofs);
    }
    std::vector<double> t_first, t_second, ratio;
    for (int round = 0; round < rounds; ++round) {
      for (int c = 0; c < kProblems; c += kChunk) {
        double a = 0.0, b = 0.0;
        if ((round + c / kChunk) % 2 == 0) {
          a = first(&problems[c], kChunk, &out[c]);
          b = second(&problems[c], kChunk, &out[c]);
        } else {
          b = second(&problems[c], kChunk, &out[c]);
          a = first(&problems[c], kChunk, &out[c]);
        }
        t_first.push_back(a);
        t_second.push_back(b);
        ratio.push_back(b / a);
      }
    }
    std::printf(
        "%zu DOF: first %.3f us, second %.3f us per call (medians of %zu chunks of %d); second/first %.3f "
        "(quartiles %.3f-%.3f)\n",
        dofs, quantile(t_first, 0.5), quantile(t_second, 0.5), ratio.size(), kChunk, quantile(ratio, 0.5),
        quantile(ratio, 0.25), quantile(ratio, 0.75));
  }
  return 0;
}
