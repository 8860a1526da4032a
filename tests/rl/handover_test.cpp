// The planning rollout's handover: the straight way to the target, appended once it is clear.
#include <gtest/gtest.h>

#include <cmath>

#include "ctap/model/configuration.hpp"
#include "ctap/model/scenario.hpp"
#include "ctap/rl/policy.hpp"
#include "ctap/rl/rollout.hpp"

namespace ctap::rl {
namespace {

// the real-world robot at its start, the target `distance` off along x, a box beside that line
// whose nearest body (the UAV nearer it) passes `gap` beyond its planning radius at the line's end
Scenario beside_the_line(double gap, double distance = 1.5) {
  Scenario s = realworld_scenario();
  s.obstacles.clear();
  s.target = s.start + Vec3(distance, 0.0, 0.0);
  const Configuration q = s.start_configuration();
  double y_max = q.platform.y();
  for (const Vec3& a : q.aerial) y_max = std::max(y_max, a.y());
  const double y = y_max + s.robot.planning.uav + gap;
  s.obstacles = {Obstacle::cuboid({s.target.x(), y + 0.2, 0.0}, {0.4, 0.4, 3.0})};
  return s;
}

TEST(Handover, TheStraightTailIsClearByItsMarginAndEndsAtTheTarget) {
  const double margin = 0.1;
  const Scenario s = beside_the_line(margin + 0.05);
  const Configuration q = s.start_configuration();
  const std::optional<Trajectory> tail = straight_handover(s, q, 2.0, margin);
  ASSERT_TRUE(tail);
  const RobotParams& r = s.robot;
  EXPECT_NEAR((tail->platform.back() - s.target).norm(), 0.0, 1e-12);
  EXPECT_GT(tail->t.front(), 2.0);
  EXPECT_TRUE(tail->has_tensions());
  const BodyRadii radii{r.planning.platform + margin, r.planning.uav + margin,
                        r.planning.cable + margin};
  for (int k = 0; k < tail->size(); ++k) {
    const Configuration c = tail->configuration(k);
    EXPECT_GE(clearance(r, s.obstacles, c, radii).value, 0.0) << k;
    for (int i = 0; i < r.n_aerial(); ++i)  // the UAVs moved with the platform
      EXPECT_NEAR((c.aerial[i] - c.platform).norm(), (q.aerial[i] - q.platform).norm(), 1e-9);
    if (k > 0) {  // within the speed limits
      const double dt = tail->t[k] - tail->t[k - 1];
      EXPECT_NEAR(dt, r.control_period, 1e-12);
      EXPECT_LE((c.platform - tail->platform[k - 1]).norm() / dt, r.max_speed_aerial);
      EXPECT_LE((c.platform - tail->platform[k - 1]).norm() / dt, r.max_rate_winch);
    }
  }
}

TEST(Handover, ALineNotClearByTheMarginOrPastAMovingBoxIsNotHandedOver) {
  const Scenario s = beside_the_line(0.05);
  const Configuration q = s.start_configuration();
  EXPECT_TRUE(straight_handover(s, q, 0.0, 0.03));
  EXPECT_FALSE(straight_handover(s, q, 0.0, 0.08));  // the box is 0.05 m beyond the radius
  EXPECT_FALSE(straight_handover(s, q, 0.0, -1.0));  // negative: never
  Scenario moving = s;
  moving.obstacle_velocity = Vec3(0.0, 0.05, 0.0);
  EXPECT_FALSE(straight_handover(moving, q, 0.0, 0.03));
  // the real-world box stands in the way
  const Scenario rw = realworld_scenario();
  EXPECT_FALSE(straight_handover(rw, rw.start_configuration(), 0.0, 0.0));
}

// An untrained policy's agents would wander off: with the line clear from the start, the
// rollout hands over before their first step and reaches the target; without the handover they
// do not get there.
TEST(Handover, APlanningRolloutHandsOverWhereTheLineIsClear) {
  const Policy p = random_policy(RobotParams{}, {32, 32}, 3);
  const Scenario s = beside_the_line(0.3);
  const Rollout handed = planning_rollout(p, s, 1, 0.0, 0.0, {}, 0.1);
  EXPECT_TRUE(handed.handed_over);
  EXPECT_TRUE(handed.reached());
  EXPECT_EQ(handed.handover_time_s, 0.0);
  EXPECT_NEAR((handed.trajectory.platform.back() - s.target).norm(), 0.0, 1e-12);
  const Rollout driven = planning_rollout(p, s, 1, 0.0, 0.0, {}, -1.0);
  EXPECT_FALSE(driven.handed_over);
  EXPECT_FALSE(driven.reached());
  // the agents decide every kPlanningControlStride control periods
  ASSERT_GE(driven.trajectory.size(), 2);
  EXPECT_NEAR(driven.trajectory.t[1] - driven.trajectory.t[0],
              kPlanningControlStride * s.robot.control_period, 1e-12);
}

// Within kHandoverNearRadius of the target the line needs only the planning radii: a box 0.05 m
// beyond them stops a handover at the start 1.5 m away, not 0.4 m away.
TEST(Handover, NearTheTargetTheLineNeedsThePlanningRadiiAlone) {
  const Policy p = random_policy(RobotParams{}, {32, 32}, 3);
  const Scenario far = beside_the_line(0.05, 1.5), near = beside_the_line(0.05, 0.4);
  ASSERT_LT(0.4, kHandoverNearRadius);
  const Rollout from_far = planning_rollout(p, far, 1, 0.0, 0.0, {}, 0.1);
  EXPECT_FALSE(from_far.handed_over && from_far.handover_time_s == 0.0);
  const Rollout from_near = planning_rollout(p, near, 1, 0.0, 0.0, {}, 0.1);
  EXPECT_TRUE(from_near.handed_over);
  EXPECT_EQ(from_near.handover_time_s, 0.0);
  EXPECT_NEAR((from_near.trajectory.platform.back() - near.target).norm(), 0.0, 1e-12);
  EXPECT_FALSE(straight_handover(near, near.start_configuration(), 0.0, 0.1));
}

}  // namespace
}  // namespace ctap::rl
