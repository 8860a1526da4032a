// The route seed (sampling/corridor.hpp) and the forest generator (sampling/forest.hpp).
#include <gtest/gtest.h>

#include "ctap/model/coltrans.hpp"
#include "ctap/sampling/corridor.hpp"
#include "ctap/sampling/forest.hpp"

namespace ctap::sampling {
namespace {

const std::string kColtrans = std::string(CTAP_SOURCE_DIR) + "/benchmarks/coltrans/";

// A wall of poles across the way from start to target, with gaps of `gap` metres between
// neighbouring poles' faces (the middle pole on the straight line).
Scenario wall_of_poles(double gap) {
  Scenario s = load_coltrans(kColtrans + "forest_3robots.yaml");
  s.obstacles.clear();
  const double pitch = 0.1 + gap;
  for (int k = -8; k <= 8; ++k)
    s.obstacles.push_back(Obstacle::cuboid({k * pitch, 0.5, 0.0}, {0.1, 0.1, 3.0}));
  return s;
}

// samples of the route every centimetre
std::vector<Vec3> along(const std::vector<Vec3>& route) {
  std::vector<Vec3> out;
  for (size_t k = 1; k < route.size(); ++k) {
    const int steps = std::max(1, static_cast<int>((route[k] - route[k - 1]).norm() / 0.01));
    for (int j = 0; j <= steps; ++j)
      out.push_back(route[k - 1] + (route[k] - route[k - 1]) * (double(j) / steps));
  }
  return out;
}

TEST(Corridor, FindsTheWayThroughAForestWhereTheStraightLineIsBlocked) {
  const Scenario s = load_coltrans(kColtrans + "forest_4robots.yaml");
  EXPECT_FALSE(straight_line_clear(s));
  const CorridorResult r = corridor_guess(s);
  ASSERT_TRUE(r.found) << r.reason;
  EXPECT_GE(r.narrowest, 0.0);
  EXPECT_EQ((r.route.front() - s.start).norm(), 0.0);
  EXPECT_EQ((r.route.back() - s.target).norm(), 0.0);
  // the pulled route keeps the clearance the team needs, away from the start and target
  for (const Vec3& p : along(r.route)) {
    if ((p - s.start).norm() > 0.3 && (p - s.target).norm() > 0.3) {
      EXPECT_GE(route_excess(s, p), -1e-6) << p.transpose();
    }
  }
  // the guess: the team along the route, from the start configuration to the target
  const Trajectory& g = r.guess;
  ASSERT_GE(g.size(), 2);
  EXPECT_EQ(g.platform.front(), s.start);
  EXPECT_LE((g.platform.back() - s.target).norm(), 1e-9);
  for (int i = 0; i < s.robot.n_aerial(); ++i) EXPECT_EQ(g.aerial[i].front(), s.start_aerial[i]);
  for (int k = 1; k < g.size(); ++k) EXPECT_GT(g.t[k], g.t[k - 1]);
}

TEST(Corridor, NamesTheGapWhereEveryGapIsTooNarrow) {
  // a UAV with its margin is 0.3 m wide: 0.25 m gaps let none through
  const Scenario s = wall_of_poles(0.25);
  const CorridorResult r = corridor_guess(s);
  EXPECT_FALSE(r.found);
  EXPECT_TRUE(r.no_way);
  EXPECT_FALSE(r.out_of_time);
  EXPECT_NE(r.reason.find("no way through"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("too narrow"), std::string::npos) << r.reason;
  // the gap next to the straight line's pole (poles 7 and 8 stand at x = -0.35 and 0)
  EXPECT_NE(r.reason.find("near obstacles 7 and 8"), std::string::npos) << r.reason;
  // 0.4 m gaps do; 0.29 m gaps, 5 mm too narrow on either side, are below the grid's
  // resolution: no way found, but none shown either
  const CorridorResult wide = corridor_guess(wall_of_poles(0.4));
  EXPECT_TRUE(wide.found) << wide.reason;
  const CorridorResult close = corridor_guess(wall_of_poles(0.29));
  EXPECT_FALSE(close.found);
  EXPECT_FALSE(close.no_way) << close.reason;
  EXPECT_NE(close.reason.find("within its resolution"), std::string::npos) << close.reason;
}

// A target in the start's own grid cell: the route is the two ends, the guess goes there.
TEST(Corridor, ATargetBesideTheStart) {
  Scenario s = load_coltrans(kColtrans + "empty_4robots.yaml");
  s.target = s.start + Vec3(0.005, 0.0, 0.0);
  const CorridorResult r = corridor_guess(s);
  ASSERT_TRUE(r.found) << r.reason;
  ASSERT_EQ(r.route.size(), 2u);
  EXPECT_EQ(r.route.front(), s.start);
  EXPECT_EQ(r.route.back(), s.target);
  EXPECT_EQ(r.guess.platform.front(), s.start);
  EXPECT_LE((r.guess.platform.back() - s.target).norm(), 1e-9);
}

TEST(Corridor, TheExcessClearanceCountsPolesForUavsAndBoxesForThePlatform) {
  Scenario s = load_coltrans(kColtrans + "forest_3robots.yaml");
  s.obstacles = {Obstacle::cuboid({0.0, 0.0, 0.0}, {0.1, 0.1, 3.0})};
  const RobotParams& robot = s.robot;
  // beside a pole taller than the UAVs fly: a UAV's planning radius, horizontally
  EXPECT_NEAR(route_excess(s, {0.5, 0.0, 0.2}), 0.45 - robot.planning.uav, 1e-12);
  // beside a low box: the platform's planning radius
  s.obstacles = {Obstacle::cuboid({0.0, 0.0, 0.0}, {0.1, 0.1, 0.3})};
  EXPECT_NEAR(route_excess(s, {0.5, 0.0, 0.2}), 0.45 - robot.planning.platform, 1e-12);
  // a winch cable's sweep counts too: the paper's team with a box between anchor and platform
  Scenario paper;
  paper.obstacles = {Obstacle::cuboid({1.0, 0.0, 0.0}, {0.1, 0.1, 1.0})};
  EXPECT_LT(route_excess(paper, {0.0, 0.0, 0.5}), 0.0);
}

TEST(Forest, TheSuiteIsSeededAndEveryForestHasAWayThrough) {
  const Suite a = generate_forest_suite(6, 3), b = generate_forest_suite(6, 3);
  ASSERT_EQ(a.scenarios.size(), 6u);
  for (size_t k = 0; k < a.scenarios.size(); ++k) {
    const Scenario& s = a.scenarios[k];
    EXPECT_EQ(s.robot.n_aerial(), 2 + static_cast<int>(k) % 5);
    EXPECT_EQ(s.robot.n_ground(), 0);
    EXPECT_EQ(to_json(s), to_json(b.scenarios[k]));
    EXPECT_FALSE(straight_line_clear(s)) << s.name;  // a pole near the line
    CorridorOptions o;
    o.place_formation = false;
    EXPECT_TRUE(corridor_guess(s, o).found) << s.name;
  }
  EXPECT_NE(to_json(generate_forest_suite(1, 4).scenarios[0]), to_json(a.scenarios[0]));
  const Suite paper = generate_forest_suite(2, 1, "paper");
  for (const Scenario& s : paper.scenarios) EXPECT_EQ(s.robot.n_ground(), 2);
  EXPECT_THROW(generate_forest_suite(1, 1, "ants"), InputError);
}

}  // namespace
}  // namespace ctap::sampling
