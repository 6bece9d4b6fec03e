// Property tests on random problems of the issue's families (ruckig, book, edge) across every
// option: synchronization time/phase/none, position/velocity interfaces, disabled DOFs,
// directional limits, out-of-limit starts (Variant B), minimum durations. Each problem goes through
// scenarios::check_problem (validity, time-optimality w.r.t. the reported minima and blocked
// intervals, determinism, consistency from mid-trajectory states, mirror and time-reversal
// symmetry, Step 2 probes), plus independent closed-form certificates and scale invariance.
// Failures print REFLEXPLAN_TEST_SEED and the problem's JSON line; REFLEXPLAN_PROPERTY_SCALE scales the
// problem counts.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <initializer_list>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "reflexplan/otg/calculator.hpp"
#include "reflexplan/scenarios/otg_check.hpp"
#include "reflexplan/scenarios/otg_json.hpp"
#include "reflexplan/scenarios/otg_property.hpp"
#include "reflexplan/scenarios/otg_random.hpp"
#include "test_support.hpp"

namespace {

using namespace reflexplan;
using reflexplan::testing::family_of;
using reflexplan::testing::problem_count;
using reflexplan::testing::run_problems;
using reflexplan::testing::solve_line;
using reflexplan::testing::Solved;
using scenarios::Family;

std::string family_check(Family family, const scenarios::RandomOptions& options, const scenarios::PropertyOptions& po,
                         scenarios::Random& random) {
  const otg::Input in = scenarios::random_problem(family, random, options);
  const std::string failure = scenarios::check_problem(in, random, po);
  return failure.empty() ? failure : scenarios::failure_line(in, failure);
}

// `r` recalculated from its own state at time `t` (criterion iv); `ok` is false (and the test has
// failed) when that calculation fails.
Solved recalculated_at(const Solved& r, double t) {
  Solved rest;
  rest.input = r.input;
  r.trajectory.at_time(t, rest.input.current_position, rest.input.current_velocity, rest.input.current_acceleration);
  rest.trajectory = otg::Trajectory(rest.input.dofs());
  std::string reason;
  if (otg::is_error(otg::calculate(rest.input, rest.trajectory, &reason))) {
    ADD_FAILURE() << reason << " (from t = " << t << ")";
    return rest;
  }
  rest.ok = true;
  return rest;
}

// Recalculates `r` from 39 states evenly spread over (t0, t1) s: each trajectory is valid and lasts
// what the first one has left, to `tolerance` (s).
void expect_reproduced_from_states(const Solved& r, double t0, double t1, double tolerance) {
  for (int k = 1; k < 40; ++k) {
    const double t = t0 + (t1 - t0) * k / 40.0;
    const Solved rest = recalculated_at(r, t);
    ASSERT_TRUE(rest.ok);
    EXPECT_EQ(scenarios::check_trajectory(rest.input, rest.trajectory), "") << "from t = " << t;
    EXPECT_NEAR(rest.trajectory.duration, r.trajectory.duration - t, tolerance) << "from t = " << t;
  }
}

TEST(OtgProperty, RuckigFamilyAllOptions) {
  run_problems(
      "ruckig/all", 1, problem_count(30000),
      [](std::uint64_t, scenarios::Random& r) {
        return family_check(Family::ruckig, scenarios::RandomOptions::all(), {}, r);
      },
      0.0);
}

TEST(OtgProperty, BookFamilyAllOptions) {
  run_problems(
      "book/all", 2, problem_count(30000),
      [](std::uint64_t, scenarios::Random& r) {
        return family_check(Family::book, scenarios::RandomOptions::all(), {}, r);
      },
      0.0);
}

TEST(OtgProperty, EdgeFamilyAllOptions) {
  run_problems(
      "edge/all", 3, problem_count(30000),
      [](std::uint64_t, scenarios::Random& r) {
        return family_check(Family::edge, scenarios::RandomOptions::all(), {}, r);
      },
      0.0);
}

// The families exactly as the issue describes them (time synchronization, position interface).
TEST(OtgProperty, FamiliesPlain) {
  run_problems(
      "plain", 4, problem_count(12000),
      [](std::uint64_t i, scenarios::Random& r) {
        const Family f = family_of(i);
        return family_check(f, {}, {}, r);
      },
      0.0);
}

// Memorylessness: a fresh calculation from any state on the trajectory reproduces its rest.
TEST(OtgProperty, RecalculationReproducesTrajectory) {
  scenarios::PropertyOptions po;
  po.strict_consistency = true;
  po.consistency_points = 3;
  po.mirror = po.reversal = po.step2_probe = false;
  run_problems(
      "strict-consistency", 5, problem_count(4000),
      [&](std::uint64_t i, scenarios::Random& r) {
        const Family f = family_of(i);
        return family_check(f, scenarios::RandomOptions::all(), po, r);
      },
      0.0);
}

// Rest-to-rest, symmetric limits: the textbook closed form of the time-optimal duration.
double rest_to_rest_duration(double distance, double v, double a, double j) {
  const double d = std::abs(distance);
  if (d == 0) return 0;
  if (v * j >= a * a) {
    const double t_acc = v / a + a / j;  // time to reach v (a reached)
    if (d >= v * t_acc) return d / v + t_acc;
    if (d >= 2 * a * a * a / (j * j)) {
      // Peak velocity vp with vp (vp/a + a/j) = d.
      const double vp = (-a / j + std::sqrt(a * a / (j * j) + 4 * d / a)) / (2 / a);
      return 2 * (vp / a + a / j);
    }
  } else {
    const double t_acc = 2 * std::sqrt(v / j);  // a not reached
    if (d >= v * t_acc) return d / v + t_acc;
  }
  return 4 * std::cbrt(d / (2 * j));
}

// A state on the last arc of a synchronized motion (found by the soak): two DOFs can only finish
// exactly at their minimum or much later (Step 1 reports a blocked interval from the minimum),
// and the third DOF's minimum is longer by the square-root rounding of its state. The
// synchronization must not jump to the end of the blocked interval (1.04 s instead of 5.5 ms):
// Step 2 reaches the slightly longer duration, so it is not blocked.
TEST(OtgProperty, BlockedIntervalFromTheMinimumIsProbed) {
  const scenarios::OtgParse parsed = scenarios::parse_otg_input(
      R"({"dofs": 3, "synchronization": "time", "control_interface": "position", "current_position": [-2.955948248458208, 3.447348121710442, 1.070757200727311], "current_velocity": [0, -0.7644994190947041, 0.6571726829708008], "current_acceleration": [0.7097623631264736, 0, -0.3812472527924011], "target_position": [2.2897024715802585, 3.5479180969923134, 6.0745470842958325], "target_velocity": [-0.18360042186982628, -0.36886775237234803, 0], "max_velocity": [4.043102356242792, 0.5408408788248402, 4.834915293511837], "max_acceleration": [3.7472665370580054, 3.2005236502115255, 7.782649232519486], "max_jerk": [10.497950145945943, 11.036623075037923, 4.757011182142996]})");
  ASSERT_TRUE(parsed.ok) << parsed.error;
  const otg::Trajectory first = otg::calculate(parsed.input);
  const double t = 3.0723116101728358;
  otg::Input mid = parsed.input;
  first.at_time(t, mid.current_position, mid.current_velocity, mid.current_acceleration);
  otg::Trajectory rest(mid.dofs());
  std::string reason;
  ASSERT_FALSE(otg::is_error(otg::calculate(mid, rest, &reason))) << reason;
  EXPECT_NEAR(rest.duration, first.duration - t, 1e-7);
  EXPECT_EQ(scenarios::check_trajectory(mid, rest), "");
}

// Fresh draws of the edge family (found by the soak): a DOF at its velocity limit reversing to the
// opposite target velocity with a tiny displacement. The solution's tail is next to the single-arc
// boundary, where the families' own parameters resolve the end position only to about sqrt(eps);
// Step 1 polishes such members in the tail's bottom acceleration.
TEST(OtgProperty, VelocityReversalNextToTheSingleArcTail) {
  for (
      const char* line :
      {R"({"dofs": 5, "synchronization": "time", "control_interface": "position", "current_position": [-1.6140225981395349, 2.802394215714202, 3.4849447371038944, 1.6613649738023561, -0.041765814823984206], "current_velocity": [7.747822660998917, 0.037869305852603036, -2.607443380606184, 0.5836345452357098, 1.5102176530107125], "current_acceleration": [0, -0.04555752967670757, 0, 0, 95.96440625804506], "target_position": [-1.615314044880658, -33.29666386141048, -20.335482235622692, 1.838686205972294, -0.041765814823984206], "target_velocity": [-7.747822660998917, 0.0773460297845091, -1.1587847857238558, -0.2811148333374978, 0], "max_velocity": [7.747822660998917, 0.0773460297845091, 4.309801311371325, 0.5836345452357098, 2.7092797241045043], "max_acceleration": [8.587537476947874, 0.02108344676877341, 5.446746130566172, 0.01081557759761155, 95.96440625804506], "max_jerk": [0.013428860780862547, 8.540676100050746, 0.11947724567212571, 0.07630675395288895, 0.2456696613929626], "min_velocity": [-17.58503369464015, -0.06846952224460061, -2.607443380606184, -0.5772999339949888, -0.7892827004129102], "min_acceleration": [-21.061865723688246, -0.04555752967670757, -4.440291750115095, -0.021806385688703266, -264.19199266048724], "enabled": [true, true, true, true, false]})", R"({"dofs": 5, "synchronization": "time", "control_interface": "position", "current_position": [-2.8532399779313167, 4.700003177786773, 2.4220031009744627, -4.289001628995957, 1.8362103428250574], "current_velocity": [0, 3.295500756245466, -0.042112064136088694, 0.10216782197675355, 95.43556994647805], "current_acceleration": [0, -0.7553603018933426, 0.08344488759179287, 0, 0], "target_position": [-10.719588313320354, 4.705252614605106, 1.6435071343410836, -4.289001628995957, 1.83607359724251], "target_velocity": [0, 3.2521115513188343, -0.015794410540486938, 0, -95.43556994647805], "max_velocity": [1.8748902847705164, 6.056868952858374, 0.015794410540486938, 0.10216782197675355, 95.43556994647805], "max_acceleration": [0.037234306281452044, 0.34049107804858575, 0.08344488759179287, 86.22513013181015, 76.48565323083692], "max_jerk": [0.24753948691409305, 12.722386343228287, 25.26090152579349, 27.92229374241729, 17.734932929877385], "min_velocity": [-2.2284775898447102, -11.165747947974802, -0.042112064136088694, -0.054848156464789716, -179.41732422263243], "min_acceleration": [-0.0744571074725061, -0.7553603018933426, -0.15222006136887553, -126.25151209807902, -14.444982322585446], "enabled": [false, true, false, true, true]})"}) {
    const Solved r = solve_line(line);
    if (r.ok) {
      EXPECT_EQ(scenarios::check_trajectory(r.input, r.trajectory), "") << line;
    }
  }
}

// States on the last arc of a synchronized motion (found by the property suites): one arc of
// -sign(a)·J brings the acceleration to zero on the target, up to the rounding the state carries.
// The families' exact members are just outside them there, and their nearest valid members take
// seconds (4.4 s, 7.4 s, 124 s instead of milliseconds); the minimum must be the arc.
TEST(OtgProperty, StateOnItsLastArcFinishesOnIt) {
  for (
      const char* line :
      {R"({"dofs":1,"current_position":[0.40378084981948703],"current_velocity":[0.62770086368962819],"current_acceleration":[-0.00083865991997922329],"target_position":[0.40429671056687394],"target_velocity":[0.62770051907333213],"max_velocity":[9.9697648544714941],"max_acceleration":[7.9677087109797045],"max_jerk":[1.0204834659454529]})",
       R"({"dofs":1,"current_position":[-10.474321246629074],"current_velocity":[-504.21925957527105],"current_acceleration":[-1.1127625676403454],"target_position":[-11.927103303930494],"target_velocity":[-504.22086264579565],"max_velocity":[574.27889588619871],"max_acceleration":[362.80536158265522],"max_jerk":[386.20900109777676]})",
       R"({"dofs":1,"current_position":[4.4024501610946061],"current_velocity":[12.199143063961717],"current_acceleration":[0.00063816446660958093],"target_position":[4.6969246458252059],"target_velocity":[12.199150766268035],"max_velocity":[12.199150766268035],"max_acceleration":[0.6504988031001806],"max_jerk":[0.026437139063239103]})"}) {
    const Solved r = solve_line(line);
    if (!r.ok) continue;
    const double t_arc = std::abs(r.input.current_acceleration[0]) / r.input.max_jerk[0];
    EXPECT_NEAR(r.trajectory.min_durations[0], t_arc, 1e-12 * t_arc) << line;
    EXPECT_EQ(scenarios::check_trajectory(r.input, r.trajectory), "") << line;
  }
}

// A state on the acceleration plateau before the last arc (found by the soak, from a 1702 s motion
// whose end carries 1.6e-12 of position rounding, more than the 2 s remainder's own): the remainder
// is the time-optimal velocity change (hold, then the last arc), not a slower family member with an
// extra arc. And a state far from its target with the same shape, which the velocity change misses
// by 2.6e-4 (1e-9 of its position), must not take it.
TEST(OtgProperty, StateOnItsLastPlateauFinishesOnIt) {
  const scenarios::OtgParse on = scenarios::parse_otg_input(
      R"({"dofs":1,"current_position":[0.78236116745483741],"current_velocity":[-0.02461629925242903],"current_acceleration":[0.014576499310345659],"target_position":[0.76125339649842849],"target_velocity":[0],"max_velocity":[28.509833789266303],"max_acceleration":[0.014576499310345659],"max_jerk":[0.020013464327501351]})");
  ASSERT_TRUE(on.ok) << on.error;
  const otg::Input& in = on.input;
  const otg::Trajectory t = otg::calculate(in);
  const double a = in.current_acceleration[0], J = in.max_jerk[0];
  const double hold = (in.target_velocity[0] - in.current_velocity[0] - a * std::abs(a) / (2 * J)) / a;
  EXPECT_NEAR(t.min_durations[0], hold + std::abs(a) / J, 1e-9);
  EXPECT_EQ(scenarios::check_trajectory(in, t), "");

  const scenarios::OtgParse far = scenarios::parse_otg_input(
      R"({"dofs":1,"current_position":[-327570.73229372717],"current_velocity":[18.314438689860253],"current_acceleration":[0.012659838270155542],"target_position":[-8.6578657301654918],"target_velocity":[92.893396282820746],"max_velocity":[92.893396282820746],"max_acceleration":[0.01265983827015554],"max_jerk":[10.976709373481508]})");
  ASSERT_TRUE(far.ok) << far.error;
  otg::Trajectory tf(1);
  std::string reason;
  ASSERT_FALSE(otg::is_error(otg::calculate(far.input, tf, &reason))) << reason;
  EXPECT_EQ(scenarios::check_trajectory(far.input, tf), "");
}

// Found by the soak. (1) A Variant B start 1100 times beyond its acceleration limit at a small
// jerk: the brake swings the velocity through 5e4 m/s and must end its hold exactly where the next
// arc lands on a velocity limit of 0.01 (the rounding of those magnitudes, 3e-9, broke the limit and
// left no valid profile). (2) A motion of 7700 s through 5e5 m of span whose exact optimum has a
// cruise of 9e-8 s at the velocity limit: a member without it ends 2e-6 off the target, within
// 1e-11 of the span but not within the issue's 1e-8 of the target, and must not be taken.
TEST(OtgProperty, LongMotionsStayOnTarget) {
  for (
      const char* line :
      {R"({"dofs":1,"current_position":[3.266023685811974],"current_velocity":[-0.20247898439523343],"current_acceleration":[-41.338949877363504],"target_position":[2.2294525139449402],"target_velocity":[0.010448907756703414],"max_velocity":[0.010448907756703414],"max_acceleration":[0.037188652621137762],"max_jerk":[0.017654281266849113]})",
       R"({"dofs":1,"current_position":[1831.4246440940644],"current_velocity":[22.96970818034551],"current_acceleration":[-0.012271659032617427],"target_position":[2.0821487296727303],"target_velocity":[23.92708873300597],"max_velocity":[23.92708873300597],"max_acceleration":[0.012271659032617427],"max_jerk":[67.58539121385755]})"}) {
    const Solved r = solve_line(line);
    if (r.ok) {
      EXPECT_EQ(scenarios::check_trajectory(r.input, r.trajectory), "") << line;
    }
  }
}

// On the velocity limit with the target ahead at that velocity (found by the soak): the cruise is
// the optimum, and a velocity dip of 1e-5 s (its position loss below rounding) is equally fast. The
// dip must not be chosen: from its own states its arcs hang on the square root of a velocity
// deficit of 4e-11, and a recalculation took 203 s instead of the remaining 17 µs.
TEST(OtgProperty, CruiseOnTheLimitIsPreferredToAnEquallyFastDip) {
  const scenarios::OtgParse parsed = scenarios::parse_otg_input(
      R"({"dofs":1,"current_position":[8.283196046761937],"current_velocity":[95.70442284470404],"current_acceleration":[0],"target_position":[8.288296082743182],"target_velocity":[95.70442284470404],"max_velocity":[95.70442284470404],"max_acceleration":[1.8930220683398893],"max_jerk":[0.2928836136886866],"min_velocity":[-174.97841436688094],"min_acceleration":[-2.185725822293262]})");
  ASSERT_TRUE(parsed.ok) << parsed.error;
  const otg::Trajectory first = otg::calculate(parsed.input);
  EXPECT_EQ(first.profiles[0].count, 1u);
  for (double f : {0.1, 0.5, 0.69, 0.9}) {
    const double t = f * first.duration;
    otg::Input mid = parsed.input;
    first.at_time(t, mid.current_position, mid.current_velocity, mid.current_acceleration);
    const otg::Trajectory rest = otg::calculate(mid);
    EXPECT_NEAR(rest.duration, first.duration - t, 1e-12) << "from t = " << t;
  }
}

// Problems the soak found (`otg-soak` draws `edge` at indices 2 mod 3 with all options), through the
// soak's own checks.
// The soak's problem `index` of `seed`: its families in turn (ruckig, book, edge), all options.
otg::Input soak_problem(std::uint64_t seed, std::uint64_t index, scenarios::Random& r) {
  r = scenarios::Random(scenarios::problem_seed(seed, index));
  return scenarios::random_problem(family_of(index), r, scenarios::RandomOptions::all());
}

void expect_soak_problems_pass(std::initializer_list<std::pair<std::uint64_t, std::uint64_t>> problems) {
  for (const auto& [seed, index] : problems) {
    scenarios::Random r(0);
    const otg::Input in = soak_problem(seed, index, r);
    scenarios::PropertyOptions o;
    o.check.dense_samples = 16;
    o.consistency_points = 1;
    EXPECT_EQ(scenarios::check_problem(in, r, o), "") << "seed " << seed << " problem " << index;
  }
}

// Remainders of short motions (found by the soak, seed 18; the single-DOF problems behind them are
// OtgClosedForms.RemaindersOfShortMotionsAreFound): both whole problems through the soak's checks.
TEST(OtgProperty, SoakProblemsWithShortRemaindersPass) {
  expect_soak_problems_pass({{18, 125780}, {18, 130736}});
}

// DOFs held to an isolated minimum, 16 days to 22 months into `edge` motions (found by the soak,
// seeds 127-1214; each failed through session 23). From the state fed back, a DOF on its last arcs
// at speed (86.6 m/s in seed 568) has no member slower than its minimum until its blocked interval
// ends, and the DOF that sets the duration finishes about a unit in the last place of the time into
// the motion later (3.1e-10 s in seed 568). Step 2 takes the time-optimal profile under slightly
// reduced acceleration limits, whose duration agrees with the synchronized one to rounding; its
// last arcs, the velocity change exact in the velocity, ended up to 3.4e-8 m off the target, from
// the velocity's rounding (the end moves 387 s per m/s of velocity there). They now end on the
// position, their velocity 6e-11 m/s off, and the DOF ends on its target 2.6e-10 s before the
// synchronized instant (the checker allows 1e-9 of the duration for it).
TEST(OtgProperty, SoakProblemsWithDofsHeldToIsolatedMinimaAtSpeedPass) {
  expect_soak_problems_pass({{127, 159089},
                             {144, 158216},
                             {520, 98297},
                             {521, 119597},
                             {568, 199016},
                             {769, 5498},
                             {958, 143861},
                             {1006, 122630},
                             {1037, 93359},
                             {1150, 68057},
                             {1214, 196937}});
}

// Velocity-interface dips (found by the soak, seeds 600, 725 and 898; each failed through session
// 24). A DOF on its velocity limit with a small acceleration, its target velocity on that limit: the
// time-optimal change dips (by up to 1.5e-10 m/s) and returns, 7.9 µs to 0.30 ms. Fed back along
// it, the natural velocity (a brought to zero at once) fell short of the target velocity by less than
// the 1e-12 of the velocities that the snap took for a past's rounding (7.5e-13 to 5.5e-11 m/s), and
// the single arc was 4.9e-8 s (seed 600) to 37 µs (seed 898) faster. Short of the target velocity, a
// snap now takes 256 units in the last place of those velocities.
TEST(OtgProperty, SoakProblemsWithVelocityInterfaceDipsPass) {
  expect_soak_problems_pass({{600, 5984}, {725, 24908}, {898, 110042}});
}

// A line of cruises (found by the soak, seed 1996; failed through session 25): two DOFs of an
// `edge` problem cruising at 0.045 and -7.86 m/s, phase-synchronized over 5.2e-7 s, their arcs
// moving them off the cruise by about 1e-20 m. Fed back 1.6e-7 s in, each DOF's own remainder is
// its displacement over its velocity, but the line's own arcs, set by velocity differences of some
// ten units in their last place, ended just beyond the line's target, where the only exact member
// loops back: 250 s. Time synchronization, a straight line to rounding there, is taken.
TEST(OtgProperty, SoakProblemWithALineOfCruisesPasses) {
  expect_soak_problems_pass({{1996, 14231}});
}

// Found by the soak, seed 34 (both failed before the fixes): (1) problem 87173, a DOF at +vmax
// with a = 2.3e-4 (1.2e-9 m/s from passing vmax: inside within the tolerance, so not braked)
// reversing to -vmax over 1.6e-3 m: only members rising 1e-9 beyond vmax fit, the families' ranges
// hold vmax exactly, and calculate reported no solution; now such a start is braked when nothing
// else is valid. (2) problem 82160, phase synchronization of a 21,000 s motion 2e5 m out to a target
// at 4 m: from a state fed back at 5,771 s the line was refused for a creep of 5e-10 m (the
// rounding of the positions passed), time synchronization was 0.1 s faster, and the
// synchronization instant moved.
TEST(OtgProperty, SoakProblemsNextToTheVelocityLimitsAndFarOutPass) {
  expect_soak_problems_pass({{34, 87173}, {34, 82160}});
}

// The single DOF of seed 34 problem 87173 (above): at +vmax, heading beyond it by 1.2e-9 m/s,
// reversing to -vmax. The brake (back on vmax) and a cruise at -vmax make the time-optimal profile;
// its velocity stays within the limit's tolerance throughout.
TEST(OtgProperty, ReversalFromAStateHeadingJustBeyondTheVelocityLimitIsSolved) {
  const Solved r = solve_line(
      R"({"dofs":1,"current_position":[0.35857287897603701],"current_velocity":[82.240655077930612],"current_acceleration":[0.00023243149866110369],"target_position":[0.36019527291800413],"target_velocity":[-82.240655077930612],"max_velocity":[82.240655077930612],"max_acceleration":[0.025810356082118971],"max_jerk":[23.340119607098572]})");
  ASSERT_TRUE(r.ok);
  // The velocity change alone takes (2·82.24 m/s)/0.0258 m/s² + 0.0258/23.3 s.
  const double vmax = 82.240655077930612, amax = 0.025810356082118971, jerk = 23.340119607098572;
  EXPECT_NEAR(r.trajectory.duration, 2.0 * vmax / amax + amax / jerk, 1e-4);
  const double tolerance = 1e-9 * vmax;
  for (int k = 0; k <= 2000; ++k) {
    const double t = r.trajectory.duration * k / 2000.0;
    double p, v, a;
    r.trajectory.at_time(t, &p, &v, &a);
    ASSERT_LE(std::abs(v), vmax + tolerance) << "t = " << t;
  }
  // Near the start too, where the brake's 2e-5 s dip sits.
  for (int k = 0; k <= 200; ++k) {
    const double t = 5e-5 * k / 200.0;
    double p, v, a;
    r.trajectory.at_time(t, &p, &v, &a);
    ASSERT_LE(v, vmax + tolerance) << "t = " << t;
  }
}

// Found by the soak, seed 233 problem 89495 (session 13; failed before the fix): a DOF at -vmax
// heading beyond it (a = -1.4e-3 m/s²) passes it by 8e-9 m/s, less than the limit's tolerance,
// so its 69 µs profile to a target velocity of -vmax is taken without a brake and dips below the
// limit on the way. From a state on that dip, 3.7e-9 m/s beyond the limit and heading back, the
// brake fought the velocity itself (only its zero-acceleration velocity had the slack): back on the
// limit 4.5 µs later, the target was behind every profile within the limits, and the recalculation
// took 33,058 s instead of the 20 µs left. The velocity itself now has the same slack.
TEST(OtgProperty, StateOnADipJustBeyondTheVelocityLimitContinuesItsProfile) {
  expect_soak_problems_pass({{233, 89495}});
  const Solved r = solve_line(
      R"({"dofs":1,"current_position":[-2.9318047461485204],"current_velocity":[-91.43234987617393],"current_acceleration":[-0.0013636343437871245],"target_position":[-2.938094848682169],"target_velocity":[-91.43234987617393],"max_velocity":[91.43234987617393],"max_acceleration":[0.011063262471951737],"max_jerk":[54.21282416311089]})");
  ASSERT_TRUE(r.ok);
  const double vmax = 91.43234987617393, t = 4.8753241052013818e-05;
  ASSERT_LT(r.trajectory.duration, 1e-4);
  double p, v, a;
  r.trajectory.at_time(t, &p, &v, &a);
  // On the dip, heading back inside, within half the tolerance (also the slack of session 13).
  ASSERT_LT(v, -vmax);
  ASSERT_GT(v, -vmax - 0.5e-9 * vmax);
  ASSERT_GT(a, 0.0);
  otg::Input from = r.input;
  from.current_position = {p};
  from.current_velocity = {v};
  from.current_acceleration = {a};
  otg::Trajectory rest(1);
  std::string reason;
  ASSERT_FALSE(otg::is_error(otg::calculate(from, rest, &reason))) << reason;
  EXPECT_NEAR(rest.duration, r.trajectory.duration - t, 1e-9);
  EXPECT_EQ(scenarios::check_trajectory(from, rest), "");
}

// A phase line of five DOFs at 400-740 m, 5e-4 s before its end (found by the soak, seed 156,
// book family, after the near-miss rule): the line's remainder, the velocity change, ended 6e-12 m
// off a line target of 1.2e-9 m, which from position 0 looked like a near miss, and the line took
// an exact member 8 % slower; the DOFs themselves resolve only 1e-13 of their positions. The line's
// coordinate now starts at the positions' magnitude.
TEST(OtgProperty, LineRemainderAtTheDofsPositionScaleIsTaken) {
  expect_soak_problems_pass({{156, 181132}});
}

// Two DOFs at rest at their targets with small accelerations, phase-synchronized (found by the
// soak, seeds 278 and 308, after the near-miss rule): each moves 1e-10 m or less, and the line took
// a member within the 1e-12 of the position that validation allows which one DOF's own Step 1 did
// not, ending 1e-9 s before that DOF's minimum. A line faster than a DOF alone is not taken.
TEST(OtgProperty, LineIsNeverFasterThanADofAlone) {
  expect_soak_problems_pass({{278, 44693}, {308, 39968}});
}

// A reversal from +vmax to -vmax at its start position, with a second DOF (found by the soak,
// seed 402): the reversal's last arcs dip 6.2e-10 m/s past -vmax, within the tolerance of 1e-9
// that validation allows. From a state 0.45 s in, on those arcs, the brake, which allowed half the
// tolerance, put the DOF back on -vmax, and from there it took a whole reversal more: 1.13 s
// instead of the 78 ms left. The brake now allows the whole tolerance.
TEST(OtgProperty, StateOnALastArcDippingWithinTheToleranceIsNotBraked) {
  expect_soak_problems_pass({{402, 184040}});
}

// More found by the soak (all failed before the fixes, the first at the start of session 5 already):
// - seed 15 problem 195944: a brake from 13.8 m/s² ended 1.2e-15 off amax; the plateau after it,
//   5,400 s long, turned that into 6.5e-12 m/s, and a recalculation 399 s before the end, holding
//   the limit itself, missed the target by 2e-8 m and took 11,424 s. Brakes end exactly on the limit.
// - seeds 46, 4, 16, 13 (problems 185945, 79562, 64610, 42809): each failed with one of the
//   remainder allowances tried in session 7 to stop near misses of tiny motions passing for
//   remainders (seed 55 problem 159269, a known limit): a bound by the change's own motion, 1e-12,
//   1e-10 and 5e-10 of the target instead of 1e-9. They guard the allowance.
// - seed 58 problem 106586: a phase-synchronized line ended 2e-8 m off a DOF's target at 1.37 m,
//   admitted by the positions passed (363 m); the line is now held to each DOF's target accuracy.
TEST(OtgProperty, SoakProblemsWithLongPlateausAndTinyRemaindersPass) {
  expect_soak_problems_pass({{15, 195944}, {58, 106586}, {46, 185945}, {4, 79562}, {16, 64610}, {13, 42809}});
}

// Near misses of tiny motions (found by the soak, seeds 55-391; the last two problems from the
// `edge` property suite after the first half of the fix): a DOF that starts at its target at rest
// with a small acceleration moves 1e-8 m or less, and from a state along its exact trajectory the
// velocity change to the target velocity ends a few 1e-9 m off the target, within the remainder's
// allowance for the rounding a past leaves (1e-9 of the target at metres), so the recalculation
// took it and was up to 1.3 ms faster than the trajectory it came from. Such a change, off by more
// than its own rounding and more than 1e-3 of its own motion, is now taken only where no member ends
// on the target. And one DOF moving alone is phase-synchronized by its own problem, not by a line
// from position 0 whose allowance is that of the displacement (seed 389: 1e-9 m instead of 4.9e-9 m,
// so the line refused the remainder its own trajectory had ended with, and took 1.2 ms for 75 µs).
TEST(OtgProperty, NearMissesOfTinyMotionsAreNotTakenForRemainders) {
  expect_soak_problems_pass({{55, 159269},
                             {86, 74720},
                             {122, 38645},
                             {158, 101306},
                             {191, 93854},
                             {226, 91925},
                             {316, 95873},
                             {345, 88214},
                             {389, 95357},
                             {391, 183620}});
  for (
      const char* line :
      {R"({"dofs":1,"synchronization":"phase","current_position":[-3.7246358304298401],"current_velocity":[0],"current_acceleration":[-0.041853661917145478],"target_position":[-3.7246358304298401],"target_velocity":[0],"max_velocity":[0.034017501596154041],"max_acceleration":[0.041853661917145478],"max_jerk":[92.574586080737149]})",
       R"({"dofs":1,"current_position":[-0.0049053437990577162],"current_velocity":[0],"current_acceleration":[-0.0039922251989871153],"target_position":[-0.0049053437990577162],"target_velocity":[0],"max_velocity":[0.2236677161823846],"max_acceleration":[0.01449528108921689],"max_jerk":[12.872015189792901]})"}) {
    const Solved r = solve_line(line);
    if (!r.ok) continue;
    scenarios::Random random(1);
    scenarios::PropertyOptions o;
    o.consistency_points = 64;
    EXPECT_EQ(scenarios::check_problem(r.input, random, o), "") << line;
  }
}

// Motions of 1e-11 m and less at metres, at rest at their targets with an acceleration (the soak,
// session 14): a remainder's velocity change ended 4.5e-12 m from a target at 7.38 m, within the
// 1e-12 of the target that then made it on target (and a family member ending there on it), so a
// state 0.33 ms into the motion took 0.37 ms for the remaining 0.42 ms of the exact member. A family
// member must now end within 16 units in the last place of the positions it passes (plus 1e-11 of
// its span), and a velocity change that rises to a peak first within its own rounding plus 1,024 of
// them, else it is a near miss. Seed 240 (session 15): a target velocity of 1.1e-8 m/s at 2.13 m,
// whose forward and time-reversed exact members are 2.4e-8 s apart, within what the positions
// resolve (the reversal check's floor, 1.8e-7 s).
TEST(OtgProperty, RemaindersOfMotionsOfAFewThousandUlpsAreTheirOwn) {
  expect_soak_problems_pass(
      {{52, 173678}, {94, 23468}, {258, 142700}, {311, 159143}, {351, 79061}, {167, 34382}, {240, 190673}});
}

// The other side of that floor (the soak, session 15, with the floor at 64 units in the last place,
// and seed 319 at 1,024): states 0.3-3 ms before the ends of motions of 8-730 s, whose velocity
// changes miss their targets by hundreds to thousands of units, the rounding of their pasts;
// refused as near misses, they took exact wiggles up to 0.36 ms slower (seed 319: its wiggle put
// the synchronization into other DOFs' blocked intervals, 30 s instead of 2.4 ms).
TEST(OtgProperty, LastArcsOfMotionsOfMinutesAreTheirRemainders) {
  expect_soak_problems_pass({{110, 62317}, {138, 27413}, {168, 8510}, {175, 24740}, {190, 150560}, {319, 15704}});
}

// A state cruising on -vmin 8.5e-5 s before a reversal, 0.58 s into a 0.84 s motion (the soak, seed
// 288): a member dipping 3.4e-10 m/s past -vmin, within the limits' tolerance, was taken 2.9e-8 s
// faster than the cruise on the limit the trajectory had taken from its start. A member faster only
// by what its excess buys is not taken.
TEST(OtgProperty, CruiseOnTheLimitIsPreferredToADipFasterOnlyByItsExcess) {
  expect_soak_problems_pass({{288, 167051}});
}

// A state 8,151 s into a 17,174 s phase-synchronized motion (the soak, seed 358): one DOF's velocity
// and acceleration are 48 and 47 units in their last place off the line, which over the 9,023 s
// left creeps 3.2e-9 m, beyond the 6.4e-10 m then allowed, so the line was refused and time
// synchronization took 0.011 s less. Rounding of the state's own may now creep up to 1e-9 of the
// target.
TEST(OtgProperty, LineFedBackAfterHoursIsKept) {
  expect_soak_problems_pass({{358, 114482}});
}

// Velocity-interface problems whose Variant B brake, from amin at a jerk of 0.02 m/s³, swings a
// DOF's velocity through 1.5e6-2.1e6 m/s over hours (the soak, seeds 287 and 299). States on the
// last arcs carry 1.6e-9 m/s of that swing's rounding, which the remainder took for a velocity
// change: recalculations 99 s and 36 s before the end took 0.5-0.6 ms longer. Seed 87 problem
// 150407 (1.9e5 m/s, from -505 m/s² at 0.012 m/s³) passes with the rounding these builds give; with
// 1/J taken in the velocity change (session 18, reverted), its state 163,287 s in was 6.6e-9 m/s off
// the last arc's end, beyond the 4e-9 allowed, and the recalculation took 1.5 ms longer.
TEST(OtgProperty, LastArcsAfterAVelocitySwingOfMegametresPerSecondAreTheirRemainders) {
  expect_soak_problems_pass({{287, 173276}, {299, 75224}, {87, 150407}});
}

// Five DOFs on the last arcs of a 727 s motion (the soak, seed 145, with a rule since dropped),
// with a minimum duration 2.8e-10 s past DOF 0's minimum, where DOF 0's only blocked interval
// begins (and lasts to 52 s). A duration within 1e-9 of a blocked interval's begin counts as
// reachable, but Step 2 does not reach this one: `calculate` failed with error_synchronization.
// Such a duration is now probed, and the synchronization moves on to the interval's end.
TEST(OtgProperty, DurationWithinRoundingOfABlockedBeginIsProbed) {
  const Solved r = solve_line(
      R"({"dofs":5,"synchronization":"time","control_interface":"position","current_position":[-6.6179243498563665,3.6222795857030405,1.6947291036357548,-0.30416962127785885,-5.979084391089877],"current_velocity":[52.018284859381765,0.0027221641635772897,2.59685668909433,2.953856233502493,0.024888628429792448],"current_acceleration":[0.07301521041461534,-0.022913449124452926,0.024696854859244277,0.1266756923542416,0.008811332817554841],"target_position":[-0.39494827513659403,3.6224412875910845,2.0054929160684267,0.049786287624152326,-5.9760650877306905],"target_velocity":[52.02265203987456,0,2.5983338555937783,2.9614329508661683,0.025415651231997904],"max_velocity":[52.02265203987456,6.89599925343815,3.8206944797044855,3.3180031282854596,0.1425821765552094],"max_acceleration":[22.061802951122626,0.022913449124452926,0.35498977009858246,7.321527463528967,0.15382653679305994],"max_jerk":[0.610373324469124,13.94050021663713,0.20645426232121558,1.0589500876961837,0.07365865926181452],"minimum_duration":0.11962385585666628})");
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(scenarios::check_trajectory(r.input, r.trajectory), "");
  EXPECT_FALSE(r.trajectory.blocked_intervals[0].blocks(r.trajectory.duration));
  EXPECT_GT(r.trajectory.duration, 50.0);
}

// The conditioning floor of a recalculated finish instant (otg_check.hpp): the square root term for
// ordinary motions; for a motion of 1e-12 m at 4.26 m, at up to 3.9e-8 m/s, the time its positions'
// rounding takes (4·eps·4.26 / 3.9e-8 = 1e-7 s, 66 times the square root term); a DOF slowed down
// to the synchronized duration adds nothing, however slowly it moves.
TEST(OtgProperty, RecalculationFloorIsTheRoundingOfTheFinish) {
  constexpr double eps = std::numeric_limits<double>::epsilon();
  const Solved ordinary = solve_line(
      R"({"dofs":2,"current_position":[0,0],"target_position":[1,1e-12],"max_velocity":[1,1],"max_acceleration":[1,1],"max_jerk":[1,1]})");
  ASSERT_TRUE(ordinary.ok);
  EXPECT_DOUBLE_EQ(scenarios::recalculation_time_floor(ordinary.input, ordinary.trajectory), std::sqrt(8 * eps));
  const Solved tiny = solve_line(
      R"({"dofs":1,"current_position":[-4.260107900654462],"current_acceleration":[0.0037943366665663006],"target_position":[-4.260107900654462],"max_velocity":[0.22727432023363306],"max_acceleration":[0.0798265311389241],"max_jerk":[184.70861011448818]})");
  ASSERT_TRUE(tiny.ok);
  double v_peak = 0.0;
  for (int k = 0; k <= 1000; ++k) {
    double p, v, a;
    tiny.trajectory.at_time(tiny.trajectory.duration * k / 1000, &p, &v, &a);
    v_peak = std::max(v_peak, std::abs(v));
  }
  const double floor = scenarios::recalculation_time_floor(tiny.input, tiny.trajectory);
  EXPECT_GE(floor, 4 * eps * 4.260107900654462 / v_peak * 0.999);
  EXPECT_LE(floor, 4 * eps * 4.260107900654462 / v_peak * 1.01);
  EXPECT_GT(floor, 50 * std::sqrt(8 * eps * 0.22727432023363306 / 184.70861011448818));
}

// Motions of years (found by the soak; both failed before the fix): each segment's integrated end
// was compared with its stored exact end to a scale that counted a hold's duration times the jerk
// limit, so after a hold of 1.5e8 s any acceleration error passed (1e-7 m/s² and more).
// - seed 59 problem 25043: with a minimum duration of 1.5e8 s, Step 2 took a blend of two members
//   whose stored states were exact but whose segments, integrated alone (as the output is used),
//   carried 5e-12 m/s² into the hold and ended 6e4 m off the target.
// - seed 64 problem 56072: recalculated 3.4e8 s into a motion, a DOF's segments ended 1.5e-8 m/s off
//   its target velocity.
// A hold now scales by its own (zero) jerk; the velocity may still carry the rounding of the
// accelerations passed over the time elapsed (eps·a·t), which no durations avoid.
TEST(OtgProperty, SoakProblemsOfYearsEndOnTarget) {
  expect_soak_problems_pass({{59, 25043}, {64, 56072}});
  // The first one's Step 2 at its probed minimum duration, checked directly.
  scenarios::Random r(0);
  otg::Input in = soak_problem(59, 25043, r);
  in.minimum_duration = 150969303.71389252;
  otg::Trajectory t(in.dofs());
  std::string reason;
  ASSERT_FALSE(otg::is_error(otg::calculate(in, t, &reason))) << reason;
  EXPECT_EQ(scenarios::check_trajectory(in, t), "");
}

// Time reversals between the velocity limits (found by the soak, seeds 28 and 70): a DOF going from
// +vmax to -vmax (0.114 m/s) over 4.4e-5 m takes 6.55727390 s (a velocity change and a cruise on the
// limit), its time reversal 1.7e-9 of that less, with a last arc 4e-10 m/s past the limit, within
// the tolerance the limits are held to. Both are valid; the soak's reversal check allows what the
// tolerance of a limit the motion reaches buys (tol/|V| of the duration) and failed without that.
TEST(OtgProperty, SoakProblemsReversedBetweenTheVelocityLimitsPass) {
  expect_soak_problems_pass({{28, 112367}, {70, 75923}});
}

// A recalculation of a phase-synchronized velocity-interface trajectory (found by the soak, seed 206
// problem 161008, `book`): DOF 0 comes from 458 m/s, outside its limits, along the line whose jerk
// is DOF 3's (1.08 m/s³, against DOF 0's 616), and passes its limit -41.5 m/s to -51.8 m/s as that
// jerk makes unavoidable. The state fed back at t = 30.7 s lies 2e-13 off the line, which calculate
// still follows (its collinearity is to 1e-12), but the check judged it by 1e-13 and so held DOF 0
// to its own jerk. The check now takes the line's jerk wherever the trajectory is phase-synchronized.
TEST(OtgProperty, SoakProblemWithAVelocityLineFedBackOffTheLinePasses) {
  expect_soak_problems_pass({{206, 161008}});
}

// Found by the soak, seed 259 problem 161801 (session 13; failed before the fix): phase
// synchronization with the velocity interface, first refused (a Variant B start). From the state
// at 504 s the DOFs were collinear to 1e-12, and the line was taken: a DOF creeping at 3e-8 m/s²
// started on it 2.6e-14 m/s² off its own acceleration, and over the 1,090 s left its stored states
// drifted 1.6e-8 m from its own segments integrated alone. The line's creep is now bounded in
// position for the velocity interface too, by the positions passed (it has no target position),
// and time synchronization is taken, as from the start.
TEST(OtgProperty, SoakProblemWithACreepingVelocityLinePasses) {
  expect_soak_problems_pass({{259, 161801}});
}

// Two DOFs of the velocity interface on the last arcs of one time-synchronized motion, fed back
// thousands of seconds in (found by the soak, seeds 315 and 391): their minima are 2e-12 of the
// remainder apart, and the slower one sets the synchronized duration. The faster one's target is
// its arc's end to rounding, and a plateau of a few ulps cannot cancel that rounding: no member of
// the fixed-duration family had a root. Its arc, then a cruise at the target, is taken.
TEST(OtgProperty, VelocityInterfaceDofsOnTheirLastArcsSynchronize) {
  expect_soak_problems_pass({{315, 152741}, {391, 392}});
  const double a0 = -0.014655108913872561, jerk = 0.025669582753692743, vt = 1.5571028985951738;
  for (const double apart : {1e-13, 1.3e-12, 4e-12, 1e-10}) {
    for (int ulps = -4; ulps <= 4; ++ulps) {
      otg::Input in(2);
      in.control_interface = otg::ControlInterface::velocity;
      in.synchronization = otg::Synchronization::time;
      for (std::size_t i = 0; i < 2; ++i) {
        const double a = i == 0 ? a0 : a0 * (1.0 + apart);
        in.current_acceleration[i] = a;
        in.target_velocity[i] = vt;
        in.max_velocity[i] = 3.0;
        in.max_acceleration[i] = 7.0;
        in.max_jerk[i] = jerk;
        in.current_velocity[i] = vt + a * a / (2.0 * jerk);  // the arc that brings a to zero ends at vt
      }
      in.current_velocity[0] += ulps * std::numeric_limits<double>::epsilon() * vt;
      otg::Trajectory t(2);
      std::string reason;
      char label[64];
      std::snprintf(label, sizeof label, "minima %g apart, start %d ulps off the arc", apart, ulps);
      const std::string line = scenarios::failure_line(in, label);
      ASSERT_FALSE(otg::is_error(otg::calculate(in, t, &reason))) << reason << "\n" << line;
      EXPECT_NEAR(t.duration, std::abs(in.current_acceleration[1]) / jerk, 1e-15) << line;
      EXPECT_EQ(scenarios::check_trajectory(in, t), "") << line;
    }
  }
}

// Velocity-interface DOFs that Step 2 could not slow down (found by the soak, seeds 427 and 448,
// both `edge` motions of about 70,000 s; both failed before the fixes):
// - seed 427 problem 34250, fed back 67,118 s in: DOF 0 is on its last arc, whose end is 2.2e-10 m/s
//   off the target velocity, which Step 1 takes for the rounding of the past and keeps at the
//   target; at the duration of DOF 4, 6.5e-12 s longer, its arc and a cruise were validated with
//   the end kept at the target, which the integration does not reach to rounding, and refused.
// - seed 448 problem 194708, with a minimum duration of 69,902 s: the root of DOF 4's fixed-time
//   family (a plateau of 7e4 s, which rounding makes a staircase of 1e-11 m/s) was returned by the
//   root finder's last, far-off step when it ran out of iterations, not its best point.
TEST(OtgProperty, VelocityInterfaceDofsSlowedDownOverLongMotionsSynchronize) {
  expect_soak_problems_pass({{427, 34250}, {448, 194708}});
  const scenarios::OtgParse fed_back = scenarios::parse_otg_input(
      R"({"dofs":5,"synchronization":"phase","control_interface":"velocity","current_position":[17287)"
      R"(25174.0144827,30444298.595914092,78761777.521713257,952494.14738486952,30003608.665883165],")"
      R"(current_velocity":[0.1122813724229168,0.05194303270002365,0.13122455788743537,0.000650081496)"
      R"(83265515,0.049731125625044115],"current_acceleration":[-0.060107009529782207,-0.013536925126)"
      R"(260618,-0.035006577350364526,-0.00042296320028283214,-0.013363449980125244],"target_position)"
      R"(":[2.9872389112611386,2.0143974765923396,-11.33332690994602,-7.044953503521481,-4.1524120955)"
      R"(731272],"target_velocity":[-0.017547535092007745,-0.0051932948352154968,-0.01808530965838018)"
      R"(5,-0.001176282531908209,-0.0025166745115473605],"max_velocity":[10.652585198818775,0.3410090)"
      R"(2812525946,0.018085309658380185,3.0628296764692378,76.999125179371902],"max_acceleration":[8)"
      R"(1.571389748436061,0.1870953668323122,0.16870832914607159,0.011927844795265933,0.013363449980)"
      R"(125244],"max_jerk":[0.013913898906280028,0.068265022195484068,0.31980562336522,0.11103778516)"
      R"(828237,0.016290062514683512],"minimum_duration":0})");
  ASSERT_TRUE(fed_back.ok) << fed_back.error;
  const scenarios::OtgParse slow = scenarios::parse_otg_input(
      R"({"dofs":5,"synchronization":"phase","control_interface":"velocity","current_position":[8.587)"
      R"(330737563821,-4.1910819110292685,-1.705101170204061,1.1671727970663266,-8.265735916121752],")"
      R"(current_velocity":[-7.684295367883533,-26.439441753808538,15.822967893646796,-8.984572709784)"
      R"(501,-4.47287413611414],"current_acceleration":[-4.339765641101956,-14.931880595409437,8.9361)"
      R"(44320025118,-5.074107394266425,-2.526090495429268],"target_position":[8.622462522978672,-4.0)"
      R"(70203580653597,-1.7774421053259746,1.2082493129175407,-8.245286408806564],"target_velocity":)"
      R"([0.023713496989208577,0.08159129658728613,-0.04882918778403005,0.027726112506458966,0.013803)"
      R"(150748624269],"max_velocity":[10.442091399045042,19.651499341264916,68.79688935804855,0.0619)"
      R"(7139875666875,0.013803150748624269],"max_acceleration":[0.3360394133205913,0.042598877991324)"
      R"(43,94.61248555931145,26.409846153547804,26.65367667704466],"max_jerk":[0.4536157861518063,0.)"
      R"(05022146382209132,5.776339520748474,0.10757346145750285,0.3124802385451124],"min_velocity":[)"
      R"(-8.769302483598992,-2.5597592734882144,-7.016507491363775,-0.09380974307620771,-0.0141496909)"
      R"(57731751],"min_acceleration":[-0.6497990205372609,-0.04854142495314542,-159.55723251780265,-)"
      R"(41.11450444818178,-66.46362623467452],"minimum_duration":1.3100317504203385})");
  ASSERT_TRUE(slow.ok) << slow.error;
  otg::Input slowed = slow.input;
  slowed.minimum_duration = 69902.288420000943;
  for (const otg::Input& in : {fed_back.input, slowed}) {
    otg::Trajectory t(in.dofs());
    std::string reason;
    ASSERT_FALSE(otg::is_error(otg::calculate(in, t, &reason))) << reason;
    EXPECT_EQ(scenarios::check_trajectory(in, t), "");
  }
}

