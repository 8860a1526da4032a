#include "ctap/model/scenario.hpp"

#include "ctap/model/coltrans.hpp"
#include "ctap/model/json_reader.hpp"
#include "ctap/model/statics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

namespace ctap {

using nlohmann::json;

namespace {

// JSON has no NaN or Infinity; files written by other tools still contain them. Quote such bare
// tokens so the strict reader can name the key that holds one. Also refuses nesting deeper than
// kMaxJsonDepth (nothing ctap reads nests deeper than 8; printing and destroying a value recurse
// once per level).
std::string quote_non_finite_tokens(const std::string& text, const std::string& source) {
  std::string out;
  out.reserve(text.size());
  bool in_string = false;
  int depth = 0;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (!in_string && (c == '[' || c == '{') && ++depth > kMaxJsonDepth) {
      const size_t line = 1 + std::count(text.begin(), text.begin() + i, '\n');
      throw InputError(source + ": malformed JSON at line " + std::to_string(line) +
                       ": nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    }
    if (!in_string && (c == ']' || c == '}')) --depth;
    if (in_string) {
      out += c;
      if (c == '\\' && i + 1 < text.size())
        out += text[++i];
      else if (c == '"')
        in_string = false;
      continue;
    }
    if (c == '"') {
      in_string = true;
      out += c;
      continue;
    }
    // a number too large for a double (1e999) becomes a marked string too
    if (std::isdigit(static_cast<unsigned char>(c)) ||
        (c == '-' && i + 1 < text.size() &&
         std::isdigit(static_cast<unsigned char>(text[i + 1])))) {
      size_t end = i + 1;
      while (end < text.size() && (std::isdigit(static_cast<unsigned char>(text[end])) ||
                                   std::strchr(".eE+-", text[end])))
        ++end;
      const std::string token = text.substr(i, end - i);
      if (!std::isfinite(std::strtod(token.c_str(), nullptr))) {
        out += '"';
        out += JsonReader::kNonFinite;
        out += token;
        out += '"';
      } else {
        out += token;
      }
      i = end - 1;
      continue;
    }
    bool replaced = false;
    for (const char* tok : {"-Infinity", "Infinity", "-inf", "inf", "NaN", "nan", "-nan"}) {
      const size_t n = std::char_traits<char>::length(tok);
      const bool boundary_before = i == 0 || !std::isalnum(static_cast<unsigned char>(text[i - 1]));
      const bool boundary_after =
          i + n >= text.size() || !std::isalnum(static_cast<unsigned char>(text[i + n]));
      if (boundary_before && boundary_after && text.compare(i, n, tok) == 0) {
        out += '"';
        out += JsonReader::kNonFinite;
        out += tok;
        out += '"';
        i += n - 1;
        replaced = true;
        break;
      }
    }
    if (!replaced) out += c;
  }
  return out;
}

}  // namespace

json parse_json_text(const std::string& text, const std::string& source) {
  if (text.size() > kMaxInputBytes)
    throw InputError(source + ": " + std::to_string(text.size()) + " bytes; at most " +
                     std::to_string(kMaxInputBytes) + " are read");
  // a key given twice in one object is bad input (the parser would keep the last silently)
  struct Frame {
    bool object = false;
    std::set<std::string> keys;
    std::string key;
    int index = -1;
  };
  std::vector<Frame> frames;
  auto path = [&frames](const std::string& key) {
    std::string p;
    for (size_t k = 0; k + 1 < frames.size(); ++k)
      p += frames[k].object ? (p.empty() ? "" : ".") + frames[k].key
                            : "[" + std::to_string(frames[k].index) + "]";
    return p.empty() ? key : p + "." + key;
  };
  const json::parser_callback_t once = [&](int, json::parse_event_t event, json& parsed) {
    using E = json::parse_event_t;
    const bool element = event == E::object_start || event == E::array_start || event == E::value;
    if (element && !frames.empty() && !frames.back().object) ++frames.back().index;
    if (event == E::object_start || event == E::array_start) {
      frames.push_back({event == E::object_start, {}, "", -1});
    } else if (event == E::object_end || event == E::array_end) {
      frames.pop_back();
    } else if (event == E::key) {
      const std::string key = parsed.get<std::string>();
      if (!frames.back().keys.insert(key).second)
        throw InputError(source + ": " + path(key) + ": expected once, given twice");
      frames.back().key = key;
    }
    return true;
  };
  try {
    return json::parse(quote_non_finite_tokens(text, source), once);
  } catch (const json::parse_error& e) {
    // e.byte is the position of the error; report it as line and column
    size_t line = 1, col = 1;
    for (size_t i = 0; i + 1 < e.byte && i < text.size(); ++i) {
      if (text[i] == '\n') {
        ++line;
        col = 1;
      } else {
        ++col;
      }
    }
    std::string what = e.what();
    const size_t p = what.find("syntax error");
    if (p != std::string::npos) what = what.substr(p);
    throw InputError(source + ": malformed JSON at line " + std::to_string(line) + ", column " +
                     std::to_string(col) + ": " + what);
  }
}

namespace {

RobotParams read_robot(const JsonReader& r) {
  RobotParams robot;
  r.require_object({"ground_anchors",     "aerial_cable_lengths", "platform_mass",
                    "max_speed_aerial",   "max_rate_winch",       "tension_min",
                    "tension_max_aerial", "tension_max_ground",   "winch_stiffness",
                    "winch_damping",      "max_acceleration",     "planning_tension_fraction",
                    "workspace",          "uav_workspace",        "min_height_platform",
                    "min_height_uav",     "min_uav_distance",     "physical_radii",
                    "planning_radii",     "reach_tolerance"});
  auto box = [](const JsonReader& b) {
    b.require_object({"min", "max"});
    const Aabb a{b["min"].vec3(), b["max"].vec3()};
    if (!(a.lo.array() < a.hi.array()).all()) b.fail_plain("expected min below max on every axis");
    return a;
  };
  auto radii = [](const JsonReader& b) {
    b.require_object({"platform", "uav", "cable"});
    return BodyRadii{b["platform"].positive(), b["uav"].positive(), b["cable"].positive()};
  };
  if (r.has("ground_anchors")) {
    robot.ground_anchors = r["ground_anchors"].vec3_list(kMaxCables);  // [] : UAVs alone
  }
  if (r.has("aerial_cable_lengths")) {
    const JsonReader l = r["aerial_cable_lengths"];
    const size_t n = l.array_size("a list of positive cable lengths", kMaxCables);
    if (n == 0) l.fail("at least one cable length");
    robot.aerial_cable_lengths.clear();
    for (size_t i = 0; i < n; ++i) robot.aerial_cable_lengths.push_back(l.at(i).positive());
  }
  if (r.has("platform_mass")) robot.platform_mass = r["platform_mass"].positive();
  if (r.has("max_speed_aerial")) robot.max_speed_aerial = r["max_speed_aerial"].positive();
  if (r.has("max_rate_winch")) robot.max_rate_winch = r["max_rate_winch"].positive();
  if (r.has("tension_min")) robot.tension_min = r["tension_min"].non_negative();
  if (r.has("tension_max_aerial")) robot.tension_max_aerial = r["tension_max_aerial"].positive();
  if (r.has("tension_max_ground")) robot.tension_max_ground = r["tension_max_ground"].positive();
  if (r.has("winch_stiffness")) robot.winch_stiffness = r["winch_stiffness"].positive();
  if (r.has("winch_damping")) robot.winch_damping = r["winch_damping"].non_negative();
  if (r.has("max_acceleration")) robot.max_acceleration = r["max_acceleration"].positive();
  if (r.has("planning_tension_fraction"))
    robot.planning_tension_fraction = r["planning_tension_fraction"].positive();
  // a team's geometry: boxes, heights (a value at or below the box's floor: no ground), spacing,
  // radii
  if (r.has("workspace")) robot.workspace = box(r["workspace"]);
  robot.uav_workspace = r.has("uav_workspace") ? box(r["uav_workspace"]) : robot.workspace;
  if (r.has("min_height_platform")) robot.min_height_platform = r["min_height_platform"].number();
  if (r.has("min_height_uav")) robot.min_height_uav = r["min_height_uav"].number();
  if (r.has("min_uav_distance")) robot.min_uav_distance = r["min_uav_distance"].non_negative();
  if (r.has("physical_radii")) robot.physical = radii(r["physical_radii"]);
  if (r.has("planning_radii")) robot.planning = radii(r["planning_radii"]);
  if (r.has("reach_tolerance")) robot.reach_tolerance = r["reach_tolerance"].positive();
  try {
    robot.validate();
  } catch (const std::invalid_argument& e) {
    r.fail_plain(e.what());
  }
  return robot;
}

ObstacleMotion read_motion(const JsonReader& r) {
  ObstacleMotion m;
  if (r.has("velocity") && r.has("path"))
    r.fail_plain("give either velocity (constant) or path (waypoints), not both");
  if (r.has("velocity")) m.velocity = r["velocity"].vec3();
  if (r.has("path")) {
    const JsonReader path = r["path"];
    const size_t n =
        path.array_size("a list of waypoints {\"t\": s, \"offset\": [x, y, z]}", kMaxMeshVertices);
    for (size_t i = 0; i < n; ++i) {
      const JsonReader w = path.at(i);
      w.require_object({"t", "offset"});
      const double t = w["t"].positive();
      if (i > 0 && !(t > m.times.back()))
        w["t"].fail("a time after the previous waypoint's (" + std::to_string(m.times.back()) +
                    " s)");
      m.times.push_back(t);
      m.offsets.push_back(w["offset"].vec3());
    }
  }
  return m;
}

// A cuboid's or a mesh's shape and place.
Obstacle read_shape(const JsonReader& r) {
  if (r.has("vertices") || r.has("faces")) {
    if (r.has("center") || r.has("size"))
      r.fail_plain("give either center and size (a cuboid) or vertices and faces (a mesh)");
    const std::vector<Vec3> vertices = r["vertices"].vec3_list(kMaxMeshVertices);
    const JsonReader f = r["faces"];
    std::vector<std::array<int, 3>> faces;
    for (size_t i = 0; i < f.array_size("a list of [i, j, k] vertex indices", 2 * kMaxMeshVertices);
         ++i) {
      const JsonReader fi = f.at(i);
      if (fi.array_size("3 vertex indices") != 3) fi.fail("3 vertex indices");
      std::array<int, 3> tri{};
      for (size_t k = 0; k < 3; ++k) {
        const double v = fi.at(k).number("an integer vertex index");
        if (v != std::floor(v) || v < 0 || v >= static_cast<double>(vertices.size()))
          fi.at(k).fail("a vertex index in [0, " + std::to_string(vertices.size()) + ")");
        tri[k] = static_cast<int>(v);
      }
      faces.push_back(tri);
    }
    try {
      return Obstacle::convex_mesh(vertices, faces);
    } catch (const std::invalid_argument& e) {
      r.fail_plain(std::string("not a convex mesh: ") + e.what());
    }
  }
  const Vec3 center = r["center"].vec3();
  const Vec3 size = r["size"].vec3(true);
  if ((size.array() <= 0).any()) r["size"].fail("3 positive extents [sx, sy, sz]");
  return Obstacle::cuboid(center, size);
}

Obstacle read_obstacle(const JsonReader& r) {
  r.require_object({"center", "size", "vertices", "faces", "velocity", "path"});
  return read_shape(r).moving(read_motion(r));
}

json vec(const Vec3& v) {
  return json::array({v.x(), v.y(), v.z()});
}

void write_motion(const ObstacleMotion& m, json& j) {
  if (!m.times.empty()) {
    j["path"] = json::array();
    for (size_t i = 0; i < m.times.size(); ++i)
      j["path"].push_back({{"t", m.times[i]}, {"offset", vec(m.offsets[i])}});
  } else if (!m.velocity.isZero()) {
    j["velocity"] = vec(m.velocity);
  }
}
json vec_list(const std::vector<Vec3>& vs) {
  json a = json::array();
  for (const Vec3& v : vs) a.push_back(vec(v));
  return a;
}

}  // namespace

bool Scenario::obstacles_move() const {
  return !obstacle_velocity.isZero() ||
         std::any_of(obstacles.begin(), obstacles.end(),
                     [](const Obstacle& o) { return o.motion().moves(); });
}

bool Scenario::obstacle_moves(size_t o) const {
  return !obstacle_velocity.isZero() || obstacles.at(o).motion().moves();
}

Vec3 Scenario::obstacle_velocity_at(size_t o, double t) const {
  return obstacle_velocity + obstacles.at(o).motion().velocity_at(t);
}

Scenario realworld_scenario() {
  Scenario s;
  s.name = "realworld";
  s.obstacles.push_back(Obstacle::cuboid({0.450, -0.498, 0.0}, {0.4, 0.4, 0.8}));
  s.start = {0.0, 0.0, 0.5};
  s.start_aerial = default_aerial_placement(s.robot, s.start);
  s.target = {0.900, -1.096, 0.853};
  return s;
}

Scenario scenario_from_json(const json& j, const std::string& source) {
  if (j.is_object() && j.contains("scenarios"))
    throw InputError(source +
                     ": scenarios: expected one scenario, got a suite file (run it with ctap "
                     "bench --suite FILE, check it with ctap check FILE)");
  const JsonReader r(j, source, "");
  r.require_object(
      {"name", "robot", "obstacles", "start", "start_aerial", "target", "obstacle_velocity"});
  Scenario s;
  if (r.has("name")) s.name = r["name"].string();
  if (r.has("robot")) s.robot = read_robot(r["robot"]);
  if (r.has("obstacles")) {
    const JsonReader o = r["obstacles"];
    for (size_t i = 0; i < o.array_size("a list of obstacles", kMaxObstacles); ++i)
      s.obstacles.push_back(read_obstacle(o.at(i)));
  }
  s.start = r["start"].vec3();
  s.target = r["target"].vec3();
  if (r.has("start_aerial")) {
    s.start_aerial = r["start_aerial"].vec3_list(kMaxCables);
    if (static_cast<int>(s.start_aerial.size()) != s.robot.n_aerial())
      r["start_aerial"].fail(std::to_string(s.robot.n_aerial()) + " UAV positions (one per cable)");
  } else {
    s.start_aerial = default_aerial_placement(s.robot, s.start);
  }
  if (r.has("obstacle_velocity")) s.obstacle_velocity = r["obstacle_velocity"].vec3();
  validate_scenario(s, source);
  return s;
}

void validate_scenario(const Scenario& s, const std::string& source) {
  auto fail = [&](const std::string& key, const std::string& what) {
    throw InputError(source + ": " + key + ": " + what);
  };
  auto where = [](const Vec3& p) {
    std::ostringstream os;
    os << "[" << p.x() << ", " << p.y() << ", " << p.z() << "]";
    return os.str();
  };
  const RobotParams& robot = s.robot;
  for (const auto& [key, p] :
       {std::pair<std::string, Vec3>{"start", s.start}, {"target", s.target}}) {
    if (!robot.workspace.contains(p)) {
      const Aabb& w = robot.workspace;
      std::ostringstream box;
      box << "[" << w.lo.x() << ", " << w.hi.x() << "] x [" << w.lo.y() << ", " << w.hi.y()
          << "] x [" << w.lo.z() << ", " << w.hi.z() << "]";
      fail(key, "expected a point inside the workspace " + box.str() + ", got " + where(p));
    }
    for (size_t o = 0; o < s.obstacles.size(); ++o)
      if (s.obstacles[o].distance(p) < robot.physical.platform)
        fail(key, "expected a point outside every obstacle, but " + where(p) + " is inside (or " +
                      "within the platform radius of) obstacles[" + std::to_string(o) + "]");
  }
  for (size_t j = 0; j < robot.ground_anchors.size(); ++j)
    for (size_t o = 0; o < s.obstacles.size(); ++o)
      if (s.obstacles[o].distance(robot.ground_anchors[j]) <= 0.0)
        fail("robot.ground_anchors[" + std::to_string(j) + "]",
             "expected an anchor outside every obstacle, but " + where(robot.ground_anchors[j]) +
                 " is inside obstacles[" + std::to_string(o) + "]");
  for (size_t i = 0; i < s.start_aerial.size(); ++i) {
    const double d = (s.start_aerial[i] - s.start).norm();
    if (std::abs(d - robot.aerial_cable_lengths[i]) > 1e-3)
      fail("start_aerial[" + std::to_string(i) + "]",
           "expected a UAV at its cable length " + std::to_string(robot.aerial_cable_lengths[i]) +
               " m from start, got " + std::to_string(d) + " m");
  }
  check_start_tensions(s, source);
}

void check_start_tensions(const Scenario& s, const std::string& source) {
  if (solve_tensions(s.robot, s.start, s.start_aerial).feasible) return;
  // which bound, moved, lets the cables hold the platform: name it, the value it would need
  // (bisection: feasibility is monotone in each bound) and the cable that sits at it there
  auto number = [](double v) {
    std::ostringstream os;
    os.precision(3);
    os << v;
    return os.str();
  };
  auto feasible = [&](const RobotParams& r) {
    return solve_tensions(r, s.start, s.start_aerial).feasible;
  };
  auto most_loaded = [&](const RobotParams& r, bool aerial) {
    const TensionSolution ts = solve_tensions(r, s.start, s.start_aerial);
    int best = aerial ? 0 : r.n_aerial();
    for (int k = 0; k < r.n_cables(); ++k)
      if ((k < r.n_aerial()) == aerial && ts.tensions[k] > ts.tensions[best]) best = k;
    return r.cable_name(best);
  };
  for (const bool aerial : {true, false}) {
    RobotParams r = s.robot;
    double& rating = aerial ? r.tension_max_aerial : r.tension_max_ground;
    const double given = rating;
    double lo = given, hi = 1e4;
    rating = hi;
    if (!feasible(r)) continue;
    for (int it = 0; it < 50; ++it) {
      rating = 0.5 * (lo + hi);
      (feasible(r) ? hi : lo) = rating;
    }
    rating = hi;
    throw InputError(source + ": robot." + (aerial ? "tension_max_aerial" : "tension_max_ground") +
                     ": the start needs " + number(hi) + " N on cable " + most_loaded(r, aerial) +
                     ", above its rating of " + number(given) +
                     " N (expected a rating that holds the platform at the start)");
  }
  RobotParams r = s.robot;
  const double given = r.tension_min;
  r.tension_min = 0.0;
  if (feasible(r)) {
    double lo = 0.0, hi = given;
    for (int it = 0; it < 50; ++it) {
      r.tension_min = 0.5 * (lo + hi);
      (feasible(r) ? lo : hi) = r.tension_min;
    }
    throw InputError(source + ": robot.tension_min: the start can keep at most " + number(lo) +
                     " N on every cable, below tension_min " + number(given) +
                     " N (expected a pretension the start can hold)");
  }
  throw InputError(source +
                   ": robot: no tensions within [tension_min, rating] hold the platform at the "
                   "start (expected ratings that can carry its weight there)");
}

Scenario parse_scenario(const std::string& text, const std::string& source) {
  return scenario_from_json(parse_json_text(text, source), source);
}

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open file");
  // in pieces, so that a file over the limit (or an endless pipe) is refused without reading it
  std::string text;
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<size_t>(in.gcount()));
    if (text.size() > kMaxInputBytes)
      throw InputError(path + ": larger than " + std::to_string(kMaxInputBytes >> 20) +
                       " MiB; ctap reads no input that large");
  }
  if (in.bad()) throw InputError(path + ": cannot read file");
  return text;
}

