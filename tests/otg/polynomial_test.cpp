// The closed-form Step 1's polynomial tools (otg/src/polynomial.hpp): real roots on an interval,
// including double roots; fitting at Chebyshev nodes; the root exclusion. And its closed forms
// (otg/src/dof_solver.hpp): family NONE's end position, the direction bound, Step 1 against the
// safeguarded search.
#include "polynomial.hpp"

#include "dof_solver.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <sstream>
#include <vector>

#include "reflexplan/otg/profile.hpp"
#include "reflexplan/scenarios/otg_check.hpp"
#include "reflexplan/scenarios/otg_random.hpp"
#include "support/seed.hpp"
#include "test_support.hpp"

namespace {

using namespace reflexplan::otg;
using namespace reflexplan::otg::detail;

// (x - r0)(x - r1)... times c·(x² + b x + q) with b² < 4q (no real roots), coefficients expanded.
Poly from_roots(const std::vector<double>& roots, double c, double b, double q) {
  Poly p = Poly{{q * c, b * c, c}, 2};
  for (double r : roots) {
    Poly next;
    next.degree = p.degree + 1;
    for (int k = 0; k <= p.degree; ++k) {
      next.c[k + 1] += p.c[k];
      next.c[k] -= r * p.c[k];
    }
    p = next;
  }
  return p;
}

TEST(OtgPolynomial, RealRootsFindsEveryRootInTheInterval) {
  REFLEXPLAN_SEEDED(7);
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int trial = 0; trial < 20000; ++trial) {
    const int n = 1 + trial % 4;  // 1..4 real roots and a quadratic factor: degree 3..6
    std::vector<double> roots;
    for (int k = 0; k < n; ++k) roots.push_back(1.5 * U(g));
    std::sort(roots.begin(), roots.end());
    // Roots closer than 1e-4 are a near-double root: tested below; keep this test about simple ones.
    bool close = false;
    for (int k = 1; k < n; ++k) close |= roots[k] - roots[k - 1] < 1e-3;
    if (close) continue;
    const double b = U(g), q = b * b / 4.0 + 0.1 + std::abs(U(g));
    const Poly p = from_roots(roots, 1.0 + 10.0 * std::abs(U(g)), b, q);
    double found[Poly::kMaxDegree];
    const int m = real_roots(p, -1.0, 1.0, found, Poly::kMaxDegree, 1e-13);
    std::vector<double> expected;
    for (double r : roots)
      if (r >= -1.0 && r <= 1.0) expected.push_back(r);
    ASSERT_EQ(m, static_cast<int>(expected.size())) << "trial " << trial;
    for (int k = 0; k < m; ++k) EXPECT_NEAR(found[k], expected[k], 1e-10) << "trial " << trial << " root " << k;
  }
}

TEST(OtgPolynomial, DoubleRootsAreFound) {
  REFLEXPLAN_SEEDED(8);
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int trial = 0; trial < 5000; ++trial) {
    const double r = 0.9 * U(g), other = 0.9 * U(g);
    if (std::abs(r - other) < 1e-2) continue;
    const Poly p = from_roots({r, r, other}, 1.0, 0.0, 1.0);
    double found[Poly::kMaxDegree];
    const int m = real_roots(p, -1.0, 1.0, found, Poly::kMaxDegree, 1e-13);
    // The touching root is reported (once, or as a pair within its conditioning).
    const bool has_double = std::any_of(found, found + m, [&](double x) { return std::abs(x - r) < 1e-6; });
    const bool has_other = std::any_of(found, found + m, [&](double x) { return std::abs(x - other) < 1e-10; });
    EXPECT_TRUE(has_double) << "trial " << trial << " double root " << r;
    EXPECT_TRUE(has_other) << "trial " << trial << " simple root " << other;
    EXPECT_LE(m, 3) << "trial " << trial;
  }
}

// A polynomial of `degree` with coefficients U(-1, 1), the constant term scaled by `constant_scale`.
Poly random_polynomial(int degree, double constant_scale, std::mt19937_64& g) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  Poly p;
  p.degree = degree;
  for (int k = 0; k <= p.degree; ++k) p.c[k] = U(g) * (k == 0 ? constant_scale : 1.0);
  return p;
}

TEST(OtgPolynomial, FitAtChebyshevNodesReproducesThePolynomial) {
  REFLEXPLAN_SEEDED(9);
  std::mt19937_64 g(seed);
  for (int trial = 0; trial < 2000; ++trial) {
    Poly p = random_polynomial(trial % (Poly::kMaxDegree + 1), 1.0, g);
    p.c[0] = 0.0;  // a root at 0, so the exclusion cannot apply
    Poly fitted;
    double ends[3];
    ASSERT_TRUE(fit_polynomial([&](double x) { return p(x); }, p.degree, fitted, ends)) << "trial " << trial;
    for (int k = 0; k <= p.degree; ++k) EXPECT_NEAR(fitted.c[k], p.c[k], 1e-12) << "trial " << trial << " c" << k;
    // The values at the interval's ends, from the Chebyshev coefficients, within their rounding.
    EXPECT_NEAR(ends[0], p(-1.0), 1e-13 + ends[2]) << "trial " << trial;
    EXPECT_NEAR(ends[1], p(1.0), 1e-13 + ends[2]) << "trial " << trial;
  }
}