// Recalculations of time-synchronized motions whose DOFs all cruise at zero acceleration, fed back
// months into them (found by the soak, seeds 164, 406 and 444; all failed before the fix). Their
// velocities are proportional to the displacements left to 1e-9 of themselves, as each DOF brakes
// in its own way at the end, which over 4.1e6 s leaves them 5e-8 m off the line, beyond rounding.
// The line was still taken, since the rounding its segments were granted took its peak acceleration
// (19 m/s², held for the last 0.05 s only) as held throughout, and its braking, under the tightest
// of the DOFs' scaled limits, was slower than the DOFs' own: the remainder 6.2 ms late (444), 15 ms
// (164), 0.13 s (406). From such a state phase synchronization takes time synchronization's duration.
TEST(OtgProperty, LinesBrakingAfterLongCruisesAreNotTakenFromStatesOffThem) {
  expect_soak_problems_pass({{164, 93134}, {406, 17990}, {444, 11261}});
  const scenarios::OtgParse parsed = scenarios::parse_otg_input(
      R"({"dofs":6,"synchronization":"phase","control_interface":"position","current_position":[-0.67)"
      R"(151678524618852,40.158413844786203,8158.236748996298,30.761812085168525,-29.484456281813276,)"
      R"(-7.8727837667967089],"current_velocity":[-9.0123668986325233e-08,-8.1575515878968989e-06,-0.)"
      R"(0019860838520957052,-7.834929637382504e-06,6.8601770513144769e-06,1.7734469138117264e-06],"c)"
      R"(urrent_acceleration":[0,0,-0,0,0,0],"target_position":[-1.041618680960618,6.6586093784923985)"
      R"(,2.1840312153932704,-1.4131131427540682,-1.3124505284820245,-0.58994597066214272],"target_ve)"
      R"(locity":[0,0,0,0,0,0],"max_velocity":[14.795773237315737,0.11257754654005997,0.0174499170620)"
      R"(30314,0.17705897899205009,0.46434246650581384,0.1500470144703564],"max_acceleration":[4.3109)"
      R"(126004595444,0.12532116004460805,64.101659783987898,0.16216035648822244,15.694706997216805,9)"
      R"(.6706968334863923],"max_jerk":[0.93016846599518965,0.012923587634500968,5.5309258290311085,4)"
      R"(.789067268723624,0.023222259464233768,0.01155066362102365],"min_velocity":[-26.0627840872683)"
      R"(55,-0.051650348947371132,-0.0019860838520957052,-0.099218035672125796,-0.70325218516976862,-)"
      R"(0.081780424364131757],"min_acceleration":[-0.53050390058789565,-0.078183030482225593,-53.842)"
      R"(359823144164,-0.019923945957863533,-32.455402338956205,-17.460014737314218]})");
  ASSERT_TRUE(parsed.ok) << parsed.error;
  otg::Input timed = parsed.input;
  timed.synchronization = otg::Synchronization::time;
  otg::Trajectory phase(parsed.input.dofs()), time(timed.dofs());
  ASSERT_FALSE(otg::is_error(otg::calculate(parsed.input, phase)));
  ASSERT_FALSE(otg::is_error(otg::calculate(timed, time)));
  EXPECT_NEAR(phase.duration, time.duration, 1e-12 * time.duration);
  EXPECT_EQ(scenarios::check_trajectory(parsed.input, phase), "");
}