void write_text_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw InputError(path + ": cannot open for writing");
  out << text;
  if (!out) throw InputError(path + ": write failed");
}

void write_text_file_atomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  write_text_file(tmp, text);
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw InputError(path + ": cannot replace it: " + ec.message());
}

Scenario load_scenario(const std::string& path) {
  if (is_coltrans_file(path)) return load_coltrans(path);
  return parse_scenario(read_text_file(path), path);
}

Suite parse_suite(const std::string& text, const std::string& source) {
  const json j = parse_json_text(text, source);
  const JsonReader r(j, source, "");
  r.require_object({"name", "seed", "note", "scenarios"});
  Suite suite;
  suite.name = r.has("name") ? r["name"].string() : "suite";
  if (r.has("note")) suite.note = r["note"].string();
  const JsonReader list = r["scenarios"];
  for (size_t i = 0; i < list.array_size("a list of scenarios", kMaxScenarios); ++i)
    suite.scenarios.push_back(scenario_from_json(
        j.at("scenarios").at(i), source + ": scenarios[" + std::to_string(i) + "]"));
  return suite;
}

Suite load_suite(const std::string& path) {
  return parse_suite(read_text_file(path), path);
}

Suite load_scenarios(const std::string& path, bool* is_suite_file) {
  if (is_coltrans_file(path)) {
    if (is_suite_file) *is_suite_file = false;
    Suite suite;
    suite.scenarios.push_back(load_coltrans(path));
    suite.name = suite.scenarios.front().name;
    return suite;
  }
  const std::string text = read_text_file(path);
  const json j = parse_json_text(text, path);
  const bool suite_file = j.is_object() && j.contains("scenarios");
  if (is_suite_file) *is_suite_file = suite_file;
  if (suite_file) return parse_suite(text, path);
  Suite suite;
  suite.scenarios.push_back(scenario_from_json(j, path));
  suite.name = suite.scenarios.front().name;
  return suite;
}

