#include "ctap/model/coltrans.hpp"

#include <cmath>
#include <filesystem>

#include "ctap/model/json_reader.hpp"
#include "ctap/model/yaml.hpp"

namespace ctap {

namespace {

// `count` finite numbers
std::vector<double> numbers(const JsonReader& r, size_t count, const std::string& what) {
  const std::string expected = std::to_string(count) + " numbers (" + what + ")";
  if (r.array_size(expected, kMaxCables * 16) != count) r.fail(expected);
  std::vector<double> out;
  for (size_t k = 0; k < count; ++k) out.push_back(r.at(k).number(expected));
  return out;
}

Aabb box_of(const JsonReader& env) {
  const std::vector<double> lo = numbers(env["min"], 3, "the payload box's lower corner");
  const std::vector<double> hi = numbers(env["max"], 3, "the payload box's upper corner");
  const Aabb box{{lo[0], lo[1], lo[2]}, {hi[0], hi[1], hi[2]}};
  if (!(box.lo.array() < box.hi.array()).all())
    env["max"].fail_plain("expected a corner above environment.min on every axis");
  return box;
}

}  // namespace

bool is_coltrans_file(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  return ext == ".yaml" || ext == ".yml";
}

Scenario coltrans_scenario(const nlohmann::json& problem, const std::string& source,
                           const ColtransTeam& team) {
  const JsonReader r(problem, source, "");
  r.require_object({"numofcables", "environment", "payload", "cables", "plannerType", "timelimit",
                    "interpolate"});
  const double count = r["numofcables"].number("a number of cables from 1 to 16");
  if (count != std::floor(count) || count < 1 || count > kMaxCables)
    r["numofcables"].fail("a number of cables from 1 to " + std::to_string(kMaxCables));
  const size_t n = static_cast<size_t>(count);

  const JsonReader cables = r["cables"];
  cables.require_object({"lengths", "attachmentpoints", "min", "max"});
  const std::vector<double> lengths =
      numbers(cables["lengths"], n, "one length per cable, numofcables = " + std::to_string(n));
  for (size_t i = 0; i < n; ++i)
    if (!(lengths[i] > 0)) cables["lengths"].at(i).fail("a positive length");
  if (cables.has("attachmentpoints")) {
    const std::vector<double> at = numbers(cables["attachmentpoints"], 3 * n,
                                           "x, y, z per cable, numofcables = " + std::to_string(n));
    for (double v : at)
      if (v != 0.0)
        cables["attachmentpoints"].fail_plain(
            "expected all zeros (ctap imports point-mass payloads; a rigid payload's attachment "
            "points are not modelled)");
  }
  // the angle bounds are their planner's search ranges; read for their count only
  for (const char* key : {"min", "max"})
    if (cables.has(key))
      numbers(cables[key], 2 * n,
              "azimuth and elevation per cable, numofcables = " + std::to_string(n));

  const JsonReader env = r["environment"];
  env.require_object({"min", "max", "obstacles"});
  const Aabb box = box_of(env);
  Scenario s;
  s.name = "coltrans";
  if (env.has("obstacles")) {
    const JsonReader list = env["obstacles"];
    const size_t m = list.array_size("a list of obstacles", kMaxObstacles);
    for (size_t k = 0; k < m; ++k) {
      const JsonReader o = list.at(k);
      o.require_object({"type", "center", "size"});
      if (o["type"].string() != "box") o["type"].fail("box (the only obstacle type ctap imports)");
      const Vec3 c = o["center"].vec3();
      const Vec3 size = o["size"].vec3(true);
      if ((size.array() <= 0).any()) o["size"].fail("3 positive extents [sx, sy, sz]");
      // their centre is the box's centre; ctap's the centre of its bottom face
      s.obstacles.push_back(Obstacle::cuboid(c - Vec3(0, 0, 0.5 * size.z()), size));
    }
  }

  const JsonReader payload = r["payload"];
  payload.require_object({"start", "goal", "shape"});
  const JsonReader shape = payload["shape"];
  shape.require_object({"type", "size"});
  if (shape["type"].string() != "sphere")
    shape["type"].fail("sphere (ctap imports point-mass payloads)");
  const double payload_radius = shape["size"].positive();
  const std::string layout = "x, y, z, qx, qy, qz, qw, then azimuth and elevation per cable: " +
                             std::to_string(7 + 2 * n) + " for numofcables = " + std::to_string(n);
  const std::vector<double> start = numbers(payload["start"], 7 + 2 * n, layout);
  const std::vector<double> goal = numbers(payload["goal"], 7 + 2 * n, layout);

  RobotParams& robot = s.robot;
  robot.ground_anchors.clear();
  robot.aerial_cable_lengths = lengths;
  robot.platform_mass = team.payload_mass;
  robot.tension_min = team.tension_min;
  robot.tension_max_aerial = team.tension_max;
  robot.workspace = box;
  // the UAVs fly above the payload's box, within a cable's length of it sideways
  double reach = 0.0;
  for (double L : lengths) reach = std::max(reach, L);
  robot.uav_workspace = {box.lo - Vec3(reach, reach, 0), box.hi + Vec3(reach, reach, reach)};
  // no ground: nothing below the boxes' floors
  robot.min_height_platform = box.lo.z();
  robot.min_height_uav = robot.uav_workspace.lo.z();
  robot.min_uav_distance = team.min_uav_distance;
  robot.physical = {payload_radius, team.uav_radius, team.cable_radius};
  robot.planning = {payload_radius + team.margin, team.uav_radius + team.margin,
                    std::max(team.cable_radius + team.margin / 2, robot.planning.cable)};
  try {
    robot.validate();
  } catch (const std::invalid_argument& e) {
    r.fail_plain(e.what());
  }

  s.start = {start[0], start[1], start[2]};
  s.target = {goal[0], goal[1], goal[2]};
  std::vector<double> azimuth(n);
  for (size_t i = 0; i < n; ++i) azimuth[i] = start[7 + 2 * i];
  if (n == 2) {
    // Two cables hold a point mass at rest only in a vertical plane: azimuths exactly opposite.
    // The files write pi as 3.14 (and pi/2 as 1.57); split the small difference between the two
    // (under kMaxAzimuthFix; a UAV moves under a millimetre). A larger one stays, and is named
    // by the start's tension check.
    constexpr double kMaxAzimuthFix = 0.01;  // [rad]
    const double d = std::remainder(azimuth[1] - azimuth[0] - M_PI, 2 * M_PI);
    if (std::abs(d) <= kMaxAzimuthFix) {
      azimuth[0] += 0.5 * d;
      azimuth[1] = azimuth[0] + M_PI;
    }
  }
  for (size_t i = 0; i < n; ++i) {
    const double az = azimuth[i], el = start[8 + 2 * i];
    s.start_aerial.push_back(s.start + lengths[i] * Vec3(std::cos(az) * std::cos(el),
                                                         std::sin(az) * std::cos(el),
                                                         std::sin(el)));
  }
  validate_scenario(s, source);
  return s;
}

Scenario load_coltrans(const std::string& path, const ColtransTeam& team) {
  Scenario s = coltrans_scenario(parse_yaml_subset(read_text_file(path), path), path, team);
  s.name = std::filesystem::path(path).stem().string();
  return s;
}

}  // namespace ctap
