#pragma once
// Internal: real polynomials of low degree and their real roots on an interval.
//
// Why: the end position of every Step 1 family member is a polynomial in the family's parameter
// (or, for the family without acceleration plateaus, one after eliminating a square root), so its
// roots are found from a handful of coefficients instead of by sampling the residual on a grid
// (seed appendix A's safeguarded search, kept as the fallback). The coefficients come from the
// residual's values at Chebyshev nodes; the roots from the derivatives' roots (monotone pieces).

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <type_traits>

namespace reflexplan::otg::detail {

/// The polynomial sum over k of c[k]·x^k, degree at most kMaxDegree.
struct Poly {
  static constexpr int kMaxDegree = 6;  // the families need 4
  std::array<double, kMaxDegree + 1> c{};
  int degree = 0;  // no coefficient beyond this index is nonzero

  double operator()(double x) const {
    double value, slope;
    evaluate(x, value, slope);
    return value;
  }
  /// p(x) and p'(x) in one pass (two independent chains).
  void evaluate(double x, double& value, double& slope) const {
    switch (degree) {  // the degrees the families have, unrolled (the same operations)
      case 2:
        return horner(x, std::integral_constant<int, 2>{}, value, slope);
      case 3:
        return horner(x, std::integral_constant<int, 3>{}, value, slope);
      case 4:
        return horner(x, std::integral_constant<int, 4>{}, value, slope);
      default:
        return horner(x, degree, value, slope);
    }
  }
  // Horner's scheme for the value and the slope; `n` is the degree, a run-time int or a constant.
  template <class Degree>
  void horner(double x, Degree n, double& value, double& slope) const {
    double v = c[n], d = 0.0;
    for (int k = n - 1; k >= 0; --k) {
      d = d * x + v;
      v = v * x + c[k];
    }
    value = v;
    slope = d;
  }
  Poly derivative() const {
    Poly d;
    d.degree = std::max(0, degree - 1);
    for (int k = 1; k <= degree; ++k) d.c[k - 1] = k * c[k];
    return d;
  }
};

namespace poly_detail {

constexpr int kMaxNodes = Poly::kMaxDegree + 1;

// For n nodes: T[n][j][k] = T_j(ξ_k) = cos(j·θ_k) with θ_k = π(2k + 1)/(2n) (T[n][1] are the nodes);
// M[j][i] = the coefficient of ξ^i in the Chebyshev polynomial T_j.
struct ChebyshevTables {
  std::array<std::array<std::array<double, kMaxNodes>, kMaxNodes>, kMaxNodes + 1> T{};
  std::array<std::array<double, kMaxNodes>, kMaxNodes> M{};
};

inline const ChebyshevTables& chebyshev_tables() {
  static const ChebyshevTables tables = [] {
    ChebyshevTables t;
    for (int m = 1; m <= kMaxNodes; ++m)
      for (int j = 0; j < m; ++j)
        for (int k = 0; k < m; ++k) t.T[m][j][k] = std::cos(j * 3.14159265358979323846 * (2 * k + 1) / (2 * m));
    t.M[0][0] = 1.0;
    if (kMaxNodes > 1) t.M[1][1] = 1.0;
    for (int j = 2; j < kMaxNodes; ++j)  // T_j = 2ξ T_{j-1} - T_{j-2}
      for (int i = 0; i < kMaxNodes; ++i) t.M[j][i] = (i > 0 ? 2.0 * t.M[j - 1][i - 1] : 0.0) - t.M[j - 2][i];
    return t;
  }();
  return tables;
}

}  // namespace poly_detail

/// The polynomial of degree `degree` that f (a function of ξ ∈ [-1, 1], polynomial of at most that
/// degree) is, from its values at the Chebyshev nodes, into p (coefficients of ξ^k); false (p unset)
/// when it provably has no root in [-1, 1]: in the Chebyshev basis (|T_j| <= 1 there) its constant
/// coefficient outweighs all others. Callers map their interval onto ξ, which keeps the
/// coefficients well conditioned. With `ends` given, the fitted values at ξ = -1 and +1 and the
/// rounding they carry go there (ends[0], ends[1], ends[2]), whether or not a root is possible.
template <class F>
bool fit_polynomial(F&& f, int degree, Poly& p, double* ends = nullptr) {
  const poly_detail::ChebyshevTables& tab = poly_detail::chebyshev_tables();
  const int n = degree + 1;
  const auto& T = tab.T[n];
  double fx[poly_detail::kMaxNodes], cj[poly_detail::kMaxNodes] = {};
  for (int k = 0; k < n; ++k) fx[k] = f(T[1][k]);
  // Discrete Chebyshev transform: exact for polynomials of degree < n.
  double rest = 0.0;
  for (int j = 0; j < n; ++j) {
    double sum = 0.0;
    for (int k = 0; k < n; ++k) sum += fx[k] * T[j][k];
    cj[j] = (j == 0 ? 1.0 : 2.0) * sum / n;
    if (j > 0) rest += std::abs(cj[j]);
  }
  if (ends) {
    // T_j(1) = 1, T_j(-1) = (-1)^j.
    double at_minus = 0.0, at_plus = 0.0;
    for (int j = 0; j < n; ++j) {
      at_plus += cj[j];
      at_minus += j % 2 == 0 ? cj[j] : -cj[j];
    }
    ends[0] = at_minus;
    ends[1] = at_plus;
    ends[2] = 1e-12 * (rest + std::abs(cj[0]));
  }
  if (std::abs(cj[0]) > rest * (1.0 + 1e-9)) return false;
  p = Poly{};
  p.degree = degree;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i <= j; ++i) p.c[i] += cj[j] * tab.M[j][i];
  return true;
}

