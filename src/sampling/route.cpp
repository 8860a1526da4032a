#include "ctap/sampling/route.hpp"

#include <algorithm>
#include <chrono>

#include "ctap/model/geometry.hpp"

namespace ctap::sampling {

bool route_motion_clear(const Scenario& scenario, const Vec3& a, const Vec3& b) {
  const RobotParams& robot = scenario.robot;
  for (const Obstacle& o : scenario.obstacles) {
    const Aabb& box = o.bounds();  // a mesh's bounding box: conservative
    if (segment_box_distance(a, b, box) < robot.planning.platform) return false;
    for (const Vec3& g : robot.ground_anchors) {
      const Vec3 sweep[3] = {g, a, b};  // a winch cable's sweep as the platform moves a -> b
      if (hull_box_distance(sweep, 3, box) < robot.planning.cable) return false;
    }
  }
  return true;
}

std::vector<Vec3> shorten_route(const Scenario& scenario, const std::vector<Vec3>& path) {
  if (path.size() < 2) return path;
  std::vector<Vec3> out{path.front()};
  size_t i = 0;
  const size_t last = path.size() - 1;
  while (i < last) {
    size_t j = last;
    while (j > i + 1 && !route_motion_clear(scenario, path[i], path[j])) --j;
    out.push_back(path[j]);
    i = j;
  }
  return out;
}

Trajectory along_route(const RobotParams& robot, const Trajectory& guess,
                       const std::vector<Vec3>& route) {
  if (guess.size() < 2 || guess.duration() <= 0.0 || route.empty()) return guess;
  std::vector<double> along(route.size(), 0.0);  // arc length at each route point
  for (size_t k = 1; k < route.size(); ++k)
    along[k] = along[k - 1] + (route[k] - route[k - 1]).norm();
  Trajectory out = Trajectory::for_robot(robot);
  const double t0 = guess.t.front();
  size_t k = 0;  // the route segment [k, k+1] of the current sample
  for (int j = 0; j < guess.size(); ++j) {
    const double s = along.back() * (guess.t[j] - t0) / guess.duration();
    while (k + 2 < route.size() && along[k + 1] < s) ++k;
    const double len = k + 1 < route.size() ? along[k + 1] - along[k] : 0.0;
    const Vec3 p = len > 0.0 ? Vec3(route[k] + std::clamp((s - along[k]) / len, 0.0, 1.0) *
                                                   (route[k + 1] - route[k]))
                             : route[k];
    Configuration q = guess.configuration(j);
    for (Vec3& a : q.aerial) a += p - q.platform;
    q.platform = p;
    out.push_back(guess.t[j], q, winch_lengths(robot, p));
  }
  return out;
}

std::vector<Vec3> platform_route(const Scenario& scenario, const SamplerOptions& options,
                                 double* seconds) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<Vec3> route;
  if (route_motion_clear(scenario, scenario.start, scenario.target)) {
    route = {scenario.start, scenario.target};
  } else {
    const SamplerResult r = sample_path(scenario, options);
    if (r.solved && !r.trajectory.platform.empty()) {
      std::vector<Vec3> path = r.trajectory.platform;
      path.front() = scenario.start;
      path.back() = scenario.target;
      route = shorten_route(scenario, path);
    }
  }
  if (seconds)
    *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return route;
}

}  // namespace ctap::sampling
