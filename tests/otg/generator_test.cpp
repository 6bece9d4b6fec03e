// The per-cycle generator: outputs fed back for the whole motion (criterion iv: no recalculation,
// no drift, the first trajectory reproduced), recalculation every cycle from the fed-back state
// (memorylessness), and target switches and limit changes at random cycles mid-motion with the
// continuity contract |Δa| <= j_max Δt and a valid new trajectory from the switch state.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "reflexplan/otg/calculator.hpp"
#include "reflexplan/otg/generator.hpp"
#include "reflexplan/scenarios/otg_check.hpp"
#include "test_support.hpp"

namespace {

using namespace reflexplan;
using reflexplan::testing::family_of;
using reflexplan::testing::problem_count;
using reflexplan::testing::run_problems;
using reflexplan::testing::solve_line;
using reflexplan::testing::Solved;
using scenarios::Family;

std::string fmt(const char* f, double a, double b = 0, double c = 0, double d = 0) {
  char buf[300];
  std::snprintf(buf, sizeof buf, f, a, b, c, d);
  return buf;
}

bool close(double x, double y, double rel) {
  return std::abs(x - y) <= rel * std::max(1.0, std::abs(y));
}

// A cycle time giving at most `cycles` cycles for the motion (1 ms for short motions).
double cycle_for(double duration, double cycles) {
  return std::max(duration / cycles, 1e-3);
}

// Continuity of consecutive generator states: |Δa| <= j Δt, |Δv| and |Δp| bounded accordingly.
std::string continuity(const otg::Input& before, const otg::Output& after, const otg::Input& limits, double dt) {
  for (std::size_t i = 0; i < before.dofs(); ++i) {
    const double j = limits.max_jerk[i];
    const double a0 = before.current_acceleration[i], a1 = after.new_acceleration[i];
    const double v0 = before.current_velocity[i], v1 = after.new_velocity[i];
    const double da = std::abs(a1 - a0), dv = std::abs(v1 - v0),
                 dp = std::abs(after.new_position[i] - before.current_position[i]);
    const double amax = std::max(std::abs(a0), std::abs(a1)) + j * dt;
    const double vmax = std::max(std::abs(v0), std::abs(v1)) + amax * dt;
    if (da > j * dt * (1 + 1e-9) + 1e-12 * std::max(1.0, std::abs(a0))) {
      return "DOF " + std::to_string(i) + fmt(": |Δa| = %.17g > j_max Δt = %.17g", da, j * dt);
    }
    if (dv > amax * dt * (1 + 1e-9) + 1e-12 * std::max(1.0, std::abs(v0))) {
      return "DOF " + std::to_string(i) + fmt(": |Δv| = %.17g exceeds %.17g", dv, amax * dt);
    }
    if (dp > vmax * dt * (1 + 1e-9) + 1e-12 * std::max(1.0, std::abs(before.current_position[i]))) {
      return "DOF " + std::to_string(i) + fmt(": |Δp| = %.17g exceeds %.17g", dp, vmax * dt);
    }
  }
  return {};
}

// Outputs fed back for the whole motion: the generator never recalculates, follows the first
// trajectory exactly, and reports `finished` in the first cycle at or after its duration.
TEST(OtgGenerator, FeedbackReproducesTrajectoryWithoutDrift) {
  run_problems(
      "feedback", 11, problem_count(3000),
      [](std::uint64_t i, scenarios::Random& r) -> std::string {
        otg::Input in = scenarios::random_problem(family_of(i), r, scenarios::RandomOptions::all());
        const otg::Input original = in;
        otg::Trajectory first(in.dofs());
        std::string reason;
        if (otg::is_error(otg::calculate(in, first, &reason))) return scenarios::failure_line(in, reason);
        if (!std::isfinite(first.duration)) return scenarios::failure_line(in, "duration not finite");
        const double dt = cycle_for(first.duration, 400);
        otg::Generator gen(in.dofs(), dt);
        otg::Output out(in.dofs());
        const long long expected_cycles = std::max(1LL, static_cast<long long>(std::ceil(first.duration / dt - 1e-9)));
        std::vector<double> p(in.dofs()), v(in.dofs()), a(in.dofs());
        for (long long k = 1; k <= expected_cycles + 1; ++k) {
          const otg::Input before = in;
          const otg::Result res = gen.update(in, out);
          if (otg::is_error(res)) return scenarios::failure_line(original, std::string("update failed: ") + out.error);
          if (out.new_calculation != (k == 1)) {
            return scenarios::failure_line(
                original, fmt("cycle %.0f: new_calculation = %.0f with the outputs fed back", k, out.new_calculation));
          }
          if (k == 1 && !scenarios::bit_identical(out.trajectory, first)) {
            return scenarios::failure_line(original, "the generator's trajectory differs from calculate's");
          }
          first.at_time(k * dt, p, v, a);
          for (std::size_t d = 0; d < in.dofs(); ++d) {
            if (!close(out.new_position[d], p[d], 1e-9) || !close(out.new_velocity[d], v[d], 1e-9) ||
                !close(out.new_acceleration[d], a[d], 1e-9)) {
              return scenarios::failure_line(original, fmt("cycle %.0f: the output leaves the first trajectory", k));
            }
          }
          if (std::string e = continuity(before, out, in, dt); !e.empty()) return scenarios::failure_line(original, e);
          const bool finished = res == otg::Result::finished;
          // Where the duration is (nearly) a multiple of the cycle, either of the two cycles is right.
          const bool may_finish = k * dt >= first.duration - 1e-9 * std::max(1.0, first.duration);
          const bool must_finish = k * dt >= first.duration + 1e-9 * std::max(1.0, first.duration);
          if (finished && !may_finish)
            return scenarios::failure_line(original, fmt("finished at cycle %.0f of %.0f", k, expected_cycles));
          if (!finished && must_finish) {
            return scenarios::failure_line(
                original, fmt("not finished at cycle %.0f (t=%.17g), duration %.17g", k, k * dt, first.duration));
          }
          out.pass_to_input(in);
          if (finished) break;
        }
        return {};
      },
      0.0);
}

// Memorylessness in the generator's use: recalculating from the fed-back state every cycle
// reproduces the first trajectory to 1e-9 and the finish instant does not drift. "" or the failure.
std::string recalculated_every_cycle(const otg::Input& original) {
  otg::Input in = original;
  otg::Trajectory first(in.dofs()), fresh(in.dofs());
  std::string reason;
  if (otg::is_error(otg::calculate(in, first, &reason))) return scenarios::failure_line(in, reason);
  if (!std::isfinite(first.duration)) return scenarios::failure_line(in, "duration not finite");
  const double dt = cycle_for(first.duration, 200);
  std::vector<double> p(in.dofs()), v(in.dofs()), a(in.dofs());
  // Up to the last cycle before the end: at the end itself the state is the target up to
  // rounding, and a target velocity makes "just past it" a different problem (come back).
  const double end = first.duration - 1e-9 * std::max(1.0, first.duration);
  // The conditioning floor of the finish instant (otg_check.hpp); 1e-9 applies on top.
  const double t_floor = scenarios::recalculation_time_floor(in, first);
  for (long long k = 1; (k - 1) * dt < end; ++k) {
    if (otg::is_error(otg::calculate(in, fresh, &reason))) {
      return scenarios::failure_line(original, fmt("cycle %.0f: ", k) + reason);
    }
    const double elapsed = (k - 1) * dt;
    if (std::abs(fresh.duration + elapsed - first.duration) > 1e-9 * std::max(1.0, first.duration) + t_floor) {
      return scenarios::failure_line(original, fmt("cycle %.0f: remaining duration %.17g + elapsed %.17g != %.17g", k,
                                                   fresh.duration, elapsed, first.duration));
    }
    // Every recalculated trajectory is valid; a DOF that is time-optimal (it sets the duration)
    // follows the first trajectory exactly (its remainder is the unique optimum from there). A
    // faster DOF, slowed down to the synchronized duration, may take another valid path: Step 2
    // picks one of many profiles of that duration and does not promise the same one.
    if (k % 20 == 1) {
      if (std::string e = scenarios::check_trajectory(in, fresh); !e.empty()) {
        return scenarios::failure_line(original, fmt("cycle %.0f: ", k) + e);
      }
    }
    fresh.at_time(dt, in.current_position, in.current_velocity, in.current_acceleration);
    first.at_time(k * dt, p, v, a);
    for (std::size_t d = 0; d < in.dofs(); ++d) {
      if (!in.enabled[d] || !close(first.min_durations[d], first.duration, 1e-9)) continue;
      // What the floor δt of the finish instant moves: p by V·δt, v by A·δt, a by J·δt. Plus
      // the representation of the instant itself: k·dt is known to eps·t, and each cycle's
      // remaining duration adds its own rounding, a random walk of about sqrt(200)·eps·t
      // over the cycles (for motions of years more than the floor: 1e-6 s at 1e8 s).
      const double delta = t_floor + 64 * std::numeric_limits<double>::epsilon() * (k * dt);
      const double V = std::max(in.max_velocity[d], -in.min_velocity_of(d));
      const double A = std::max(in.max_acceleration[d], -in.min_acceleration_of(d));
      const double J = in.max_jerk[d];
      if (std::abs(in.current_position[d] - p[d]) > 1e-9 * std::max(1.0, std::abs(p[d])) + V * delta ||
          std::abs(in.current_velocity[d] - v[d]) > 1e-9 * std::max(1.0, std::abs(v[d])) + A * delta ||
          std::abs(in.current_acceleration[d] - a[d]) > 1e-9 * std::max(1.0, std::abs(a[d])) + J * delta) {
        return scenarios::failure_line(
            original, "DOF " + std::to_string(d) +
                          fmt(": at cycle %.0f the recalculated state (p=%.17g) leaves the first trajectory (p=%.17g)",
                              k, in.current_position[d], p[d]));
      }
    }
  }
  return {};
}

// The recalculation from the state that recalculated_every_cycle(first.input) reaches at cycle k:
// valid, and lasting what is left of the first trajectory.
void expect_remainder_at_cycle(const Solved& first, const Solved& at_cycle, long long k) {
  EXPECT_EQ(scenarios::check_trajectory(at_cycle.input, at_cycle.trajectory), "");
  const double dt = cycle_for(first.trajectory.duration, 200);
  EXPECT_NEAR(at_cycle.trajectory.duration, first.trajectory.duration - static_cast<double>(k - 1) * dt, 1e-9);
}

// A problem (its JSON line) recalculated every cycle, and its state at cycle k (its line)
// recalculated alone: both solved, phase-synchronized or not as given, the every-cycle run clean,
// and the cycle's trajectory the first one's remainder. Returns the cycle's.
Solved expect_recalculated_every_cycle_and_at(const char* problem_line, bool problem_phase, const char* cycle_line,
                                              long long k, bool cycle_phase) {
  const Solved problem = solve_line(problem_line);
  EXPECT_TRUE(problem.ok);
  EXPECT_EQ(problem.trajectory.phase_synchronized, problem_phase);
  if (problem.ok) {
    EXPECT_EQ(recalculated_every_cycle(problem.input), "");
  }
  Solved at_cycle = solve_line(cycle_line);
  EXPECT_TRUE(at_cycle.ok);
  EXPECT_EQ(at_cycle.trajectory.phase_synchronized, cycle_phase);
  if (problem.ok && at_cycle.ok) {
    expect_remainder_at_cycle(problem, at_cycle, k);
  }
  return at_cycle;
}

TEST(OtgGenerator, RecalculationEveryCycleDoesNotDrift) {
  run_problems(
      "recalculate-every-cycle", 12, problem_count(3000),
      [](std::uint64_t i, scenarios::Random& r) -> std::string {
        scenarios::RandomOptions options = scenarios::RandomOptions::all();
        options.p_minimum_duration = 0;  // a minimum duration is relative to each calculation
        options.p_none = 0;              // unsynchronized DOFs that finish early leave their targets
        return recalculated_every_cycle(scenarios::random_problem(family_of(i), r, options));
      },
      0.0);
}

// DOF 0 swings from +vmax (93.3 m/s) out to 5,300 m and back to -vmax at its target over 207 s; the
// other DOFs set the duration until near the end (found by the test above at scale 100, seed 101
// problem 19307). From cycle 130's state, Step 2 slowed DOF 0 down with a member at the UDUD
// family's boundary: its last arc's root, 1e-12 of the arcs' time beyond zero length, clamped to
// it, ended 1.3e-9 m off the target (within the accuracy) with its velocity's error hidden by the
// tail's snap. The states fed back carried that miss, a later remainder 2.3e-9 m of it, and at
// cycle 199 the last arc, beyond what a remainder may miss, gave way to a loop: 346 s instead of
// 2.1 s. A root is now clamped from its rounding only.
TEST(OtgGenerator, SlowedDownDofRecalculatedEveryCycleStaysOnItsTarget) {
  const Solved problem = solve_line(
      R"({"dofs":4,"synchronization":"time","current_position":[1.0403528405374374,-3.4390982323615131,3.5618342164077368,1.6320511385022749],"current_velocity":[93.298171178234369,0,4.0640952082059716,0],"current_acceleration":[0,0,0,-0.78086184057013419],"target_position":[1.9423025164864893,9.9594210490148978,-2.9752841565101487,1.642970020540014],"target_velocity":[-93.298171178234369,-0.067438853924036632,-2.8635452733041196,-0.11023870380787554],"max_velocity":[93.298171178234369,0.067438853924036632,4.0640952082059716,0.18758496139372013],"max_acceleration":[1.4349679963910513,40.020839657634596,63.659593959585173,13.572820336035393],"max_jerk":[0.03421839521963696,0.012626476102229018,0.032467201560780763,0.20575462713292406]})");
  ASSERT_TRUE(problem.ok);
  EXPECT_EQ(recalculated_every_cycle(problem.input), "");

  const Solved at_cycle_130 = solve_line(
      R"({"dofs":4,"synchronization":"time","current_position":[5312.3743643246671,5.4319518078563531,32.411786806675593,-1.0007208747759173],"current_velocity":[-40.310859916899695,0.067438853924036632,-0.14214135926849433,0.037585804981130982],"current_acceleration":[-1.3928163141859022,0,0,0],"target_position":[1.9423025164864893,9.9594210490148978,-2.9752841565101487,1.642970020540014],"target_velocity":[-93.298171178234369,-0.067438853924036632,-2.8635452733041196,-0.11023870380787554],"max_velocity":[93.298171178234369,0.067438853924036632,4.0640952082059716,0.18758496139372013],"max_acceleration":[1.4349679963910513,40.020839657634596,63.659593959585173,13.572820336035393],"max_jerk":[0.03421839521963696,0.012626476102229018,0.032467201560780763,0.20575462713292406]})");
  ASSERT_TRUE(at_cycle_130.ok);
  const otg::Trajectory& t = at_cycle_130.trajectory;
  EXPECT_EQ(scenarios::check_trajectory(at_cycle_130.input, t), "");
  ASSERT_LT(t.min_durations[0], t.duration - 1.0);  // DOF 0 is slowed down (Step 2)
  // To the rounding of the positions it passes (ulp(5312 m) = 9.1e-13 m), not merely within 1e-8.
  EXPECT_NEAR(t.profiles[0].end().position, at_cycle_130.input.target_position[0], 1e-11);
}

// Three DOFs each reverse at their velocity limits over 42 s; DOF 1 is slowed down to its slowest
// members throughout (found by the test above at 100 times its size, seed 101 problem 297740).
// Fed back 0.21 s before the end, DOFs 0 and 2 are on their last arcs, isolated minima 2.7e-13 s
// apart, and DOF 1's slowest member there lasts 4.2e-12 s less: the begin of its blocked interval,
// known only to rounding. Step 2 found no member of the duration itself, and the synchronization
// went to that interval's end, 83 s. DOF 1 now takes its slowest member and cruises the rest.
TEST(OtgGenerator, DofSlowedDownToItsSlowestMembersFinishesWithTheOthers) {
  const Solved problem = solve_line(
      R"({"dofs":3,"synchronization":"time","current_position":[0.83614453200949523,2.0999612647280039,-2.7527634644494685],"current_velocity":[0.50682514075293184,0.24707742609132569,0],"current_acceleration":[-0.0022555680624341684,0,-0.0027329473817537704],"target_position":[0.53353856342663653,2.0999612647280039,-1.8608859968195359],"target_velocity":[-0.50682514075293184,-0.24707742609132569,-0.022775608859631223],"max_velocity":[0.50682514075293184,0.24707742609132569,0.023440464310956956],"max_acceleration":[0.027778642319371289,0.011975183153225545,0.015437980165678716],"max_jerk":[25.115937639959217,0.038620877649870565,0.41001326103340763]})");
  ASSERT_TRUE(problem.ok);
  EXPECT_EQ(recalculated_every_cycle(problem.input), "");

  const Solved last_cycle = solve_line(
      R"({"dofs":3,"synchronization":"time","current_position":[0.63891719430716054,2.1516001647286691,-1.856403767743251],"current_velocity":[-0.5010316797787443,-0.2467956459695145,-0.019837994098820533],"current_acceleration":[-0.027778642319371289,-0.0028193100314257025,-0.015437980165678716],"target_position":[0.53353856342663653,2.0999612647280039,-1.8608859968195359],"target_velocity":[-0.50682514075293184,-0.24707742609132569,-0.022775608859631223],"max_velocity":[0.50682514075293184,0.24707742609132569,0.023440464310956956],"max_acceleration":[0.027778642319371289,0.011975183153225545,0.015437980165678716],"max_jerk":[25.115937639959217,0.038620877649870565,0.41001326103340763]})");
  ASSERT_TRUE(last_cycle.ok);
  const otg::Trajectory& t = last_cycle.trajectory;
  EXPECT_EQ(scenarios::check_trajectory(last_cycle.input, t), "");
  EXPECT_NEAR(t.duration, std::max(t.min_durations[0], t.min_durations[2]), 1e-12);
  ASSERT_EQ(t.blocked_intervals[1].count, 1u);
  EXPECT_GT(t.duration, t.blocked_intervals[1].intervals[0].begin);  // just past it
  EXPECT_NEAR(t.profiles[1].end().position, last_cycle.input.target_position[1], 1e-11);
}

// Tails that end with a small peak at speed: the last two arcs of DOF 4 (below) peak at 6.9e-5 m/s²
// at 22 m/s, where the end position moves 1.6e5 m per m/s of end velocity. Recalculated every cycle
// (found by the test above at 100 times its size, seed 108 problems 13745 and 154022, seed 109
// problem 108806), the velocity change exact in the velocity missed the target by up to 2.9e-8 m
// from the velocity's rounding alone, and the families' member ending on the position sits on their
// boundary: found from some states and not from others, so the minimum moved by 1e-9 s from state to
// state, and DOFs held to isolated minima, or left without a member, took loops (201 s and 212 s
// for the 1 s left; 1,237 s for the 19 s left). The change's arcs now end on the position, their
// velocity off by the state's rounding.
TEST(OtgGenerator, TailsWithASmallPeakAtSpeedRecalculatedEveryCycleEndOnTime) {
  const char* const problems[] = {
      R"({"dofs":6,"synchronization":"time","control_interface":"position","current_position":[1.5417146111151736,1.8947784296363872,-0.72414282188295698,5.423420416367585,1.6918716190701808,-4.8426765277549997],"current_velocity":[-0.038374144629276588,0,0.18268286061045247,-0.19898974397770811,22.29123992288736,2.7451844657394915],"current_acceleration":[-0.0011903606277977943,-1.0085768002958708,0.33765620844267191,-19.548402059290822,0,0.8709817185795472],"target_position":[1.7876222998873914,1.8947784296363872,-0.72344682395722804,2.6016296408119954,1.516965264179474,-35.650350773853404],"target_velocity":[0.023632444881837786,0.10597106091885342,-0.56164601717757223,0.080710327330080989,-22.29123992288736,-1.7668642432482089],"max_velocity":[0.094801323760167214,0.10597106091885342,2.1971858986852686,0.97311805831975906,22.29123992288736,28.823037573838103],"max_acceleration":[0.060708338077683652,8.8769626110888886,0.33765620844267191,20.4129789007041,11.453879354586595,0.8709817185795472],"max_jerk":[0.14556940871446666,6.9678593633965873,2.3021910850933245,8.3506905082960046,0.017695330349694938,1.3704730831247662],"min_velocity":[-0.038374144629276588,-0.16976411121926588,-0.56164601717757223,-0.19898974397770811,-49.934639611359017,-3.6424855839248669],"min_acceleration":[-0.0077274293699254011,-1.0085768002958708,-0.61720707569567113,-3.8270117607717258,-2.7572834535616857,-0.42942582437392252]})",
      R"({"dofs":3,"synchronization":"time","control_interface":"position","current_position":[1.3511965023621335,0.93888707773459679,-2.004146073120475],"current_velocity":[-7.9514223873124044,-0.66651764759240351,16.755111612985878],"current_acceleration":[0,0.010629775527458959,0],"target_position":[13.720018245174497,0.94065781115152858,-2.0323952341030074],"target_velocity":[5.6693764706565224,0,-16.755111612985878],"max_velocity":[5.6693764706565224,20.882762479238263,16.755111612985878],"max_acceleration":[2.2374607997741931,0.062405678023026143,39.563677208541876],"max_jerk":[0.042023920200111718,21.816617226036602,0.011978092840187353],"min_velocity":[-7.9514223873124044,-56.194783352384945,-20.793725624803436],"min_acceleration":[-0.2542233483185482,-0.055916765723848648,-46.809086999946487]})",
      R"({"dofs":4,"synchronization":"time","control_interface":"position","current_position":[0.44789420483184622,-8.9903021635584359,-2.5025593037681664,-2.7495175040322195],"current_velocity":[-14.319173492046456,0,-43.458804229631767,-37.238702706633553],"current_acceleration":[-0.78742057719710434,-0.051861363263719207,-0.033673940386948847,-0.088051475482279457],"target_position":[0.44789420483184622,-8.9903021635584359,-13.051695767238902,-2.7636881481589426],"target_velocity":[0,0.34655594280394342,-43.458804229631767,-20.118138400357459],"max_velocity":[14.319173492046456,0.34655594280394342,43.458804229631767,20.118138400357459],"max_acceleration":[0.78742057719710434,0.092934568225616576,0.13506943071288605,0.095972808362116427],"max_jerk":[0.075956196887289343,13.568077060473055,0.094858648205383242,0.40236085825770729]})",
  };
  for (const char* line : problems) {
    const Solved problem = solve_line(line);
    ASSERT_TRUE(problem.ok);
    EXPECT_EQ(recalculated_every_cycle(problem.input), "") << line;
  }

  // The first problem's state at its last cycle (cycle 199 of 200).
  const Solved first = solve_line(problems[0]);
  const Solved last_cycle = solve_line(
      R"({"dofs":6,"synchronization":"time","control_interface":"position","current_position":[1.7770191298151754,1.8816979098058964,-0.39467981584488582,2.0379650238949885,23.89357932262492,-34.032387765707362],"current_velocity":[0.0025958963300544628,1.447471491355056e-05,-0.034063493099653119,0.75029799804433595,-22.282461144724525,-1.4030160174667499],"current_acceleration":[0,0,-0.40989849331958517,0,-0.017626582106876898,-0.42942582437392252],"target_position":[1.7876222998873914,1.8947784296363872,-0.72344682395722804,2.6016296408119954,1.516965264179474,-35.650350773853404],"target_velocity":[0.023632444881837786,0.10597106091885342,-0.56164601717757223,0.080710327330080989,-22.29123992288736,-1.7668642432482089],"max_velocity":[0.094801323760167214,0.10597106091885342,2.1971858986852686,0.97311805831975906,22.29123992288736,28.823037573838103],"max_acceleration":[0.060708338077683652,8.8769626110888886,0.33765620844267191,20.4129789007041,11.453879354586595,0.8709817185795472],"max_jerk":[0.14556940871446666,6.9678593633965873,2.3021910850933245,8.3506905082960046,0.017695330349694938,1.3704730831247662],"min_velocity":[-0.038374144629276588,-0.16976411121926588,-0.56164601717757223,-0.19898974397770811,-49.934639611359017,-3.6424855839248669],"min_acceleration":[-0.0077274293699254011,-1.0085768002958708,-0.61720707569567113,-3.8270117607717258,-2.7572834535616857,-0.42942582437392252]})");
  ASSERT_TRUE(first.ok && last_cycle.ok);
  expect_remainder_at_cycle(first, last_cycle, 199);
  EXPECT_NEAR(last_cycle.trajectory.profiles[4].end().position, last_cycle.input.target_position[4], 1e-12);
}

// A phase-synchronized line of four DOFs from rest to rest over 309 s, 1,100 m out (found by the
// test above at 100 times its size, seed 109 problem 45661). Recalculated every cycle, 4.6 s
// before the end the displacement left (7 m) is known only to the positions' rounding, 6e-12 of
// itself, so the velocities (1.6 m/s) lie on its direction only to 1e-11 m/s, beyond the 1e-12 of
// themselves that collinearity allowed: time synchronization took 22 ms less than the line. The
// direction's own rounding now counts for the other vectors.
TEST(OtgGenerator, LineFarOutRecalculatedEveryCycleStaysTheLine) {
  const char* problem =
      R"({"dofs":4,"synchronization":"phase","control_interface":"position","current_position":[-48.402330220721296,577.31162881380465,-990.45945254796823,378.24686124543746],"current_velocity":[-0,0,-0,0],"current_acceleration":[-0,0,-0,0],"target_position":[-555.93006884178737,694.12577412035239,-1126.9149954144848,557.38108734691559],"target_velocity":[-0,0,-0,0],"max_velocity":[16.012838512732685,40.239279388457597,747.20663449560061,950.23386477421889],"max_acceleration":[416.64123834711643,249.6163956739436,861.74454464013422,54.121603851608654],"max_jerk":[61.338408778797891,980.91100025303717,542.39480445417644,16.797960657287113],"min_velocity":[-1.6462484820114023,-57.402819101012575,-478.45189899524144,-446.37064751557779],"min_acceleration":[-924.53860817193322,-312.53453583403075,-158.3008916739424,-52.124782835781986]})";
  const char* cycle_198 =
      R"({"dofs":4,"synchronization":"phase","control_interface":"position","current_position":[-548.61414556866623,692.4419187184883,-1124.9480127141539,554.79889891853406],"current_velocity":[-1.6462484820114023,0.3789056139292985,-0.44261567045849054,0.58105089703486246],"current_acceleration":[-0,0,-0,0],"target_position":[-555.93006884178737,694.12577412035239,-1126.9149954144848,557.38108734691559],"target_velocity":[0,0,0,0],"max_velocity":[16.012838512732685,40.239279388457597,747.20663449560061,950.23386477421889],"max_acceleration":[416.64123834711643,249.6163956739436,861.74454464013422,54.121603851608654],"max_jerk":[61.338408778797891,980.91100025303717,542.39480445417644,16.797960657287113],"min_velocity":[-1.6462484820114023,-57.402819101012575,-478.45189899524144,-446.37064751557779],"min_acceleration":[-924.53860817193322,-312.53453583403075,-158.3008916739424,-52.124782835781986]})";
  expect_recalculated_every_cycle_and_at(problem, true, cycle_198, 198, true);
}

// Two DOFs cruising at their target velocities (21 and 25 m/s) with a correction of micrometres,
// phase-synchronized over 9 ms (found by the test above at 100 times its size, seed 113 problem
// 288146). From the state 1 ms in, DOF 1's member continuing the line, whose last plateau at its
// acceleration limit (0.022 m/s²) moves the end 1,145 s per m/s, ended 2.3e-12 m off its target
// from the velocity's rounding and was not taken (OtgClosedForms.MemberEndingOffByItsTailsConditioningIsOnTheTarget):
// the line missed DOF 1's target and time synchronization took 1.7e-8 s longer.
TEST(OtgGenerator, CorrectionAtSpeedRecalculatedEveryCycleStaysTheLine) {
  const Solved problem = solve_line(
      R"({"dofs":2,"synchronization":"phase","control_interface":"position","current_position":[0.48393727121523417,1.7542244019662792],"current_velocity":[21.174845368852303,-25.190036061057114],"current_acceleration":[0,-0],"target_position":[0.67594006432178633,1.5258138894960347],"target_velocity":[21.174845368852303,-25.190036061057114],"max_velocity":[24.473872346197091,42.989696026132599],"max_acceleration":[0.57636070217423074,0.022000602344649109],"max_jerk":[16.969378970938692,18.60870656557557]})");
  ASSERT_TRUE(problem.ok);
  EXPECT_TRUE(problem.trajectory.phase_synchronized);
  EXPECT_EQ(recalculated_every_cycle(problem.input), "");
}

// Two DOFs cruising on a phase-synchronized line of 2,431 s (found by the test above at 100 times its
// size, seed 118 problem 81506). Recalculated every cycle, 96 cycles in, their constant velocities
// lie 1.05e-13 m/s off the direction of the displacement left, which the positions' rounding has
// turned by 2.4e-14: 106 units in the last place of DOF 0's velocity, so not a start off the line by
// its own rounding, and its creep over the 1,276 s left (1.3e-10 m) was refused. Time
// synchronization was 1.06 s faster. The direction's rounding now counts as the start's own.
TEST(OtgGenerator, CruiseOnALineRecalculatedEveryCycleStaysTheLine) {
  const char* problem =
      R"({"dofs":2,"synchronization":"phase","control_interface":"position","current_position":[-0.098041588390246168,2.8405038567356642],"current_velocity":[18.03355214238729,16.086363329621886],"current_acceleration":[-0,-0],"target_position":[-0.15427646808967346,2.7903409881283032],"target_velocity":[17.943231883240518,16.005795480692914],"max_velocity":[32.220787378081674,25.068306683937042],"max_acceleration":[15.453240634173083,0.039586801697842143],"max_jerk":[0.053816826546835603,0.098434130775845396],"min_velocity":[-10.229431314071993,-3.9732556007302309],"min_acceleration":[-3.1335853019512325,-0.043730494328103268]})";
  const char* cycle_96 =
      R"({"dofs":2,"synchronization":"phase","control_interface":"position","current_position":[24.00636209486597,24.342213139030399],"current_velocity":[-4.4542020208420325,-3.9732556007302304],"current_acceleration":[-0,-0],"target_position":[-0.15427646808967346,2.7903409881283032],"target_velocity":[17.943231883240518,16.005795480692914],"max_velocity":[32.220787378081674,25.068306683937042],"max_acceleration":[15.453240634173083,0.039586801697842143],"max_jerk":[0.053816826546835603,0.098434130775845396],"min_velocity":[-10.229431314071993,-3.9732556007302309],"min_acceleration":[-3.1335853019512325,-0.043730494328103268]})";
  expect_recalculated_every_cycle_and_at(problem, true, cycle_96, 96, true);
}

// One DOF at -vmax (-12.6 m/s) with its acceleration pushing beyond it, to be 0.0366 m on at -vmax
// after 2.9 ms (found by the test above at 100 times its size, seed 120 problem 175202): the Variant
// B brake (+J for 1.0 ms, back exactly onto -vmax), then -J, +J and a cruise. Fed back 1 ms in, the
// state is 0.11 µs before the brake's end, 2.9e-9 m/s beyond -vmax (within the tolerance): unbraked,
// its minimum turned back at once, 4.8e-13 s faster, and its acceleration left the first
// trajectory's by 6e-6 m/s² at the next cycle. The brake's continuation is now kept.
TEST(OtgGenerator, BrakeOntoTheVelocityLimitRecalculatedEveryCycleIsContinued) {
  const Solved problem = solve_line(
      R"({"dofs":1,"synchronization":"time","control_interface":"position","current_position":[3.0893724695426004],"current_velocity":[-12.596482173610422],"current_acceleration":[-0.027098383825870126],"target_position":[3.0528148364514451],"target_velocity":[-12.596482173610422],"max_velocity":[12.596482173610422],"max_acceleration":[0.16099629358622045],"max_jerk":[54.190907726194631]})");
  ASSERT_TRUE(problem.ok);
  EXPECT_EQ(recalculated_every_cycle(problem.input), "");

  const Solved cycle_2 = solve_line(
      R"({"dofs":1,"synchronization":"time","control_interface":"position","current_position":[3.0767759828516161],"current_velocity":[-12.596482176540384],"current_acceleration":[0.027092523900324503],"target_position":[3.0528148364514451],"target_velocity":[-12.596482173610422],"max_velocity":[12.596482173610422],"max_acceleration":[0.16099629358622045],"max_jerk":[54.190907726194631]})");
  ASSERT_TRUE(cycle_2.ok);
  expect_remainder_at_cycle(problem, cycle_2, 2);
  // The brake's rest first: +J up to -vmax itself.
  const otg::Profile& rest = cycle_2.trajectory.profiles[0];
  ASSERT_GE(rest.count, 2U);
  EXPECT_GT(rest.segments[0].jerk, 0.0);
  EXPECT_NEAR(rest.segments[0].duration, 1.08e-7, 1e-9);
  EXPECT_EQ(rest.ends[0].velocity, -12.596482173610422);

  // Not a state far beyond the limit, on a Variant B swing: DOF 1 at -vmax with +amax at a jerk of
  // 0.046 m/s³ swings out to 2.5e4 m/s and back onto -vmax over days (found by the test above at 100
  // times its size, seed 135 problem 40946, with the first version of this rule). Fed back 6,950 m/s
  // beyond vmax, its brake is a no-op within the tolerance and the exact one is not; taking the
  // exact brake's profile there left the target by 1.1e-7 m.
  const Solved swing = solve_line(
      R"({"dofs":2,"synchronization":"time","control_interface":"position","current_position":[-7.395339021804379,1.0688423486503367],"current_velocity":[12.83377038951624,-93.35039179574474],"current_acceleration":[4.6117505594590735,48.51063765335759],"target_position":[-7.401732859006266,1.048936108875087],"target_velocity":[-12.83377038951624,-93.35039179574474],"max_velocity":[12.83377038951624,93.35039179574474],"max_acceleration":[4.6117505594590735,48.51063765335759],"max_jerk":[0.09162927825146434,0.045893979078824115]})");
  ASSERT_TRUE(swing.ok);
  EXPECT_EQ(recalculated_every_cycle(swing.input), "");
}

// Two DOFs from Variant B starts, time-synchronized over 310 s (phase requested; not collinear at the
// start), each ending with a last arc (found by the test above at 100 times its size, seed 128
// problem 102272). Last arcs that end together have collinear states, so from 3.1 s before the end
// the line was taken; fed back every cycle, its coordinate's natural velocity lay beyond the target
// velocity (the DOFs' minima 5.1e-12 s apart), and the line reversed: 1.6e-5 s slower than both
// DOFs' own minima. Time synchronization, which is that line already, is taken.
TEST(OtgGenerator, LastArcsRecalculatedEveryCycleAreNotTakenForALine) {
  const char* problem =
      R"({"dofs":2,"synchronization":"phase","control_interface":"position","current_position":[-0.26762481492396184,5.7220614595502095],"current_velocity":[-92.0995080304593,-15.908313129066872],"current_acceleration":[0.1586971673397901,0.23380058111099225],"target_position":[-5.437709836129712,-1.8947656244708844],"target_velocity":[0,0],"max_velocity":[48.692499535617465,1.9528613970555804],"max_acceleration":[1.3426747242174184,0.34151969285142614],"max_jerk":[0.014996414958002099,0.05261149527424175]})";
  const char* cycle_199 =
      R"({"dofs":2,"synchronization":"phase","control_interface":"position","current_position":[-5.5120108101190892,-2.1554336143084827],"current_velocity":[0.071955333791625428,0.25243884717331055],"current_acceleration":[-0.046455829429266127,-0.16297966262787872],"target_position":[-5.437709836129712,-1.8947656244708844],"target_velocity":[0,0],"max_velocity":[48.692499535617465,1.9528613970555804],"max_acceleration":[1.3426747242174184,0.34151969285142614],"max_jerk":[0.014996414958002099,0.052611495274241749]})";
  // at cycle 199 a straight line, as time synchronization gives it
  const Solved at_199 = expect_recalculated_every_cycle_and_at(problem, false, cycle_199, 199, true);
  EXPECT_NEAR(at_199.trajectory.duration,
              std::max(at_199.trajectory.min_durations[0], at_199.trajectory.min_durations[1]), 1e-12);
}

// A 2.8 s phase-synchronized line of four DOFs at 180-660 m, from rest with collinear accelerations
// to collinear target velocities, reversing on the way (found by the test above at 100 times its
// size, seed 147 problem 177088). Fed back every cycle, each DOF's first segment integrates from its
// own state, so their rounding off the line accumulates from cycle to cycle: at cycle 73, where the
// velocities pass zero, they lay 1.7e-12 m/s off the line at 0.065 m/s, beyond 1e-12 of themselves,
// and time synchronization, 0.11 s faster than the line, was taken. The velocities' collinearity is
// now judged to the rounding of the velocities the motion passes.
TEST(OtgGenerator, LineThroughZeroVelocityRecalculatedEveryCycleStaysTheLine) {
  const char* problem =
      R"({"dofs":4,"synchronization":"phase","control_interface":"position","current_position":[644.87557744503761,-546.71789084917737,-632.95427671075436,229.1872852563763],"current_velocity":[-0,0,-0,0],"current_acceleration":[74.612449142712236,-227.83093351168012,29.47398571484181,-263.53016020172907],"target_position":[629.89357363581018,-500.96997675506884,-638.87258352585786,282.10351987074785],"target_velocity":[5.3077993982028406,-16.20749493790613,2.0967278977888495,-18.747075612698339],"max_velocity":[132.53410330820373,82.498827193719137,756.65185960875363,117.96673801327957],"max_acceleration":[964.8698530196865,278.38770890784519,301.71099253239839,401.09593821351592],"max_jerk":[640.8580888080063,895.13477328189515,264.83789140903491,525.64620326243858]})";
  const char* cycle_73 =
      R"({"dofs":4,"synchronization":"phase","control_interface":"position","current_position":[657.37795587365963,-584.89420835700719,-628.01549065774782,185.02905391491223],"current_velocity":[0.06501034299858599,-0.19851066817781282,0.025680887612464565,-0.22961565130851724],"current_acceleration":[-74.48266442865831,227.43463272139968,-29.422717155074221,263.07176234881058],"target_position":[629.89357363581018,-500.96997675506884,-638.87258352585786,282.10351987074785],"target_velocity":[5.3077993982028406,-16.20749493790613,2.0967278977888495,-18.747075612698339],"max_velocity":[132.53410330820373,82.498827193719137,756.65185960875363,117.96673801327957],"max_acceleration":[964.8698530196865,278.38770890784519,301.71099253239839,401.09593821351592],"max_jerk":[640.8580888080063,895.13477328189515,264.83789140903491,525.64620326243858]})";
  expect_recalculated_every_cycle_and_at(problem, true, cycle_73, 73, true);
}

// Runs the generator from `in`; at cycle `switch_cycle` replaces the target (and/or limits) by
// `next`'s; checks continuity every cycle and the new trajectory from the switch state.
std::string run_with_switch(const otg::Input& start, const otg::Input& next, double dt, long long switch_cycle) {
  otg::Input in = start;
  otg::Generator gen(in.dofs(), dt);
  otg::Output out(in.dofs());
  bool switched = false;
  long long cycles_after = 0, expected_after = -1;
  double new_duration = 0;
  // A switch may lead to a motion of hours at a 1 ms cycle: step at most kMaxCyclesAfter cycles of
  // it (continuity, no spurious recalculation); finishing on time is then the feedback test's part.
  constexpr long long kMaxCyclesAfter = 20000;
  for (long long k = 1; k <= switch_cycle || cycles_after <= expected_after + 2; ++k) {
    if (switched && cycles_after >= kMaxCyclesAfter) return {};
    if (k == switch_cycle) {
      otg::Input s = next;
      s.current_position = in.current_position;
      s.current_velocity = in.current_velocity;
      s.current_acceleration = in.current_acceleration;
      // A DOF disabled before the switch keeps its acceleration: over the cycles of days of a slow
      // motion it drifts to 1e15 m and more, and enabled by the switch it would have to come back
      // from there. That is 12 orders beyond the issue's range (positions 1e-3..1e3), where doubles
      // no longer resolve the accuracy asked for; such a switch is not part of the test.
      for (std::size_t d = 0; d < s.dofs(); ++d) {
        if (std::abs(s.current_position[d]) > 1e9 || std::abs(s.current_velocity[d]) > 1e6) return {};
      }
      in = s;
      switched = true;
    }
    const otg::Input before = in;
    const otg::Result res = gen.update(in, out);
    if (otg::is_error(res)) return std::string("update failed: ") + out.error + " at " + scenarios::otg_input_line(in);
    if (switched && cycles_after == 0) {
      if (!out.new_calculation) return "no recalculation at the switch";
      if (std::string e = scenarios::check_trajectory(in, out.trajectory); !e.empty()) {
        return "trajectory from the switch state: " + e + "\n" + scenarios::otg_input_line(in);
      }
      new_duration = out.trajectory.duration;
      expected_after = std::max(1LL, static_cast<long long>(std::ceil(new_duration / dt - 1e-9)));
    } else if (k > 1 && out.new_calculation) {
      return fmt("recalculation at cycle %.0f without a change of input", k);
    }
    if (std::string e = continuity(before, out, in, dt); !e.empty()) {
      return fmt("cycle %.0f (switch at %.0f): ", k, switch_cycle) + e;
    }
    out.pass_to_input(in);
    if (switched) ++cycles_after;
    if (res == otg::Result::finished && (switched || switch_cycle > 1e9)) {
      if (switched && std::abs(cycles_after - expected_after) > 1) {
        return fmt("finished %.0f cycles after the switch, the new duration %.17g needs %.0f", cycles_after,
                   new_duration, expected_after);
      }
      return {};
    }
    if (res == otg::Result::finished && !switched && k < switch_cycle) {
      // Finished before the switch: keep cycling at the target (a standstill or constant velocity).
    }
  }
  return fmt("did not finish %.0f cycles after the switch (new duration %.17g)", cycles_after, new_duration);
}

// Runs `a` through the generator at a cycle giving about 300 cycles, switching to `b` (targets
// and/or limits) at a random cycle; "" or the failure with both problems.
std::string switch_at_random_cycle(const otg::Input& a, const otg::Input& b, scenarios::Random& r, const char* what,
                                   const char* next_label) {
  otg::Trajectory t(a.dofs());
  std::string reason;
  if (otg::is_error(otg::calculate(a, t, &reason))) return scenarios::failure_line(a, reason);
  if (!std::isfinite(t.duration)) return scenarios::failure_line(a, "duration not finite");
  const double dt = cycle_for(t.duration, 300);
  const long long at = 1 + static_cast<long long>(r.uniform() * std::max(1.0, t.duration / dt));
  const std::string e = run_with_switch(a, b, dt, at);
  if (e.empty()) return {};
  return scenarios::failure_line(a, std::string(what) + fmt(" at cycle %.0f, dt %.17g: ", at, dt) + e + "\n" +
                                        next_label + " " + scenarios::otg_input_line(b));
}

TEST(OtgGenerator, TargetSwitchMidMotion) {
  run_problems(
      "target-switch", 13, problem_count(3000),
      [](std::uint64_t i, scenarios::Random& r) -> std::string {
        scenarios::RandomOptions options = scenarios::RandomOptions::all();
        options.p_minimum_duration = 0;
        const Family f = family_of(i);
        otg::Input a = scenarios::random_problem(f, r, options);
        options.dofs = a.dofs();
        otg::Input b = scenarios::random_problem(f, r, options);
        // Keep a's limits: only the target, the synchronization and the interface switch.
        b.max_velocity = a.max_velocity, b.max_acceleration = a.max_acceleration, b.max_jerk = a.max_jerk;
        b.min_velocity = a.min_velocity, b.min_acceleration = a.min_acceleration;
        for (std::size_t d = 0; d < b.dofs(); ++d) {
          b.target_velocity[d] = std::clamp(b.target_velocity[d], b.min_velocity_of(d), b.max_velocity[d]);
        }
        return switch_at_random_cycle(a, b, r, "switch", "switch to");
      },
      0.0);
}

TEST(OtgGenerator, LimitChangeMidMotion) {
  run_problems(
      "limit-change", 14, problem_count(3000),
      [](std::uint64_t i, scenarios::Random& r) -> std::string {
        scenarios::RandomOptions options = scenarios::RandomOptions::all();
        options.p_minimum_duration = 0;
        otg::Input a = scenarios::random_problem(family_of(i), r, options);
        otg::Input b = a;
        // New limits, often below the current velocity or acceleration (Variant B from the switch on).
        for (std::size_t d = 0; d < b.dofs(); ++d) {
          b.max_velocity[d] *= r.uniform(0.2, 2.0);
          b.max_acceleration[d] *= r.uniform(0.2, 2.0);
          b.max_jerk[d] *= r.uniform(0.2, 2.0);
          if (b.min_velocity) (*b.min_velocity)[d] *= r.uniform(0.2, 2.0);
          if (b.min_acceleration) (*b.min_acceleration)[d] *= r.uniform(0.2, 2.0);
          b.target_velocity[d] = std::clamp(b.target_velocity[d], b.min_velocity_of(d), b.max_velocity[d]);
        }
        return switch_at_random_cycle(a, b, r, "limit change", "new limits");
      },
      0.0);
}

}  // namespace
