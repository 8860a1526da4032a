#include "ctap/render/report.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <sstream>
#include <vector>

#include "ctap/model/quantile.hpp"
#include "ctap/render/html.hpp"

namespace ctap {

namespace {

using nlohmann::json;

const char* const kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd",
                               "#ff7f0e", "#17becf", "#8c564b", "#e377c2"};

std::string number(double v, int digits = 3) {
  std::ostringstream os;
  os << std::setprecision(digits) << v;
  return os.str();
}

// Horizontal box plots (whiskers at the 5th and 95th percentiles, points beyond them), one row
// per planner, on a linear or log axis.
std::string box_plots(const std::string& title, const std::vector<std::string>& planners,
                      const std::map<std::string, std::vector<double>>& values, bool log_axis) {
  const int W = 560, row = 34, left = 90, right = 20, top = 28;
  const int H = top + row * static_cast<int>(planners.size()) + 30;
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& [p, v] : values)
    for (double x : v)
      if (!log_axis || x > 0) lo = std::min(lo, x), hi = std::max(hi, x);
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
    << "\" font-size=\"11\"><text x=\"" << left << "\" y=\"16\" font-weight=\"600\">"
    << html_escape(title) << "</text>";
  if (!(lo <= hi)) return s.str() + "<text x=\"90\" y=\"50\">no values</text></svg>";
  if (log_axis) {
    lo = std::pow(10.0, std::floor(std::log10(lo)));
    hi = std::pow(10.0, std::ceil(std::log10(hi)));
  } else {
    const double pad = 0.05 * std::max(hi - lo, 1e-3);
    lo -= pad;
    hi += pad;
  }
  auto X = [&](double v) {
    const double f = log_axis ? (std::log10(v) - std::log10(lo)) / (std::log10(hi) - std::log10(lo))
                              : (v - lo) / (hi - lo);
    return left + f * (W - left - right);
  };
  const int axis = top + row * static_cast<int>(planners.size());
  s << "<line x1=\"" << left << "\" x2=\"" << W - right << "\" y1=\"" << axis << "\" y2=\"" << axis
    << "\" stroke=\"#888\"/>";
  std::vector<double> ticks;
  if (log_axis)
    for (double t = lo; t <= hi * 1.0001; t *= 10) ticks.push_back(t);
  else
    for (int k = 0; k <= 5; ++k) ticks.push_back(lo + k * (hi - lo) / 5);
  for (double t : ticks)
    s << "<line x1=\"" << X(t) << "\" x2=\"" << X(t) << "\" y1=\"" << top << "\" y2=\"" << axis
      << "\" stroke=\"#eee\"/><text x=\"" << X(t) << "\" y=\"" << axis + 14
      << "\" text-anchor=\"middle\" fill=\"#555\">" << number(t) << "</text>";
  for (size_t k = 0; k < planners.size(); ++k) {
    const std::string& p = planners[k];
    const double y = top + row * k + row / 2.0;
    const char* color = kColors[k % 8];
    s << "<text x=\"" << left - 6 << "\" y=\"" << y + 4 << "\" text-anchor=\"end\">"
      << html_escape(p) << "</text>";
    std::vector<double> v;
    for (double x : values.at(p))
      if (!log_axis || x > 0) v.push_back(x);
    if (v.empty()) continue;
    const double q05 = quantile(v, 0.05), q25 = quantile(v, 0.25), q50 = quantile(v, 0.5),
                 q75 = quantile(v, 0.75), q95 = quantile(v, 0.95);
    s << "<line x1=\"" << X(q05) << "\" x2=\"" << X(q95) << "\" y1=\"" << y << "\" y2=\"" << y
      << "\" stroke=\"" << color << "\"/><rect x=\"" << X(q25) << "\" y=\"" << y - 9
      << "\" width=\"" << std::max(1.0, X(q75) - X(q25)) << "\" height=\"18\" fill=\"" << color
      << "\" fill-opacity=\"0.25\" stroke=\"" << color << "\"/><line x1=\"" << X(q50) << "\" x2=\""
      << X(q50) << "\" y1=\"" << y - 9 << "\" y2=\"" << y + 9 << "\" stroke=\"" << color
      << "\" stroke-width=\"2\"><title>median " << number(q50) << "</title></line>";
    for (double x : v)
      if (x < q05 || x > q95)
        s << "<circle cx=\"" << X(x) << "\" cy=\"" << y << "\" r=\"2\" fill=\"" << color << "\"/>";
  }
  return s.str() + "</svg>";
}

// a summary's statistic, a dash where it has none (no successful run: null)
std::string statistic(const json& stats, const char* key, int digits) {
  const auto it = stats.find(key);
  return it != stats.end() && it->is_number() ? number(it->get<double>(), digits) : "&ndash;";
}

}  // namespace