// A phase-synchronized motion with a minimum duration (found by the soak, seed 356): a DOF turns
// from -vmax back to its start at +vmax in 4.35 s, and from its state 1.28 s in, the remainder is the
// member that begins a blocked interval, the reduced minimum duration an ulp inside it. Time
// synchronization probes such a duration; the line jumped to the interval's end, 0.39 s later.
TEST(OtgProperty, LineWithAMinimumDurationNextToABlockedIntervalsBeginPasses) {
  expect_soak_problems_pass({{356, 57455}});
}

// Motions of a few 1e-11 m, or less, at positions of metres (found by the soak, seeds 41, 52, 62):
// the end position as a function of the duration touches the target (a double root), and the
// rounding of the positions splits the touching point into two solutions 3e-3 of the duration
// apart (20 % for a motion of 1e-15 m). Step 1 reported the gap as a blocked interval, though valid
// profiles of those durations exist: time synchronization took the interval's end, phase
// synchronization a duration inside it. An interval narrower than the positions resolve is now
// probed by Step 2 where the synchronization time falls into it.
TEST(OtgProperty, SoakProblemsWithIntervalsBelowThePositionResolutionPass) {
  expect_soak_problems_pass({{41, 139884}, {52, 80021}, {62, 147369}, {62, 157346}});
  // Seed 52 problem 80021 directly: one DOF at its target at rest with a = 3.8e-4 m/s², whose two
  // Step 1 solutions at 5.8300e-4 s and 5.8491e-4 s enclose the probed minimum duration.
  scenarios::Random r(0);
  otg::Input in = soak_problem(52, 80021, r);
  in.synchronization = otg::Synchronization::time;
  in.minimum_duration = 0.00058301627135855369;
  otg::Trajectory t(in.dofs());
  std::string reason;
  ASSERT_FALSE(otg::is_error(otg::calculate(in, t, &reason))) << reason;
  EXPECT_EQ(t.duration, *in.minimum_duration);
  EXPECT_EQ(scenarios::check_trajectory(in, t), "");
}

