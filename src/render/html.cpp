#include "ctap/render/html.hpp"

#include <cmath>
#include <cstdlib>
#include <map>
#include <mutex>
#include <sstream>

#include <nlohmann/json.hpp>

#include "render/viewer_js.hpp"  // (generated into the build folder)

namespace ctap {

namespace {

using nlohmann::json;

// numbers to 0.1 mm / 1 mN / 1 ms: the files stay small, the picture the same
double round4(double v) {
  return std::round(v * 1e4) / 1e4;
}
json points(const std::vector<Vec3>& ps) {
  json a = json::array();
  for (const Vec3& p : ps) a.push_back({round4(p.x()), round4(p.y()), round4(p.z())});
  return a;
}
json numbers(const std::vector<double>& v) {
  json a = json::array();
  for (double x : v) a.push_back(round4(x));
  return a;
}

json trajectory_json(const Trajectory& t) {
  json j;
  j["t"] = numbers(t.t);
  j["platform"] = points(t.platform);
  j["aerial"] = json::array();
  for (const auto& u : t.aerial) j["aerial"].push_back(points(u));
  j["tensions"] = json::array();
  if (t.has_tensions())
    for (const auto& c : t.tensions) j["tensions"].push_back(numbers(c));
  return j;
}

json scene_json(const Scenario& s, const std::vector<ViewedRun>& runs, const std::string& title) {
  const RobotParams& r = s.robot;
  // the scenario file's own form of what it shares with the page (obstacles, boxes, radii)
  const json file = to_json(s);
  json sc;
  sc["name"] = s.name;
  sc["n_aerial"] = r.n_aerial();
  sc["n_ground"] = r.n_ground();
  sc["anchors"] = file["robot"]["ground_anchors"];
  sc["start"] = file["start"];
  sc["target"] = file["target"];
  sc["velocity"] = file["obstacle_velocity"];
  sc["reach_tolerance"] = r.reach_tolerance;
  sc["radii"] = file["robot"]["physical_radii"];
  sc["workspace"] = file["robot"]["workspace"];
  sc["tension_min"] = r.tension_min;
  sc["ratings"] = json::array();
  for (int k = 0; k < r.n_cables(); ++k) sc["ratings"].push_back(r.tension_max(k));
  sc["obstacles"] = file["obstacles"];
  json j;
  j["title"] = title;
  j["scenario"] = sc;
  j["runs"] = json::array();
  for (const ViewedRun& v : runs) {
    const PlanResult& pr = *v.result;
    json run;
    run["label"] = html_escape(v.label);
    run["success"] = pr.success;
    run["status"] = to_string(pr.status);
    run["executed"] = trajectory_json(pr.trajectory);
    run["planned"] = pr.plan.empty() ? json() : trajectory_json(pr.plan);
    j["runs"].push_back(run);
  }
  return j;
}

std::string three_dir() {
  if (const char* env = std::getenv("CTAP_THREE_DIR")) return env;
  return CTAP_THREE_DIR;
}

// a script's text, safe inside <script>: no "</script" can end the element early ("<\/" means
// the same in JavaScript strings, regular expressions and JSON)
std::string script_safe(std::string text) {
  for (const char* end : {"</script", "</SCRIPT"})
    for (size_t p = text.find(end); p != std::string::npos; p = text.find(end, p + 3))
      text.replace(p, 2, "<\\/");
  return text;
}

struct ThreeJs {
  std::string three, controls;  // three.min.js, OrbitControls.js
};

// three.js from `dir`, read once per folder (bench --html writes a page per run, in threads)
const ThreeJs& three_js(const std::string& dir) {
  static std::mutex guard;
  static std::map<std::string, ThreeJs> read;
  const std::lock_guard<std::mutex> lock(guard);
  auto it = read.find(dir);
  if (it != read.end()) return it->second;
  ThreeJs js;
  try {
    js.three = read_text_file(dir + "/three.min.js");
    js.controls = read_text_file(dir + "/examples/js/controls/OrbitControls.js");
  } catch (const InputError& e) {
    throw InputError(std::string("the viewer needs three.js (Debian: sudo apt-get install "
                                 "libjs-three; or CTAP_THREE_DIR=DIR): ") +
                     e.what());
  }
  return read.emplace(dir, std::move(js)).first->second;
}

}  // namespace

std::string html_escape(const std::string& text) {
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

std::string viewer_html(const Scenario& scenario, const std::vector<ViewedRun>& runs,
                        const std::string& title, const std::string& side_html) {
  const ThreeJs& js = three_js(three_dir());
  const std::string &three = js.three, &controls = js.controls;
  std::ostringstream h;
  h << R"(<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>)"
    << html_escape(title) << R"( - ctap</title>
<style>
html, body { margin: 0; height: 100%; font: 13px/1.35 system-ui, sans-serif; color: #222; overflow: hidden; }
#app { display: flex; height: calc(100% - 40px); }
#view { flex: 1; min-width: 0; position: relative; }
#side { width: 380px; overflow-y: auto; padding: 8px 12px; border-left: 1px solid #ddd; background: #fff; }
#bar { height: 40px; display: flex; align-items: center; gap: 10px; padding: 0 12px; border-top: 1px solid #ddd; background: #fafafa; }
#time { flex: 1; }
h1 { font-size: 15px; margin: 4px 0 8px; }
.run { margin: 3px 0; } .swatch { display: inline-block; width: 12px; height: 12px; vertical-align: -1px; }
.ok { color: #2ca02c; } .bad { color: #d62728; font-weight: 600; } .pick { color: #666; margin-left: 6px; }
.plot .name { color: #555; margin-top: 6px; } table { border-collapse: collapse; margin-top: 10px; }
td, th { border-bottom: 1px solid #eee; padding: 2px 6px; text-align: right; } th:first-child, td:first-child { text-align: left; }
.key { color: #555; margin: 6px 0; } .key span { display: inline-block; width: 18px; height: 3px; vertical-align: 3px; margin: 0 3px 0 8px; }
</style></head>
<body>
<div id="app"><div id="view"></div><div id="side">
<h1>)"
    << html_escape(title) << R"(</h1>
<div id="runs"></div>
<div><label><input type="checkbox" id="plan"> planned paths (dashed)</label>
<label style="margin-left:10px"><input type="checkbox" id="animate-plan"> move as planned</label></div>
<div class="key">cables:<span style="background:#2ca02c"></span>low<span style="background:#e6b800"></span>near 0.9 x rating<span style="background:#ff7f0e"></span>over it<span style="background:#d62728"></span>over 1.1 x<span style="background:#b0b0b0"></span>slack</div>
<div id="plots"></div>
)" << side_html
    << R"(
</div></div>
<div id="bar"><button id="play">pause</button><input type="range" id="time" min="0" max="1" step="0.01" value="0"><span id="clock"></span>
<select id="speed"><option value="0.5">0.5x</option><option value="1" selected>1x</option><option value="2">2x</option><option value="4">4x</option></select>
<span style="color:#777">drag to orbit, scroll to zoom</span></div>
<script id="ctap-data" type="application/json">)"
    << script_safe(scene_json(scenario, runs, title).dump()) << "</script>\n<script>"
    << script_safe(three) << "</script>\n<script>" << script_safe(controls) << "</script>\n<script>"
    << script_safe(kViewerJs) << "</script>\n</body></html>\n";
  return h.str();
}

}  // namespace ctap
