// The closed-form Step 1's polynomial tools (otg/src/polynomial.hpp): real roots on an interval,
// including double roots; fitting at Chebyshev nodes; the root exclusion; the ring with sqrt(q).
#include "polynomial.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "reflexplan/otg/profile.hpp"
#include "support/seed.hpp"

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

TEST(OtgPolynomial, FitAtChebyshevNodesReproducesThePolynomial) {
  REFLEXPLAN_SEEDED(9);
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int trial = 0; trial < 2000; ++trial) {
    Poly p;
    p.degree = trial % (Poly::kMaxDegree + 1);
    for (int k = 0; k <= p.degree; ++k) p.c[k] = U(g);
    p.c[0] = 0.0;  // a root at 0, so the exclusion cannot apply
    Poly fitted;
    ASSERT_TRUE(fit_polynomial([&](double x) { return p(x); }, p.degree, fitted)) << "trial " << trial;
    for (int k = 0; k <= p.degree; ++k) EXPECT_NEAR(fitted.c[k], p.c[k], 1e-12) << "trial " << trial << " c" << k;
  }
}

TEST(OtgPolynomial, ExclusionNeverDropsARoot) {
  REFLEXPLAN_SEEDED(10);
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  int excluded = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    Poly p;
    p.degree = 1 + trial % Poly::kMaxDegree;
    for (int k = 0; k <= p.degree; ++k) p.c[k] = U(g) * (k == 0 ? 3.0 : 1.0);
    Poly fitted;
    if (fit_polynomial([&](double x) { return p(x); }, p.degree, fitted)) continue;
    ++excluded;
    // Excluded: no sign change anywhere on a fine grid of [-1, 1].
    const double s0 = p(-1.0);
    for (int k = 0; k <= 2000; ++k) ASSERT_GT(p(-1.0 + k / 1000.0) * s0, 0.0) << "trial " << trial;
  }
  EXPECT_GT(excluded, 1000);  // the exclusion does apply (it is what makes empty families cheap)
}

TEST(OtgPolynomial, SqrtRingGivesBothBranches) {
  REFLEXPLAN_SEEDED(11);
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const double q = 2.0 * std::abs(U(g)), s = std::sqrt(q);
    const State start{U(g), U(g), U(g)};
    const double j1 = 3.0 * U(g), j2 = 3.0 * U(g);
    const SqrtNumber t1{U(g), U(g), q}, t2{U(g), U(g), q};
    const RingState<SqrtNumber> r0{{start.position, 0.0, q}, {start.velocity, 0.0, q}, {start.acceleration, 0.0, q}};
    const RingState<SqrtNumber> e = integrate_ring(integrate_ring(r0, j1, t1), j2, t2);
    for (double sign : {1.0, -1.0}) {
      const State x = integrate(integrate(start, j1, t1.A + sign * s * t1.B), j2, t2.A + sign * s * t2.B);
      EXPECT_NEAR(e.position.A + sign * s * e.position.B, x.position, 1e-12) << "trial " << trial;
      EXPECT_NEAR(e.velocity.A + sign * s * e.velocity.B, x.velocity, 1e-12) << "trial " << trial;
      EXPECT_NEAR(e.acceleration.A + sign * s * e.acceleration.B, x.acceleration, 1e-12) << "trial " << trial;
    }
  }
}

}  // namespace
