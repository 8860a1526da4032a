#include "ctap/optim/screening.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <sstream>

#include "ctap/model/geometry.hpp"
#include "ctap/model/stopwatch.hpp"
#include "ctap/optim/transcription.hpp"

namespace ctap::optim {

std::vector<int> obstacles_near(const Scenario& scenario, const Trajectory& path, double distance,
                                const std::vector<int>& among) {
  const RobotParams& robot = scenario.robot;
  std::vector<std::vector<Obstacle>> single;
  for (int o : among) single.push_back({scenario.obstacles[o]});
  std::vector<bool> near(among.size(), false);
  auto check = [&](const Configuration& q) {
    for (size_t i = 0; i < among.size(); ++i)
      if (!near[i] && clearance(robot, single[i], q, robot.planning).value < distance)
        near[i] = true;
  };
  // the points of the path, and between them up to 8 more, about 5 cm apart
  for (int k = 0; k < path.size(); ++k) {
    check(path.configuration(k));
    if (k + 1 == path.size()) break;
    const double gap = (path.platform[k + 1] - path.platform[k]).norm();
    const int sub = std::clamp(static_cast<int>(std::ceil(gap / 0.05)), 1, 8);
    for (int s = 1; s < sub; ++s)
      check(path.configuration_at(path.t[k] + (path.t[k + 1] - path.t[k]) * s / sub));
  }
  std::vector<int> out;
  for (size_t i = 0; i < among.size(); ++i)
    if (near[i]) out.push_back(among[i]);
  return out;
}

std::vector<char> bodies_near(const Transcription& whole, const Eigen::VectorXd& x,
                              double distance) {
  const std::vector<SweptBody>& bodies = whole.swept_bodies();
  std::vector<char> near(bodies.size(), 1);
  std::array<Vec3, 4> pts;
  for (size_t b = 0; b < bodies.size(); ++b) {
    const SweptBody& body = bodies[b];
    const Obstacle& obstacle = whole.geometries()[body.geometry];
    if (!obstacle.is_cuboid() || body.points.size() > pts.size()) continue;
    const int count = static_cast<int>(body.points.size());
    Aabb hull{Vec3::Constant(INFINITY), Vec3::Constant(-INFINITY)};
    for (int i = 0; i < count; ++i) {
      pts[i] = body.points[i].eval(x.data());
      hull.lo = hull.lo.cwiseMin(pts[i]);
      hull.hi = hull.hi.cwiseMax(pts[i]);
    }
    // the gap between the points' bounding box and the box bounds the hull's distance from below:
    // most bodies are that far (with a little slack, so that rounding decides nothing)
    const Aabb& box = obstacle.bounds();
    const Vec3 gap = (box.lo - hull.hi).cwiseMax(hull.lo - box.hi).cwiseMax(0.0);
    if (gap.norm() - body.margin >= distance + 1e-9) {
      near[b] = 0;
      continue;
    }
    near[b] = hull_box_distance(pts.data(), count, box) - body.margin < distance;
  }
  return near;
}

OptimizerResult optimize_screened(const Scenario& scenario, const OptimizerOptions& options,
                                  const std::optional<Trajectory>& guess,
                                  const std::string& guess_name,
                                  const ScreeningOptions& screening) {
  const int total = static_cast<int>(scenario.obstacles.size());
  if (total <= screening.solve_whole_up_to) return optimize(scenario, options, guess, guess_name);

  const auto t0 = std::chrono::steady_clock::now();
  // the whole scene's intervals, whatever the subset
  OptimizerOptions opt = options;
  opt.transcription.intervals = interval_count(scenario, opt.transcription);
  Scenario sub = scenario;
  sub.obstacles.clear();
  const Trajectory start_path =
      guess ? *guess : Transcription(sub, opt.transcription).straight_line_guess();

  std::vector<int> all(total), active;
  for (int o = 0; o < total; ++o) all[o] = o;
  active = obstacles_near(scenario, start_path, screening.near, all);

  OptimizerResult sum;
  std::optional<Trajectory> from = guess;
  for (int round = 1;; ++round) {
    sub.obstacles.clear();
    for (int o : active) sub.obstacles.push_back(scenario.obstacles[o]);
    OptimizerResult r = optimize(sub, opt, from, guess_name);
    r.iterations += sum.iterations;
    r.solve_time_s += sum.solve_time_s;
    r.ipopt_time_s += sum.ipopt_time_s;
    r.ipopt_clock_reads += sum.ipopt_clock_reads;
    std::vector<int> rest;
    for (int o : all)
      if (!std::binary_search(active.begin(), active.end(), o)) rest.push_back(o);
    const std::vector<int> added = r.plan.size() > 0
                                       ? obstacles_near(scenario, r.plan, screening.margin, rest)
                                       : std::vector<int>{};
    std::ostringstream note;
    note << " (screened: " << active.size() << " of " << total << " obstacles, " << round
         << (round == 1 ? " solve)" : " solves)");
    if (added.empty() || !r.ok() || round >= screening.max_rounds || r.deadline_passed) {
      r.initial_guess += note.str();
      r.solve_time_s = seconds_since(t0);  // the screening's own work included
      if (!added.empty() && r.ok()) {
        r.status = SolveStatus::kFailed;  // near an obstacle the NLP did not hold
        r.ipopt_status += " (near unscreened obstacles after the last round)";
      }
      return r;
    }
    active.insert(active.end(), added.begin(), added.end());
    std::sort(active.begin(), active.end());
    sum = r;
    from = r.plan;  // the next round starts from this solution (named as the first guess)
  }
}

}  // namespace ctap::optim
