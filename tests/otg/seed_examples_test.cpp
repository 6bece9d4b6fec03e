// The seed's worked examples (Kröger, On-Line Trajectory Generation in Robotic Systems), each to
// ±3 ms. The book's values are in mm (or normalized); here they are converted to m (÷1000), which
// leaves every time unchanged.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "reflexplan/otg/calculator.hpp"
#include "reflexplan/otg/generator.hpp"
#include "reflexplan/scenarios/otg_check.hpp"
#include "reflexplan/scenarios/otg_json.hpp"

namespace {

using namespace reflexplan;
constexpr double kMs3 = 0.003;  // ±3 ms

// Constant-jerk pieces with consecutive equal jerks merged.
std::vector<otg::Segment> merged(const otg::Profile& p) {
  std::vector<otg::Segment> out;
  for (std::size_t k = 0; k < p.count; ++k) {
    if (!out.empty() && out.back().jerk == p.segments[k].jerk) {
      out.back().duration += p.segments[k].duration;
    } else {
      out.push_back(p.segments[k]);
    }
  }
  return out;
}

// Times within the profile where the state satisfies `pred` over an interval of positive length
// (checked at the midpoint of each segment).
template <typename Pred>
double time_where(const otg::Profile& p, Pred pred) {
  double total = 0, t = 0;
  for (std::size_t k = 0; k < p.count; ++k) {
    const otg::State mid = p.at_time(t + p.segments[k].duration / 2);
    if (pred(mid, p.segments[k].jerk)) total += p.segments[k].duration;
    t += p.segments[k].duration;
  }
  return total;
}

// Eqn (4.41): one DOF, t_min = 5.795 s with the PosTriNegTri profile; the solution of eqn (4.45):
// 2t = 1.109 s (a_peak1 = 511.155 mm/s²), 3t = 2.686 s (a = 0, v = 435.764 mm/s, p = -227.969 mm),
// 4t = 4.240 s (a_peak2 = -503.603 mm/s²).
TEST(OtgSeedExamples, Eqn4_41_PosTriNegTri) {
  otg::Input in(1);
  in.current_position = {-0.499};
  in.current_velocity = {-0.335};
  in.current_acceleration = {0.152};
  in.max_acceleration = {0.972};
  in.target_position = {-0.090};
  in.target_velocity = {-0.347};
  in.max_velocity = {0.985};
  in.max_jerk = {0.324};
  const otg::Trajectory t = otg::calculate(in);
  EXPECT_EQ(scenarios::check_trajectory(in, t), "");
  EXPECT_NEAR(t.min_durations[0], 5.795, kMs3);
  EXPECT_NEAR(t.duration, 5.795, kMs3);
  // PosTriNegTri: jerk +J, -J, +J (the middle piece runs through a = 0 to the negative peak).
  const std::vector<otg::Segment> m = merged(t.profiles[0]);
  ASSERT_EQ(m.size(), 3u) << "expected the PosTriNegTri profile (+J, -J, +J)";
  EXPECT_NEAR(m[0].jerk, 0.324, 1e-12);
  EXPECT_NEAR(m[1].jerk, -0.324, 1e-12);
  EXPECT_NEAR(m[2].jerk, 0.324, 1e-12);
  EXPECT_NEAR(m[0].duration, 1.109, kMs3);
  EXPECT_NEAR(m[0].duration + m[1].duration, 4.240, kMs3);
  const otg::State peak1 = t.profiles[0].at_time(m[0].duration);
  EXPECT_NEAR(peak1.acceleration, 0.511155, 0.324 * kMs3);
  const otg::State peak2 = t.profiles[0].at_time(m[0].duration + m[1].duration);
  EXPECT_NEAR(peak2.acceleration, -0.503603, 0.324 * kMs3);
  const otg::State zero = t.profiles[0].at_time(2.686);
  EXPECT_NEAR(zero.acceleration, 0.0, 0.324 * kMs3);
  EXPECT_NEAR(zero.velocity, 0.435764, 0.001);
  EXPECT_NEAR(zero.position, -0.227969, 0.002);
  // Eqn (4.45): 2v = 32.555 mm/s, 4v = 44.382 mm/s, 2p = -703.408 mm, 4p = 246.573 mm.
  EXPECT_NEAR(peak1.velocity, 0.032555, 0.001);
  EXPECT_NEAR(peak2.velocity, 0.044382, 0.001);
  EXPECT_NEAR(peak1.position, -0.703408, 0.002);
  EXPECT_NEAR(peak2.position, 0.246573, 0.002);
}

// Eqn (4.49): Variant B start, |A0| beyond A_max and a velocity that will unavoidably leave its
// limit; brought back inside first, then the PosTrapZeroNegTrap profile (a at +A_max, a cruise at
// +V_max, a at -A_max).
TEST(OtgSeedExamples, Eqn4_49_VariantB) {
  otg::Input in(1);
  in.current_position = {-0.100};
  in.current_velocity = {-0.270};
  in.current_acceleration = {-0.450};
  in.max_acceleration = {0.300};
  in.target_position = {0.300};
  in.target_velocity = {-0.100};
  in.max_velocity = {0.300};
  in.max_jerk = {0.900};
  const otg::Trajectory t = otg::calculate(in);
  EXPECT_EQ(scenarios::check_trajectory(in, t), "");
  const otg::Profile& p = t.profiles[0];
  ASSERT_GT(p.count, 0u);
  EXPECT_NEAR(p.segments[0].jerk, 0.9, 1e-12) << "the acceleration must return at full jerk";
  const double at_plus_amax =
      time_where(p, [](const otg::State& s, double j) { return j == 0 && std::abs(s.acceleration - 0.3) < 1e-9; });
  const double cruise = time_where(p, [](const otg::State& s, double j) {
    return j == 0 && std::abs(s.acceleration) < 1e-9 && std::abs(s.velocity - 0.3) < 1e-9;
  });
  const double at_minus_amax =
      time_where(p, [](const otg::State& s, double j) { return j == 0 && std::abs(s.acceleration + 0.3) < 1e-9; });
  EXPECT_GT(at_plus_amax, 0.0) << "PosTrap: a plateau at +A_max";
  EXPECT_GT(cruise, 0.0) << "Zero: a cruise at +V_max";
  EXPECT_GT(at_minus_amax, 0.0) << "NegTrap: a plateau at -A_max";
  // The velocity first overshoots -V_max (unavoidably: -270 - 450²/(2·900) = -382.5 mm/s).
  const otg::PositionExtrema e = t.position_extrema(0);
  EXPECT_LT(e.min, -0.1);
  EXPECT_NEAR(p.at_time(0.5).velocity, -0.3825, 1e-9);
}

// Eqn (5.6), Type II (acceleration-limited; here with a jerk limit 5000 times A_max/s): t_min =
// 2.820 s and the inoperative interval [4.950 s, 10.050 s].
TEST(OtgSeedExamples, Eqn5_6_BlockedInterval) {
  otg::Input in(1);
  in.current_position = {0.050};
  in.current_velocity = {0.080};
  in.target_position = {0.300};
  in.target_velocity = {0.070};
  in.max_velocity = {0.200};
  in.max_acceleration = {0.020};
  in.max_jerk = {100.0};
  const otg::Trajectory t = otg::calculate(in);
  EXPECT_EQ(scenarios::check_trajectory(in, t), "");
  EXPECT_NEAR(t.min_durations[0], 2.820, kMs3);
  ASSERT_GE(t.blocked_intervals[0].count, 1u);
  EXPECT_NEAR(t.blocked_intervals[0].intervals[0].begin, 4.950, kMs3);
  EXPECT_NEAR(t.blocked_intervals[0].intervals[0].end, 10.050, kMs3);

  // Synchronization: a duration inside the interval is moved to its end, one before it is kept.
  for (const auto& [asked, expected] : {std::pair{4.0, 4.0}, std::pair{7.0, 10.050}, std::pair{12.0, 12.0}}) {
    otg::Input slow = in;
    slow.minimum_duration = asked;
    const otg::Trajectory s = otg::calculate(slow);
    EXPECT_EQ(scenarios::check_trajectory(slow, s), "") << "minimum_duration " << asked;
    EXPECT_NEAR(s.duration, expected, kMs3) << "minimum_duration " << asked;
  }
  // With a second DOF that needs 7 s, t_sync = 10.05 s.
  otg::Input two(2);
  two.current_position = {0.050, 0.0};
  two.current_velocity = {0.080, 0.0};
  two.target_position = {0.300, 0.7};
  two.target_velocity = {0.070, 0.0};
  two.max_velocity = {0.200, 0.1};
  two.max_acceleration = {0.020, 100.0};
  two.max_jerk = {100.0, 1e3};
  const otg::Trajectory s = otg::calculate(two);
  EXPECT_EQ(scenarios::check_trajectory(two, s), "");
  EXPECT_GT(s.min_durations[1], 7.0);
  EXPECT_LT(s.min_durations[1], 7.1);
  EXPECT_NEAR(s.duration, 10.050, kMs3);
}

// Eqn (8.1): 4 DOFs from an arbitrary state; t_sync = 5340 ms set by DOF 3 (index 2), which
// reaches its maximum velocity; its profile NegTrapZeroPosTri (eqn 8.2).
TEST(OtgSeedExamples, Eqn8_1_FourDofs) {
  otg::Input in(4);
  in.current_position = {0.1, -0.2, 0.4, -0.8};
  in.current_velocity = {0.3, -0.2, -0.05, 0.2};
  in.current_acceleration = {-0.35, -0.3, -0.05, 0.35};
  in.target_position = {-0.8, -0.5, -0.3, -0.4};
  in.target_velocity = {-0.05, -0.05, -0.1, -0.4};
  in.max_velocity = {0.8, 0.75, 0.15, 0.6};
  in.max_acceleration = {0.4, 0.4, 0.1, 0.3};
  in.max_jerk = {0.2, 0.4, 0.1, 0.6};
  const otg::Trajectory t = otg::calculate(in);
  EXPECT_EQ(scenarios::check_trajectory(in, t), "");
  EXPECT_NEAR(t.duration, 5.340, kMs3);
  EXPECT_EQ(t.min_durations[2], t.duration);
  for (std::size_t i : {0u, 1u, 3u}) EXPECT_LT(t.min_durations[i], t.duration);
  const otg::Profile& p = t.profiles[2];
  EXPECT_GT(
      time_where(p, [](const otg::State& s, double j) { return j == 0 && std::abs(s.acceleration + 0.1) < 1e-9; }), 0.0)
      << "NegTrap: a plateau at -A_max";
  EXPECT_GT(time_where(p,
                       [](const otg::State& s, double j) {
                         return j == 0 && std::abs(s.acceleration) < 1e-9 && std::abs(s.velocity + 0.15) < 1e-9;
                       }),
            0.0)
      << "Zero: a cruise at -V_max";
  const std::vector<otg::Segment> m = merged(p);
  ASSERT_GE(m.size(), 2u);
  EXPECT_GT(m[m.size() - 2].jerk, 0.0);
  EXPECT_LT(m.back().jerk, 0.0);
  // PosTri at the end: the last acceleration peak stays below A_max.
  const otg::State last_peak = p.at_time(t.duration - m.back().duration);
  EXPECT_GT(last_peak.acceleration, 0.0);
  EXPECT_LT(last_peak.acceleration, 0.1 - 1e-6);

  // The shipped scenario file holds the same problem.
  std::ifstream f(REFLEXPLAN_SOURCE_DIR "/scenarios/otg/seed-8.1.jsonl");
  std::string line;
  ASSERT_TRUE(std::getline(f, line));
  const scenarios::OtgParse parsed = scenarios::parse_otg_input(line);
  ASSERT_TRUE(parsed.ok) << parsed.error;
  EXPECT_TRUE(parsed.input == in);
}

struct SwitchRun {
  std::vector<double> finish_times;            // s, when each target was reached
  std::vector<std::vector<double>> positions;  // per cycle
  std::vector<double> sync_minus_dof0;         // duration - min_durations[0] per calculation
  double position0_at_first_switch = 0;
  std::string failure;
};

// Runs the generator (1 ms) from `in`: switches to `targets[k]` at `switch_times[k]` (s; < 0: when
// the previous target is reached); records when each target is reached.
SwitchRun run_switches(otg::Input in, const std::vector<otg::Input>& targets, const std::vector<double>& switch_times) {
  SwitchRun r;
  const double dt = 0.001;
  otg::Generator gen(in.dofs(), dt);
  otg::Output out(in.dofs());
  std::size_t next = 0;
  bool finished = false;
  for (long long k = 0; k < 20000; ++k) {
    const double t = k * dt;
    if (next < targets.size() &&
        ((switch_times[next] < 0 && finished) || (switch_times[next] >= 0 && t >= switch_times[next] - dt / 2))) {
      otg::Input s = targets[next];
      s.current_position = in.current_position;
      s.current_velocity = in.current_velocity;
      s.current_acceleration = in.current_acceleration;
      if (next == 0) r.position0_at_first_switch = in.current_position[0];
      in = s;
      ++next;
      finished = false;
    }
    const otg::Input before = in;
    const otg::Result res = gen.update(in, out);
    if (otg::is_error(res)) {
      r.failure = out.error;
      return r;
    }
    if (out.new_calculation) {
      if (std::string e = scenarios::check_trajectory(in, out.trajectory); !e.empty()) r.failure += e + "; ";
      r.sync_minus_dof0.push_back(out.trajectory.duration - out.trajectory.min_durations[0]);
    }
    for (std::size_t i = 0; i < in.dofs(); ++i) {
      if (std::abs(out.new_acceleration[i] - before.current_acceleration[i]) > in.max_jerk[i] * dt * (1 + 1e-9)) {
        r.failure += "acceleration jump at t=" + std::to_string(t) + "; ";
      }
    }
    r.positions.push_back(out.new_position);
    out.pass_to_input(in);
    if (res == otg::Result::finished && !finished) {
      finished = true;
      r.finish_times.push_back(t + dt);  // the cycle instant of the new state
      if (next == targets.size()) break;
    }
  }
  return r;
}

// Eqn (8.3): 2 DOFs, 4518 ms without the sensor event; with it at 1674 ms (DOF 1 at 300 mm), the
// target (800, 600) mm with velocity (100, 100) mm/s is reached at 3879 ms, then (800, 850) mm at
// rest at 6 s.
TEST(OtgSeedExamples, Eqn8_3_SensorEvent) {
  otg::Input in(2);
  in.current_position = {0.100, 0.200};
  in.target_position = {0.800, 0.850};
  in.max_velocity = {0.300, 0.200};
  in.max_acceleration = {0.200, 0.300};
  in.max_jerk = {0.400, 0.500};
  const otg::Trajectory t = otg::calculate(in);
  EXPECT_EQ(scenarios::check_trajectory(in, t), "");
  EXPECT_NEAR(t.duration, 4.518, kMs3);

  otg::Input evade = in;
  evade.target_position = {0.800, 0.600};
  evade.target_velocity = {0.100, 0.100};
  otg::Input back = in;
  const SwitchRun r = run_switches(in, {evade, back}, {1.674, -1.0});
  EXPECT_EQ(r.failure, "");
  EXPECT_NEAR(r.position0_at_first_switch, 0.300, 0.300 * kMs3);
  ASSERT_EQ(r.finish_times.size(), 2u);
  EXPECT_NEAR(r.finish_times[0], 3.879, kMs3);
  EXPECT_NEAR(r.finish_times[1], 6.000, kMs3);
}

// Eqns (8.4)-(8.6): time vs phase synchronization with a switch at 1000 ms (new target with
// velocity and new limits), reached at 3873 ms, then the original target reached at 6756 ms. DOF 1
// (index 0) determines t_sync throughout, so its progression is the same in both; the phase-
// synchronized path is a straight line, the time-synchronized one is not.
TEST(OtgSeedExamples, Eqn8_4_to_8_6_TimeVersusPhase) {
  otg::Input in(2);
  in.current_position = {0.100, 0.100};
  in.target_position = {0.700, 0.300};
  in.max_velocity = {0.200, 0.200};
  in.max_acceleration = {0.300, 0.300};
  in.max_jerk = {0.400, 0.400};
  otg::Input sensor = in;
  sensor.target_position = {0.550, 0.250};
  sensor.target_velocity = {-0.150, -0.050};
  sensor.max_velocity = {0.300, 0.300};
  sensor.max_acceleration = {0.400, 0.400};
  sensor.max_jerk = {0.500, 0.500};
  otg::Input back = sensor;
  back.target_position = {0.700, 0.300};
  back.target_velocity = {0.0, 0.0};

  SwitchRun runs[2];
  for (int mode = 0; mode < 2; ++mode) {
    const auto sync = mode == 0 ? otg::Synchronization::time : otg::Synchronization::phase;
    otg::Input a = in, b = sensor, c = back;
    a.synchronization = b.synchronization = c.synchronization = sync;
    runs[mode] = run_switches(a, {b, c}, {1.0, -1.0});
    const SwitchRun& r = runs[mode];
    SCOPED_TRACE(otg::to_string(sync));
    EXPECT_EQ(r.failure, "");
    ASSERT_EQ(r.finish_times.size(), 2u);
    EXPECT_NEAR(r.finish_times[0], 3.873, kMs3);
    EXPECT_NEAR(r.finish_times[1], 6.756, kMs3);
    ASSERT_EQ(r.sync_minus_dof0.size(), 3u);
    for (double d : r.sync_minus_dof0) EXPECT_NEAR(d, 0.0, 1e-9) << "DOF 1 (index 0) sets t_sync";
  }
  ASSERT_EQ(runs[0].positions.size(), runs[1].positions.size());
  double deviation_time = 0, deviation_phase = 0;
  for (std::size_t k = 0; k < runs[0].positions.size(); ++k) {
    EXPECT_NEAR(runs[0].positions[k][0], runs[1].positions[k][0], 1e-9) << "DOF 0 differs at cycle " << k;
    // Distance from the line through (0.1, 0.1) along (3, 1).
    auto off = [](const std::vector<double>& p) {
      return std::abs((p[0] - 0.1) * 1 - (p[1] - 0.1) * 3) / std::sqrt(10.0);
    };
    deviation_time = std::max(deviation_time, off(runs[0].positions[k]));
    deviation_phase = std::max(deviation_phase, off(runs[1].positions[k]));
  }
  EXPECT_LT(deviation_phase, 1e-9) << "the phase-synchronized path must be straight";
  EXPECT_GT(deviation_time, 1e-3) << "the time-synchronized path is not straight (Fig. 8.6)";
}

}  // namespace
