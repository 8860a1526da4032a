// Scenarios and suites: the files users write (docs/scenario.md), with strict validation.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "ctap/model/configuration.hpp"
#include "ctap/model/obstacle.hpp"
#include "ctap/model/robot.hpp"

namespace ctap {

// Bad input: the message names the file, the key and what was expected.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Scenario {
  std::string name = "scenario";
  RobotParams robot;
  std::vector<Obstacle> obstacles;
  Vec3 start{0.0, 0.0, 0.5};
  std::vector<Vec3> start_aerial;  // filled with the default placement when not given
  Vec3 target{0.0, 0.0, 0.5};
  // [m/s], constant, of every obstacle (on top of each one's own motion, Obstacle::motion)
  Vec3 obstacle_velocity = Vec3::Zero();

  Configuration start_configuration() const { return {start, start_aerial}; }
  bool obstacles_move() const;
  // Whether obstacle o moves (its own motion or obstacle_velocity).
  bool obstacle_moves(size_t o) const;
  // Obstacle o's velocity at time t (its motion's and obstacle_velocity).
  Vec3 obstacle_velocity_at(size_t o, double t) const;
};

struct Suite {
  std::string name;
  std::vector<Scenario> scenarios;
  std::string note;  // how a generated suite was made, where that needs saying
};

// The paper's real-world case (docs/model.md section 7), the embedded default scenario.
Scenario realworld_scenario();

// Parse and validate. `source` (a file name) prefixes every error message.
Scenario scenario_from_json(const nlohmann::json& j, const std::string& source);
Scenario parse_scenario(const std::string& text, const std::string& source);
Scenario load_scenario(const std::string& path);
Suite parse_suite(const std::string& text, const std::string& source);
Suite load_suite(const std::string& path);
// A scenario file or a suite file, told apart by its "scenarios" key; a scenario gives a suite of
// one. Files named *.yaml or *.yml are coltrans-planning problems (model/coltrans.hpp), here and
// in load_scenario.
Suite load_scenarios(const std::string& path, bool* is_suite_file = nullptr);

// Geometric validation beyond the file's types: start, target and ground anchors outside every
// obstacle, start and target inside the workspace, start UAVs on their cable spheres.
void validate_scenario(const Scenario& s, const std::string& source);
// Throws InputError naming the bound when the robot's tension ratings cannot hold the platform
// at the start (part of validate_scenario).
void check_start_tensions(const Scenario& s, const std::string& source);

// The scenario as understood, defaults filled in.
nlohmann::json to_json(const Scenario& s);
nlohmann::json to_json(const Suite& s);
nlohmann::json to_json(const RobotParams& r);
// A robot object as a scenario's "robot" key holds it (defaults for what it leaves out), found at
// `key` of `source` ("" : the top level); InputError naming both when bad.
RobotParams robot_from_json(const nlohmann::json& j, const std::string& source,
                            const std::string& key = "robot");

// Limits of what ctap reads: any input larger or deeper is bad input, not an allocation or a
// recursion without bound.
constexpr size_t kMaxInputBytes = size_t{64} << 20;  // a file
constexpr int kMaxJsonDepth = 64;                    // nesting of JSON arrays and objects
constexpr size_t kMaxObstacles = 1000;               // per scenario
constexpr size_t kMaxMeshVertices = 10000;           // per obstacle (and faces)
constexpr size_t kMaxScenarios = 100000;             // per suite
constexpr size_t kMaxCables = 16;                    // aerial, and ground

// Read a whole file (at most kMaxInputBytes); throws InputError naming it when it cannot be read.
std::string read_text_file(const std::string& path);
// Parse JSON text (NaN and Infinity tokens kept for the readers to name); throws InputError with
// the line and column of a syntax error, for inputs over the limits above too.
nlohmann::json parse_json_text(const std::string& text, const std::string& source);
// Write a whole file; throws InputError naming it when it cannot be written.
void write_text_file(const std::string& path, const std::string& text);
// The same, atomically: written beside it as PATH.tmp, then renamed over it (a reader, or a
// process killed midway, sees the old file or the new one, never a part).
void write_text_file_atomic(const std::string& path, const std::string& text);