// Found by the soak (seeds 92 and 88; both failed before the fixes):
// - seed 92 problem 36671: a DOF reversing from +vmax to -vmax (20.16 m/s) that must also move
//   7.8e-5 m back. Two members are equally fast to 1e-13: the velocity change with a cruise of
//   4e-6 s on -vmax, and one whose last arc dips 8e-12 m/s past -vmax (within the tolerance) with
//   three segments as well. The dip was kept; from its states, on the limit, no member dips past it
//   again, and the recalculation 6.4 s in took 19.4 s instead of 2.2 s. Of equally fast candidates
//   with as many segments, the one within the limits themselves is kept now.
// - seed 88 problem 151145: phase synchronization over 4,240 s; from a state fed back 136 s in,
//   one DOF's acceleration was 3 ulps off the line, whose creep over the 4,104 s left (1.8e-10 m)
//   the line refused, and time synchronization was 0.01 s faster than the line taken before. The
//   creep is allowed what the segments themselves resolve (eps·a·T²/2).
TEST(OtgProperty, SoakProblemsOnTheLimitsAndFedBackOnALinePass) {
  expect_soak_problems_pass({{92, 36671}, {88, 151145}});
  // The reversal directly: it stays within -vmax (but for rounding), and a recalculation from its
  // state 6.4 s in takes the time left.
  const Solved r = solve_line(
      R"({"dofs":1,"current_position":[5.2352952810435225],"current_velocity":[20.163524462557167],"current_acceleration":[0],"target_position":[5.2352175618882395],"target_velocity":[-20.163524462557167],"max_velocity":[20.163524462557167],"max_acceleration":[26.870266513985005],"max_jerk":[2.1837012351739049]})");
  ASSERT_TRUE(r.ok);
  // The velocity's extremes are at the segments' ends (where the acceleration is zero or changes).
  const double vmax = 20.163524462557167;
  const otg::Profile& profile = r.trajectory.profiles[0];
  for (std::size_t k = 0; k < profile.count; ++k) EXPECT_GE(profile.ends[k].velocity, -vmax - 1e-13 * vmax) << k;
  const double t = 6.3991333548748965;
  const Solved rest = recalculated_at(r, t);
  ASSERT_TRUE(rest.ok);
  EXPECT_NEAR(rest.trajectory.duration, r.trajectory.duration - t, 1e-9 * r.trajectory.duration);
}

