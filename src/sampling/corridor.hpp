// The route seed: how the platform gets through, found before the optimizer runs. A grid search
// for the platform alone with the clearance the team needs, string-pulled, with the UAV formation
// placed along it waypoint by waypoint. Where no way exists it says which passage is too narrow.
#pragma once

#include <string>
#include <vector>

#include "ctap/model/scenario.hpp"
#include "ctap/model/stopwatch.hpp"
#include "ctap/model/trajectory.hpp"

namespace ctap::sampling {

struct CorridorOptions {
  int max_cells = 60000;           // the search grid's cells (its spacing follows, >= min_cell)
  double min_cell = 0.02;          // [m]
  double waypoint_spacing = 0.05;  // [m] between the formation's placements along the route
  double speed_margin = 0.85;      // time-parameterisation at this fraction of the limits
  bool place_formation = true;     // false: the route alone (no guess)
  // Ways solved at once by opt-route and auto: the shortest, then each next one searched with the
  // routes before it made costly (`avoid`), kept where it takes another way.
  int ways = 1;
  // Another way: steps within `avoid_radius` of these routes' segments (a route per list, from
  // earlier searches) cost `avoid_factor` times their length, so the search takes a different
  // way where one exists.
  std::vector<std::vector<Vec3>> avoid;
  double avoid_radius = 0.15;  // [m]
  double avoid_factor = 4.0;
  Deadline deadline;
};

struct CorridorResult {
  bool found = false;          // a route from start to target with the clearance the team needs
  std::vector<Vec3> route;     // the platform's route, string-pulled
  Trajectory guess;            // the team along the route, time-parameterised
  int placements_invalid = 0;  // waypoints where no valid formation was found (guess kept)
  double narrowest = 0.0;      // [m] the least excess clearance along the route (route_excess)
  // not found, and shown: every way's narrowest passage is too narrow by more than the grid's
  // resolution (else the search is inconclusive: no way found on its grid)
  bool no_way = false;
  std::string reason;  // when not found: which passage is too narrow, and for whom
  double time_s = 0.0;
  bool out_of_time = false;
};

// An obstacle the UAVs cannot fly over or under at the platform's height (a pole, a wall): it
// spans the UAVs' box from the floor up.
bool spans_uav_height(const RobotParams& robot, const Aabb& box);

// [m] The distance from p to a route (a polyline).
double distance_to_route(const std::vector<Vec3>& route, const Vec3& p);

// The excess clearance of the platform at p, in metres beyond what the team needs there (negative:
// no legal configuration passes p): the platform's planning radius from every obstacle; each
// winch cable, anchor to p, its cable radius; and, from an obstacle that spans the UAVs' whole
// height range (a pole or wall they cannot fly over), a UAV's planning radius horizontally, as
// every UAV must pass through any gap that the platform passes.
double route_excess(const Scenario& scenario, const Vec3& p);

// The route seed for `scenario` (obstacles where they stand at t = 0).
CorridorResult corridor_guess(const Scenario& scenario, const CorridorOptions& options = {});

// Whether the straight line start -> target is clear for the team: route_excess >= 0 and the
// start's formation carried along it clear of every obstacle with the planning radii (sampled
// every `step` m; no nearer than the start and target themselves are).
bool straight_line_clear(const Scenario& scenario, double step = 0.02);

}  // namespace ctap::sampling