TEST(OtgPolynomial, ExclusionNeverDropsARoot) {
  REFLEXPLAN_SEEDED(10);
  std::mt19937_64 g(seed);
  int excluded = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const Poly p = random_polynomial(1 + trial % Poly::kMaxDegree, 3.0, g);
    Poly fitted;
    if (fit_polynomial([&](double x) { return p(x); }, p.degree, fitted)) continue;
    ++excluded;
    // Excluded: no sign change anywhere on a fine grid of [-1, 1].
    const double s0 = p(-1.0);
    for (int k = 0; k <= 2000; ++k) ASSERT_GT(p(-1.0 + k / 1000.0) * s0, 0.0) << "trial " << trial;
  }
  EXPECT_GT(excluded, 1000);  // the exclusion does apply (it is what makes empty families cheap)
}

TEST(OtgPolynomial, BernsteinExclusionKeepsItsMargin) {
  REFLEXPLAN_SEEDED(11);
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  int apart = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const Poly p = random_polynomial(3 + trial % 2, 2.0, g);
    const double r = 1.0 + 1e-9, margin = 1e-3 * std::abs(U(g));
    if (!poly_detail::bernstein_apart(p, r, margin)) continue;
    ++apart;
    // Excluded: p stays beyond the margin, on one side, everywhere on [-r, r].
    const double s0 = p(-r) > 0.0 ? 1.0 : -1.0;
    for (int k = 0; k <= 4000; ++k) ASSERT_GT(s0 * p(-r + k * r / 2000.0), margin) << "trial " << trial;
  }
  EXPECT_GT(apart, 2000);  // the exclusion does apply
}

// Family NONE's closed-form end position against its three arcs integrated, on both peak branches
// (formal durations of either sign included: the quartic is zero on either branch).
TEST(OtgPolynomial, NoneEndPositionGivesBothBranches) {
  REFLEXPLAN_SEEDED(11);
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  int real_peaks = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const double v0 = 3.0 * U(g), a0 = 2.0 * U(g), vf = 3.0 * U(g), dp = 5.0 * U(g), J = 0.5 + 4.0 * std::abs(U(g));
    const double u = -3.0 * std::abs(U(g));
    const NoneEndPosition none(v0, a0, vf, dp, J);
    const NoneEndPosition::Parts e = none.at(u);
    ASSERT_DOUBLE_EQ(e.q, u * u - (J * (v0 - vf) - 0.5 * a0 * a0)) << "trial " << trial;
    if (e.q < 0.0) continue;
    ++real_peaks;
    for (double sign : {1.0, -1.0}) {
      const double a1 = sign * std::sqrt(e.q);
      const State x =
          integrate(integrate(integrate(State{0.0, v0, a0}, J, (a1 - a0) / J), -J, (a1 - u) / J), J, -u / J);
      const double scale = 1.0 + std::abs(dp) + std::abs(e.A) + std::abs(a1 * e.B);
      EXPECT_NEAR(x.velocity, vf, 1e-12 * (1.0 + std::abs(v0) + e.q / J)) << "trial " << trial;
      EXPECT_NEAR(x.acceleration, 0.0, 1e-12) << "trial " << trial;
      EXPECT_NEAR(e.A + a1 * e.B, x.position - dp, 1e-12 * scale) << "trial " << trial << " branch " << sign;
    }
  }
  EXPECT_GT(real_peaks, 1000);
}

// The closed forms against the safeguarded search alone (an independent method) on fresh draws of
// the three families, per DOF: never a longer minimum, and the same blocked intervals except
// where the search misses a pair of solutions (it samples on a grid; the closed forms found, e.g., a
// blocked [1.965, 2.572] s that makes the search's calculate fail there with error_synchronization).
TEST(OtgClosedForms, AgreeWithTheSafeguardedSearch) {
  REFLEXPLAN_SEEDED(12);
  using reflexplan::scenarios::Family;
  int compared = 0, blocked_seen = 0, differing = 0;
  for (int i = 0; i < 6000; ++i) {
    reflexplan::scenarios::Random r(reflexplan::scenarios::problem_seed(seed, static_cast<std::uint64_t>(i)));
    const Family family = reflexplan::testing::family_of(static_cast<std::uint64_t>(i));
    reflexplan::scenarios::RandomOptions options;
    options.p_out_of_limits = 0.2;  // Variant B starts too
    const Input in = reflexplan::scenarios::random_problem(family, r, options);
    for (std::size_t k = 0; k < in.dofs(); ++k) {
      const State s{in.current_position[k], in.current_velocity[k], in.current_acceleration[k]};
      const DofLimits l{in.max_velocity[k], in.min_velocity_of(k), in.max_acceleration[k], in.min_acceleration_of(k),
                        in.max_jerk[k]};
      Profile fast, reference;
      BlockedIntervals b_fast, b_reference;
      const bool ok_fast = time_optimal_position(s, in.target_position[k], in.target_velocity[k], l, fast, b_fast);
      const bool ok_reference =
          time_optimal_position_by_search(s, in.target_position[k], in.target_velocity[k], l, reference, b_reference);
      std::ostringstream what;
      what.precision(17);
      what << "problem " << i << " DOF " << k << ": p " << s.position << " v " << s.velocity << " a " << s.acceleration
           << " -> p " << in.target_position[k] << " v " << in.target_velocity[k] << "; limits v [" << l.vmin << ", "
           << l.vmax << "] a [" << l.amin << ", " << l.amax << "] j " << l.jerk;
      ASSERT_TRUE(ok_fast) << what.str();
      if (!ok_reference) continue;
      ++compared;
      const double t = reference.duration();
      EXPECT_LE(fast.duration(), t + 1e-9 * std::max(1.0, t)) << what.str();
      bool same = b_fast.count == b_reference.count && std::abs(fast.duration() - t) <= 1e-9 * std::max(1.0, t);
      for (std::size_t m = 0; same && m < b_fast.count; ++m) {
        const Interval x = b_fast.intervals[m], y = b_reference.intervals[m];
        same = std::abs(x.begin - y.begin) <= 1e-7 * std::max(1.0, y.begin) &&
               std::abs(x.end - y.end) <= 1e-7 * std::max(1.0, y.end);
      }
      differing += !same;
      blocked_seen += b_fast.count > 0;
    }
  }
  EXPECT_GT(compared, 10000);
  EXPECT_GT(blocked_seen, 100);  // the comparison covers blocked intervals, not only minima
  EXPECT_LE(differing, compared / 1000) << differing << " of " << compared << " DOFs differ";
  std::printf("closed forms vs search: %d of %d DOFs differ, %d with blocked intervals\n", differing, compared,
              blocked_seen);
}

}  // namespace

