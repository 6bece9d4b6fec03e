#include "reflexplan/scenarios/otg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>

namespace reflexplan::scenarios {

Samples::Samples(std::size_t dofs)
    : position(dofs),
      velocity(dofs),
      acceleration(dofs),
      jerk(dofs),
      max_velocity(dofs),
      min_velocity(dofs),
      max_acceleration(dofs),
      min_acceleration(dofs),
      max_jerk(dofs) {}

void Samples::add(double t, const double* p, const double* v, const double* a, const double* j,
                  const otg::Input& limits) {
  time.push_back(t);
  for (std::size_t i = 0; i < dofs(); ++i) {
    position[i].push_back(p[i]);
    velocity[i].push_back(v[i]);
    acceleration[i].push_back(a[i]);
    jerk[i].push_back(j[i]);
    max_velocity[i].push_back(limits.max_velocity[i]);
    min_velocity[i].push_back(limits.min_velocity_of(i));
    max_acceleration[i].push_back(limits.max_acceleration[i]);
    min_acceleration[i].push_back(limits.min_acceleration_of(i));
    max_jerk[i].push_back(limits.max_jerk[i]);
  }
}

Samples sample_trajectory(const otg::Trajectory& traj, const otg::Input& in, double dt) {
  const std::size_t n = traj.dofs();
  Samples s(n);
  std::vector<double> p(n), v(n), a(n), j(n);
  const auto steps = static_cast<long long>(std::floor(traj.duration / dt));
  for (long long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    traj.at_time(t, p.data(), v.data(), a.data(), j.data());
    s.add(t, p.data(), v.data(), a.data(), j.data(), in);
  }
  if (s.time.empty() || s.time.back() < traj.duration) {
    traj.at_time(traj.duration, p.data(), v.data(), a.data(), j.data());
    s.add(traj.duration, p.data(), v.data(), a.data(), j.data(), in);
  }
  return s;
}

void write_csv(std::ostream& out, const Samples& s) {
  out << "t";
  for (std::size_t i = 0; i < s.dofs(); ++i) out << ",p" << i << ",v" << i << ",a" << i << ",j" << i;
  out << '\n';
  char b[32];
  for (std::size_t k = 0; k < s.size(); ++k) {
    std::snprintf(b, sizeof b, "%.17g", s.time[k]);
    out << b;
    for (std::size_t i = 0; i < s.dofs(); ++i) {
      for (const auto* series : {&s.position, &s.velocity, &s.acceleration, &s.jerk}) {
        std::snprintf(b, sizeof b, ",%.17g", (*series)[i][k]);
        out << b;
      }
    }
    out << '\n';
  }
}

namespace {

const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                         "#8c564b", "#e377c2", "#17becf", "#bcbd22", "#7f7f7f"};

// Text for SVG elements (titles and labels may come from user files).
std::string xml_escaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

struct Axis {
  double lo, hi;
  std::vector<double> ticks;
};

// A padded range with "nice" ticks (1, 2 or 5 times a power of ten).
Axis nice_axis(double lo, double hi, int target_ticks, bool pad) {
  if (!(hi > lo)) {
    const double m = std::max(1.0, std::abs(lo)) * 0.5;
    lo -= m, hi += m;
  } else if (pad) {
    const double m = 0.05 * (hi - lo);
    lo -= m, hi += m;
  }
  const double raw = (hi - lo) / target_ticks;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double f : {1.0, 2.0, 5.0, 10.0}) {
    step = f * mag;
    if (step >= raw) break;
  }
  Axis a{lo, hi, {}};
  for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9 * step; t += step) {
    a.ticks.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
  }
  return a;
}

std::string label(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

}  // namespace

