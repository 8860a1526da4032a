// The sampling stage: OMPL planning in configuration space (platform position and each UAV's
// direction on its cable sphere), and Ceres repair of configurations. No OMPL or Ceres types here.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ctap/model/configuration.hpp"
#include "ctap/model/scenario.hpp"
#include "ctap/model/stopwatch.hpp"
#include "ctap/model/trajectory.hpp"

namespace ctap::sampling {

// The values of SamplerOptions::planner.
inline std::vector<std::string> sampler_planner_names() {
  return {"rrtconnect", "rrtstar", "prm"};
}

struct SamplerOptions {
  std::string planner = "rrtconnect";  // OMPL's: rrtconnect | rrtstar | prm
  double time_limit = 2.0;             // [s] for the OMPL solve
  std::uint64_t seed = 1;
  int goal_placements = 4;         // UAV placements tried at the target
  double max_polar_deg = 75.0;     // UAV directions within this angle of vertical
  double resolution = 0.004;       // validity-checking resolution (fraction of the extent)
  int shortcut_attempts = 600;     // seeded shortcutting after the solve
  double waypoint_spacing = 0.02;  // [m] of state-space distance between output samples
  double speed_margin = 0.85;      // time-parameterisation at this fraction of the limits
  // Stop by this moment (PlanOptions::time_limit_s): the OMPL solve gets at most what is left,
  // shortcutting stops early (default: none)
  Deadline deadline;
};

struct SamplerResult {
  bool solved = false;       // an exact path start -> target
  std::string status;        // OMPL's planner status, e.g. "Exact solution"
  double time_s = 0.0;       // wall time: goal placement, planning, simplification
  int states = 0;            // waypoints in the output
  Trajectory trajectory;     // time-parameterised at the speed limits
  bool out_of_time = false;  // the deadline came before an exact path (trajectory: OMPL's best)
  bool shortened = true;     // false: the deadline cut shortcutting short
};

SamplerResult sample_path(const Scenario& scenario, const SamplerOptions& options);

// A given path (e.g. the learned rollout) joined to the target and shortcut the way
// sample_path's own is, with the planning radii. The join: from the path's latest valid state by
// a valid motion to a valid configuration at the target (the path's end carried there, else one
// of sample_path's placements). Not solved when no such join exists.
SamplerResult shortcut_path(const Scenario& scenario, const Trajectory& path,
                            const SamplerOptions& options);

// Ceres least squares onto the feasible set: cable closure, equilibrium with tension bounds, and
// clearance (planning radii), heights and UAV separation as hinge residuals, staying near `q`.
struct RepairResult {
  bool valid = false;  // check_configuration passes afterwards
  Configuration q;
  double final_cost = 0.0;
  int iterations = 0;
};
RepairResult repair_configuration(const RobotParams& robot, const std::vector<Obstacle>& obstacles,
                                  const Configuration& q, bool fix_platform);

}  // namespace ctap::sampling
