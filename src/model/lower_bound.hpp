// A lower bound on the platform's path length: the shortest path of a point from start to target
// that keeps the planning clearance from every obstacle.
#pragma once

#include <vector>

#include "ctap/model/obstacle.hpp"

namespace ctap {

struct PathBound {
  double length = 0.0;     // [m]
  std::vector<Vec3> path;  // start, bend points on obstacle edges, target
};

// Each cuboid inflated by `clearance` (its Minkowski sum with a ball) is replaced by an inscribed
// union of boxes, the cuboid grown by clearance * v for seven unit directions v; a convex mesh is
// used as it is. The geodesic around these polyhedra is found on a visibility graph over points on
// their edges, then its bend points are slid along their edges to the local optimum. Because the
// polyhedra lie inside the true clearance region, the result is a lower bound up to the
// discretisation of the edges (well under a millimetre for obstacles of this size). With more than
// kMaxBoundObstacles obstacles, only that many nearest to the straight line are used: a looser
// bound, found in bounded time.
inline constexpr size_t kMaxBoundObstacles = 4;
// Paths stay above `floor` (the bottom of the platform's workspace).
PathBound path_length_lower_bound(const Vec3& start, const Vec3& target,
                                  const std::vector<Obstacle>& obstacles, double clearance,
                                  double floor = 0.0);
// The bound of a scenario's platform: start to target, its planning radius as the clearance,
// above the workspace's floor.
PathBound path_length_lower_bound(const struct Scenario& scenario);
// [s] The least time to cover that bound at `speed_margin` of the slowest actuator's limit (the
// UAVs' speed, and the winches' rate when the team has winches), at least `at_least`.
double shortest_duration(const struct Scenario& scenario, double speed_margin = 0.85,
                         double at_least = 1.0);

}  // namespace ctap