// Two states found when the NONE range was narrowed to real peaks (u² >= C) and the fit's values
// were perturbed by rounding: their members have a zero peak (a1 = 0), where the product of both
// branches changes sign from the real to the imaginary side. A 19 ms remainder recalculated near the
// end of a 7-DOF phase-synchronized motion was lost (a 19.02 ms member was taken instead of the
// 18.98 ms one); and taking the range's end as an extra root instead gave a 6e-12 m remainder a
// spurious third solution, hence a blocked interval over durations the phase-synchronized profile
// reaches validly. Both minima must agree with the safeguarded search, and the second one's blocked
// interval too (in the first, the closed forms also find the pair at 19.02 ms and 0.549 s, which the
// search's grid misses).
TEST(OtgClosedForms, ZeroPeakMembersAgreeWithTheSearch) {
  struct Case {
    State s;
    double pf, vf;
    DofLimits l;
    bool compare_blocked;
  };
  const Case cases[] = {
      {{-2.0044523269664323, -0.013838943067745378, 0.00865243194114898},
       -2.0047142283556694,
       -0.013756744130238648,
       {12.304407856914047, -21.983914563526177, 4.89431033141572, -6.433789576477417, 1.3689867787064276},
       false},
      {{-1.3479019988632444, 7.4298789372727556e-08, -0.00061594102764150026},
       -1.3479019988572696,
       0.0,
       {0.094801460089326134, -0.094801460089326134, 0.056108114427437815, -0.056108114427437815, 2.9582458676041323},
       true},
  };
  for (const Case& c : cases) {
    Profile fast, reference;
    BlockedIntervals b_fast, b_reference;
    ASSERT_TRUE(time_optimal_position(c.s, c.pf, c.vf, c.l, fast, b_fast));
    ASSERT_TRUE(time_optimal_position_by_search(c.s, c.pf, c.vf, c.l, reference, b_reference));
    const double t = reference.duration();
    // To 1e-12, or to what doubles resolve: the second case moves 6e-12 m at 1.35 m, at up to
    // 7.4e-8 m/s, so one unit in the last place of its positions is 3e-9 s of its duration.
    EXPECT_NEAR(fast.duration(), t, std::max(1e-12 * t, reflexplan::scenarios::position_resolution_time(reference)))
        << "start p " << c.s.position;
    if (!c.compare_blocked) continue;
    ASSERT_EQ(b_fast.count, b_reference.count) << "start p " << c.s.position;
    for (std::size_t m = 0; m < b_fast.count; ++m) {
      EXPECT_NEAR(b_fast.intervals[m].begin, b_reference.intervals[m].begin, 1e-5 * b_reference.intervals[m].begin);
      EXPECT_NEAR(b_fast.intervals[m].end, b_reference.intervals[m].end, 1e-5 * b_reference.intervals[m].end);
    }
  }
}

// Remainders of short motions (found by the soak, seed 18). (1) Two arcs finish a 0.0073 s motion
// at 28.57 m/s; fed back and projected onto the phase-synchronized line, the velocity carries 4 ulps
// of rounding, which moves the arcs' end by 1.04e-9 m through the square root of the 4e-7 m/s
// change: the remainder is still the velocity change (254 s otherwise). (2) A DOF cruising at its
// target velocity (equal to 1 ulp) 3e-5 m from its target: the fastest profile is a wiggle at
// u = -4.6e-4 on a family range of [-2.05, 0], whose product of branch residuals (1e-9) lies far
// below the fit's resolution there; the family is fitted again next to the range end.
TEST(OtgClosedForms, RemaindersOfShortMotionsAreFound) {
  {
    const DofLimits l{28.72147968966831, -28.72147968966831, 0.5298096920866745, -0.5298096920866745,
                      0.027655542362625078};
    Profile p;
    BlockedIntervals b;
    ASSERT_TRUE(time_optimal_position({0.0, 28.571999858032434, -1.4031900623439456e-05}, 0.20737244601500185,
                                      28.571999444688732, l, p, b));
    // The velocity change alone: -J to u, +J to zero. Exact in the velocity it misses by 1.04e-9 m,
    // so its peak is moved by what those 4 ulps of velocity leave, and it ends on the target.
    const double a = -1.4031900623439456e-05, J = l.jerk, v = 28.571999858032434;
    const double u = -std::sqrt((a * a + 2 * J * (v - 28.571999444688732)) / 2);
    EXPECT_NEAR(p.duration(), (a - 2 * u) / J, 4 * kEps * v / -u);
    EXPECT_NEAR(p.end().position, 0.20737244601500185, 1e-12);
    std::vector<double> jerks;
    for (std::size_t k = 0; k < p.count; ++k) {
      if (p.segments[k].duration > 0) jerks.push_back(p.segments[k].jerk);
    }
    EXPECT_EQ(jerks, (std::vector<double>{-J, J}));
  }
  {
    const DofLimits l{97.46398808458898, -97.46398808458898, 2.0512720448491435, -2.0512720448491435,
                      0.023024342058690136};
    const State s{2.5939080413967552, 0.00037056528241561395, 0.0};
    Profile fast, reference;
    BlockedIntervals bf, br;
    ASSERT_TRUE(time_optimal_position(s, 2.5939377317440915, 0.00037056528241561406, l, fast, bf));
    ASSERT_TRUE(time_optimal_position_by_search(s, 2.5939377317440915, 0.00037056528241561406, l, reference, br));
    EXPECT_NEAR(fast.duration(), reference.duration(), 1e-9 * reference.duration());
    EXPECT_LT(fast.duration(), 0.0792);  // the wiggle up first (0.07916 s), not down first (0.08116 s)
  }
}