RobotParams robot_from_json(const json& j, const std::string& source, const std::string& key) {
  return read_robot(JsonReader(j, source, key));  // validated there
}

json to_json(const RobotParams& r) {
  json j;
  j["ground_anchors"] = vec_list(r.ground_anchors);
  j["aerial_cable_lengths"] = r.aerial_cable_lengths;
  j["platform_mass"] = r.platform_mass;
  j["max_speed_aerial"] = r.max_speed_aerial;
  j["max_rate_winch"] = r.max_rate_winch;
  j["tension_min"] = r.tension_min;
  j["tension_max_aerial"] = r.tension_max_aerial;
  j["tension_max_ground"] = r.tension_max_ground;
  j["winch_stiffness"] = r.winch_stiffness;
  j["winch_damping"] = r.winch_damping;
  j["max_acceleration"] = r.max_acceleration;
  j["planning_tension_fraction"] = r.planning_tension_fraction;
  j["workspace"] = {{"min", vec(r.workspace.lo)}, {"max", vec(r.workspace.hi)}};
  j["uav_workspace"] = {{"min", vec(r.uav_workspace.lo)}, {"max", vec(r.uav_workspace.hi)}};
  j["min_height_platform"] = r.min_height_platform;
  j["min_height_uav"] = r.min_height_uav;
  j["min_uav_distance"] = r.min_uav_distance;
  auto radii = [](const BodyRadii& b) {
    return json{{"platform", b.platform}, {"uav", b.uav}, {"cable", b.cable}};
  };
  j["physical_radii"] = radii(r.physical);
  j["planning_radii"] = radii(r.planning);
  j["reach_tolerance"] = r.reach_tolerance;
  return j;
}

json to_json(const Scenario& s) {
  json j;
  j["name"] = s.name;
  j["robot"] = to_json(s.robot);
  j["obstacles"] = json::array();
  for (const Obstacle& o : s.obstacles) {
    json obstacle;
    if (o.is_cuboid()) {
      obstacle = {{"center", vec(o.bottom_center())}, {"size", vec(o.size())}};
    } else {
      json faces = json::array();
      for (const auto& f : o.mesh_faces()) faces.push_back({f[0], f[1], f[2]});
      obstacle = {{"vertices", vec_list(o.mesh_vertices())}, {"faces", faces}};
    }
    write_motion(o.motion(), obstacle);
    j["obstacles"].push_back(std::move(obstacle));
  }
  j["start"] = vec(s.start);
  j["start_aerial"] = vec_list(s.start_aerial);
  j["target"] = vec(s.target);
  j["obstacle_velocity"] = vec(s.obstacle_velocity);
  return j;
}

json to_json(const Suite& s) {
  json j;
  j["name"] = s.name;
  if (!s.note.empty()) j["note"] = s.note;
  j["scenarios"] = json::array();
  for (const Scenario& sc : s.scenarios) j["scenarios"].push_back(to_json(sc));
  return j;
}

}  // namespace ctap
