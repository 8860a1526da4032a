#include "ctap/sampling/forest.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "ctap/model/coltrans.hpp"
#include "ctap/model/random.hpp"
#include "ctap/model/stopwatch.hpp"
#include "ctap/sampling/corridor.hpp"

namespace ctap::sampling {

namespace {

constexpr double kPole = 0.1, kPoleHeight = 3.0;  // [m] width, height

// The coltrans team of n UAVs on 0.5 m cables, its payload box and start formation as their
// files have them (UAVs spread evenly in azimuth, 1.1 rad of elevation)
Scenario uav_team(int n) {
  nlohmann::json problem;
  problem["numofcables"] = n;
  problem["cables"]["lengths"] = std::vector<double>(n, 0.5);
  problem["environment"]["min"] = {-1.0, -1.2, 0.0};
  problem["environment"]["max"] = {1.0, 2.2, 0.5};
  problem["environment"]["obstacles"] = nlohmann::json::array();
  std::vector<double> start{0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 1.0};
  std::vector<double> goal{0.0, 2.0, 0.0, 0.0, 0.0, 0.0, 1.0};
  for (int i = 0; i < n; ++i) {
    const double az = M_PI / 2 + 2 * M_PI * i / n;
    for (auto* v : {&start, &goal}) {
      v->push_back(az);
      v->push_back(1.1);
    }
  }
  problem["payload"]["start"] = start;
  problem["payload"]["goal"] = goal;
  problem["payload"]["shape"] = {{"type", "sphere"}, {"size", 0.01}};
  return coltrans_scenario(problem, "forest suite");
}

// The paper's team, carried along its winches' axis (the winch cables then sweep the vertical
// plane of the way, where no pole may stand)
Scenario paper_team() {
  Scenario s;
  s.start = {-0.9, 0.0, 0.5};
  s.target = {0.9, 0.0, 0.5};
  s.start_aerial = default_aerial_placement(s.robot, s.start);
  return s;
}

}  // namespace

std::vector<std::string> forest_team_names() {
  return {"uavs", "paper"};
}

Suite generate_forest_suite(int count, std::uint64_t seed, const std::string& team) {
  const std::vector<std::string> teams = forest_team_names();
  if (std::find(teams.begin(), teams.end(), team) == teams.end())
    throw InputError("forest suite: expected a team of uavs or paper, got '" + team + "'");
  if (count < 1 || count > static_cast<int>(kMaxScenarios))
    throw InputError("forest suite: count: expected 1 to " + std::to_string(kMaxScenarios) +
                     " cases, got " + std::to_string(count));
  Suite suite;
  suite.name = team == "paper" ? "forest-paper" : "forest";
  const bool uavs = team == "uavs";
  for (std::uint64_t attempt = 0; static_cast<int>(suite.scenarios.size()) < count; ++attempt) {
    if (stop_requested()) throw Interrupted(suite.name + " suite: stopped");
    if (attempt > 200u * static_cast<std::uint64_t>(count) + 200u)
      throw InputError("forest suite: no forest with a way through among " +
                       std::to_string(attempt) + " draws");
    const int index = static_cast<int>(suite.scenarios.size());
    Scenario s = uavs ? uav_team(2 + index % 5) : paper_team();
    Rng rng(Rng::derive(seed, 0x20000 + attempt));
    // UAVs alone: 6-12 poles between start and target (along y), across the payload's box, the
    // first within 0.1 m of the straight line. The paper's team: 4-8 poles between start and
    // target (along x) within 1 m of the line, the first 0.1-0.3 m beside it (its UAVs fly 0.5 m
    // to either side)
    const int poles = static_cast<int>(uavs ? rng.uniform(6.0, 13.0) : rng.uniform(4.0, 9.0));
    for (int k = 0; k < poles; ++k) {
      double along = 0.0, across = 0.0;
      if (uavs) {
        along = rng.uniform(s.start.y() + 0.5, s.target.y() - 0.5);
        across = k == 0 ? rng.uniform(-0.1, 0.1) : rng.uniform(-1.0, 1.0);
      } else {
        along = rng.uniform(-0.5, 0.5);
        across = k == 0 ? (rng.uniform() < 0.5 ? -1.0 : 1.0) * rng.uniform(0.1, 0.3)
                        : rng.uniform(-1.0, 1.0);
      }
      const Vec3 c = uavs ? Vec3(across, along, 0.0) : Vec3(along, across, 0.0);
      s.obstacles.push_back(Obstacle::cuboid(c, {kPole, kPole, kPoleHeight}));
    }
    char name[48];
    std::snprintf(name, sizeof(name), "%s-%03d", suite.name.c_str(), index);
    s.name = name;
    try {
      validate_scenario(s, "forest suite");
    } catch (const InputError&) {
      continue;
    }
    const ConfigurationCheck start =
        check_configuration(s.robot, s.obstacles, s.start_configuration(), s.robot.planning);
    if (!start.valid()) continue;
    if (!find_placement(s.robot, s.obstacles, s.target, Rng::derive(seed, attempt), 400)) continue;
    // a way through with the margin: searched with radii that much larger
    Scenario wider = s;
    wider.robot.planning.platform += kForestPassageMargin;
    wider.robot.planning.uav += kForestPassageMargin;
    wider.robot.planning.cable += kForestPassageMargin;
    CorridorOptions options;  // a fine grid of its own: the suite does not follow the planner's
    options.max_cells = 1000000;
    options.min_cell = 0.02;
    options.place_formation = false;
    if (!corridor_guess(wider, options).found) continue;
    suite.scenarios.push_back(std::move(s));
  }
  return suite;
}

}  // namespace ctap::sampling