// Ranges of a random case around one cuboid obstacle (defaults: the paper suite's).
struct CaseRanges {
  std::string name = "paper";
  Vec3 size_lo{0.1, 0.1, 0.2}, size_hi{0.5, 0.5, 1.0};  // length, width, height [m]
  double center_radius = 0.8;                           // obstacle centre within this of the origin
  bool with_obstacle = true;  // false: the target is drawn the same way, the obstacle removed
  double target_max_distance = 1e9;  // reject targets farther than this from the start [m]
};
// One case drawn from `rng`, or nullopt when its start or target is infeasible (draw again).
std::optional<Scenario> random_case(class Rng& rng, int index, const CaseRanges& ranges);

// The seeded paper suite of docs/model.md section 7: `count` cases, each one's start and target
// statically feasible and clear of the obstacle. Deterministic per (count, seed).
Suite generate_paper_suite(int count, std::uint64_t seed);

// A cluttered case: `boxes` small cuboids (0.08-0.2 m wide, 0.2-0.7 m tall) scattered over the
// disc of radius 1.8 m around the start (0, 0, 0.5), none over the start or the target; the
// target 0.8-1.6 m from the start, 0.3-1.0 m up. Nullopt when the start or the target is
// infeasible (draw again).
std::optional<Scenario> clutter_case(class Rng& rng, int index, int boxes);
// `count` cluttered cases ("clutterN-000", ...), deterministic per (count, boxes, seed).
Suite generate_clutter_suite(int count, int boxes, std::uint64_t seed);

// Ranges of the wider generator: 0-4 boxes from thin poles to wide low blocks, starts off the
// origin, targets around any box or anywhere reachable. The learned planner trains on one set of
// ranges (its curriculum narrows them) and is validated on another (`validation_ranges`).
struct SceneRanges {
  std::string name = "scene";
  int boxes_lo = 1, boxes_hi = 4;
  Vec3 size_lo{0.05, 0.05, 0.1}, size_hi{0.8, 0.8, 1.5};  // length, width, height [m]
  double box_radius = 1.4;                                // box centres within this of the origin
  double start_radius = 0.5;                              // start within this of the origin
  double start_z_lo = 0.4, start_z_hi = 0.7;
  double target_lo = 0.3, target_hi = 2.0;  // distance from the start [m]
  double target_z_lo = 0.2, target_z_hi = 1.4;
  double near_box = 0.6;  // probability that the target is placed beside a box (else anywhere)
  // every cable at the start below this fraction of its rating (a start off the origin can put
  // a cable at its rating, where any motion overloads it)
  double start_load = 0.7;
  // the first box stands across the straight line from start to target (in the way)
  bool block_line = false;
  RobotParams robot;  // the team (default: the paper's two UAVs and two winches)
  // every length above (and the generator's own offsets) in units of this [m per paper metre]
  double length_scale = 1.0;
  // These ranges for `robot`, every length scaled by its mean aerial cable length over the paper
  // team's 1 m (a team on 0.5 m cables meets boxes, starts and targets half as large and far).
  SceneRanges for_team(const RobotParams& robot) const;
};
// One case drawn from `rng`, or nullopt when no feasible start and target were found (draw again).
std::optional<Scenario> scene_case(class Rng& rng, int index, const SceneRanges& ranges);
// The validation generator's ranges: wider than training's (boxes farther out, starts farther
// from the origin, targets up to 2.4 m away) and a box always in the way.
SceneRanges validation_ranges();
// `count` cases of the validation generator ("validation-000", ...), deterministic per (count,
// seed, robot); its seeds are drawn from their own stream, apart from the paper suite's and
// training's. `robot`: the team.
Suite generate_validation_suite(int count, std::uint64_t seed, const RobotParams& robot = {});

}  // namespace ctap