// Random single-DOF problems of Step 1 for the tests built on a direction's members: limits
// 10^U(-2, 2); a start position U(-4, 4); the start velocity and acceleration and the target
// velocity on a limit, zero or within it. Only states Step 1 sees (after a brake: the acceleration
// can return to zero within the velocity limits) are drawn.
struct Step1Draw {
  DofLimits l;
  State s;
  double vf;
};
// The draw in the coordinates of direction d (+1 or -1): positions, velocities and accelerations
// times d, the limits swapped for d < 0.
Step1Draw in_direction(const Step1Draw& p, double d) {
  const DofLimits& l = p.l;
  return {d > 0 ? l : DofLimits{-l.vmin, -l.vmax, -l.amin, -l.amax, l.jerk},
          {d * p.s.position, d * p.s.velocity, d * p.s.acceleration},
          d * p.vf};
}
class Step1Draws {
 public:
  explicit Step1Draws(std::uint64_t seed) : g_(seed), extra_(seed) {}
  // False when the draw is not a state Step 1 sees (a trial to skip).
  bool next(Step1Draw& p) {
    auto limit = [&] { return std::pow(10.0, -2.0 + 4.0 * U_(g_)); };
    auto within = [&](double lo, double hi) {
      const double r = U_(g_);
      return r < 0.15 ? lo : r < 0.3 ? hi : r < 0.4 ? 0.0 : lo + (hi - lo) * U_(g_);
    };
    p.l = DofLimits{limit(), -limit(), limit(), -limit(), limit()};
    p.s = State{4.0 * (2.0 * U_(g_) - 1.0), within(p.l.vmin, p.l.vmax), within(p.l.amin, p.l.amax)};
    p.vf = within(p.l.vmin, p.l.vmax);
    const double v_natural = p.s.velocity + p.s.acceleration * std::abs(p.s.acceleration) / (2.0 * p.l.jerk);
    return v_natural <= p.l.vmax && v_natural >= p.l.vmin;
  }
  // A uniform number in [0, 1) for what a test draws besides the problems (a stream of its own, so
  // that the problems stay those of the seed).
  double uniform() { return U_(extra_); }

 private:
  std::mt19937_64 g_, extra_;
  std::uniform_real_distribution<double> U_{0.0, 1.0};
};

// Step 1's direction bound (direction_excluded) never excludes the end of a member. Members of the
// families whose first arc is +J (in the direction's coordinates) are built here directly from
// their arcs over a grid of first-arc peaks, plateaus and cruises, ending at (vf, 0): +J to a1 (held
// at amax or not), -J to zero acceleration at the velocity peak, a cruise there when it is
// positive, then the time-optimal descent to vf (-J, a plateau at amin when needed, +J); and the
// members without a real peak (a0 < a1 < 0); all within the velocity limits, from states whose
// acceleration can return to zero within them (what Step 1 sees after a brake). Their end
// positions must not be excluded; the bound must still exclude some targets (it is not vacuous).
TEST(OtgClosedForms, DirectionBoundNeverExcludesAMember) {
  REFLEXPLAN_SEEDED(13);
  Step1Draws draws(seed);
  long members = 0, excluded_targets = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    Step1Draw p;
    if (!draws.next(p)) continue;
    const DofLimits& l = p.l;
    const State& s = p.s;
    const double vf = p.vf;
    for (double d : {+1.0, -1.0}) {
      const Step1Draw m = in_direction(p, d);
      const double J = l.jerk, amax = m.l.amax, amin = m.l.amin;
      const State& sm = m.s;
      const double vfm = m.vf;
      auto check = [&](const State& end, const char* what) {
        ++members;
        ASSERT_NEAR(end.acceleration, 0.0, 1e-9 * (1.0 + amax - amin)) << what << " trial " << trial;
        ASSERT_NEAR(end.velocity, vfm, 1e-9 * (1.0 + std::abs(vfm) + std::abs(sm.velocity))) << what;
        EXPECT_FALSE(direction_excluded(s, d * end.position, vf, l, d))
            << what << " trial " << trial << " d " << d << " end " << end.position;
        if (direction_excluded(s, d * (end.position - 1.0 - std::abs(end.position)), vf, l, d)) ++excluded_targets;
      };
      // The time-optimal descent from (v, 0) down to vfm.
      auto descend = [&](State x) {
        const double drop = x.velocity - vfm;
        if (J * drop <= amin * amin) {
          const double u = -std::sqrt(J * drop);
          return integrate(integrate(x, -J, -u / J), J, -u / J);
        }
        x = integrate(x, -J, -amin / J);
        x = integrate(x, 0.0, (drop - amin * amin / J) / -amin);
        return integrate(x, J, -amin / J);
      };
      for (int i = 0; i <= 40; ++i) {
        const double a1 = sm.acceleration + (amax - sm.acceleration) * i / 40.0;
        const State head = integrate(sm, J, (a1 - sm.acceleration) / J);
        if (a1 < 0.0) {
          // No real peak: -J to u, +J to zero; u from the end velocity.
          const double u2 = a1 * a1 - 0.5 * sm.acceleration * sm.acceleration - J * (vfm - sm.velocity);
          if (u2 < a1 * a1 || -std::sqrt(u2) < amin) continue;
          const double u = -std::sqrt(u2);
          check(integrate(integrate(head, -J, (a1 - u) / J), J, -u / J), "no peak");
          continue;
        }
        for (int k = 0; k <= (i == 40 ? 6 : 0); ++k) {  // plateaus at amax
          const double t2 = k == 0 ? 0.0 : std::pow(10.0, -3.0 + k) / amax;
          const State peak = integrate(integrate(head, 0.0, t2), -J, a1 / J);
          const double vmax = m.l.vmax;
          if (peak.velocity < vfm || peak.velocity > vmax * (1.0 + 1e-9)) continue;  // valid members only
          check(descend(peak), "peak");
          if (peak.velocity > 0.0)
            for (double t4 : {1e-6, 1e-2, 1.0}) check(descend(integrate(peak, 0.0, t4)), "cruise");
        }
      }
    }
  }
  EXPECT_GT(members, 20000);
  EXPECT_GT(excluded_targets, members / 4);  // the bound does exclude far targets behind
}