std::string bench_report_html(
    const json& summary, const std::function<std::string(int, const std::string&)>& viewer_of) {
  const std::vector<std::string> planners =
      summary.at("planner_order").get<std::vector<std::string>>();
  std::map<std::string, std::vector<double>> times, ratios;
  for (const std::string& p : planners) times[p], ratios[p];
  for (const json& r : summary.at("runs")) {
    const std::string p = r.at("planner");
    times[p].push_back(r.at("planning_time_s").get<double>());
    if (r.at("success").get<bool>()) ratios[p].push_back(r.at("path_length_ratio").get<double>());
  }
  std::ostringstream h;
  const std::string title = "ctap bench: " + summary.at("suite").get<std::string>();
  h << "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>"
    << html_escape(title) << R"(</title>
<style>
body { font: 13px/1.4 system-ui, sans-serif; color: #222; margin: 16px 24px; }
table { border-collapse: collapse; margin: 8px 0 18px; } th { cursor: pointer; background: #f3f4f6; }
td, th { border-bottom: 1px solid #e5e7eb; padding: 3px 8px; text-align: right; }
td:first-child, th:first-child, td.l, th.l { text-align: left; } .bad { color: #d62728; font-weight: 600; }
.plots { display: flex; flex-wrap: wrap; gap: 16px; } h2 { font-size: 15px; margin-top: 22px; }
</style></head><body>
<h1 style="font-size:18px">)"
    << html_escape(title) << "</h1>\n<p>" << summary.at("count").get<int>() << " cases, seed "
    << summary.at("seed").get<long long>() << ", wall time "
    << number(summary.value("wall_time_s", 0.0)) << " s. Every run executed in MuJoCo and judged: "
    << "reached within the tolerance, clear of obstacles, no cable over 1.1 &times; its "
       "rating.</p>\n"
    << "<h2>Planners</h2><table><tr><th>planner</th><th>success</th><th class=\"l\">failures</th>"
       "<th>time median [s]</th><th>p95 [s]</th><th>path / bound (median)</th></tr>";
  for (const std::string& p : planners) {
    const json& e = summary.at("planners").at(p);
    std::string fails;
    for (const auto& [k, v] : e.at("failures").items())
      if (v.get<int>() > 0)
        fails += (fails.empty() ? "" : ", ") + k + " " + std::to_string(v.get<int>());
    h << "<tr><td>" << html_escape(p) << "</td><td>" << e.at("successes").get<int>() << "/"
      << e.at("runs").get<int>() << "</td><td class=\"l\">" << (fails.empty() ? "&ndash;" : fails)
      << "</td><td>" << statistic(e.at("planning_time_s"), "median", 3) << "</td><td>"
      << statistic(e.at("planning_time_s"), "p95", 3) << "</td><td>"
      << statistic(e.at("path_length_ratio"), "median", 4) << "</td></tr>";
  }
  h << "</table>\n<div class=\"plots\">"
    << box_plots("planning time [s], log scale (box: quartiles; whiskers: 5-95 %)", planners, times,
                 true)
    << box_plots("executed path / lower bound (successful runs)", planners, ratios, false)
    << "</div>\n<h2>Runs</h2><p>Click a column to sort.</p>\n<table id=\"runs\"><thead><tr>";
  const char* columns[] = {"case",         "planner",       "status",     "time [s]", "path [m]",
                           "path / bound", "clearance [m]", "T / rating", "viewer"};
  for (const char* c : columns) h << "<th>" << c << "</th>";
  h << "</tr></thead><tbody>";
  for (const json& r : summary.at("runs")) {
    const std::string p = r.at("planner"), status = r.at("status");
    const std::string link = viewer_of ? viewer_of(r.at("index").get<int>(), p) : "";
    h << "<tr><td>" << html_escape(r.at("scenario").get<std::string>()) << "</td><td>"
      << html_escape(p) << "</td><td" << (r.at("success").get<bool>() ? "" : " class=\"bad\"")
      << ">" << status << "</td><td>" << number(r.at("planning_time_s").get<double>())
      << "</td><td>" << number(r.at("path_length_m").get<double>(), 4) << "</td><td>"
      << number(r.at("path_length_ratio").get<double>(), 4) << "</td><td>"
      << (r.at("min_clearance_m").is_null() ? std::string("&ndash;")  // no obstacles
                                            : number(r.at("min_clearance_m").get<double>(), 3))
      << "</td><td>"
      << (r.contains("max_tension_ratio") ? number(r.at("max_tension_ratio").get<double>(), 3)
                                          : std::string("&ndash;"))  // not simulated
      << "</td><td>" << (link.empty() ? "" : "<a href=\"" + html_escape(link) + "\">view</a>")
      << "</td></tr>";
  }
  h << R"(</tbody></table>
<script>
// sort the runs table by a column: numbers as numbers, text as text; a second click reverses
document.querySelectorAll("#runs th").forEach((th, col) => th.addEventListener("click", () => {
  const body = document.querySelector("#runs tbody"), rows = Array.from(body.rows);
  const up = th.dataset.up !== "1";
  document.querySelectorAll("#runs th").forEach((t) => delete t.dataset.up);
  if (up) th.dataset.up = "1";
  const key = (r) => { const t = r.cells[col].textContent, v = parseFloat(t); return isNaN(v) ? t : v; };
  rows.sort((a, b) => { const x = key(a), y = key(b); return (x < y ? -1 : x > y ? 1 : 0) * (up ? 1 : -1); });
  rows.forEach((r) => body.appendChild(r));
}));
document.body.dataset.ready = "1";
</script>
</body></html>
)";
  return h.str();
}

}  // namespace ctap
