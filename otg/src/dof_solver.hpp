#pragma once
// Internal: the single-DOF problems every synchronized trajectory is made of (seed ch. 4, 5).

#include <algorithm>
#include <cmath>
#include <limits>

#include "reflexplan/otg/profile.hpp"
#include "reflexplan/otg/trajectory.hpp"

namespace reflexplan::otg::detail {

/// The spacing of doubles at 1: rounding of a value x is about kEps·|x|.
inline constexpr double kEps = std::numeric_limits<double>::epsilon();

/// How far (m or rad) a profile's end may miss its target position: the 1e-8 of the target,
/// plus the rounding of the position magnitudes (`magnitude`) and of the displacement (`span`) the
/// motion passes on the way.
inline double target_accuracy(double target, double magnitude, double span) {
  return 1e-8 * std::max(1.0, std::abs(target)) + 8.0 * kEps * (span + magnitude);
}

/// How far (m or rad) a profile's segment ends lie from its start position: the extent of its motion.
inline double motion_extent(const Profile& p) {
  double extent = 0.0;
  for (std::size_t k = 0; k < p.count; ++k) extent = std::max(extent, std::abs(p.ends[k].position - p.start.position));
  return extent;
}

/// Family NONE's end position in closed form (seed ch. 4: no acceleration plateau, no cruise), in
/// the tail's bottom acceleration u: from (0, v0, a0), +J to the peak a1, -J to u, +J to zero,
/// ending at velocity vf. Ending at vf fixes a1² = q = u² - C; eliminating the arcs' durations
/// t1 = (a1 - a0)/J, td = (a1 - u)/J, tu = -u/J from the end position leaves, relative to the
/// displacement dp, A(u) + a1·B(u): both peak branches (a1 = ±sqrt(q)) in one pair of values, and
/// (A + s·B)(A - s·B) = A² - q·B², a quartic in u (its u⁶ and u⁵ terms cancel).
struct NoneEndPosition {
  /// The residual's parts at one u (m, s and m/s² as their products give m).
  struct Parts {
    double A, B, q;
  };
  /// C = J·(v0 - vf) - a0²/2: the peak is a1² = u² - C (also for the arcs built from u).
  static double peak_offset(double v0, double a0, double vf, double J) { return J * (v0 - vf) - 0.5 * a0 * a0; }
  NoneEndPosition(double v0, double a0, double vf, double dp, double J)
      : C(peak_offset(v0, a0, vf, J)),
        iJ2((1.0 / J) * (1.0 / J)),
        K(dp + a0 * v0 * (1.0 / J) - a0 * a0 * a0 * iJ2 * (1.0 / 3.0)),
        Bc((v0 + vf) * (1.0 / J) - 0.5 * a0 * a0 * iJ2),
        two_vf_iJ(2.0 * vf * (1.0 / J)) {}
  /// A = -(K + 2·vf·u/J + u³/J²), B = Bc + u²/J², q = u² - C.
  Parts at(double u) const {
    const double u2 = u * u;
    return {-(K + u * (two_vf_iJ + u2 * iJ2)), Bc + u2 * iJ2, u2 - C};
  }
  double C;                      ///< J·(v0 - vf) - a0²/2 (m²/s⁴): the peak is imaginary for u² < C
  double iJ2, K, Bc, two_vf_iJ;  // 1/J², and the terms of A and B
};

/// Kinematic limits of one DOF: vmin < 0 < vmax, amin < 0 < amax, jerk > 0.
struct DofLimits {
  double vmax, vmin, amax, amin, jerk;
};

/// The arc that begins a time-optimal velocity change from `s` whose first arc has the sign of `d`
/// (+1 or -1), jerk d·J, where it meets zero acceleration: before the start for d·a0 >= 0 (the arc
/// from zero acceleration that led to a0), after it otherwise (the arc from a0 to zero). Its point
/// of zero acceleration is at velocity v_zero, and a time-optimal change from there to a state of
/// zero acceleration is point-symmetric: it covers its mean velocity times its duration (PeakChainEnd).
/// So the change from `s` to (v, 0) covers x_arc + (v_zero + v)/2 · (D + lead) for its duration D:
/// D + lead (lead = d·a0/J) is the symmetric change's, and x_arc the arc's displacement, taken off
/// or put before it.
struct StartArc {
  StartArc(const State& s, double J, double d) {
    const double a0 = s.acceleration, t = std::abs(a0) / J;
    v_zero = s.velocity - 0.5 * d * std::abs(a0) * t;  // a0²/(2J)
    // ∓v0·t + a0·t²/3: the cubic's terms with d·J·t = ±a0 collected.
    x_arc = (d * a0 >= 0.0 ? -s.velocity : s.velocity) * t + a0 * t * t * (1.0 / 3.0);
    lead = d * a0 >= 0.0 ? t : -t;
  }
  double v_zero;  ///< m/s
  double x_arc;   ///< m
  double lead;    ///< d·a0/J (s): how long the symmetric change runs before the start (< 0: after)
};

/// A time-optimal velocity change by dv >= 0 (m/s) between two states of zero acceleration, under
/// the acceleration limit A (m/s², with iA = 1/A) and the jerk limit J (m/s³, iJ = 1/J): it is
/// point-symmetric, with peak acceleration P = sqrt(J·dv) and duration 2P/J, or, where J·dv > A²,
/// a plateau at P = A and duration dv/A + A/J. So it covers its mean velocity times its duration.
struct SymmetricChange {
  SymmetricChange(double dv, double A, double iA, double J, double iJ)
      : plateau(J * dv > A * A),
        peak(plateau ? A : std::sqrt(J * dv)),
        duration(plateau ? dv * iA + A * iJ : 2.0 * peak * iJ) {}
  bool plateau;     ///< whether it holds the limit A
  double peak;      ///< P (m/s²)
  double duration;  ///< s
};

/// The end of a one-member direction's chain by velocity peak (dof_solver.cpp, peak_chain), in
/// closed form: from `start` (in the direction's coordinates, with its limits), the time-optimal
/// velocity change to (vp, 0) and then the one to (vf, 0), vp >= max(v_natural, vf). The descent is
/// a SymmetricChange; the rise is one from the start arc's v_zero (StartArc, first arc +J), with
/// that arc's displacement x_arc, which depends on the start alone.
struct PeakChainEnd {
  PeakChainEnd(const State& start, double pf, double vf, const DofLimits& l)
      : J(l.jerk),
        amax(l.amax),
        amin_magnitude(-l.amin),
        vf(vf),
        arc(start, l.jerk, 1.0),
        dp(pf - start.position),
        iJ(1.0 / l.jerk),
        iA{1.0 / l.amax, -1.0 / l.amin} {}
  struct Point {
    double residual;   ///< end position - pf (m)
    double slope;      ///< of the residual in vp (s): vp·(1/P1 + 1/P2) + (P1 + P2)/(2J)
    double curvature;  ///< its derivative (s²/m)
  };
  /// One division per change without a plateau (1/P); the rest multiplies by reciprocals taken
  /// once, since the Halley steps on E wait for each evaluation.
  Point at(double vp) const {
    Point r{-dp + arc.x_arc, 0.0, 0.0};
    // The rise from v_zero and the descent to vf (vp >= both on the chain).
    const double from[2] = {arc.v_zero, vf}, limit[2] = {amax, amin_magnitude};
    for (int k = 0; k < 2; ++k) {
      const SymmetricChange change(std::max(0.0, vp - from[k]), limit[k], iA[k], J, iJ);
      const double P = change.peak, iP = change.plateau ? iA[k] : 1.0 / P;
      r.residual += 0.5 * (from[k] + vp) * change.duration;
      r.slope += vp * iP + 0.5 * P * iJ;
      // Without a plateau P moves with vp: P' = J/(2P).
      r.curvature += change.plateau ? iP : iP * (1.25 - 0.5 * vp * J * iP * iP);
    }
    return r;
  }
  double J, amax, amin_magnitude, vf;  ///< the limits (amin as its magnitude) and the target velocity
  StartArc arc;                        ///< the rise's start arc
  double dp;                           ///< pf - the start position (m)
  double iJ, iA[2];                    ///< 1/J and the reciprocals of the limits
};

/// Step 1's bound on a direction: true when provably no member of the families whose first arc has
/// the sign of `d` (+1 or -1) ends at (pf, vf, 0) from `start` (acceleration within the limits), so
/// that Step 1 skips that direction: the members' end is at or beyond the time-optimal velocity
/// change's end, less what they can run backward when d·vf < 0 and a margin for what validation
/// tolerates.
bool direction_excluded(const State& start, double pf, double vf, const DofLimits& limits, double d);

/// Whether the direction whose first arc is +J (coordinates mirrored so) has at most one member,
/// from (v0, a0) to vf under the jerk limit J: then Step 1 stops at the first member it finds there.
/// Its members form one chain, each one's velocity at or above the one before it until that one ends
/// (a longer first arc or plateau at amax, a later descent), and its end position grows along the
/// chain when:
/// - vf >= 0: after the one before it has ended, a member's velocity stays at or above vf >= 0;
/// - a0 >= 0 and v_natural = v0 + a0²/(2J) >= 0: every member rises to a velocity peak
///   vp >= v_natural >= 0 at zero acceleration, then descends to vf. The rise's displacement grows
///   with vp (its velocity is at or above a lower rise's, and at or above vp >= 0 once that one has
///   ended), and so does the descent's, (vp + vf)/2 times its duration T(vp) (it is symmetric in time): by
///   T/2·(3vp - vf)/(2(vp - vf)) without a plateau and vp/|amin| + |amin|/(2J) with one, both > 0
///   for vp >= 0 > vf; a cruise at vmax > 0 only adds.
/// Not otherwise: with vf < 0 and a0 < 0 the members without a velocity peak come first, and a
/// state at v0 >= 0 can then have two, as can one whose lowest peak is below zero
/// (OtgClosedForms.ChainsEndInOrderWhereTheDirectionHasOneMember).
inline bool direction_has_one_member(double v0, double a0, double vf, double J) {
  return vf >= 0.0 || (a0 >= 0.0 && v0 + a0 * a0 / (2.0 * J) >= 0.0);
}

/// Whether Step 1 may stop at the first member it finds in the direction whose first arc has the
/// sign of `d` (+1 or -1), from `start` to (pf, vf, 0): where direction_has_one_member holds, and
/// from a start with d·a0 >= 0 also where the target lies beyond the end of the direction's member
/// with the lowest velocity peak (its members' ends fall to a lowest one and then only rise).
bool one_member_in_direction(const State& start, double pf, double vf, const DofLimits& limits, double d);

/// Step 1, position interface: the time-optimal profile from `start` to (pf, vf, 0), including a
/// Variant B recovery prefix when `start` is, or will unavoidably be, outside the limits; and the
/// blocked intervals of durations. False only when no valid profile was found.
bool time_optimal_position(const State& start, double pf, double vf, const DofLimits& limits, Profile& profile,
                           BlockedIntervals& blocked);

/// Step 1 as above by the safeguarded grid search alone (seed appendix A), without the closed forms:
/// the independent reference the closed forms are tested against (slower; not used by calculate).
bool time_optimal_position_by_search(const State& start, double pf, double vf, const DofLimits& limits,
                                     Profile& profile, BlockedIntervals& blocked);

/// Step 2, position interface: a profile reaching (pf, vf, 0) at exactly `duration` within the limits.
bool fixed_time_position(const State& start, double pf, double vf, const DofLimits& limits, double duration,
                         Profile& profile);

/// Step 2 at a `duration` within rounding past `reachable`, the begin of a blocked interval (which
/// BlockedIntervals::blocks admits as reachable): the member of duration `reachable`, then a cruise
/// at vf for the rest, where that still ends on the target. A begin is known only to rounding, and
/// a DOF slowed down to its slowest member for a whole motion ends up next to one.
bool fixed_time_position_past(const State& start, double pf, double vf, const DofLimits& limits, double reachable,
                              double duration, Profile& profile);

/// Step 1, velocity interface: the time-optimal profile to (vf, 0), position free.
bool time_optimal_velocity(const State& start, double vf, const DofLimits& limits, Profile& profile);

/// Step 2, velocity interface: reach (vf, 0) at exactly `duration`.
bool fixed_time_velocity(const State& start, double vf, const DofLimits& limits, double duration, Profile& profile);

}  // namespace reflexplan::otg::detail
