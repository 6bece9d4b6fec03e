#pragma once
/// @file
/// Random OTG problems from the distributions of issue 2 §3 (SI units), reproducible from a seed
/// and an index: problem i of seed S is the same on every machine and thread.

#include <cstdint>
#include <optional>
#include <string_view>

#include "reflexplan/otg/input.hpp"

namespace reflexplan::scenarios {

/// The problem families.
enum class Family {
  ruckig,  ///< 3 or 7 DOF: positions N(0, 4²); current v N(0, 0.8²) w.p. 0.9 else 0, current a
           ///< likewise w.p. 0.8, target v likewise w.p. 0.7; amax, jmax U(0.1, 12);
           ///< vmax U(0.1, 12) + |target v|
  book,    ///< 1–6 DOF: current p, v, a and target p U(-1000, 1000); limits U(1, 1000); target v
           ///< U(-vmax, vmax) (the seed's robustness test)
  edge,    ///< 1–6 DOF: limits 10^U(-2, 2); current p N(0, 4²); target = current or current +
           ///< N(0, 4²)·10^U(-3, 1); current v, current a, target v each on a limit (±), zero, or
           ///< uniform within the limits
};

std::string_view to_string(Family f);
std::optional<Family> family_from_string(std::string_view name);

/// Which options are drawn on top of a family's state and limits (probabilities per problem).
struct RandomOptions {
  std::optional<std::size_t> dofs;          ///< fixed DOF count instead of the family's
  double p_phase = 0.0;                     ///< synchronization "phase"
  double p_none = 0.0;                      ///< synchronization "none"
  double p_collinear = 0.0;                 ///< (with phase) make the inputs collinear
  double p_velocity_interface = 0.0;        ///< control interface "velocity"
  double p_disabled = 0.0;                  ///< some DOFs disabled (each w.p. 0.3)
  double p_directional = 0.0;               ///< asymmetric min_velocity / min_acceleration
  double p_out_of_limits = 0.0;             ///< current v or a beyond its limit (Variant B)
  double p_minimum_duration = 0.0;          ///< a minimum_duration U(0, 10) s

  /// Every option with a moderate probability (the property tests' and otg-soak's default).
  static RandomOptions all();
};

/// Deterministic per (seed, index): a 64-bit generator state for problem `index`.
std::uint64_t problem_seed(std::uint64_t seed, std::uint64_t index);

/// A small, fast, portable random source (SplitMix64) with the draws the families need.
class Random {
 public:
  explicit Random(std::uint64_t state) : state_(state) {}
  std::uint64_t next();
  double uniform();                          ///< [0, 1)
  double uniform(double lo, double hi);      ///< [lo, hi)
  double normal(double mean, double sigma);  ///< Box–Muller
  std::size_t below(std::size_t n);          ///< {0, ..., n-1}
  bool chance(double p) { return uniform() < p; }

 private:
  std::uint64_t state_;
};

/// Draws one problem of `family` with the options; the result always passes otg::validate.
otg::Input random_problem(Family family, Random& random, const RandomOptions& options = {});

}  // namespace reflexplan::scenarios
