#include "ctap/render/svg.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace ctap {

namespace {

const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                         "#9467bd", "#8c564b", "#e377c2", "#17becf"};

std::string esc(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<')
      o += "&lt;";
    else if (c == '>')
      o += "&gt;";
    else if (c == '&')
      o += "&amp;";
    else
      o += c;
  }
  return o;
}

double nice_step(double range, int ticks) {
  const double raw = range / ticks, mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (raw <= m * mag) return m * mag;
  return 10 * mag;
}

}  // namespace

std::string svg_line_chart(const std::string& title, const std::string& x_label,
                           const std::string& y_label, const std::vector<Series>& series) {
  const double W = 760, H = 420, L = 70, R = 150, T = 40, B = 50;
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const Series& s : series)
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.y[i])) continue;
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]);
      y1 = std::max(y1, s.y[i]);
    }
  if (x0 > x1) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  if (x1 - x0 < 1e-12) x1 = x0 + 1;
  if (y1 - y0 < 1e-12) y0 -= 0.5, y1 += 0.5;
  auto px = [&](double x) { return L + (x - x0) / (x1 - x0) * (W - L - R); };
  auto py = [&](double y) { return T + (y1 - y) / (y1 - y0) * (H - T - B); };
  std::ostringstream o;
  o << std::setprecision(6);
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" "
       "fill=\"white\"/>\n";
  o << "<text x=\"" << W / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">" << esc(title)
    << "</text>\n";
  const double xs = nice_step(x1 - x0, 6), ys = nice_step(y1 - y0, 6);
  for (double x = std::ceil(x0 / xs) * xs; x <= x1 + 1e-9; x += xs)
    o << "<line x1=\"" << px(x) << "\" y1=\"" << T << "\" x2=\"" << px(x) << "\" y2=\"" << H - B
      << "\" stroke=\"#eee\"/><text x=\"" << px(x) << "\" y=\"" << H - B + 16
      << "\" text-anchor=\"middle\">" << x << "</text>\n";
  for (double y = std::ceil(y0 / ys) * ys; y <= y1 + 1e-9; y += ys)
    o << "<line x1=\"" << L << "\" y1=\"" << py(y) << "\" x2=\"" << W - R << "\" y2=\"" << py(y)
      << "\" stroke=\"#eee\"/><text x=\"" << L - 6 << "\" y=\"" << py(y) + 4
      << "\" text-anchor=\"end\">" << y << "</text>\n";
  o << "<rect x=\"" << L << "\" y=\"" << T << "\" width=\"" << W - L - R << "\" height=\""
    << H - T - B << "\" fill=\"none\" stroke=\"#444\"/>\n";
  o << "<text x=\"" << (L + W - R) / 2 << "\" y=\"" << H - 12 << "\" text-anchor=\"middle\">"
    << esc(x_label) << "</text>\n<text transform=\"translate(18," << (T + H - B) / 2
    << ") rotate(-90)\" text-anchor=\"middle\">" << esc(y_label) << "</text>\n";
  for (size_t k = 0; k < series.size(); ++k) {
    const Series& s = series[k];
    const char* c = kColors[k % 8];
    o << "<polyline fill=\"none\" stroke=\"" << c << "\" stroke-width=\"1.5\" points=\"";
    for (size_t i = 0; i < s.x.size(); ++i)
      if (std::isfinite(s.y[i])) o << px(s.x[i]) << "," << py(s.y[i]) << " ";
    o << "\"/>\n<line x1=\"" << W - R + 12 << "\" y1=\"" << T + 10 + 18 * k << "\" x2=\""
      << W - R + 32 << "\" y2=\"" << T + 10 + 18 * k << "\" stroke=\"" << c
      << "\" stroke-width=\"2\"/><text x=\"" << W - R + 38 << "\" y=\"" << T + 14 + 18 * k << "\">"
      << esc(s.name) << "</text>\n";
  }
  o << "</svg>\n";
  return o.str();
}

