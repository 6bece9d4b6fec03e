#pragma once
/// @file
/// Sampled OTG motions and their output: CSV (t, p, v, a, j per DOF) and an SVG figure with
/// position, velocity, acceleration and jerk panels over time, one line per DOF, limits dashed
/// (like the figures of the seed's chapter 8). SI units (s, m or rad and their derivatives).

#include <iosfwd>
#include <string>
#include <vector>

#include "reflexplan/otg/input.hpp"
#include "reflexplan/otg/trajectory.hpp"

namespace reflexplan::scenarios {

/// A motion sampled at increasing times, with the limits in force at each sample.
struct Samples {
  explicit Samples(std::size_t dofs = 0);

  std::size_t dofs() const { return position.size(); }
  std::size_t size() const { return time.size(); }

  /// Appends one sample: time (s) and per DOF p, v, a, j (arrays of dofs() entries); the limits
  /// are taken from `limits`.
  void add(double t, const double* p, const double* v, const double* a, const double* j, const otg::Input& limits);

  std::vector<double> time;                                                 ///< s
  std::vector<std::vector<double>> position, velocity, acceleration, jerk;  ///< [dof][sample]
  std::vector<std::vector<double>> max_velocity, min_velocity, max_acceleration, min_acceleration, max_jerk;
  std::vector<double> events;  ///< instants (s) of target switches, drawn as vertical lines
};

/// Samples `trajectory` every `dt` seconds from 0 to its duration (the end included exactly).
Samples sample_trajectory(const otg::Trajectory& trajectory, const otg::Input& input, double dt);

/// Header "t,p0,v0,a0,j0,p1,..." then one row per sample, full precision.
void write_csv(std::ostream& out, const Samples& samples);

struct PlotOptions {
  std::string title;
  /// Legend label per DOF (e.g. joint names); empty: "DOF i".
  std::vector<std::string> labels;
  double width = 960;         ///< px
  double panel_height = 200;  ///< px per panel
};

/// Four stacked panels (position, velocity, acceleration, jerk) sharing the time axis.
void write_svg(std::ostream& out, const Samples& samples, const PlotOptions& options = {});

}  // namespace reflexplan::scenarios
