#include "model/trajectory.hpp"

#include <gtest/gtest.h>

#include "model/scenario.hpp"

namespace ctap {
namespace {

Trajectory straight(const RobotParams& robot, const Vec3& a, const Vec3& b, int n, double dt) {
  Trajectory tr = Trajectory::for_robot(robot);
  for (int k = 0; k < n; ++k) {
    const Vec3 p = a + (b - a) * (static_cast<double>(k) / (n - 1));
    const Configuration q{p, default_aerial_placement(robot, p)};
    tr.push_back(k * dt, q, winch_lengths(robot, p));
  }
  return tr;
}

TEST(Trajectory, MetricsOfAStraightLine) {
  const RobotParams robot;
  const Trajectory tr = straight(robot, {-0.5, 0, 0.5}, {0.5, 0, 0.5}, 11, 0.5);
  tr.validate(robot);
  const TrajectoryMetrics m = measure(robot, {}, Vec3::Zero(), {0.5, 0, 0.55}, tr, robot.physical);
  EXPECT_NEAR(m.path_length, 1.0, 1e-12);
  EXPECT_NEAR(m.final_error, 0.05, 1e-12);
  EXPECT_NEAR(m.max_uav_speed, 0.2, 1e-12);  // 0.1 m per 0.5 s
  EXPECT_GT(m.min_clearance.value, 1e8);     // no obstacles
}

TEST(Trajectory, ClearanceFindsTheCableThatCrossesABuilding) {
  const RobotParams robot;
  const Trajectory tr = straight(robot, {0, 0, 0.5}, {0, -1.0, 0.5}, 21, 0.25);
  // a wall across x = 0.8: the platform and UAVs pass beside it, the +x winch cable through it
  const std::vector<Obstacle> obs{Obstacle::cuboid({0.9, -0.5, 0.0}, {0.1, 0.2, 0.3})};
  const TrajectoryMetrics m = measure(robot, obs, Vec3::Zero(), {0, -1, 0.5}, tr, robot.physical);
  EXPECT_LT(m.min_clearance.value, 0.0);
  EXPECT_EQ(m.min_clearance.body, "ground cable 0");
}

TEST(Trajectory, MovingObstacleIsMeasuredWhereItIsAtEachSample) {
  const RobotParams robot;
  const Trajectory tr = straight(robot, {0, 0, 0.5}, {0, 0, 0.5}, 11, 1.0);
  const std::vector<Obstacle> obs{Obstacle::cuboid({0.0, -1.0, 0.0}, {0.2, 0.2, 1.0})};
  const TrajectoryMetrics still =
      measure(robot, obs, Vec3::Zero(), {0, 0, 0.5}, tr, robot.physical);
  const TrajectoryMetrics moving =
      measure(robot, obs, Vec3(0, 0.1, 0), {0, 0, 0.5}, tr, robot.physical);
  EXPECT_GT(still.min_clearance.value, 0.0);
  EXPECT_LT(moving.min_clearance.value, 0.0);  // after 10 s it sits on the platform
}

TEST(Trajectory, InterpolatesAndRejectsInconsistentLists) {
  const RobotParams robot;
  Trajectory tr = straight(robot, {0, 0, 0.5}, {1, 0, 0.5}, 3, 1.0);
  EXPECT_NEAR(tr.configuration_at(0.5).platform.x(), 0.25, 1e-12);
  EXPECT_NEAR(tr.configuration_at(9.0).platform.x(), 1.0, 1e-12);
  EXPECT_NEAR(tr.winch_lengths_at(1.0)[0], (robot.ground_anchors[0] - Vec3(0.5, 0, 0.5)).norm(),
              1e-12);
  tr.aerial[1].pop_back();
  EXPECT_THROW(tr.validate(robot), std::invalid_argument);
}

}  // namespace
}  // namespace ctap