// The time-optimal descent from x (acceleration a1 >= amin) -J first down to (vf, 0): -J to u, or
// to amin and a plateau there, then +J to zero, into `end` (and whether it has the plateau); false
// when there is no such descent.
bool descend_to(State x, double vf, double J, double amin, State& end, bool* plateau = nullptr) {
  const double a1 = x.acceleration, u2 = 0.5 * a1 * a1 - J * (vf - x.velocity);
  if (u2 < 0.0 || (a1 < 0.0 && u2 < a1 * a1)) return false;
  const double u = -std::sqrt(u2);
  if (plateau) *plateau = u < amin;
  if (u >= amin) {
    end = integrate(integrate(x, -J, (a1 - u) / J), J, -u / J);
    return true;
  }
  const double hold = (vf - x.velocity - (a1 * a1 - 2.0 * amin * amin) / (2.0 * J)) / amin;
  x = integrate(x, -J, (a1 - amin) / J);
  x.acceleration = amin;
  end = integrate(integrate(x, 0.0, hold), J, -amin / J);
  return true;
}

// Where direction_has_one_member holds, Step 1 stops at the first member it finds in a direction.
// The direction's chain of members (first arc +J in its coordinates) is built here from its arcs:
// the peak a1 rising from a0 to amax, then the plateau at amax growing, each followed by the
// descent to (vf, 0) (-J to u, or to amin with a plateau there, then +J to zero), until the velocity
// peak reaches vmax; then the cruise there. Along it the end position must not fall back where the
// condition holds; where it does not, some chains must fall back (two members for one target), from
// states moving forward with a0 < 0 and from states with a0 >= 0 whose lowest peak is below zero.
// Those from a0 >= 0 fall only before they rise, and one_member_in_direction, which lets Step 1
// stop at the first member also beyond their lowest-peak member, must never do so for a target
// the chain crosses twice.
TEST(OtgClosedForms, ChainsEndInOrderWhereTheDirectionHasOneMember) {
  REFLEXPLAN_SEEDED(17);
  Step1Draws draws(seed);
  long chains = 0, falling_back = 0, falling_back_forward = 0, falling_back_low_peak = 0;
  long stopping_targets = 0, stopping_beyond_lowest_peak = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    Step1Draw p;
    if (!draws.next(p)) continue;
    for (double d : {+1.0, -1.0}) {
      const Step1Draw m = in_direction(p, d);
      const double J = m.l.jerk, amax = m.l.amax, amin = m.l.amin, vmax = m.l.vmax;
      const State& sm = m.s;
      const double vfm = m.vf;
      auto descend = [&](const State& x, State& end) { return descend_to(x, vfm, J, amin, end); };
      std::vector<double> ends;
      auto peak_velocity = [&](const State& x) { return x.velocity + x.acceleration * x.acceleration / (2.0 * J); };
      State e, boundary = sm;
      bool reached_vmax = false;
      for (int i = 0; i <= 400 && !reached_vmax; ++i) {
        const double a1 = sm.acceleration + (amax - sm.acceleration) * i / 400.0;
        const State head = integrate(sm, J, (a1 - sm.acceleration) / J);
        if (a1 >= 0.0 && peak_velocity(head) > vmax) {
          reached_vmax = true;  // the peak reaches vmax with a1 = sqrt(J(vmax - v0) + a0²/2)
          boundary = integrate(
              sm, J,
              (std::sqrt(J * (vmax - sm.velocity) + 0.5 * sm.acceleration * sm.acceleration) - sm.acceleration) / J);
        } else if (descend(head, e)) {
          ends.push_back(e.position);
        }
      }
      if (!reached_vmax && amax > sm.acceleration) {
        const State top = integrate(sm, J, (amax - sm.acceleration) / J);
        const double t2_max = (vmax - peak_velocity(top)) / amax;
        for (int k = 1; k < 100 && t2_max > 0.0; ++k)  // the last, at vmax, follows
          if (descend(integrate(top, 0.0, t2_max * k / 100.0), e)) ends.push_back(e.position);
        reached_vmax = t2_max > 0.0;
        boundary = integrate(top, 0.0, std::max(0.0, t2_max));
      }
      if (reached_vmax) {
        // The peak at vmax, then cruises there.
        State peak = integrate(boundary, -J, boundary.acceleration / J);
        peak.acceleration = 0.0;
        for (double t4 : {0.0, 1e-3, 1.0})
          if (descend(integrate(peak, 0.0, t4), e)) ends.push_back(e.position);
      }
      if (ends.size() < 2) continue;
      ++chains;
      double extent = 0.0;
      for (double p : ends) extent = std::max(extent, std::abs(p - sm.position));
      const double rounding = 1e-10 * (1.0 + std::abs(sm.position) + extent);
      bool falls_back = false;
      for (std::size_t k = 1; k < ends.size(); ++k) falls_back |= ends[k] < ends[k - 1] - rounding;
      // From a0 >= 0 every chain falls to its lowest end, if at all, and then only rises: a target
      // beyond its first end (the member with the lowest velocity peak) has one member there too.
      if (sm.acceleration >= 0.0) {
        bool rose = false, falls_after_rising = false;
        for (std::size_t k = 1; k < ends.size(); ++k) {
          if (ends[k] > ends[k - 1] + rounding) rose = true;
          if (rose && ends[k] < ends[k - 1] - rounding) falls_after_rising = true;
        }
        EXPECT_FALSE(falls_after_rising) << "trial " << trial << " d " << d << " v0 " << sm.velocity << " a0 "
                                         << sm.acceleration << " vf " << vfm;
      }
      // Step 1 stops at the first member only where the chain reaches the target once: targets
      // between neighbouring ends, crossed at least there.
      for (std::size_t k = 1; k < ends.size(); k += 1 + ends.size() / 8) {
        const double target = 0.5 * (ends[k - 1] + ends[k]);
        int crossings = 0;
        for (std::size_t i = 1; i < ends.size(); ++i)
          crossings += (ends[i - 1] < target - rounding && ends[i] > target + rounding) ||
                       (ends[i - 1] > target + rounding && ends[i] < target - rounding);
        if (!one_member_in_direction(p.s, d * target, p.vf, p.l, d)) continue;
        ++stopping_targets;
        if (!direction_has_one_member(sm.velocity, sm.acceleration, vfm, J)) ++stopping_beyond_lowest_peak;
        EXPECT_LE(crossings, 1) << "trial " << trial << " d " << d << " target " << target;
      }
      if (direction_has_one_member(sm.velocity, sm.acceleration, vfm, J)) {
        EXPECT_FALSE(falls_back) << "trial " << trial << " d " << d << " v0 " << sm.velocity << " a0 "
                                 << sm.acceleration << " vf " << vfm;
      } else if (falls_back) {
        ++falling_back;
        if (sm.velocity >= 0.0 && sm.acceleration < 0.0) ++falling_back_forward;
        if (sm.acceleration >= 0.0) ++falling_back_low_peak;
      }
    }
  }
  EXPECT_GT(chains, 3000);
  EXPECT_GT(falling_back, 0);                 // the condition is needed:
  EXPECT_GT(falling_back_forward, 0);         // v0 >= 0 with a0 < 0 is not enough,
  EXPECT_GT(falling_back_low_peak, 0);        // nor a0 >= 0 with a peak below zero
  EXPECT_GT(stopping_beyond_lowest_peak, 0);  // which a target beyond the lowest-peak member is
  std::printf(
      "chains %ld, falling back outside the condition %ld (%ld forward with a0 < 0, %ld with a0 >= 0); "
      "targets Step 1 stops at %ld, %ld of them beyond the lowest-peak member\n",
      chains, falling_back, falling_back_forward, falling_back_low_peak, stopping_targets, stopping_beyond_lowest_peak);
}

