// The oracle behind the fast dynamic suite: the optimizer knowing how the boxes move.
#include <gtest/gtest.h>

#include "ctap/api/api.hpp"
#include "ctap/api/dynamic_suite.hpp"
#include "ctap/optim/outcome.hpp"
#include "ctap/optim/transcription.hpp"

namespace ctap {
namespace {

// A tall box walks across the real-world way at 0.3 m/s: the one-shot plan, made around where the
// box stands at t = 0, runs into it; the oracle's plan, which knows when it will pass, is judged
// a success in the simulation.
TEST(Oracle, KnowingTheMotionPlansAroundABoxCrossingTheWay) {
  Scenario s = realworld_scenario();
  ObstacleMotion walk;
  walk.velocity = Vec3(0.3, 0.0, 0.0);
  s.obstacles.push_back(Obstacle::cuboid({-0.9, -0.7, 0.0}, {0.3, 0.3, 1.8}).moving(walk));
  const PlanResult once = solve(s, PlanOptions{});
  EXPECT_FALSE(once.success) << to_string(once.status);
  const std::optional<Trajectory> plan = oracle_plan(s);
  ASSERT_TRUE(plan.has_value());
  const PlanResult judged = execute_plan(s, *plan, SimOptions{});
  EXPECT_TRUE(judged.success) << to_string(judged.status) << " " << judged.min_clearance_body;
}

// Time-indexed obstacles: at a fixed duration each interval meets the box its obstacle sweeps
// over it (the last until the settling), and T is fixed.
TEST(Oracle, TimeIndexedObstaclesAreTheBoxesSweptOverEachInterval) {
  Scenario s = realworld_scenario();
  ObstacleMotion walk;
  walk.velocity = Vec3(0.1, 0.0, 0.0);
  s.obstacles = {Obstacle::cuboid({0.0, 1.0, 0.0}, {0.2, 0.2, 0.5}).moving(walk)};
  optim::TranscriptionOptions o;
  o.fixed_duration = 10.0;
  o.intervals = 20;
  const optim::Transcription tr(s, o);
  ASSERT_EQ(tr.geometries().size(), 20u);
  for (int k = 0; k < 20; ++k) {
    const Aabb& b = tr.geometries()[k].bounds();
    const double t0 = 0.5 * k, t1 = k + 1 < 20 ? 0.5 * (k + 1) : 10.0 + o.settle_time;
    EXPECT_NEAR(b.lo.x(), -0.1 + 0.1 * t0, 1e-12) << k;
    EXPECT_NEAR(b.hi.x(), 0.1 + 0.1 * t1, 1e-12) << k;
    EXPECT_NEAR(b.lo.y(), 0.9, 1e-12);
  }
  for (const optim::SweptBody& body : tr.swept_bodies())
    EXPECT_EQ(body.geometry, body.obstacle * 20 + body.interval);
  const int T = tr.layout().time();
  EXPECT_EQ(tr.nlp().x_lo[T], 10.0);
  EXPECT_EQ(tr.nlp().x_hi[T], 10.0);
}

// A prediction's horizon: a moving obstacle meets only the intervals that begin before it (here
// 2.2 s: intervals 0-4 of 0.5 s), a static one every interval.
TEST(Oracle, AHorizonKeepsMovingObstaclesOnlyOverTheIntervalsBeforeIt) {
  Scenario s = realworld_scenario();
  ObstacleMotion walk;
  walk.velocity = Vec3(0.1, 0.0, 0.0);
  s.obstacles = {Obstacle::cuboid({0.0, 1.0, 0.0}, {0.2, 0.2, 0.5}).moving(walk),
                 Obstacle::cuboid({0.0, -1.0, 0.0}, {0.2, 0.2, 0.5})};
  optim::TranscriptionOptions o;
  o.fixed_duration = 10.0;
  o.intervals = 20;
  const int all = static_cast<int>(optim::Transcription(s, o).swept_bodies().size());
  o.obstacle_horizon = 2.2;
  const optim::Transcription tr(s, o);
  int moving = 0, still = 0;
  for (const optim::SweptBody& body : tr.swept_bodies()) {
    (body.obstacle == 0 ? moving : still) += 1;
    if (body.obstacle == 0) {
      EXPECT_LT(body.interval, 5);
    }
  }
  EXPECT_EQ(moving * 4, still);  // 5 of 20 intervals
  EXPECT_EQ(moving + still, all * 5 / 8);
}

// The exact check of a time-indexed plan meets a moving obstacle only within the horizon: a robot
// standing where a box arrives after 3 s is accepted at a 1.5 s horizon and rejected without one.
TEST(Oracle, TheExactCheckKeepsToTheHorizon) {
  Scenario s = realworld_scenario();
  ObstacleMotion walk;
  walk.velocity = Vec3(0.0, 0.5, 0.0);
  s.obstacles = {
      Obstacle::cuboid({s.start.x(), s.start.y() - 2.5, 0.0}, {0.3, 0.3, 2.0}).moving(walk)};
  const Configuration q = s.start_configuration();
  std::vector<double> winch;
  for (const Vec3& g : s.robot.ground_anchors) winch.push_back((g - q.platform).norm());
  optim::OptimizerResult r;
  r.status = optim::SolveStatus::kSolved;
  r.time_indexed = true;
  r.plan = Trajectory::for_robot(s.robot);
  for (double t : {0.0, 1.0, 2.0, 3.0, 4.0}) r.plan.push_back(t, q, winch);
  r.obstacle_horizon = 1.5;
  EXPECT_TRUE(optim::to_outcome(s, r).ok);
  r.obstacle_horizon = INFINITY;
  EXPECT_FALSE(optim::to_outcome(s, r).ok);
}

}  // namespace
}  // namespace ctap