void write_svg(std::ostream& out, const Samples& s, const PlotOptions& o) {
  std::size_t longest_label = 6;  // "limits", "DOF 10"
  for (const auto& l : o.labels) longest_label = std::max(longest_label, l.size());
  const double left = 90, right = std::max(110.0, 56.0 + 7.0 * static_cast<double>(longest_label));
  const double top = o.title.empty() ? 20 : 44, gap = 34, bottom = 46;
  const double plot_w = o.width - left - right;
  const double height = top + 4 * o.panel_height + 3 * gap + bottom;
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << o.width << "\" height=\"" << height
      << "\" viewBox=\"0 0 " << o.width << ' ' << height << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  out << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  if (!o.title.empty()) {
    out << "<text x=\"" << o.width / 2 << "\" y=\"26\" text-anchor=\"middle\" font-size=\"15\">" << xml_escaped(o.title)
        << "</text>\n";
  }
  if (s.size() == 0) {
    out << "</svg>\n";
    return;
  }
  const Axis tx = nice_axis(s.time.front(), s.time.back(), 10, false);
  const double t0 = s.time.front(), t1 = std::max(s.time.back(), t0 + 1e-9);
  auto X = [&](double t) { return left + plot_w * (t - t0) / (t1 - t0); };

  struct Panel {
    const char* name;
    const std::vector<std::vector<double>>* data;
    const std::vector<std::vector<double>>* upper;
    const std::vector<std::vector<double>>* lower;  // nullptr: -upper
  };
  const Panel panels[4] = {{"position", &s.position, nullptr, nullptr},
                           {"velocity", &s.velocity, &s.max_velocity, &s.min_velocity},
                           {"acceleration", &s.acceleration, &s.max_acceleration, &s.min_acceleration},
                           {"jerk", &s.jerk, &s.max_jerk, nullptr}};
  const char* units[4] = {"m | rad", "m/s | rad/s", "m/s\u00b2 | rad/s\u00b2", "m/s\u00b3 | rad/s\u00b3"};

  for (int k = 0; k < 4; ++k) {
    const Panel& P = panels[k];
    const double y_top = top + k * (o.panel_height + gap);
    double lo = INFINITY, hi = -INFINITY;
    for (std::size_t i = 0; i < s.dofs(); ++i) {
      for (double v : (*P.data)[i]) lo = std::min(lo, v), hi = std::max(hi, v);
      if (P.upper) {
        for (std::size_t q = 0; q < s.size(); ++q) {
          const double u = (*P.upper)[i][q], l = P.lower ? (*P.lower)[i][q] : -u;
          lo = std::min(lo, l), hi = std::max(hi, u);
        }
      }
    }
    const Axis ay = nice_axis(lo, hi, 5, true);
    auto Y = [&](double v) { return y_top + o.panel_height * (ay.hi - v) / (ay.hi - ay.lo); };

    out << "<g>\n<rect x=\"" << left << "\" y=\"" << y_top << "\" width=\"" << plot_w << "\" height=\""
        << o.panel_height << "\" fill=\"none\" stroke=\"#444\"/>\n";
    for (double t : ay.ticks) {
      out << "<line x1=\"" << left << "\" x2=\"" << left + plot_w << "\" y1=\"" << Y(t) << "\" y2=\"" << Y(t)
          << "\" stroke=\"#e4e4e4\"/>\n<text x=\"" << left - 6 << "\" y=\"" << Y(t) + 4 << "\" text-anchor=\"end\">"
          << label(t) << "</text>\n";
    }
    for (double t : tx.ticks) {
      out << "<line x1=\"" << X(t) << "\" x2=\"" << X(t) << "\" y1=\"" << y_top << "\" y2=\"" << y_top + o.panel_height
          << "\" stroke=\"#e4e4e4\"/>\n<text x=\"" << X(t) << "\" y=\"" << y_top + o.panel_height + 15
          << "\" text-anchor=\"middle\">" << label(t) << "</text>\n";
    }
    if (ay.lo < 0 && ay.hi > 0) {
      out << "<line x1=\"" << left << "\" x2=\"" << left + plot_w << "\" y1=\"" << Y(0) << "\" y2=\"" << Y(0)
          << "\" stroke=\"#999\"/>\n";
    }
    const double yc = y_top + o.panel_height / 2;
    out << "<text transform=\"translate(" << 22 << ',' << yc << ") rotate(-90)\" text-anchor=\"middle\">" << P.name
        << " (" << units[k] << ")</text>\n";
    for (double e : s.events) {
      out << "<line x1=\"" << X(e) << "\" x2=\"" << X(e) << "\" y1=\"" << y_top << "\" y2=\"" << y_top + o.panel_height
          << "\" stroke=\"#555\" stroke-dasharray=\"2,3\"/>\n";
    }

    // One polyline per DOF, reduced to first/min/max/last per pixel column (one point where the
    // column spans less than half a pixel), without the inner points of constant runs.
    auto polyline = [&](const std::vector<double>& values, const char* color, const char* extra) {
      std::vector<std::pair<double, double>> pts;
      std::size_t q = 0;
      while (q < s.size()) {
        const int column = static_cast<int>(X(s.time[q]));
        std::size_t end = q, qmin = q, qmax = q;
        while (end < s.size() && static_cast<int>(X(s.time[end])) == column) {
          if (values[end] < values[qmin]) qmin = end;
          if (values[end] > values[qmax]) qmax = end;
          ++end;
        }
        std::size_t keep[4] = {q, std::min(qmin, qmax), std::max(qmin, qmax), end - 1};
        const bool flat = std::abs(Y(values[qmax]) - Y(values[qmin])) < 0.5;
        std::size_t last = static_cast<std::size_t>(-1);
        for (std::size_t idx : keep) {
          if (idx == last || (flat && idx != q && !(end == s.size() && idx == end - 1))) continue;
          last = idx;
          pts.emplace_back(X(s.time[idx]), Y(values[idx]));
        }
        q = end;
      }
      out << "<polyline fill=\"none\" stroke=\"" << color << "\" " << extra << " points=\"";
      char b[48];
      for (std::size_t k = 0; k < pts.size(); ++k) {
        const bool inner_of_run = k > 0 && k + 1 < pts.size() && std::abs(pts[k - 1].second - pts[k].second) < 0.01 &&
                                  std::abs(pts[k + 1].second - pts[k].second) < 0.01;
        if (inner_of_run) continue;
        std::snprintf(b, sizeof b, "%.1f,%.1f ", pts[k].first, pts[k].second);
        out << b;
      }
      out << "\"/>\n";
    };
    for (std::size_t i = 0; i < s.dofs(); ++i) {
      const char* color = kColors[i % (sizeof kColors / sizeof *kColors)];
      if (P.upper) {
        std::vector<double> neg;
        const std::vector<double>* low = P.lower ? &(*P.lower)[i] : nullptr;
        if (!low) {
          neg = (*P.upper)[i];
          for (double& v : neg) v = -v;
          low = &neg;
        }
        polyline((*P.upper)[i], color, "stroke-width=\"1\" stroke-dasharray=\"6,4\" opacity=\"0.8\"");
        polyline(*low, color, "stroke-width=\"1\" stroke-dasharray=\"6,4\" opacity=\"0.8\"");
      }
      polyline((*P.data)[i], color, "stroke-width=\"1.6\"");
    }
    out << "</g>\n";
  }
  out << "<text x=\"" << left + plot_w / 2 << "\" y=\"" << height - 10 << "\" text-anchor=\"middle\">time (s)</text>\n";
  for (std::size_t i = 0; i < s.dofs(); ++i) {
    const double y = top + 10 + 18 * static_cast<double>(i);
    const char* color = kColors[i % (sizeof kColors / sizeof *kColors)];
    out << "<line x1=\"" << o.width - right + 14 << "\" x2=\"" << o.width - right + 40 << "\" y1=\"" << y << "\" y2=\""
        << y << "\" stroke=\"" << color << "\" stroke-width=\"2\"/><text x=\"" << o.width - right + 46 << "\" y=\""
        << y + 4 << "\">" << (i < o.labels.size() ? xml_escaped(o.labels[i]) : "DOF " + std::to_string(i))
        << "</text>\n";
  }
  const double y = top + 14 + 18 * static_cast<double>(s.dofs());
  out << "<line x1=\"" << o.width - right + 14 << "\" x2=\"" << o.width - right + 40 << "\" y1=\"" << y << "\" y2=\""
      << y << "\" stroke=\"#444\" stroke-dasharray=\"6,4\"/><text x=\"" << o.width - right + 46 << "\" y=\"" << y + 4
      << "\">limits</text>\n";
  out << "</svg>\n";
}

}  // namespace reflexplan::scenarios