// The distance a profile covers as rounding sees it (m): each segment's larger end speed times its
// duration, summed.
double span_of(const Profile& q) {
  double span = 0.0;
  for (std::size_t k = 0; k < q.count; ++k) {
    const State& from = k ? q.ends[k - 1] : q.start;
    span += std::max(std::abs(from.velocity), std::abs(q.ends[k].velocity)) * q.segments[k].duration;
  }
  return span;
}

// The peak chain's end in closed form (PeakChainEnd, Step 1 in a direction with one member) against
// the two velocity changes it stands for, built and integrated by the velocity interface's Step 1:
// its end position to rounding, and its slope against central differences. It fails with the arc
// between a0 and zero acceleration taken the wrong way for either sign of a0, or with the
// plateau's duration written as for a peak.
TEST(OtgClosedForms, PeakChainEndIsTheTwoVelocityChanges) {
  REFLEXPLAN_SEEDED(23);
  Step1Draws draws(seed);
  long checked = 0, with_plateau = 0, from_negative = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    Step1Draw p;
    if (!draws.next(p)) continue;
    for (double d : {+1.0, -1.0}) {
      const Step1Draw m = in_direction(p, d);
      const double J = m.l.jerk, a0 = m.s.acceleration;
      const double lo = std::max(m.s.velocity + a0 * std::abs(a0) / (2.0 * J), m.vf), hi = m.l.vmax;
      if (!(lo < hi)) continue;
      const double vp = lo + (hi - lo) * draws.uniform(), pf = 4.0 * (2.0 * draws.uniform() - 1.0);
      Profile rise, descent;
      ASSERT_TRUE(time_optimal_velocity(m.s, vp, m.l, rise));
      const State top = rise.count ? rise.ends[rise.count - 1] : m.s;
      ASSERT_TRUE(time_optimal_velocity(top, m.vf, m.l, descent));
      const State end = descent.count ? descent.ends[descent.count - 1] : top;
      const PeakChainEnd chain(m.s, pf, m.vf, m.l);
      const PeakChainEnd::Point at = chain.at(vp);
      // Rounding grows with the positions passed and the distance covered (velocity times time).
      double extent = std::abs(m.s.position) + std::abs(pf);
      for (const Profile* q : {&rise, &descent})
        for (std::size_t k = 0; k < q->count; ++k) extent = std::max(extent, std::abs(q->ends[k].position));
      const double span = span_of(rise) + span_of(descent);
      const double tolerance = 1e-12 * (1.0 + extent + span);
      std::ostringstream what;
      what.precision(17);
      what << "trial " << trial << " d " << d << ": v0 " << m.s.velocity << " a0 " << a0 << " vp " << vp << " vf "
           << m.vf << "; limits v [" << m.l.vmin << ", " << m.l.vmax << "] a [" << m.l.amin << ", " << m.l.amax
           << "] j " << J;
      EXPECT_NEAR(at.residual, end.position - pf, tolerance) << what.str();
      // The slope against a central difference small against vp's distance from where a change has
      // zero duration (there the slope grows as 1/sqrt of that distance) and from the chain's ends.
      const double h = 1e-4 * std::min({vp - lo, hi - vp, vp - m.vf, vp - chain.arc.v_zero});
      if (h > 1e-9 * (1.0 + std::abs(vp))) {
        const double difference = (chain.at(vp + h).residual - chain.at(vp - h).residual) / (2.0 * h);
        EXPECT_NEAR(at.slope, difference, 1e-4 * std::abs(difference) + 1e-9 * (1.0 + extent) / h) << what.str();
      }
      ++checked;
      with_plateau += J * (vp - m.vf) > m.l.amin * m.l.amin || J * (vp - chain.arc.v_zero) > m.l.amax * m.l.amax;
      from_negative += a0 < 0.0;
    }
  }
  EXPECT_GT(checked, 2000);
  EXPECT_GT(with_plateau, 200);
  EXPECT_GT(from_negative, 200);
}

