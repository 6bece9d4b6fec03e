// `reflexplan otg`: JSON-lines OTG problems in, result lines out; CSV / SVG of a single problem,
// optionally with target switches run through the per-cycle generator.
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "reflexplan/otg/calculator.hpp"
#include "reflexplan/otg/generator.hpp"
#include "reflexplan/scenarios/otg_json.hpp"
#include "reflexplan/scenarios/otg_plot.hpp"

namespace reflexplan::cli {

namespace {

using namespace reflexplan::scenarios;

struct Switch {
  bool when_reached = false;
  double at = 0.0;  // s
  std::string overrides;
};

bool blank(const std::string& line) {
  for (char c : line) {
    if (c == '#') return true;
    if (!std::isspace(static_cast<unsigned char>(c))) return false;
  }
  return true;
}

// Runs the generator from `input`, applying the switches; fills `samples` (every cycle) and a JSON
// summary per switch. Returns false (with `error`) when a switch line is invalid or update fails.
bool simulate(const otg::Input& input, const std::vector<Switch>& switches, double cycle, Samples& samples,
              nlohmann::json& summary, std::string& error) {
  const std::size_t n = input.dofs();
  otg::Generator generator(n, cycle);
  otg::Output out(n);
  otg::Input current = input;
  otg::Trajectory first = otg::calculate(input);
  std::vector<double> j0(n);
  {
    std::vector<double> p(n), v(n), a(n);
    first.at_time(0.0, p.data(), v.data(), a.data(), j0.data());
  }
  samples.add(0.0, current.current_position.data(), current.current_velocity.data(),
              current.current_acceleration.data(), j0.data(), current);
  std::size_t next = 0;
  long long cycles = 0;
  double segment_start = 0.0;
  bool finished = false;
  nlohmann::json parts = nlohmann::json::array();
  const long long max_cycles = static_cast<long long>(1e8);
  for (; cycles < max_cycles; ++cycles) {
    const double t = static_cast<double>(cycles) * cycle;
    if (next < switches.size() &&
        ((switches[next].when_reached && finished) ||
         (!switches[next].when_reached && t >= switches[next].at - 0.5 * cycle))) {
      OtgParse p = apply_otg_overrides(switches[next].overrides, current);
      if (!p.ok) {
        error = "--switch-target " + std::to_string(next) + ": " + p.error;
        return false;
      }
      parts.push_back({{"from", segment_start}, {"until", t}});
      segment_start = t;
      current = std::move(p.input);
      samples.events.push_back(t);
      ++next;
      finished = false;
    }
    if (finished && next == switches.size()) break;
    const otg::Result r = generator.update(current, out);
    if (otg::is_error(r)) {
      error = std::string("update at t=") + std::to_string(t) + " s: " + otg::to_string(r) + ": " + out.error;
      return false;
    }
    if (out.new_calculation) {
      parts.push_back({{"recalculated_at", t}, {"duration", out.trajectory.duration}});
    }
    samples.add(t + cycle, out.new_position.data(), out.new_velocity.data(), out.new_acceleration.data(),
                out.new_jerk.data(), current);
    out.pass_to_input(current);
    finished = r == otg::Result::finished;
  }
  summary["cycle"] = cycle;
  summary["calculations"] = parts;
  summary["finished_at"] = static_cast<double>(cycles) * cycle;
  return true;
}

}  // namespace

int run_otg(const OtgArgs& args) {
  std::ifstream file;
  if (!args.file.empty() && args.file != "-") {
    file.open(args.file);
    if (!file) {
      std::cerr << "reflexplan otg: cannot open " << args.file << '\n';
      return 2;
    }
  }
  std::istream& in = file.is_open() ? static_cast<std::istream&>(file) : std::cin;
  if (args.switch_at.size() != args.switch_target.size()) {
    std::cerr << "reflexplan otg: --switch-at and --switch-target must be given in pairs\n";
    return 2;
  }
  std::vector<Switch> switches;
  for (std::size_t k = 0; k < args.switch_at.size(); ++k) {
    Switch s;
    s.overrides = args.switch_target[k];
    if (args.switch_at[k] == "reached") {
      s.when_reached = true;
    } else {
      try {
        std::size_t used = 0;
        s.at = std::stod(args.switch_at[k], &used);
        if (used != args.switch_at[k].size() || !(s.at >= 0)) throw std::invalid_argument("");
      } catch (const std::exception&) {
        std::cerr << "reflexplan otg: --switch-at " << args.switch_at[k] << ": expected seconds or 'reached'\n";
        return 2;
      }
    }
    switches.push_back(std::move(s));
  }
  const bool sampling = !args.csv.empty() || !args.plot.empty();

  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    if (!blank(line)) lines.push_back(std::move(line));
  }
  if ((sampling || !switches.empty()) && lines.size() != 1) {
    std::cerr << "reflexplan otg: --csv, --plot and --switch-* need exactly one problem, got " << lines.size() << '\n';
    return 2;
  }

  bool all_ok = true;
  for (const std::string& line : lines) {
    OtgParse p = parse_otg_input(line);
    if (!p.ok) {
      std::cout << otg_error_line("error_invalid_input", p.error) << '\n';
      all_ok = false;
      continue;
    }
    otg::Trajectory traj(p.input.dofs());
    std::string reason;
    const auto t0 = std::chrono::steady_clock::now();
    const otg::Result r = otg::calculate(p.input, traj, &reason);
    const auto t1 = std::chrono::steady_clock::now();
    std::optional<double> calc_us;
    if (args.time) calc_us = std::chrono::duration<double, std::micro>(t1 - t0).count();
    if (otg::is_error(r)) all_ok = false;
    std::string result = otg_result_line(r, traj, reason, calc_us);

    if ((sampling || !switches.empty()) && !otg::is_error(r)) {
      const double dt = args.sample_dt > 0 ? args.sample_dt : 0.001;
      Samples samples(p.input.dofs());
      if (switches.empty()) {
        samples = sample_trajectory(traj, p.input, dt);
      } else {
        nlohmann::json summary;
        std::string error;
        if (!simulate(p.input, switches, dt, samples, summary, error)) {
          std::cerr << "reflexplan otg: " << error << '\n';
          all_ok = false;
        }
        nlohmann::json j = nlohmann::json::parse(result);
        j["simulation"] = summary;
        result = j.dump();
      }
      if (!args.csv.empty()) {
        std::ofstream csv(args.csv);
        if (!csv) {
          std::cerr << "reflexplan otg: cannot write " << args.csv << '\n';
          return 2;
        }
        write_csv(csv, samples);
      }
      if (!args.plot.empty()) {
        std::ofstream svg(args.plot);
        if (!svg) {
          std::cerr << "reflexplan otg: cannot write " << args.plot << '\n';
          return 2;
        }
        PlotOptions options;
        char title[160];
        std::snprintf(title, sizeof title, "%s: %zu DOF, %s synchronization, duration %.4f s",
                      args.file.empty() ? "stdin" : args.file.c_str(), p.input.dofs(),
                      otg::to_string(p.input.synchronization), traj.duration);
        options.title = title;
        write_svg(svg, samples, options);
      }
    }
    std::cout << result << '\n';
  }
  return all_ok ? 0 : 1;
}

}  // namespace reflexplan::cli