// Found by the soak (seed 113 problem 105446, 6 DOFs; failed before the fix): DOF 1 cruises at
// -vmax (29.9 m/s) 8.7e-6 m before its target, to be passed at -vmax. Besides the cruise of 2.9e-7 s
// its only member of the families is a reversal to +vmax and back (277 s, jerk 0.0125), so the
// durations between are blocked. Step 1 missed that member: at the fitted root the formal branch's
// residual (the displacement) was smaller than the member's, the formal branch was polished, had no
// member, and the interval was not reported; Step 2 then found no profile of the 56.3 s the other
// DOFs needed and calculate failed. The other branch is now tried where the first has no member.
TEST(OtgProperty, SoakProblemWithAReversalBehindATinyCruisePasses) {
  expect_soak_problems_pass({{113, 105446}});
  const Solved r = solve_line(
      R"({"dofs":1,"current_position":[4.2276357575880716],"current_velocity":[-29.934904306762473],"current_acceleration":[0],"target_position":[4.2276270369930256],"target_velocity":[-29.934904306762473],"max_velocity":[29.934904306762473],"max_acceleration":[13.725926579349748],"max_jerk":[0.012481212397659612],"minimum_duration":56.268731931538383})");
  ASSERT_TRUE(r.ok);
  ASSERT_EQ(r.trajectory.blocked_intervals[0].count, 1u);
  const otg::Interval blocked = r.trajectory.blocked_intervals[0].intervals[0];
  EXPECT_LT(blocked.begin, 56.268731931538383);
  // The reversal: 4·sqrt(2·vmax/J) (two velocity changes of 2·vmax at full jerk, no plateau).
  const double reversal = 4.0 * std::sqrt(2.0 * 29.934904306762473 / 0.012481212397659612);
  EXPECT_NEAR(blocked.end, reversal, 1e-6 * reversal);
  EXPECT_NEAR(r.trajectory.duration, blocked.end, 1e-9 * reversal);
  EXPECT_EQ(scenarios::check_trajectory(r.input, r.trajectory), "");
}

// Found by the soak (seed 145 problem 105776, phase synchronization of 4 DOFs; failed before the
// fix): from a state fed back 1.79 s into the line, 0.087 s before its end, DOF 0 has two Step 1
// solutions 8e-7 of the duration apart (a near double root, whose durations are known only to about
// the square root of rounding) and a blocked interval from the second to 0.95 s. The duration the
// line needs, set by DOF 1, lay 1.4e-8 of itself past that begin: time synchronization took 0.95 s
// while the line took 0.087 s. A synchronization time just past an interval's begin is now tried by
// Step 2 first.
TEST(OtgProperty, SoakProblemJustPastABlockedIntervalsBeginPasses) {
  expect_soak_problems_pass({{145, 105776}});
}

// A DOF cruising exactly on its velocity limit towards its target (found by the soak, seed 12, with
// a first version of the finer fit next to the NONE range's end): a wiggle below the limit, within
// the limit's 1e-9 tolerance, is faster by 2.3e-12 s than the cruise. It is no faster in substance
// (the tolerance is all it gains), and from its states, beyond the limit, a recalculation braked and
// took 262 s instead of 2 ms: the cruise must be kept (Step 1 counts candidates within 1e-9 of the
// duration as equally fast, fewer segments winning; the present fit does not find the wiggle).
TEST(OtgProperty, CruiseOnTheLimitIsPreferredToAWiggleWithinTheTolerance) {
  const Solved r = solve_line(
      R"({"dofs":1,"current_position":[3.8527925970114296],"current_velocity":[-90.82891136808011],"current_acceleration":[0],"target_position":[3.3613351914080014],"target_velocity":[-90.82891136808011],"max_velocity":[90.82891136808011],"max_acceleration":[19.559721549785902],"max_jerk":[0.042133820613907864]})");
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.trajectory.profiles[0].count, 1u);
  for (double f : {0.2, 0.63, 0.9}) {
    const double t = f * r.trajectory.duration;
    otg::Input mid = r.input;
    r.trajectory.at_time(t, mid.current_position, mid.current_velocity, mid.current_acceleration);
    const otg::Trajectory rest = otg::calculate(mid);
    EXPECT_NEAR(rest.duration, r.trajectory.duration - t, 1e-12) << "from t = " << t;
  }
}

