// Obstacle screening (optim/screening.hpp): the NLP holds the obstacles near the path, the plan
// clears them all.
#include "optim/screening.hpp"

#include <gtest/gtest.h>

#include "api/api.hpp"

namespace ctap::optim {
namespace {

TEST(Screening, ObstaclesNearAPathAreTheOnesItPasses) {
  Scenario s = realworld_scenario();
  s.obstacles.clear();
  // the platform moves along x at 0.5 m: a box on its way, one 2 m to the side
  s.start = {-1.0, 0.0, 0.5};
  s.target = {1.0, 0.0, 0.5};
  s.obstacles.push_back(Obstacle::cuboid({0.0, 0.0, 0.0}, {0.2, 0.2, 0.3}));
  s.obstacles.push_back(Obstacle::cuboid({0.0, 2.0, 0.0}, {0.2, 0.2, 0.3}));
  Trajectory path = Trajectory::for_robot(s.robot);
  for (int k = 0; k <= 10; ++k) {
    Configuration q{s.start + (s.target - s.start) * (k / 10.0), {}};
    for (const Vec3& a : default_aerial_placement(s.robot, q.platform)) q.aerial.push_back(a);
    path.push_back(k * 1.0, q, winch_lengths(s.robot, q.platform));
  }
  EXPECT_EQ(obstacles_near(s, path, 0.25, {0, 1}), std::vector<int>{0});
  EXPECT_EQ(obstacles_near(s, path, 0.25, {1}), std::vector<int>{});
  // far enough, everything is near
  EXPECT_EQ(obstacles_near(s, path, 5.0, {0, 1}), (std::vector<int>{0, 1}));
}

TEST(Screening, ClutterIsSolvedWithFewerObstaclesAndThePlanClearsThemAll) {
  const Scenario s = generate_clutter_suite(1, 64, 1).scenarios.front();
  OptimizerOptions o;
  const OptimizerResult r = optimize_screened(s, o, std::nullopt, "straight line");
  ASSERT_TRUE(r.ok()) << r.ipopt_status;
  EXPECT_NE(r.initial_guess.find("of 64 obstacles"), std::string::npos) << r.initial_guess;
  // every obstacle, the unscreened ones too, cleared with the planning radii at the knots
  for (int k = 0; k < r.plan.size(); ++k)
    EXPECT_GE(clearance(s.robot, s.obstacles, r.plan.configuration(k), s.robot.planning).value,
              -1e-3)
        << "knot " << k;
  // and judged in simulation through the planner
  PlanOptions po;
  po.planner = "opt";
  const PlanResult judged = solve(s, po);
  EXPECT_TRUE(judged.success) << to_string(judged.status) << " " << judged.note;
  EXPECT_GE(judged.min_clearance_m, 0.0);
}

TEST(Screening, SmallScenesAreSolvedWhole) {
  const Scenario s = realworld_scenario();
  OptimizerOptions o;
  const OptimizerResult a = optimize_screened(s, o, std::nullopt, "straight line");
  const OptimizerResult b = optimize(s, o);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.initial_guess, b.initial_guess);
  EXPECT_EQ(a.x, b.x);
}

}  // namespace
}  // namespace ctap::optim
