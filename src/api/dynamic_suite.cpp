#include "ctap/api/dynamic_suite.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>

#include "ctap/api/api.hpp"
#include "ctap/model/lower_bound.hpp"
#include "ctap/model/random.hpp"
#include "ctap/model/stopwatch.hpp"
#include "ctap/optim/outcome.hpp"
#include "ctap/sim/result.hpp"

namespace ctap {

namespace {

// the oracle's durations, as multiples of the fastest the actuators allow along the bound
constexpr double kOracleDurations[] = {1.3, 1.8, 2.5, 3.5};
constexpr int kOracleIterations = 300;  // per solve

// A box crossing `point` at time `at`, moving at `speed` in direction `heading`; turning (then
// it turns by `turn` radians `after` seconds past the point, walks on 3 s and stops).
Obstacle crossing_box(Rng& rng, const Vec3& point, double at) {
  const double w = rng.uniform(0.3, 0.5), l = rng.uniform(0.3, 0.5), h = rng.uniform(0.6, 1.8);
  const double speed = rng.uniform(0.1, 0.5), heading = rng.uniform(0, 2 * M_PI);
  const Vec3 v(speed * std::cos(heading), speed * std::sin(heading), 0.0);
  const Vec3 start(point.x() - v.x() * at, point.y() - v.y() * at, 0.0);
  ObstacleMotion m;
  if (rng.uniform() < 0.5) {
    m.velocity = v;
  } else {
    const double after = rng.uniform(0.5, 2.0);
    const double turn = (rng.uniform() < 0.5 ? -1 : 1) * rng.uniform(M_PI / 4, 3 * M_PI / 4);
    const Vec3 v2(std::cos(turn) * v.x() - std::sin(turn) * v.y(),
                  std::sin(turn) * v.x() + std::cos(turn) * v.y(), 0.0);
    m.times = {at + after, at + after + 3.0};
    m.offsets = {v * (at + after), v * (at + after) + v2 * 3.0};
  }
  return Obstacle::cuboid(start, {w, l, h}).moving(m);
}

std::optional<Scenario> dynamic_case(const Scenario& base, std::uint64_t seed) {
  Rng rng(seed);
  Scenario s = base;
  const RobotParams& robot = s.robot;
  const double reach = shortest_duration(s, 0.85, 0.0);  // [s], the fastest
  const int boxes = 1 + static_cast<int>(rng.uniform() * 3);
  for (int b = 0; b < boxes; ++b) {
    // where it crosses: the platform's straight way, or a winch cable's line to it
    const double u = rng.uniform(0.2, 0.9);
    Vec3 point = s.start + u * (s.target - s.start);
    if (robot.n_ground() > 0 && rng.uniform() < 0.5) {
      const Vec3& anchor = robot.ground_anchors[static_cast<int>(rng.uniform() * robot.n_ground())];
      point = anchor + rng.uniform(0.3, 0.8) * (point - anchor);
    }
    s.obstacles.push_back(crossing_box(rng, point, rng.uniform(0.5, 1.5 * reach)));
  }
  // the robot must be clear where it starts, and the target clear of every box's place at t = 0
  const std::vector<Obstacle> now = obstacles_at(s.obstacles, s.obstacle_velocity, 0.0);
  if (!check_configuration(robot, now, s.start_configuration(), robot.planning).valid())
    return std::nullopt;
  for (const Obstacle& o : now)
    if (o.distance(s.target) < robot.planning.platform) return std::nullopt;
  return s;
}

}  // namespace

std::optional<Trajectory> oracle_plan(const Scenario& scenario) {
  const double reach = shortest_duration(scenario);
  // the guess: the default planner's plan around the obstacles where they stand at t = 0 (else
  // the straight line)
  PlanOptions first;
  first.time_limit_s = 10.0;
  const PlanOutcome around = plan(scenario, first);
  const std::optional<Trajectory> guess =
      around.ok ? std::optional<Trajectory>(around.plan) : std::nullopt;
  for (double factor : kOracleDurations) {
    optim::OptimizerOptions o;
    o.transcription.fixed_duration = factor * reach;
    o.max_iterations = kOracleIterations;
    const optim::OptimizerResult r = optim::optimize(scenario, o, guess, "plan around t = 0");
    if (!r.ok()) continue;
    const PlanOutcome out = optim::to_outcome(scenario, r);
    if (!out.ok) continue;
    const PlanResult judged = execute_plan(scenario, out.plan, SimOptions{});
    if (judged.success) return out.plan;
  }
  return std::nullopt;
}

DynamicSuite generate_dynamic_fast_suite(int count, std::uint64_t seed) {
  DynamicSuite out;
  out.suite.name = "dynamic-fast";
  // candidates in batches, judged on two threads, kept in the order drawn
  const Suite bases = generate_paper_suite(std::max(1, count), seed);
  std::uint64_t attempt = 0;
  while (static_cast<int>(out.suite.scenarios.size()) < count) {
    if (stop_requested()) throw Interrupted("dynamic-fast suite: stopped");
    std::vector<std::optional<Scenario>> batch;
    for (int b = 0; b < 8; ++b, ++attempt) {
      const Scenario& base = bases.scenarios[attempt % bases.scenarios.size()];
      batch.push_back(dynamic_case(base, Rng::derive(seed, 9000 + attempt)));
    }
    std::vector<char> solved(batch.size(), 0);
    auto judge_from = [&](size_t first) {
      for (size_t i = first; i < batch.size(); i += 2)
        solved[i] = batch[i] && oracle_plan(*batch[i]).has_value();
    };
    std::thread other(judge_from, 1);
    judge_from(0);
    other.join();
    for (size_t i = 0; i < batch.size(); ++i) {
      if (!batch[i]) continue;
      ++out.candidates;
      if (!solved[i] || static_cast<int>(out.suite.scenarios.size()) >= count) continue;
      char name[40];
      std::snprintf(name, sizeof name, "dynamic-fast-%03d",
                    static_cast<int>(out.suite.scenarios.size()));
      batch[i]->name = name;
      out.suite.scenarios.push_back(std::move(*batch[i]));
    }
  }
  out.suite.note = std::to_string(count) + " of " + std::to_string(out.candidates) +
                   " scenes drawn: those the oracle (the optimizer knowing the boxes' motion) "
                   "solves";
  return out;
}

}  // namespace ctap