// A state from the middle of a 44-hour motion (found by the soak): both DOFs cruise, their
// velocities collinear with the remaining displacement to 1e-12 absolute, so phase synchronization
// applies; but DOF 1 creeps at 2e-7 m/s, and a start velocity 1e-12 off the line over 1.5e5 s misses
// its target by 4e-8. Phase synchronization must then fall back to time synchronization, and the
// segments themselves (not only the stored end states) must end on the targets.
TEST(OtgProperty, PhaseSynchronizationOverALongCruiseEndsOnTarget) {
  const scenarios::OtgParse parsed = scenarios::parse_otg_input(
      R"({"dofs":2,"synchronization":"phase","control_interface":"position","current_position":[2139.4040484877892,-4.0035201840419505],"current_velocity":[-0.01401503456408628,-2.0999190222290602e-07],"current_acceleration":[-0,0],"target_position":[-10.339851810502761,-4.0357305517982587],"target_velocity":[0,0],"max_velocity":[0.01401503456408628,4.0765296144279404],"max_acceleration":[0.036045195111839942,18.093013205527416],"max_jerk":[1.5321247990980098,26.228515490748567]})");
  ASSERT_TRUE(parsed.ok) << parsed.error;
  otg::Trajectory t(2);
  std::string reason;
  ASSERT_FALSE(otg::is_error(otg::calculate(parsed.input, t, &reason))) << reason;
  EXPECT_EQ(scenarios::check_trajectory(parsed.input, t), "");
  for (std::size_t i = 0; i < 2; ++i) {
    otg::State s = t.profiles[i].start;
    for (std::size_t k = 0; k < t.profiles[i].count; ++k)
      s = otg::integrate(s, t.profiles[i].segments[k].jerk, t.profiles[i].segments[k].duration);
    EXPECT_NEAR(s.position, parsed.input.target_position[i], 1e-8 * std::max(1.0, std::abs(s.position))) << "DOF " << i;
  }
}

TEST(OtgProperty, RestToRestMatchesClosedForm) {
  run_problems("rest-to-rest", 6, problem_count(10000), [](std::uint64_t, scenarios::Random& r) -> std::string {
    otg::Input in(1);
    in.current_position[0] = r.uniform(-10, 10);
    in.target_position[0] = in.current_position[0] + (r.chance(0.5) ? 1 : -1) * std::pow(10.0, r.uniform(-3, 3));
    in.max_velocity[0] = std::pow(10.0, r.uniform(-3, 3));
    in.max_acceleration[0] = std::pow(10.0, r.uniform(-3, 3));
    in.max_jerk[0] = std::pow(10.0, r.uniform(-3, 3));
    otg::Trajectory t(1);
    std::string reason;
    if (otg::is_error(otg::calculate(in, t, &reason))) return scenarios::failure_line(in, reason);
    const double expected = rest_to_rest_duration(in.target_position[0] - in.current_position[0], in.max_velocity[0],
                                                  in.max_acceleration[0], in.max_jerk[0]);
    if (std::abs(t.min_durations[0] - expected) > 1e-9 * std::max(1.0, expected)) {
      char b[160];
      std::snprintf(b, sizeof b, "min_duration %.17g, closed form %.17g", t.min_durations[0], expected);
      return scenarios::failure_line(in, b);
    }
    if (std::string e = scenarios::check_trajectory(in, t); !e.empty()) return scenarios::failure_line(in, e);
    return {};
  });
}

// Velocity interface from constant velocity: |Δv|/a + a/j or 2 sqrt(|Δv|/j).
TEST(OtgProperty, VelocityChangeMatchesClosedForm) {
  run_problems("velocity-change", 7, problem_count(5000), [](std::uint64_t, scenarios::Random& r) -> std::string {
    otg::Input in(1);
    in.control_interface = otg::ControlInterface::velocity;
    in.max_velocity[0] = std::pow(10.0, r.uniform(-3, 3));
    in.max_acceleration[0] = std::pow(10.0, r.uniform(-3, 3));
    in.max_jerk[0] = std::pow(10.0, r.uniform(-3, 3));
    in.current_position[0] = r.uniform(-10, 10);
    in.current_velocity[0] = r.uniform(-1, 1) * in.max_velocity[0];
    in.target_velocity[0] = r.uniform(-1, 1) * in.max_velocity[0];
    const double dv = std::abs(in.target_velocity[0] - in.current_velocity[0]);
    const double a = in.max_acceleration[0], j = in.max_jerk[0];
    const double expected = dv >= a * a / j ? dv / a + a / j : 2 * std::sqrt(dv / j);
    otg::Trajectory t(1);
    std::string reason;
    if (otg::is_error(otg::calculate(in, t, &reason))) return scenarios::failure_line(in, reason);
    if (std::abs(t.min_durations[0] - expected) > 1e-9 * std::max(1.0, expected)) {
      char b[160];
      std::snprintf(b, sizeof b, "min_duration %.17g, closed form %.17g", t.min_durations[0], expected);
      return scenarios::failure_line(in, b);
    }
    if (std::string e = scenarios::check_trajectory(in, t); !e.empty()) return scenarios::failure_line(in, e);
    return {};
  });
}

// The near misses' own family, probed densely (the soak recalculates from one state per problem):
// one DOF at rest at its target with an acceleration of U(-1, 1)·amax, limits 10^U(-2, 2) (jerk
// to 10^2.5), so that it moves out and back by 1e-14 to 1e-2 m; every synchronization; each
// recalculated from 8 states. Some recalculations still take a faster profile that ends within the
// rounding allowed a remainder (docs/otg.md, Known limits): 0.03-0.25 % of the problems (seeds
// 1-16), 0.2-0.3 % with session 14's build, 0.4-0.6 % with session 13's.
TEST(OtgProperty, TinyMotionsFromRestAtTheTargetAreReproduced) {
  run_problems(
      "tiny-motions", 10, problem_count(6000),
      [](std::uint64_t, scenarios::Random& r) -> std::string {
        otg::Input in(1);
        in.max_velocity[0] = std::pow(10.0, r.uniform(-2, 2));
        in.max_acceleration[0] = std::pow(10.0, r.uniform(-2, 2));
        in.max_jerk[0] = std::pow(10.0, r.uniform(-2, 2.5));
        in.current_position[0] = r.normal(0, 4);
        in.target_position[0] = in.current_position[0];
        in.current_acceleration[0] = r.uniform(-1, 1) * in.max_acceleration[0];
        const std::uint64_t sync = r.below(3);
        in.synchronization = sync == 0   ? otg::Synchronization::time
                             : sync == 1 ? otg::Synchronization::phase
                                         : otg::Synchronization::none;
        scenarios::PropertyOptions o;
        o.check.dense_samples = 16;
        o.consistency_points = 8;
        const std::string failure = scenarios::check_problem(in, r, o);
        return failure.empty() ? failure : scenarios::failure_line(in, failure);
      },
      0.003);
}

// Three states a cycle (0.529 s) apart, 21 s before the end of a 106 s motion (DOF 2 of `OtgGenerator`
// seed 108 problem 154022 at 100 times its size): +J for 21 s, then -J for 0.84 ms from a peak of
// 1e-5 m/s² at 16.8 m/s, where the end position moves 1.7e6 m per m/s of end velocity. The velocity
// change exact in the velocity missed the target by 1.97e-8 m from the middle state (taken, within
// the accuracy) and by more from the others (left to the families' member on the position), so its
// minimum was 1.18e-9 s later than the others' and a DOF held to an isolated minimum took a loop.
// From each state the minimum is now the same tail, the time elapsed apart, ending on the position.
TEST(OtgProperty, MinimaAlongATailWithASmallPeakAtSpeedAreTheTimeElapsedApart) {
  const double cycle = 105.78686337629203 / 200;
  const double states[3][3] = {{340.96812291634092, -13.938925512622848, -0.259740403739391},
                               {333.55930831077495, -14.074635561071416, -0.25340477938542377},
                               {326.07959826704001, -14.206994480380301, -0.24706915503145657}};
  otg::Input in(1);
  in.target_position[0] = -2.0323952341030074;
  in.target_velocity[0] = -16.75511161298588;
  in.max_velocity[0] = 16.75511161298588;
  in.min_velocity = std::vector<double>{-20.793725624803436};
  in.max_acceleration[0] = 39.563677208541876;
  in.min_acceleration = std::vector<double>{-46.80908699994649};
  in.max_jerk[0] = 0.011978092840187353;
  double minimum[3];
  for (int k = 0; k < 3; ++k) {
    in.current_position[0] = states[k][0];
    in.current_velocity[0] = states[k][1];
    in.current_acceleration[0] = states[k][2];
    otg::Trajectory t(1);
    ASSERT_FALSE(otg::is_error(otg::calculate(in, t))) << "state " << k;
    EXPECT_EQ(scenarios::check_trajectory(in, t), "") << "state " << k;
    EXPECT_NEAR(t.profiles[0].end().position, in.target_position[0], 1e-12) << "state " << k;
    minimum[k] = t.min_durations[0];
  }
  EXPECT_NEAR(minimum[0] - minimum[1], cycle, 1e-12);
  EXPECT_NEAR(minimum[1] - minimum[2], cycle, 1e-12);
}

// A state 0.618 s into a 0.624 s phase-synchronized motion of two DOFs on their last arcs (found by
// the `edge` suite at 10 times its size, seed 102 problem 227642): DOF 1's minimum, 2.2e-9 s before
// DOF 0's, is reported isolated, its blocked interval beginning 2.1e-12 s before it (both known
// only to rounding), and lasting to 0.98 s. The line reaches both targets at DOF 0's minimum, so
// DOF 1 has a member there: time synchronization went to 0.98 s, as the interval's begin was not
// the minimum to 1e-12 s and so not probed, and the line's duration was reported inside a blocked
// interval. Such a begin is now probed to the square root of rounding, and a line's duration begins
// any interval that held it.
TEST(OtgProperty, MinimumJustBeforeAnotherDofsIsReachedByBothSynchronizations) {
  const char* line =
      R"({"dofs":2,"synchronization":"time","current_position":[4.4065253172087093,-3.0063196325503898],"current_velocity":[0.024995340161470047,0.033317259949596681],"current_acceleration":[0.0071611922606976686,0.0095454313707035998],"target_position":[4.4066759269783971,-3.0061188789373072],"target_velocity":[0.025016902692454893,0.033346001484832945],"max_velocity":[19.849592894450875,0.033346001484832945],"max_acceleration":[1.0262805609842689,0.17816388333909225],"max_jerk":[1.1891617600625852,1.5890821004152296]})";
  const Solved time = solve_line(line);
  ASSERT_TRUE(time.ok);
  EXPECT_EQ(scenarios::check_trajectory(time.input, time.trajectory), "");
  EXPECT_EQ(time.trajectory.duration, time.trajectory.min_durations[0]);
  otg::Input phase = time.input;
  phase.synchronization = otg::Synchronization::phase;
  otg::Trajectory t(2);
  ASSERT_FALSE(otg::is_error(otg::calculate(phase, t)));
  EXPECT_TRUE(t.phase_synchronized);
  EXPECT_EQ(scenarios::check_trajectory(phase, t), "");
  EXPECT_NEAR(t.duration, time.trajectory.duration, 1e-15);
}