// The start arc of a velocity change (StartArc, behind Step 2's cruise family and the peak chain)
// against the time-optimal velocity change itself, built and integrated by the velocity interface's
// Step 1, to any velocity within the limits (up and down, from either sign of a0): the change covers
// x_arc + (v_zero + v)/2 · (D + lead). It fails with the arc taken before the start where it is
// after it (or the other way round), or with the lead's sign flipped.
TEST(OtgClosedForms, StartArcGivesTheVelocityChangesEnd) {
  REFLEXPLAN_SEEDED(29);
  Step1Draws draws(seed);
  long checked = 0, down = 0, arc_after = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    Step1Draw p;
    if (!draws.next(p)) continue;
    const double v = p.l.vmin + (p.l.vmax - p.l.vmin) * draws.uniform();
    Profile change;
    ASSERT_TRUE(time_optimal_velocity(p.s, v, p.l, change));
    if (change.count == 0) continue;
    // Up (first arc +J) to a velocity at or above the natural one; its first segment is a hold
    // from a0 = amax (either sign counts next to the natural velocity, where the arc is the change).
    const double d = v >= p.s.velocity + p.s.acceleration * std::abs(p.s.acceleration) / (2.0 * p.l.jerk) ? 1.0 : -1.0;
    const StartArc arc(p.s, p.l.jerk, d);
    const double covered = arc.x_arc + 0.5 * (arc.v_zero + v) * (change.duration() + arc.lead);
    const State& end = change.ends[change.count - 1];
    const double span = span_of(change);
    std::ostringstream what;
    what.precision(17);
    what << "trial " << trial << ": v0 " << p.s.velocity << " a0 " << p.s.acceleration << " to " << v << "; limits a ["
         << p.l.amin << ", " << p.l.amax << "] j " << p.l.jerk;
    EXPECT_NEAR(p.s.position + covered, end.position, 1e-12 * (1.0 + std::abs(end.position) + span)) << what.str();
    ++checked;
    down += d < 0.0;
    arc_after += d * p.s.acceleration < 0.0;
  }
  std::printf("checked %ld, %ld down first, %ld with the arc after the start\n", checked, down, arc_after);
  EXPECT_GT(checked, 1500);
  EXPECT_GT(down, 500);
  EXPECT_GT(arc_after, 300);
}

// Step 1's direction bound from a state moving forward (DirectionBound): what is left of a member's
// last descent once its velocity passes zero, the time-optimal change from (0, a), a <= 0, to
// (vf, 0), runs back no farther than the one from (0, 0), with or without the plateau at amin.
TEST(OtgClosedForms, DescentFromZeroAccelerationRunsBackFarthest) {
  REFLEXPLAN_SEEDED(19);
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  auto limit = [&] { return std::pow(10.0, -2.0 + 4.0 * U(g)); };
  long plateaus = 0, checked = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const double J = limit(), amin = -limit(), vf = -limit();
    // From (0, a): all of them have the descent (below).
    auto descent = [&](double a) {
      State end;
      bool plateau = false;
      EXPECT_TRUE(descend_to(State{0.0, 0.0, a}, vf, J, amin, end, &plateau)) << "a " << a;
      plateaus += plateau;
      return end;
    };
    const State from_rest = descent(0.0);
    ASSERT_NEAR(from_rest.velocity, vf, 1e-9 * (1.0 - vf));
    // Accelerations from which the descent still needs its first -J arc: a²/(2J) <= |vf| (the last
    // 1e-12 of it left out, where rounding may leave that arc a negative duration).
    const double a_lowest = std::max(amin, -std::sqrt(-2.0 * J * vf) * (1.0 - 1e-12));
    for (int k = 1; k <= 20; ++k) {
      const double a = a_lowest * k / 20.0;
      const State e = descent(a);
      ASSERT_NEAR(e.velocity, vf, 1e-9 * (1.0 - vf + a * a / J)) << "trial " << trial;
      ++checked;
      EXPECT_GE(e.position, from_rest.position - 1e-12 * std::abs(from_rest.position))
          << "trial " << trial << " J " << J << " amin " << amin << " vf " << vf << " a " << a;
    }
  }
  EXPECT_GT(plateaus, checked / 10);  // both shapes are covered
}

