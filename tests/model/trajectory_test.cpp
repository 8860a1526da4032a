#include "ctap/model/trajectory.hpp"

#include <gtest/gtest.h>

#include "ctap/model/scenario.hpp"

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

#include <fstream>

#include "ctap/render/render.hpp"
#include "ctap/render/svg.hpp"

namespace ctap {
namespace {

TEST(Pictures, SvgViewsShowEveryTrajectoryAndTheObstacle) {
  const Scenario s = realworld_scenario();
  Trajectory tr = Trajectory::for_robot(s.robot);
  tr.push_back(0.0, s.start_configuration(), winch_lengths(s.robot, s.start));
  Configuration q = s.start_configuration();
  q.platform = s.target;
  tr.push_back(5.0, q, winch_lengths(s.robot, s.target));
  const std::string svg = svg_views(s, {{"first", tr}, {"second", tr}});
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("first"), std::string::npos);
  EXPECT_NE(svg.find("second"), std::string::npos);
  EXPECT_NE(svg.find("#c8765a"), std::string::npos);  // the obstacle
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  const std::string chart = svg_line_chart("t", "x", "y", {{"a", {0, 1, 2}, {1, 3, 2}}});
  EXPECT_NE(chart.find("polyline"), std::string::npos);
}

TEST(Pictures, PngEncoderWritesAValidHeader) {
  const std::string path = ::testing::TempDir() + "/ctap_test.png";
  std::vector<unsigned char> rgb(3 * 4 * 3, 200);
  write_png(path, 4, 3, rgb);
  std::ifstream f(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(f)), {});
  ASSERT_GT(bytes.size(), 40u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(bytes.substr(12, 4), "IHDR");
  EXPECT_EQ(bytes.substr(bytes.size() - 8, 4), "IEND");
}

TEST(Pictures, MujocoRendersOffscreen) {
  const Scenario s = realworld_scenario();
  Trajectory tr = Trajectory::for_robot(s.robot);
  tr.push_back(0.0, s.start_configuration(), winch_lengths(s.robot, s.start));
  const std::string path = ::testing::TempDir() + "/ctap_render.png";
  RenderOptions o;
  o.width = 160;
  o.height = 120;
  render_frames(s, tr, {0.0, 0.0}, path, o);
  std::ifstream f(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(f)), {});
  ASSERT_GT(bytes.size(), 100u);
  // width 2 x 160, height 120 in the header
  const auto u32 = [&](size_t at) {
    return (static_cast<unsigned char>(bytes[at]) << 24) |
           (static_cast<unsigned char>(bytes[at + 1]) << 16) |
           (static_cast<unsigned char>(bytes[at + 2]) << 8) |
           static_cast<unsigned char>(bytes[at + 3]);
  };
  EXPECT_EQ(u32(16), 320u);
  EXPECT_EQ(u32(20), 120u);
}

}  // namespace
}  // namespace ctap