namespace poly_detail {

// single_root's answer when it cannot prove a single root (NaN).
inline constexpr double kNoSingleRoot = std::numeric_limits<double>::quiet_NaN();

// Ascending order of a few values (insertion sort: no library call for at most seven).
inline void sort_small(double* x, int n) {
  for (int i = 1; i < n; ++i)
    for (int j = i; j > 0 && x[j] < x[j - 1]; --j) std::swap(x[j], x[j - 1]);
}

// The root in [a, b] of p, monotone there with p(a) = fa, p(b) = fb of opposite signs: Newton
// steps from the secant point, kept inside the shrinking bracket (bisection when one leaves it).
inline double monotone_root(const Poly& p, double a, double b, double fa, double fb, double tol) {
  double x = a - fa * (b - a) / (fb - fa);
  if (!(x > a && x < b)) x = 0.5 * (a + b);
  for (int it = 0; it < 100; ++it) {
    double fx, d;
    p.evaluate(x, fx, d);
    if (fx == 0.0) return x;
    if ((fx > 0) == (fa > 0)) {
      a = x;
      fa = fx;
    } else {
      b = x;
    }
    double next = d != 0.0 ? x - fx / d : 0.5 * (a + b);
    if (!(next > a && next < b)) next = 0.5 * (a + b);
    if (std::abs(next - x) <= tol || b - a <= tol) return next;
    x = next;
  }
  return x;
}

// The Bernstein coefficients of p (degree 3 or 4) on [-r, r] (with x = r(2t - 1), in t) into b;
// returns their count. p lies in their convex hull there. (Inlined: on the path of every fit.)
[[gnu::always_inline]] inline int bernstein_coefficients(const Poly& p, double r, double* b) {
  const double r2 = r * r;
  const double a0 = p.c[0], a1 = p.c[1] * r, a2 = p.c[2] * r2, a3 = p.c[3] * (r2 * r);
  if (p.degree == 4) {
    const double a4 = p.c[4] * (r2 * r2);
    const double even = a0 + a2 + a4, odd = a1 + a3;
    b[0] = even - odd;
    b[1] = a0 - a4 + 0.5 * (a3 - a1);
    b[2] = a0 + a4 - a2 * (1.0 / 3.0);
    b[3] = a0 - a4 + 0.5 * (a1 - a3);
    b[4] = even + odd;
    return 5;
  }
  const double even = a0 + a2, odd = a1 + a3, third = (1.0 / 3.0) * (a1 + a2);
  b[0] = even - odd;
  b[1] = a0 + a3 - third;
  b[2] = a0 - a3 + (1.0 / 3.0) * (a1 - a2);
  b[3] = even + odd;
  return 4;
}

// True when p (degree 3 or 4) stays farther than `margin` from zero on [-r, r]: its Bernstein
// coefficients there are all beyond the margin on one side. Most quartics without a root, and most
// derivatives without one, are rejected by this instead of by locating their critical points.
inline bool bernstein_apart(const Poly& p, double r, double margin) {
  double b[5];
  const int n = bernstein_coefficients(p, r, b);
  const bool positive = b[0] > margin;
  if (!positive && !(b[0] < -margin)) return false;
  for (int k = 1; k < n; ++k)
    if (positive ? !(b[k] > margin) : !(b[k] < -margin)) return false;
  return true;
}

// The quartic p's root in [-r, r] when it provably has exactly one and no critical point touching
// zero elsewhere (what the isolation below would also report, to within tol), else NaN. One sign
// change in p's Bernstein coefficients there means exactly one root x*; with p = (x - x*)·q and
// |q| >= M on [-r, r], a critical point x_c (p' = q + (x - x*)q' = 0) has |x_c - x*| >= M/max|q'|,
// so |p(x_c)| >= M²/max|q'|: far from touching when that is well above `touch`.
inline double single_root(const Poly& p, double r, double scale, double touch, double tol) {
  double b[5];
  bernstein_coefficients(p, r, b);
  int changes = 0;
  for (int k = 0; k < 5; ++k) {
    if (b[k] == 0.0) return kNoSingleRoot;
    if (k > 0) changes += (b[k] > 0.0) != (b[k - 1] > 0.0);
  }
  if (changes != 1) return kNoSingleRoot;
  const double f_lo = p(-r), f_hi = p(r);
  if (!(f_lo != 0.0 && f_hi != 0.0 && (f_lo > 0.0) != (f_hi > 0.0))) return kNoSingleRoot;
  const double x = monotone_root(p, -r, r, f_lo, f_hi, tol);
  Poly q;
  q.degree = 3;
  q.c[3] = p.c[4];
  q.c[2] = p.c[3] + x * q.c[3];
  q.c[1] = p.c[2] + x * q.c[2];
  q.c[0] = p.c[1] + x * q.c[1];
  const double M = 1e-3 * scale;
  if (!bernstein_apart(q, r, M)) return kNoSingleRoot;
  const double slope_bound = std::abs(q.c[1]) + 2.0 * std::abs(q.c[2]) * r + 3.0 * std::abs(q.c[3]) * (r * r);
  if (!(M * M >= 10.0 * touch * slope_bound)) return kNoSingleRoot;
  return x;
}

// tol: the absolute accuracy wanted for the roots (critical points need less: they only separate
// the monotone pieces).
inline int roots_in(const Poly& q, double lo, double hi, double r, double* out, int max_roots, double tol) {
  // The terms' magnitudes on |x| <= r: their largest is the scale rounding refers to; leading
  // coefficients below its rounding are dropped; no root where the constant term outweighs the rest.
  double term[Poly::kMaxDegree + 1], scale = 0.0, rest = 0.0, rk = 1.0;
  for (int k = 0; k <= q.degree; ++k, rk *= r) {
    term[k] = std::abs(q.c[k]) * rk;
    scale = std::max(scale, term[k]);
    if (k > 0) rest += term[k];
  }
  Poly p = q;
  while (p.degree > 0 && term[p.degree] <= 1e-15 * scale) {
    rest -= term[p.degree];
    p.c[p.degree--] = 0.0;
  }
  if (term[0] > rest * (1.0 + 1e-12)) return 0;
  const double touch = 1e-10 * scale;
  if ((p.degree == 3 || p.degree == 4) && lo == -hi && bernstein_apart(p, hi, touch)) return 0;
  int n = 0;
  auto add = [&](double x) {
    if (n < max_roots && x >= lo && x <= hi) out[n++] = x;
  };
  if (p.degree == 0) return 0;
  if (p.degree == 1) {
    add(-p.c[0] / p.c[1]);
    return n;
  }
  if (p.degree == 2) {
    const double A = p.c[2], B = p.c[1], C = p.c[0];
    const double disc = B * B - 4.0 * A * C;
    // A touching root whose discriminant came out slightly negative from rounding is kept.
    if (disc < 0.0) {
      if (-disc <= 1e-12 * B * B + 1e-300) add(-B / (2.0 * A));
      return n;
    }
    const double qq = -0.5 * (B + std::copysign(std::sqrt(disc), B));
    double x1 = qq / A, x2 = qq != 0.0 ? C / qq : x1;
    if (x1 > x2) std::swap(x1, x2);
    add(x1);
    if (x2 != x1) add(x2);
    return n;
  }
  if (p.degree == 4 && lo == -hi) {
    const double x = single_root(p, hi, scale, touch, tol);
    if (!std::isnan(x)) {
      add(x);
      return n;
    }
  }
  // Between consecutive critical points p is monotone: one root at most, where the sign changes.
  const Poly dp = p.derivative();
  double crit[Poly::kMaxDegree + 2];
  const int nc = roots_in(dp, lo, hi, r, crit, Poly::kMaxDegree, std::max(tol, 1e-6 * r));
  sort_small(crit, nc);
  double pts[Poly::kMaxDegree + 3];
  int np = 0;
  pts[np++] = lo;
  for (int k = 0; k < nc; ++k)
    if (crit[k] > pts[np - 1] && crit[k] < hi) pts[np++] = crit[k];
  pts[np++] = hi;
  double f_prev = p(pts[0]);
  if (f_prev == 0.0) add(pts[0]);
  for (int k = 0; k + 1 < np; ++k) {
    const double f_next = p(pts[k + 1]);
    if (f_next == 0.0) {
      add(pts[k + 1]);
    } else if (f_prev != 0.0 && (f_prev > 0) != (f_next > 0)) {
      add(monotone_root(p, pts[k], pts[k + 1], f_prev, f_next, tol));
    } else if (k + 1 < np - 1 && std::abs(f_next) <= touch) {
      add(pts[k + 1]);  // a critical point touching zero: a double root (validation decides)
    }
    f_prev = f_next;
  }
  return n;
}

}  // namespace poly_detail

/// The real roots of p in [lo, hi] to within `tol` (absolute), ascending (double roots once, up to
/// rounding): into roots[], at most max_roots; returns their count.
inline int real_roots(const Poly& p, double lo, double hi, double* roots, int max_roots, double tol) {
  if (!(hi >= lo) || !std::isfinite(lo) || !std::isfinite(hi)) return 0;
  const double r = std::max({std::abs(lo), std::abs(hi), 1e-300});
  const int n = poly_detail::roots_in(p, lo, hi, r, roots, max_roots, tol);
  poly_detail::sort_small(roots, n);
  return n;
}

}  // namespace reflexplan::otg::detail
