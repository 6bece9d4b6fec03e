#pragma once
// Vector helpers of the milestone velocities (velocities.cpp: the heuristic; parameterize.cpp: the
// optimization), in configuration space (m and rad mixed).
#include <cmath>
#include <cstddef>
#include <vector>

namespace reflexplan::planner::detail {

inline double norm(const std::vector<double>& x) {
  double s = 0.0;
  for (double v : x) s += v * v;
  return std::sqrt(s);
}

/// The unit directions of the edges into and out of interior vertex i of `positions`, into `din`
/// and `dout` (resized), and the edges' lengths into `lengths` when given. False, leaving the
/// directions unnormalized, when either edge is shorter than 1e-12.
inline bool unit_edge_directions(const std::vector<std::vector<double>>& positions, std::size_t i,
                                 std::vector<double>& din, std::vector<double>& dout, double* lengths = nullptr) {
  const std::size_t dofs = positions[i].size();
  din.resize(dofs);
  dout.resize(dofs);
  for (std::size_t j = 0; j < dofs; ++j) {
    din[j] = positions[i][j] - positions[i - 1][j];
    dout[j] = positions[i + 1][j] - positions[i][j];
  }
  const double lin = norm(din), lout = norm(dout);
  if (lengths) lengths[0] = lin, lengths[1] = lout;
  if (lin < 1e-12 || lout < 1e-12) return false;
  for (std::size_t j = 0; j < dofs; ++j) {
    din[j] /= lin;
    dout[j] /= lout;
  }
  return true;
}

}  // namespace reflexplan::planner::detail