// A DOF that must gain 1.09 m/s at amax = 0.179 m/s², so that every member holds amax for most of
// its duration (found by the soak, seed 1139 problem 181608, a `ruckig` problem: calculate failed
// with error_synchronization at DOF 4's 7.09 s). Between the members holding amax last (UDUD_PEAK,
// which end short of the target) and the cruise family's, Step 2 had no family: only blends, and at
// 7.04 s and 7.09 s not even those. Its members there hold both peaks (UDUD_HELD_PEAKS). Every
// duration from the DOF's minimum to its blocked interval's begin is now reached by its own member.
TEST(OtgProperty, DofHoldingItsAccelerationLimitForMostOfTheDurationIsSlowedDown) {
  const Solved r = solve_line(
      R"({"dofs":7,"synchronization":"phase","current_position":[3.2075331673558849,-1.0256036310118679,-0.98245905830805846,-6.3565504812617544,2.3608624606029291,-1.3015869130371553,-4.0865981881195328],"current_velocity":[0.20050590516073075,0.47930397567335326,1.5468615762313704,-0.21211431879462153,0.52199452299738447,0.28206974977571275,0.13492540233520167],"current_acceleration":[0.2281105253386112,-1.7624931741159973,0,-4.268210329940012,0.093745367753304873,-0.17353525216786755,0.15654822672323723],"target_position":[-2.9306166417103343,8.6670444849070929,-3.0685674013423254,3.8045852167687872,-2.6565047281400305,4.2500454323430858,0.44034800080935199],"target_velocity":[0.39441831703139019,-0.4841489415808215,0,1.0300832440074086,-0.19074442568417535,1.3729599332711078,-0.93068121090942468],"max_velocity":[8.5892668976953832,10.512946872612554,1.1336046936436979,10.607453179883507,3.413793545989888,9.6898732785242387,12.269951445958661],"max_acceleration":[4.8354247605857372,5.8982796742171253,5.1007485045989416,3.9314523915494499,7.0637640732096703,0.17904154209398854,10.627597302313342],"max_jerk":[1.5199790478636395,4.5675745742959117,3.8912210686455446,7.4808465137078874,0.60768541357681982,0.58449852207939612,10.754379345325315]})");
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(scenarios::check_trajectory(r.input, r.trajectory), "");
  EXPECT_EQ(r.trajectory.duration, r.trajectory.min_durations[4]);

  otg::Input one(1);
  one.current_position = {r.input.current_position[5]};
  one.current_velocity = {r.input.current_velocity[5]};
  one.current_acceleration = {r.input.current_acceleration[5]};
  one.target_position = {r.input.target_position[5]};
  one.target_velocity = {r.input.target_velocity[5]};
  one.max_velocity = {r.input.max_velocity[5]};
  one.max_acceleration = {r.input.max_acceleration[5]};
  one.max_jerk = {r.input.max_jerk[5]};
  otg::Trajectory t(1);
  ASSERT_FALSE(otg::is_error(otg::calculate(one, t)));
  ASSERT_EQ(t.blocked_intervals[0].count, 1u);
  const double from = t.min_durations[0], to = t.blocked_intervals[0].intervals[0].begin;
  ASSERT_LT(from + 0.5, to);
  int unreached = 0;
  for (int k = 1; k < 400; ++k) {
    one.minimum_duration = from + (to - from) * k / 400;
    std::string reason;
    if (otg::is_error(otg::calculate(one, t, &reason)) || t.duration != *one.minimum_duration ||
        !scenarios::check_trajectory(one, t).empty()) {
      ++unreached;
      ADD_FAILURE() << "minimum_duration " << *one.minimum_duration << ": " << reason << " duration " << t.duration;
      if (unreached > 5) break;
    }
  }
  EXPECT_EQ(unreached, 0);
}

// A DOF on its target at its target velocity (5.3e-4 m/s) and zero acceleration: its minimum is 0,
// and the next profile that ends there is a loop of 0.68 s (-J, +J, -J), so every duration in
// between is blocked. The families' search found the empty profile on a grid point and missed the
// loop inside that grid cell, so no blocked interval was reported, and with a minimum duration of
// 0.017 s Step 2 was asked for a blocked duration: error_synchronization (found by the soak, seed
// 695 problem 189008).
TEST(OtgProperty, DofOnItsTargetAtSpeedReportsTheLoopsBlockedInterval) {
  const Solved r = solve_line(
      R"({"dofs":2,"synchronization":"phase","current_position":[-3.6545641427945119,4.8744413738943386],"current_velocity":[-0.0068819209727951905,0.00053342751253261482],"current_acceleration":[0,0],"target_position":[-3.6545641427945119,4.8744413738943386],"target_velocity":[-0.0068819209727951905,0.00053342751253261482],"max_velocity":[0.82118967047826519,10.683753018355276],"max_acceleration":[1.5904623732042151,39.607670812293414],"max_jerk":[0.04453710679269101,0.036774042450313689],"enabled":[false,true],"minimum_duration":0.017137391241351607})");
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(scenarios::check_trajectory(r.input, r.trajectory), "");
  ASSERT_EQ(r.trajectory.blocked_intervals[1].count, 1u);
  EXPECT_EQ(r.trajectory.blocked_intervals[1].intervals[0].begin, 0.0);
  // The loop -J, +J, -J for t, 2t, t falls behind a cruise at vf by 2·J·t³, which is vf·4t when it
  // ends on the target: t = sqrt(2·vf/J). The synchronized duration is its end.
  const double vf = r.input.target_velocity[1], J = r.input.max_jerk[1];
  EXPECT_NEAR(r.trajectory.blocked_intervals[1].intervals[0].end, 4.0 * std::sqrt(2.0 * vf / J), 1e-9);
  EXPECT_NEAR(r.trajectory.duration, 4.0 * std::sqrt(2.0 * vf / J), 1e-9);
}

// At vmax with a small acceleration (a Variant B brake), then a reversal to the velocity limit's
// opposite at the acceleration limit over 6,630 s, back to the start position: the peak chain's
// member has a descent of 3.2e-7 m/s at 84.7 m/s, where one unit in the last place of its velocity
// peak moves the end by 2.6e-9 m, and it ended 1.5e-8 m off the target (found by the soak, seed 492
// problem 113801). Such a chain is left to the families, whose member ends on it.
TEST(OtgProperty, PeakChainThatCannotPlaceItsEndIsLeftToTheFamilies) {
  const Solved r = solve_line(
      R"({"dofs":1,"synchronization":"phase","current_position":[1.2636572855204817],"current_velocity":[84.681477799597872],"current_acceleration":[0.00091390665291307682],"target_position":[1.2636572855204817],"target_velocity":[-84.681477799597872],"max_velocity":[84.681477799597872],"max_acceleration":[0.033926092248701877],"max_jerk":[0.66812713535348711],"min_velocity":[-127.61407059410185],"min_acceleration":[-0.025543711502783978]})");
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(scenarios::check_trajectory(r.input, r.trajectory), "");
  EXPECT_NEAR(r.trajectory.profiles[0].end().position, r.input.target_position[0], 1e-9);
}

// A state 2.5 ms before the end of a 9.9 ms phase-synchronized motion (found by the soak, seed 717
// problem 176300), on its last arc: its natural velocity is 9.9e-10 m/s above vf. Against amax²/J
// of 3.8e5 m/s that is within the past's rounding, but the arc it needs lasts 8 µs: the change
// snapped to the single arc missed the target by 1.9e-5 m, and the families' next member took 39 s.
// The remainder is the plain velocity change: a descent to -sqrt(J·(v - vf) + a²/2) and back.
TEST(OtgProperty, LastArcJustAboveTheTargetVelocityEndsWithThePlainChange) {
  const Solved r = solve_line(
      R"({"dofs":1,"current_position":[-8.0734426864496349],"current_velocity":[1.2210210214845858],"current_acceleration":[-6.3386923905521579e-05],"target_position":[-8.0704042837814605],"target_velocity":[1.2210209421220075],"max_velocity":[7.6593615825842525],"max_acceleration":[98.472778285429882],"max_jerk":[0.025633617041926977]})");
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(scenarios::check_trajectory(r.input, r.trajectory), "");
  const double v = r.input.current_velocity[0], a = r.input.current_acceleration[0];
  const double vf = r.input.target_velocity[0], J = r.input.max_jerk[0];
  const double peak = -std::sqrt(J * (v - vf) + a * a / 2.0);
  EXPECT_NEAR(r.trajectory.min_durations[0], (a - 2.0 * peak) / J, 1e-9);
}

// DOF 0 on its target at its target velocity, which is its velocity limit (vf = vmin), with DOF 1
// a 15 µs tiny motion (found by the soak, seed 849 problem 109577). DOF 0 can end on its target
// only at once or after a loop of 0.041 s. Step 2's last resort (arrive, then cruise at vf) ended
// its bisection on a jump of the excess and cruised the whole 15 µs, 1.8e-8 m off the target
// (within the issue's accuracy at 4.68 m), and a recalculation 4.6 µs in took the loop: 0.041 s.
// The synchronized duration is now the loop's end, and it is reproduced from a state along it.
TEST(OtgProperty, DofOnItsTargetAtItsVelocityLimitIsNotCruisedOffIt) {
  const Solved r = solve_line(
      R"({"dofs":2,"synchronization":"time","current_position":[4.6818316449151469,-2.8828397583539052],"current_velocity":[-0.001188895812351356,0],"current_acceleration":[0,-0.00050647219922489092],"target_position":[4.6818316449151469,-2.8828397583539052],"target_velocity":[-0.001188895812351356,0],"max_velocity":[0.010413916990516976,16.242570638825576],"max_acceleration":[0.71274568799957905,0.014501160852723169],"max_jerk":[59.895051383250944,81.51655116953863],"min_velocity":[-0.001188895812351356,-34.975159001212397],"min_acceleration":[-0.087080237226150867,-0.033952968150133482]})");
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(scenarios::check_trajectory(r.input, r.trajectory), "");
  const double pf = r.input.target_position[0];
  EXPECT_NEAR(r.trajectory.profiles[0].end().position, pf, 1e-12 * std::abs(pf));
  const double t = 4.6330258979685836e-06;
  const Solved rest = recalculated_at(r, t);
  ASSERT_TRUE(rest.ok);
  EXPECT_NEAR(rest.trajectory.duration, r.trajectory.duration - t, 1e-9);
}

// Step 2's blend of two members of a duration (where no single member ends on the target), found
// by the soak (seeds 820, 859, 880): states fed back 16 days to 6 months into `edge` motions, at
// positions of 2e6-4e7 m, with remainders of 9.9 h to 6.1 days. The blend's pieces were the
// differences of instants from the start, known there only to 7e-12-6e-11 s; a ramp at J that much
// off left an acceleration 1.7e-13-3e-13 m/s^2 off its stored plateau, and held for the plateau's
// 1,004-5,739 s that put the end of the integrated segments (what `reflexplan otg` reports) 1.5e-7,
// 1.7e-6 and 4.3e-6 m off targets at 0.45-8.8 m. Pieces now last the time left in both members'
// segments.
TEST(OtgProperty, BlendedMembersOfLongRemaindersIntegrateToTheTarget) {
  expect_soak_problems_pass({{820, 7592}, {859, 3311}, {880, 48698}});
}

// A first calculation the soak found without a solution (seed 925 problem 110879, DOF 1): at -vmax
// with a = -2.1e-7 m/s^2, so that bringing the acceleration to zero passes -vmax by 1e-12 m/s,
// within the tolerance (not braked) but beyond the families' exact ranges; it must reverse to
// +vmax and end 1.67e-4 m behind its start. The retry with the exact brake did not brake either,
// since its test allowed 1e-12 of v for rounding. Braked, it is an ordinary start, and its minimum
// is that of the same DOF at a = 0 to rounding (the brake's 1.9e-5 s replaces the cruise at -vmax
// it would have taken first).
TEST(OtgProperty, StateRunningOutJustBeyondMinusVmaxThenReversingIsSolved) {
  const Solved r = solve_line(
      R"({"dofs":1,"current_position":[-1.521861820454145],"current_velocity":[-9.290179861976345],"current_acceleration":[-2.0843767943416747e-07],"target_position":[-1.5220292400400912],"target_velocity":[9.290179861976345],"max_velocity":[9.290179861976345],"max_acceleration":[0.01495052444444576],"max_jerk":[0.021821071626436477]})");
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(scenarios::check_trajectory(r.input, r.trajectory), "");
  otg::Input without_acceleration = r.input;
  without_acceleration.current_acceleration[0] = 0.0;
  const otg::Trajectory plain = otg::calculate(without_acceleration);
  EXPECT_NEAR(r.trajectory.duration, plain.duration, 1e-9 * plain.duration);
  expect_soak_problems_pass({{925, 110879}});
}

