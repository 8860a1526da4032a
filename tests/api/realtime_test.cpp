// The receding-horizon planner against the clock: re-solved plans take effect after their
// latency, stitched to where the robot is by then; deterministic timing reproduces; a budget too
// short for any re-solve keeps the robot on its plan.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "ctap/api/api.hpp"

namespace ctap {
namespace {

Scenario drifting_building() {
  Scenario s = realworld_scenario();
  s.obstacle_velocity = Vec3(0.0, 0.03, 0.0);
  return s;
}

PlanOptions replan(const std::string& timing, double budget, double period = 0.5) {
  PlanOptions o;
  o.planner = "replan";
  o.replan.timing = timing;
  o.replan.cycle_budget = budget;
  o.replan.period = period;
  return o;
}

// A re-solve given longer than a period (0.35 s budget, 0.2 s period): each plan takes effect
// exactly its latency (0.35 s rounded up to the control period) after it was asked for, the
// robot on the old plan meanwhile; the commanded motion has no jump where plans switch.
TEST(Realtime, AReSolvedPlanTakesEffectExactlyItsLatencyLater) {
  const Scenario s = drifting_building();
  const PlanResult r = solve(s, replan("fixed", 0.35, 0.2));
  ASSERT_TRUE(r.replanning.has_value());
  const Replanning& p = *r.replanning;
  const double dt = s.robot.control_period;
  EXPECT_NEAR(p.latency_s, std::ceil(0.35 / dt - 1e-9) * dt, 1e-12);
  EXPECT_GT(p.latency_s, 0.2);
  ASSERT_GE(p.switch_times_s.size(), 3u);
  ASSERT_EQ(p.asked_times_s.size(), p.compute_s.size());
  // each switch is a re-solve's ask plus the latency; the next ask a period after the switch
  size_t ask = 0;
  for (double t_switch : p.switch_times_s) {
    while (ask < p.asked_times_s.size() && p.asked_times_s[ask] + p.latency_s < t_switch - 1e-9)
      ++ask;
    ASSERT_LT(ask, p.asked_times_s.size());
    EXPECT_NEAR(p.asked_times_s[ask] + p.latency_s, t_switch, 1e-9);
  }
  // stitched: no commanded UAV moves further in a control period than its speed limit allows
  const Trajectory& cmd = r.plan;
  for (int k = 1; k < cmd.size(); ++k)
    for (const auto& a : cmd.aerial)
      EXPECT_LE((a[k] - a[k - 1]).norm(),
                1.05 * s.robot.max_speed_aerial * (cmd.t[k] - cmd.t[k - 1]) + 1e-9)
          << "at " << cmd.t[k] << " s";
  EXPECT_TRUE(r.success) << to_string(r.status) << " " << r.note;
  EXPECT_GT(p.stale_s, 0.0);
}

// Fixed timing does not depend on how fast the machine is: two runs are the same run.
TEST(Realtime, FixedTimingReproducesRunToRun) {
  const Scenario s = drifting_building();
  const PlanResult a = solve(s, replan("fixed", 0.1));
  const PlanResult b = solve(s, replan("fixed", 0.1));
  ASSERT_TRUE(a.replanning && b.replanning);
  EXPECT_EQ(a.replanning->switch_times_s, b.replanning->switch_times_s);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (int k = 0; k < a.trajectory.size(); ++k)
    ASSERT_EQ(a.trajectory.platform[k], b.trajectory.platform[k]) << "at sample " << k;
  EXPECT_EQ(a.status, b.status);
}

// A budget no re-solve can meet (1 microsecond of wall time): every re-solve keeps the previous
// plan, the robot never jumps, and the run ends as the first plan does.
TEST(Realtime, ABudgetTooShortForAnyReSolveKeepsThePlan) {
  const Scenario s = realworld_scenario();
  const PlanResult r = solve(s, replan("wall", 1e-6));
  ASSERT_TRUE(r.replanning.has_value());
  EXPECT_GT(r.replanning->compute_s.size(), 0u);
  EXPECT_EQ(r.replanning->kept, static_cast<int>(r.replanning->compute_s.size()));
  EXPECT_TRUE(r.replanning->switch_times_s.empty());
  EXPECT_TRUE(r.success) << to_string(r.status) << " " << r.note;
  EXPECT_GE(r.min_clearance_m, 0.0);
}

// Paused timing: the simulation waits for each solve, plans switch where they are asked for.
TEST(Realtime, PausedTimingSwitchesAtOnce) {
  const PlanResult r = solve(drifting_building(), replan("paused", 0.1));
  ASSERT_TRUE(r.replanning.has_value());
  const Replanning& p = *r.replanning;
  EXPECT_EQ(p.latency_s, 0.0);
  ASSERT_FALSE(p.switch_times_s.empty());
  // every plan takes effect at the moment its re-solve was asked for: the robot is on a stale
  // plan only after a re-solve that kept the previous one, until the next ask (0.5 s)
  for (double t_switch : p.switch_times_s)
    EXPECT_NE(std::find(p.asked_times_s.begin(), p.asked_times_s.end(), t_switch),
              p.asked_times_s.end())
        << t_switch;
  EXPECT_LE(p.stale_s, p.kept * 0.5 + 1e-9);
  EXPECT_TRUE(r.success) << to_string(r.status) << " " << r.note;
}

// A box standing on the target at t = 0 blocks it only if it stays: one walking away leaves it
// for the robot (planners check the target against the obstacles that stay).
TEST(Realtime, ATargetBlockedOnlyAtTheStartIsNotInfeasible) {
  Scenario s = realworld_scenario();
  const Obstacle box = Obstacle::cuboid({0.9, -1.096, 0.0}, {0.3, 0.3, 1.5});
  s.obstacles.push_back(box);
  ASSERT_TRUE(infeasible_endpoints(s, "x").has_value());
  EXPECT_EQ(infeasible_endpoints(s, "x")->status, PlanStatus::kInfeasibleTarget);
  ObstacleMotion away;
  away.velocity = Vec3(0.0, -0.4, 0.0);
  s.obstacles.back() = box.moving(away);
  EXPECT_FALSE(infeasible_endpoints(s, "x").has_value());
}

// The same box walking off the target: no plan exists around it where it stands, so replan holds
// the start until it has seen the box move, then plans around where it is going and arrives.
TEST(Realtime, ReplanWaitsForABoxStandingOnTheTargetToWalkOff) {
  Scenario s = realworld_scenario();
  ObstacleMotion away;
  away.velocity = Vec3(0.0, -0.4, 0.0);
  s.obstacles.push_back(Obstacle::cuboid({0.9, -1.096, 0.0}, {0.3, 0.3, 1.5}).moving(away));
  const PlanResult r = solve(s, replan("fixed", 0.1));
  ASSERT_TRUE(r.replanning.has_value());
  ASSERT_FALSE(r.replanning->switch_times_s.empty());
  // held at the start until the first plan takes effect
  for (int k = 0; k < r.trajectory.size() && r.trajectory.t[k] < 0.5; ++k)
    EXPECT_LT((r.trajectory.platform[k] - s.start).norm(), 2e-3) << "at " << r.trajectory.t[k];
  EXPECT_GT((r.trajectory.configuration_at(2.0).platform - s.start).norm(), 0.02);
  EXPECT_TRUE(r.success) << to_string(r.status) << " " << r.note;
  // a box that stays there leaves the robot where it started, the planner failed
  s.obstacles.back() = Obstacle::cuboid({0.9, -1.096, 0.0}, {0.3, 0.3, 1.5});
  const PlanResult stays = solve(s, replan("fixed", 0.1));
  EXPECT_FALSE(stays.success);
  EXPECT_NE(stays.status, PlanStatus::kCollision);
}

}  // namespace
}  // namespace ctap