std::string svg_views(const Scenario& s, const std::vector<NamedTrajectory>& trajectories) {
  // two panels: top view (x right, y up) and side view (x right, z up), same scale
  const double scale = 110;  // pixels per metre
  const double xmin = -2.0, xmax = 2.0, ymin = -2.0, ymax = 1.2, zmin = 0.0, zmax = 2.4;
  const double pw = (xmax - xmin) * scale, ph_top = (ymax - ymin) * scale,
               ph_side = (zmax - zmin) * scale;
  const double margin = 30, legend = 24;
  const double W = 2 * pw + 3 * margin, H = std::max(ph_top, ph_side) + 2 * margin + legend + 40;
  std::ostringstream o;
  o << std::setprecision(5);
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" "
       "fill=\"white\"/>\n";
  struct Panel {
    double ox, oy, h;
    int a, b;  // axes: 0 x, 1 y, 2 z
    double amin, bmin;
    const char* title;
  };
  const Panel panels[2] = {
      {margin, margin + 18, ph_top, 0, 1, xmin, ymin, "top view (x, y)"},
      {2 * margin + pw, margin + 18, ph_side, 0, 2, xmin, zmin, "side view (x, z)"}};
  for (const Panel& p : panels) {
    auto X = [&](const Vec3& v) { return p.ox + (v[p.a] - p.amin) * scale; };
    auto Y = [&](const Vec3& v) { return p.oy + p.h - (v[p.b] - p.bmin) * scale; };
    o << "<text x=\"" << p.ox << "\" y=\"" << p.oy - 6 << "\" font-size=\"14\">" << p.title << " — "
      << esc(s.name) << "</text>\n";
    o << "<rect x=\"" << p.ox << "\" y=\"" << p.oy << "\" width=\"" << pw << "\" height=\"" << p.h
      << "\" fill=\"#fafafa\" stroke=\"#999\"/>\n";
    // 0.5 m grid
    for (double g = std::ceil(p.amin * 2) / 2; g <= p.amin + pw / scale + 1e-9; g += 0.5)
      o << "<line x1=\"" << p.ox + (g - p.amin) * scale << "\" y1=\"" << p.oy << "\" x2=\""
        << p.ox + (g - p.amin) * scale << "\" y2=\"" << p.oy + p.h
        << "\" stroke=\"#eee\"/><text x=\"" << p.ox + (g - p.amin) * scale << "\" y=\""
        << p.oy + p.h + 13 << "\" text-anchor=\"middle\" font-size=\"10\" fill=\"#777\">" << g
        << "</text>\n";
    for (double g = std::ceil(p.bmin * 2) / 2; g <= p.bmin + p.h / scale + 1e-9; g += 0.5)
      o << "<line x1=\"" << p.ox << "\" y1=\"" << p.oy + p.h - (g - p.bmin) * scale << "\" x2=\""
        << p.ox + pw << "\" y2=\"" << p.oy + p.h - (g - p.bmin) * scale
        << "\" stroke=\"#eee\"/><text x=\"" << p.ox + 3 << "\" y=\""
        << p.oy + p.h - (g - p.bmin) * scale - 2 << "\" font-size=\"10\" fill=\"#777\">" << g
        << "</text>\n";
    for (const Obstacle& ob : s.obstacles) {
      const Aabb& bb = ob.bounds();
      const double x0 = X(bb.lo), x1 = X(bb.hi), y0 = Y(bb.hi), y1 = Y(bb.lo);
      o << "<rect x=\"" << std::min(x0, x1) << "\" y=\"" << std::min(y0, y1) << "\" width=\""
        << std::abs(x1 - x0) << "\" height=\"" << std::abs(y1 - y0)
        << "\" fill=\"#c8765a\" fill-opacity=\"0.6\" stroke=\"#8a4a33\"/>\n";
    }
    for (const Vec3& g : s.robot.ground_anchors)
      o << "<rect x=\"" << X(g) - 5 << "\" y=\"" << Y(g) - 5
        << "\" width=\"10\" height=\"10\" fill=\"#333\"/>\n";
    for (size_t k = 0; k < trajectories.size(); ++k) {
      const Trajectory& tr = trajectories[k].trajectory;
      if (tr.empty()) continue;
      const char* c = kColors[k % 8];
      // cables at key frames
      for (int f = 0; f <= 4; ++f) {
        const int i = (tr.size() - 1) * f / 4;
        const Configuration q = tr.configuration(i);
        for (const Vec3& a : q.aerial)
          o << "<line x1=\"" << X(a) << "\" y1=\"" << Y(a) << "\" x2=\"" << X(q.platform)
            << "\" y2=\"" << Y(q.platform) << "\" stroke=\"" << c
            << "\" stroke-opacity=\"0.35\"/>\n";
        for (const Vec3& g : s.robot.ground_anchors)
          o << "<line x1=\"" << X(g) << "\" y1=\"" << Y(g) << "\" x2=\"" << X(q.platform)
            << "\" y2=\"" << Y(q.platform) << "\" stroke=\"" << c
            << "\" stroke-opacity=\"0.25\" stroke-dasharray=\"4 3\"/>\n";
      }
      for (const auto& path : tr.aerial) {
        o << "<polyline fill=\"none\" stroke=\"" << c
          << "\" stroke-width=\"1\" stroke-dasharray=\"2 2\" points=\"";
        for (const Vec3& a : path) o << X(a) << "," << Y(a) << " ";
        o << "\"/>\n";
      }
      o << "<polyline fill=\"none\" stroke=\"" << c << "\" stroke-width=\"2.2\" points=\"";
      for (const Vec3& pnt : tr.platform) o << X(pnt) << "," << Y(pnt) << " ";
      o << "\"/>\n";
    }
    o << "<circle cx=\"" << X(s.start) << "\" cy=\"" << Y(s.start)
      << "\" r=\"5\" fill=\"#222\"/><circle cx=\"" << X(s.target) << "\" cy=\"" << Y(s.target)
      << "\" r=\"6\" fill=\"none\" stroke=\"#e00\" stroke-width=\"2\"/>\n";
  }
  // legend
  double lx = margin;
  const double ly = H - 30;
  for (size_t k = 0; k < trajectories.size(); ++k) {
    o << "<line x1=\"" << lx << "\" y1=\"" << ly - 4 << "\" x2=\"" << lx + 22 << "\" y2=\""
      << ly - 4 << "\" stroke=\"" << kColors[k % 8] << "\" stroke-width=\"2.5\"/><text x=\""
      << lx + 28 << "\" y=\"" << ly << "\">" << esc(trajectories[k].name) << "</text>\n";
    lx += 40 + 8.0 * trajectories[k].name.size();
  }
  o << "<text x=\"" << margin << "\" y=\"" << ly + 18
    << "\" fill=\"#555\">metres; thick: platform; dotted: UAVs; thin: aerial cables, dashed: winch "
       "cables (5 key frames); black dot: start; red ring: target; squares: winches</text>\n";
  o << "</svg>\n";
  return o.str();
}

