// A route for the platform alone, start to target: what the learned planner's agents follow
// (rl::EnvConfig::route), in the way PRM-RL (Faust et al. 2018) has a learned local policy follow
// a sampling planner's waypoints.
#pragma once

#include <vector>

#include "ctap/model/scenario.hpp"
#include "ctap/model/trajectory.hpp"
#include "ctap/sampling/sampler.hpp"

namespace ctap::sampling {

// Whether the platform moving straight a -> b keeps its planning radius from every box and each
// winch cable (anchor to platform, which sweeps the triangle anchor, a, b) its cable radius. Exact
// for boxes; a mesh obstacle counts as its bounding box. The UAVs and their cables are left to
// the agents.
bool route_motion_clear(const Scenario& scenario, const Vec3& a, const Vec3& b);

// `path` string-pulled: from each kept point, the farthest later point it reaches clear
// (route_motion_clear); the first and last points stay.
std::vector<Vec3> shorten_route(const Scenario& scenario, const std::vector<Vec3>& path);

// The guess laid along `route` (a platform path from its start to its end, e.g. its own
// string-pulled: shorten_route), travelled at a constant speed over the guess's duration; the UAVs
// keep their offsets from the platform at every sample, the winches their taut lengths, and the
// tensions are dropped (an optimizer's start derives its own).
Trajectory along_route(const RobotParams& robot, const Trajectory& guess,
                       const std::vector<Vec3>& route);

// The straight line when it is clear; else sample_path's platform positions, shortened; empty when
// sample_path finds no path. `seconds`: the wall time it took. Moving obstacles count where they
// stand at the start (the agents following the route see them move).
std::vector<Vec3> platform_route(const Scenario& scenario, const SamplerOptions& options,
                                 double* seconds = nullptr);

}  // namespace ctap::sampling