// A plateau at a small acceleration limit reached from the large one (soak seed 896 problem 16739,
// DOF 1: from amax = 0.0119 to amin = -0.00146 m/s^2, held for 1.3e5 s while the velocity swings
// from 95.7 to -97 m/s). The arc reaches amin only to the rounding of the accelerations it passes,
// 19 units in the last place of amin, and the plateau held that error: its velocity ended 5.4e-13
// m/s off what the last arc needs, which the tail's snap hid. A state fed back from the plateau
// (on amin again after its brake) reached the target velocity 3.7e-10 s sooner and, at 97 m/s,
// missed the target by up to 3.4e-8 m. The plateau now holds the limit exactly.
TEST(OtgProperty, StatesOnALongPlateauAtASmallAccelerationLimitEndOnTheTarget) {
  const Solved r = solve_line(
      R"({"dofs":1,"current_position":[-0.7198170207003655],"current_velocity":[-84.86179113926889],"current_acceleration":[0],"target_position":[-0.7253065148888098],"target_velocity":[-96.95970636528348],"max_velocity":[96.95970636528348],"max_acceleration":[0.011871074725977877],"max_jerk":[0.039634073208030085],"min_velocity":[-176.6436114653075],"min_acceleration":[-0.001464735657469448]})");
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(scenarios::check_trajectory(r.input, r.trajectory), "");
  const double T = r.trajectory.duration;
  // States along the amin plateau, which runs from about 15,211 s to T - 0.04 s.
  expect_reproduced_from_states(r, 15300.0, T - 100.0, 1e-9);
  expect_soak_problems_pass({{896, 16739}});
}

// Step 1's peak chain next to the square root at its end (soak seed 931 problem 165038, DOF 1:
// from +vmax to -vmax through a 1,564 s plateau, then a rise of 7.1e-9 m/s to vf). The member's
// end goes with the square root of the rise, so the Halley steps left the bracket and were
// bisected, each halving the distance to the chain's end: 24 iterations stopped 3.3e-9 m short,
// which was taken (within 1e-9 of the target). The exact member is 1.85e-9 s slower; recalculated
// from its states, the DOF took that one, and in the 4-DOF problem that pushed another DOF, on an
// isolated minimum at the first remainder, into its blocked interval (2.6e-8 m off its target).
TEST(OtgProperty, PeakChainNextToItsSquareRootEndConverges) {
  const Solved r = solve_line(
      R"({"dofs":1,"current_position":[4.214274947152411],"current_velocity":[1.7598585133947402],"current_acceleration":[0],"target_position":[4.211550626097402],"target_velocity":[-1.7598585133947402],"max_velocity":[1.7598585133947402],"max_acceleration":[0.016990141364797026],"max_jerk":[0.011928876857187907],"min_velocity":[-2.8817845039717085],"min_acceleration":[-0.0022494550088062474]})");
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(scenarios::check_trajectory(r.input, r.trajectory), "");
  const double pf = r.input.target_position[0], T = r.trajectory.duration;
  EXPECT_NEAR(r.trajectory.profiles[0].end().position, pf, 1e-12 * std::abs(pf));
  expect_reproduced_from_states(r, 0.0, T, 1e-10);
  expect_soak_problems_pass({{931, 165038}});
}

// A state 1.7 s before the end of a motion that ends on its velocity limit (vf = vmin), on its
// last arcs: its acceleration runs out 2.5e-11 m/s beyond the limit (found by the soak, seed 14,
// from a 80 s edge-family motion). That is within the tolerance the limits are held to, so it is not
// a Variant B start: braking first made the recalculation take 161 s instead of the remaining 1.7 s.
TEST(OtgProperty, StateEndingOnTheVelocityLimitIsNotBraked) {
  const Solved r = solve_line(
      R"({"dofs":1,"current_position":[31.449860572954663],"current_velocity":[-20.491382106005148],"current_acceleration":[-0.04376120781170323],"target_position":[-3.244896218276402],"target_velocity":[-20.528383093361292],"max_velocity":[20.528383093361292],"max_acceleration":[25.34959322569092],"max_jerk":[0.025878273049743328]})");
  ASSERT_TRUE(r.ok);
  EXPECT_NEAR(r.trajectory.min_durations[0], 1.6911031597591, 1e-9);
  EXPECT_EQ(scenarios::check_trajectory(r.input, r.trajectory), "");
}

// Scale invariance over the numerical range: positions scaled by sp and time by st (velocities by
// sp/st, ...) scale every duration by st. Limits stay within [1e-3, 1e3]; durations reach hours.
// A real velocity change of 4.3e-5 under a large acceleration limit and a small jerk (amax²/J =
// 5e7): the snap that keeps a fed-back state on its final arc (rounding of the velocities its
// past can have had) must not take it for rounding and finish at once.
TEST(OtgProperty, SmallVelocityChangeIsNotSnapped) {
  const scenarios::OtgParse parsed = scenarios::parse_otg_input(
      R"({"dofs":1,"control_interface":"velocity","current_position":[-0.36570300926324606],"current_velocity":[-0.00025980629627817377],"current_acceleration":[0],"target_velocity":[-0.00030311960395857426],"max_velocity":[0.0010953442735273495],"max_acceleration":[568.97535382115564],"max_jerk":[0.0064610172372469516]})");
  ASSERT_TRUE(parsed.ok) << parsed.error;
  otg::Trajectory t(1);
  ASSERT_FALSE(otg::is_error(otg::calculate(parsed.input, t)));
  const double dv = std::abs(parsed.input.target_velocity[0] - parsed.input.current_velocity[0]);
  EXPECT_NEAR(t.min_durations[0], 2 * std::sqrt(dv / parsed.input.max_jerk[0]), 1e-9);
  EXPECT_EQ(scenarios::check_trajectory(parsed.input, t), "");
}

TEST(OtgProperty, ScaleInvarianceOverTheRange) {
  run_problems(
      "scaled", 8, problem_count(8000),
      [](std::uint64_t, scenarios::Random& r) -> std::string {
        scenarios::RandomOptions options = scenarios::RandomOptions::all();
        options.p_minimum_duration = 0;
        const otg::Input base = scenarios::random_problem(Family::ruckig, r, options);
        double sp = 1, st = 1;
        for (int attempt = 0; attempt < 100; ++attempt) {
          sp = std::pow(10.0, r.uniform(-3, 3));
          st = std::pow(10.0, r.uniform(-1, 3.5));
          bool in_range = true;
          for (std::size_t i = 0; i < base.dofs(); ++i) {
            for (double lim : {base.max_velocity[i] * sp / st, base.max_acceleration[i] * sp / (st * st),
                               base.max_jerk[i] * sp / (st * st * st)}) {
              in_range = in_range && lim >= 1e-3 && lim <= 1e3;
            }
          }
          if (in_range) break;
          sp = st = 1;
        }
        otg::Input in = base;
        auto scale = [](std::vector<double>& x, double f) {
          for (double& c : x) c *= f;
        };
        scale(in.current_position, sp), scale(in.target_position, sp);
        scale(in.current_velocity, sp / st), scale(in.target_velocity, sp / st), scale(in.max_velocity, sp / st);
        scale(in.current_acceleration, sp / (st * st)), scale(in.max_acceleration, sp / (st * st));
        scale(in.max_jerk, sp / (st * st * st));
        if (in.min_velocity) scale(*in.min_velocity, sp / st);
        if (in.min_acceleration) scale(*in.min_acceleration, sp / (st * st));
        otg::Trajectory tb(base.dofs()), ts(in.dofs());
        std::string reason;
        if (otg::is_error(otg::calculate(base, tb, &reason))) return scenarios::failure_line(base, reason);
        if (otg::is_error(otg::calculate(in, ts, &reason))) return scenarios::failure_line(in, reason);
        if (std::abs(ts.duration - st * tb.duration) > 1e-9 * std::max(1.0, st * tb.duration)) {
          char b[200];
          std::snprintf(b, sizeof b, "scaled by sp=%.6g st=%.6g: duration %.17g, expected %.17g", sp, st, ts.duration,
                        st * tb.duration);
          return scenarios::failure_line(in, b);
        }
        if (std::string e = scenarios::check_trajectory(in, ts); !e.empty()) return scenarios::failure_line(in, e);
        return {};
      },
      0.0);
}

// True when some enabled DOF is outside its limits or will unavoidably leave them (position interface).
bool needs_recovery(const otg::Input& in) {
  for (std::size_t i = 0; i < in.dofs(); ++i) {
    if (!in.enabled[i]) continue;
    const double v = in.current_velocity[i], a = in.current_acceleration[i];
    if (a > in.max_acceleration[i] || a < in.min_acceleration_of(i)) return true;
    if (in.control_interface == otg::ControlInterface::velocity) continue;
    const double v_zero = v + a * std::abs(a) / (2.0 * in.max_jerk[i]);
    if (v > in.max_velocity[i] || v < in.min_velocity_of(i) || v_zero > in.max_velocity[i] ||
        v_zero < in.min_velocity_of(i)) {
      return true;
    }
  }
  return false;
}

// The state along the straight line of a collinear input, against the tightest scaled limits (the
// documented rule of phase synchronization): does it need recovery there? The line's direction is
// the largest of the input's vectors (displacement, velocity change, current velocity and
// acceleration, target velocity): for a DOF at rest at its target with an acceleration, that of
// the acceleration, not the displacement, which is zero.
bool line_state_needs_recovery(const otg::Input& in) {
  const std::size_t n = in.dofs();
  const bool velocity = in.control_interface == otg::ControlInterface::velocity;
  std::vector<double> d(n, 0.0);
  double norm = 0.0;
  for (int which = 0; which < 5; ++which) {
    std::vector<double> c(n, 0.0);
    double c_norm = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      if (!in.enabled[i]) continue;
      c[i] = which == 0   ? (velocity ? 0.0 : in.target_position[i] - in.current_position[i])
             : which == 1 ? in.target_velocity[i] - in.current_velocity[i]
             : which == 2 ? in.current_velocity[i]
             : which == 3 ? in.current_acceleration[i]
                          : in.target_velocity[i];
      c_norm += c[i] * c[i];
    }
    c_norm = std::sqrt(c_norm);
    if (c_norm > norm) d = c, norm = c_norm;
  }
  if (norm == 0.0) return false;
  double s_v = 0, s_a = 0, vmax = INFINITY, vmin = -INFINITY, amax = INFINITY, amin = -INFINITY, jerk = INFINITY;
  for (std::size_t i = 0; i < n; ++i) {
    if (!in.enabled[i] || d[i] == 0.0) continue;
    const double u = d[i] / norm, inv = 1.0 / std::abs(u);
    s_v += in.current_velocity[i] * u;
    s_a += in.current_acceleration[i] * u;
    vmax = std::min(vmax, (u > 0 ? in.max_velocity[i] : -in.min_velocity_of(i)) * inv);
    vmin = std::max(vmin, (u > 0 ? in.min_velocity_of(i) : -in.max_velocity[i]) * inv);
    amax = std::min(amax, (u > 0 ? in.max_acceleration[i] : -in.min_acceleration_of(i)) * inv);
    amin = std::max(amin, (u > 0 ? in.min_acceleration_of(i) : -in.max_acceleration[i]) * inv);
    jerk = std::min(jerk, in.max_jerk[i] * inv);
  }
  const double tol = 1e-9;
  const double v_zero = s_v + s_a * std::abs(s_a) / (2.0 * jerk);
  return s_a > amax * (1 + tol) || s_a < amin * (1 + tol) ||
         (!velocity &&
          (s_v > vmax * (1 + tol) || s_v < vmin * (1 + tol) || v_zero > vmax * (1 + tol) || v_zero < vmin * (1 + tol)));
}

// Phase synchronization on collinear inputs gives a straight path in position space.
TEST(OtgProperty, PhaseSynchronizationIsStraight) {
  run_problems("phase-straight", 9, problem_count(6000), [](std::uint64_t i, scenarios::Random& r) -> std::string {
    scenarios::RandomOptions options;
    options.p_phase = 1.0;
    options.p_collinear = 1.0;
    options.p_velocity_interface = 0.2;
    const Family f = family_of(i);
    const otg::Input in = scenarios::random_problem(f, r, options);
    if (!scenarios::inputs_collinear(in, nullptr, 1e-13)) return {};
    otg::Trajectory t(in.dofs());
    std::string reason;
    if (otg::is_error(otg::calculate(in, t, &reason))) return scenarios::failure_line(in, reason);
    if (std::string e = scenarios::check_trajectory(in, t); !e.empty()) return scenarios::failure_line(in, e);
    // Phase synchronization is documented for states inside the limits: a state that needs Variant B
    // recovery is time-synchronized, so that every DOF recovers at its own full jerk.
    if (needs_recovery(in)) return {};
    // Along the line, the jerk is the tightest of the scaled jerks: a state that is unsafe there is
    // time-synchronized (documented); every other collinear input must give a straight path.
    if (!t.phase_synchronized) {
      if (!line_state_needs_recovery(in)) return scenarios::failure_line(in, "phase fell back to time");
      return {};
    }
    if (std::string e = scenarios::check_straight(in, t); !e.empty()) return scenarios::failure_line(in, e);
    return {};
  });
}

}  // namespace