std::string svg_tensions(const RobotParams& robot, const Trajectory& executed,
                         const Trajectory& plan) {
  // the charts stacked in one picture (nested svg elements, 420 px each)
  std::string charts;
  int count = 0;
  for (const bool aerial : {true, false}) {
    std::vector<Series> series;
    const int first = aerial ? 0 : robot.n_aerial();
    const int last = aerial ? robot.n_aerial() : robot.n_cables();
    if (first == last) continue;
    for (int k = first; k < last; ++k) {
      if (static_cast<int>(executed.tensions.size()) > k)
        series.push_back({robot.cable_name(k) + " executed", executed.t, executed.tensions[k]});
      if (plan.has_tensions())
        series.push_back({robot.cable_name(k) + " planned", plan.t, plan.tensions[k]});
    }
    const double limit = robot.overload_limit(first);
    const double t_end =
        std::max(executed.empty() ? 0.0 : executed.t.back(), plan.empty() ? 0.0 : plan.t.back());
    series.push_back({"overload limit", {0.0, t_end}, {limit, limit}});
    std::string chart = svg_line_chart(std::string(aerial ? "aerial" : "ground") +
                                           " cables: tension (overload above 1.1 x rating)",
                                       "time [s]", "tension [N]", series);
    chart.replace(chart.find("<svg "), 5, "<svg y=\"" + std::to_string(420 * count++) + "\" ");
    charts += chart;
  }
  return "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"760\" height=\"" +
         std::to_string(420 * count) + "\">\n" + charts + "</svg>\n";
}

}  // namespace ctap