// A state cruising below its velocity limit (a synchronized DOF, seed 69 problem 79164 of the soak):
// the time-optimal profile's first arc lasts 9e-8 s, so its peak a1 = 7e-7 sits next to the NONE
// family's branch point (a1 = 0), where the residual's slope in u is infinite. Polished in u to
// rounding, u drifted 1.8e-6 off the member, which then failed validation; the t1 polish was skipped
// because u looked resolved, and Step 1 reported a minimum 2e-6 relative too long (a wiggle in the
// other direction). The reference search finds the member.
TEST(OtgClosedForms, FirstArcNextToZeroIsFoundAfterTheUPolishFails) {
  const DofLimits l{10.41160240162422, -1.871715191447529, 10.29208328340086, -17.347413969677106, 7.8688378046980629};
  const State s{-1.2406131145468211, 2.6617656543280166, 0.0};
  Profile fast, reference;
  BlockedIntervals bf, br;
  ASSERT_TRUE(time_optimal_position(s, 0.35881722814235051, 0.1947177921154879, l, fast, bf));
  ASSERT_TRUE(time_optimal_position_by_search(s, 0.35881722814235051, 0.1947177921154879, l, reference, br));
  EXPECT_NEAR(fast.duration(), reference.duration(), 1e-12 * reference.duration());
  ASSERT_GE(fast.count, 1u);
  EXPECT_GT(fast.segments[0].jerk, 0.0);  // the short first arc up, not the wiggle down first
}

// A DOF 1 ms into a 9 ms correction at 25 m/s (DOF 1 of `OtgGenerator` seed 113 problem 288146 at
// 100 times its size, a phase-synchronized line): -J to amin, plateaus at both acceleration limits
// (0.022 m/s²), -J to zero. Its member, built with the last plateau's length solved from the
// velocity, ends 2.3e-12 m off the target, where that plateau moves the end 1,145 s per m/s, and
// beyond the 2e-12 its span admits: the minimum was a member 1.7e-8 s slower, and the line was left.
// Its last velocity change is now solved for the position: no longer than the search's minimum,
// and on the target.
TEST(OtgClosedForms, MemberEndingOffByItsTailsConditioningIsOnTheTarget) {
  const DofLimits l{42.9896960261326, -42.9896960261326, 0.02200060234464911, -0.02200060234464911, 18.60870656557557};
  const State s{1.729034362803771, -25.1900453654104, -0.018608706565575575};
  const double pf = 1.5258138894960347, vf = -25.190036061057114;
  Profile fast, reference;
  BlockedIntervals b_fast, b_reference;
  ASSERT_TRUE(time_optimal_position(s, pf, vf, l, fast, b_fast));
  ASSERT_TRUE(time_optimal_position_by_search(s, pf, vf, l, reference, b_reference));
  EXPECT_NEAR(fast.duration(), reference.duration(), 1e-12);
  EXPECT_NEAR(fast.end().position, pf, 1e-12);
  EXPECT_EQ(fast.end().velocity, vf);
  // Its first arc continues the start's (-J down to amin).
  ASSERT_GT(fast.count, 0u);
  EXPECT_LT(fast.segments[0].jerk, 0.0);
}

// A tiny motion (the tiny motions' suite, seed 101 problem 12084): at rest at its target at -5.66 m
// with a = -0.0028 m/s², J = 0.0127 m/s³, out and back by 1e-4 m in 0.95 s. The closed forms' member
// missed the target, and its tail solved for the position ended 5.2e-13 m/s off the target velocity
// (snapped to it), 3.4e-10 s slower than the exact member, which the safeguarded search finds but,
// with a candidate found, was not run. A state on that last arc took the velocity's error for a
// difference to reverse. A tail solved for the position no longer stands in for the search.
TEST(OtgClosedForms, TailSolvedForThePositionDoesNotStandInForTheSearch) {
  const DofLimits l{0.70992331789094054, -0.70992331789094054, 0.010105221789236308, -0.010105221789236308,
                    0.012741607344187882};
  const State s{-5.6560127574476775, 0.0, -0.002761024676506484};
  const double pf = s.position, vf = 0.0;
  Profile fast, reference;
  BlockedIntervals b_fast, b_reference;
  ASSERT_TRUE(time_optimal_position(s, pf, vf, l, fast, b_fast));
  ASSERT_TRUE(time_optimal_position_by_search(s, pf, vf, l, reference, b_reference));
  EXPECT_LE(fast.duration(), reference.duration() + 1e-12);
  // The last arc as integrated, not as stored (a stored end is snapped onto the target velocity).
  ASSERT_GE(fast.count, 2u);
  const State& before_last = fast.ends[fast.count - 2];
  const double t = fast.segments[fast.count - 1].duration, j = fast.segments[fast.count - 1].jerk;
  const double end_velocity = before_last.velocity + before_last.acceleration * t + 0.5 * j * t * t;
  EXPECT_NEAR(end_velocity, vf, 1e-16);
  EXPECT_NEAR(fast.end().position, pf, 1e-15);
}
