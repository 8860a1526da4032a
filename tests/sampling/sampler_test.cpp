#include "ctap/sampling/sampler.hpp"

#include <gtest/gtest.h>

#include "ctap/model/random.hpp"
#include "ctap/sampling/route.hpp"

namespace ctap::sampling {
namespace {

TEST(Sampler, FindsAValidTimedPathOnTheRealWorldCase) {
  const Scenario s = realworld_scenario();
  const SamplerResult r = sample_path(s, SamplerOptions{});
  ASSERT_TRUE(r.solved) << r.status;
  const Trajectory& tr = r.trajectory;
  tr.validate(s.robot);
  EXPECT_LT((tr.platform.front() - s.start).norm(), 1e-9);
  EXPECT_LT((tr.platform.back() - s.target).norm(), 1e-9);
  for (int k = 0; k < tr.size(); ++k)
    EXPECT_TRUE(
        check_configuration(s.robot, s.obstacles, tr.configuration(k), s.robot.planning).valid())
        << "waypoint " << k;
  const TrajectoryMetrics m =
      measure(s.robot, s.obstacles, Vec3::Zero(), s.target, tr, s.robot.planning);
  EXPECT_LE(m.max_uav_speed, s.robot.max_speed_aerial + 1e-9);
  EXPECT_LE(m.max_winch_rate, s.robot.max_rate_winch + 1e-9);
}

TEST(Sampler, SameSeedSamePath) {
  const Scenario s = realworld_scenario();
  SamplerOptions o;
  const SamplerResult a = sample_path(s, o), b = sample_path(s, o);
  ASSERT_TRUE(a.solved && b.solved);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (int k = 0; k < a.trajectory.size(); ++k)
    EXPECT_EQ(a.trajectory.platform[k], b.trajectory.platform[k]);
  o.seed = 2;
  const SamplerResult c = sample_path(s, o);
  ASSERT_TRUE(c.solved);
  bool same = a.trajectory.size() == c.trajectory.size();
  for (int k = 0; same && k < a.trajectory.size(); ++k)
    same = a.trajectory.platform[k] == c.trajectory.platform[k];
  EXPECT_FALSE(same);  // another seed, another path
}

TEST(Sampler, ShortcutsAGivenPathAndCarriesItToTheTarget) {
  const Scenario s = realworld_scenario();
  SamplerOptions raw;
  raw.shortcut_attempts = 0;  // RRT-Connect's own jagged path
  const SamplerResult r = sample_path(s, raw);
  ASSERT_TRUE(r.solved) << r.status;
  // stop short of the target, as a learned rollout does (within the reach tolerance)
  Trajectory path = Trajectory::for_robot(s.robot);
  for (int k = 0; k < r.trajectory.size(); ++k) {
    if ((r.trajectory.platform[k] - s.target).norm() < 0.02) break;
    path.push_back(r.trajectory.t[k], r.trajectory.configuration(k),
                   winch_lengths(s.robot, r.trajectory.platform[k]));
  }
  const SamplerResult sc = shortcut_path(s, path, SamplerOptions{});
  ASSERT_TRUE(sc.solved) << sc.status;
  const Trajectory& tr = sc.trajectory;
  tr.validate(s.robot);
  EXPECT_LT((tr.platform.front() - s.start).norm(), 1e-9);
  EXPECT_LT((tr.platform.back() - s.target).norm(), 1e-9);
  EXPECT_LT(path_length(tr.platform), 0.8 * path_length(path.platform));
  for (int k = 0; k < tr.size(); ++k)
    EXPECT_TRUE(
        check_configuration(s.robot, s.obstacles, tr.configuration(k), s.robot.planning).valid())
        << "waypoint " << k;
  // the start alone: carrying it to the target runs through the building
  Trajectory start = Trajectory::for_robot(s.robot);
  start.push_back(0.0, s.start_configuration(), winch_lengths(s.robot, s.start));
  EXPECT_FALSE(shortcut_path(s, start, SamplerOptions{}).solved);
  EXPECT_FALSE(shortcut_path(s, Trajectory::for_robot(s.robot), SamplerOptions{}).solved);
}

TEST(Repair, ProjectsBrokenConfigurationsOntoTheFeasibleSet) {
  const Scenario s = realworld_scenario();
  Rng rng(4);
  int repaired = 0, broken = 0;
  for (int n = 0; n < 20; ++n) {
    Configuration q = s.start_configuration();
    q.platform += Vec3(rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2), rng.uniform(0, 0.3));
    for (Vec3& a : q.aerial)  // off their cable spheres, skewed
      a += Vec3(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.1));
    if (check_configuration(s.robot, s.obstacles, q, s.robot.planning).valid()) continue;
    ++broken;
    const RepairResult r = repair_configuration(s.robot, s.obstacles, q, true);
    repaired += r.valid;
    EXPECT_EQ(r.q.platform, q.platform);  // fixed
  }
  EXPECT_GE(broken, 15);
  EXPECT_GE(repaired, broken - 1);
}

TEST(Repair, MovesAUavOutOfTheBuilding) {
  const Scenario s = realworld_scenario();
  Configuration q{Vec3(0.45, -0.1, 0.5), {}};
  q.aerial = {Vec3(0.45, -0.45, 0.5 + 0.94), Vec3(0.45, 0.4, 1.3)};  // UAV 0 above the roof edge
  ASSERT_FALSE(check_configuration(s.robot, s.obstacles, q, s.robot.planning).valid());
  const RepairResult r = repair_configuration(s.robot, s.obstacles, q, true);
  EXPECT_TRUE(r.valid)
      << check_configuration(s.robot, s.obstacles, r.q, s.robot.planning).reason(s.robot);
}

// Without obstacles there is no clearance to repair, only the cables and tensions (once a Ceres
// check failure: a cost with no residuals).
TEST(Repair, RepairsWithoutObstacles) {
  const Scenario s = realworld_scenario();
  Configuration q = s.start_configuration();
  q.aerial[0] += Vec3(0.0, 0.2, -0.1);  // off its cable sphere
  const RepairResult r = repair_configuration(s.robot, {}, q, true);
  EXPECT_TRUE(r.valid) << check_configuration(s.robot, {}, r.q, s.robot.planning).reason(s.robot);
}

// A scene with one low box between the platform's path and winch 0's anchor at (1.5, 0, 0).
Scenario box_beside_the_way(double height) {
  Scenario s;
  s.obstacles = {Obstacle::cuboid({1.0, 0.0, 0.0}, {0.2, 0.2, height})};
  return s;
}

TEST(Route, AMotionIsClearOnlyWhereThePlatformAndEveryWinchCableSweepPass) {
  // at 0.8 m the platform passes 1 m from the box; winch 0's cable, from (1.5, 0, 0), crosses
  // x = 1 at a third of the platform's height as the platform passes y = 0
  const Vec3 a(0.0, -0.5, 0.8), b(0.0, 0.5, 0.8);
  EXPECT_FALSE(route_motion_clear(box_beside_the_way(0.4), a, b));  // the cable's sweep hits it
  EXPECT_TRUE(route_motion_clear(box_beside_the_way(0.1), a, b));   // it passes over
  // farther along y the cable passes beside the box
  EXPECT_TRUE(route_motion_clear(box_beside_the_way(0.4), Vec3(0.0, 0.6, 0.8), Vec3(0, 1, 0.8)));
  // the platform itself through the box
  Scenario through;
  through.obstacles = {Obstacle::cuboid({0.0, 0.0, 0.0}, {0.4, 0.4, 0.5})};
  EXPECT_FALSE(route_motion_clear(through, Vec3(-1.0, 0.0, 0.3), Vec3(1.0, 0.0, 0.3)));
  EXPECT_TRUE(route_motion_clear(through, Vec3(-1.0, 0.0, 1.5), Vec3(1.0, 0.0, 1.5)));
  // over a taller box the far winch's cable still hits its top edge
  through.obstacles = {Obstacle::cuboid({0.0, 0.0, 0.0}, {0.4, 0.4, 1.0})};
  EXPECT_FALSE(route_motion_clear(through, Vec3(-1.0, 0.0, 1.5), Vec3(1.0, 0.0, 1.5)));
}

TEST(Route, StringPullingKeepsTheEndsAndLeavesOnlyClearLegs) {
  Scenario open;
  open.obstacles.clear();
  const std::vector<Vec3> zigzag{
      {0, 0, 0.5}, {0.2, 0.3, 0.6}, {0.4, -0.3, 0.7}, {0.6, 0.3, 0.6}, {0.8, 0, 0.5}};
  const std::vector<Vec3> straight = shorten_route(open, zigzag);
  ASSERT_EQ(straight.size(), 2u);
  EXPECT_EQ(straight.front(), zigzag.front());
  EXPECT_EQ(straight.back(), zigzag.back());

  // the real-world case: its box stands in the way, so the route comes from the sampling planner
  const Scenario s = realworld_scenario();
  ASSERT_FALSE(route_motion_clear(s, s.start, s.target));
  double seconds = -1.0;
  const std::vector<Vec3> route = platform_route(s, SamplerOptions{}, &seconds);
  ASSERT_GE(route.size(), 3u);
  EXPECT_GE(seconds, 0.0);
  EXPECT_EQ(route.front(), s.start);
  EXPECT_EQ(route.back(), s.target);
  double length = 0.0;
  for (size_t k = 0; k + 1 < route.size(); ++k) {
    EXPECT_TRUE(route_motion_clear(s, route[k], route[k + 1])) << "leg " << k;
    length += (route[k + 1] - route[k]).norm();
  }
  // no longer than the sampling planner's own platform path
  const SamplerResult r = sample_path(s, SamplerOptions{});
  ASSERT_TRUE(r.solved);
  double sampled = 0.0;
  for (size_t k = 0; k + 1 < r.trajectory.platform.size(); ++k)
    sampled += (r.trajectory.platform[k + 1] - r.trajectory.platform[k]).norm();
  EXPECT_LE(length, sampled + 1e-9);
  // a clear straight line is the route
  EXPECT_EQ(platform_route(open, SamplerOptions{}), (std::vector<Vec3>{open.start, open.target}));
}

TEST(Route, AGuessLaidAlongARouteTravelsItEvenlyWithItsUavsOffsetAsBefore) {
  const Scenario s = realworld_scenario();
  // a guess that goes out sideways and back, slowly at first, each UAV offset from the platform
  Trajectory guess = Trajectory::for_robot(s.robot);
  const Vec3 a = s.start, b = s.start + Vec3(1.0, 0.0, 0.0), side(0.0, 0.4, 0.0);
  for (int j = 0; j <= 10; ++j) {
    const double u = j / 10.0;
    Configuration q;
    q.platform = a + u * u * (b - a) + 4.0 * u * (1.0 - u) * side;
    for (int i = 0; i < s.robot.n_aerial(); ++i)
      q.aerial.push_back(q.platform + Vec3(0.1 * i, 0.2 * j, 1.0));
    guess.push_back(0.5 * j, q, winch_lengths(s.robot, q.platform), {1.0, 2.0, 3.0, 4.0});
  }
  const Trajectory out = along_route(s.robot, guess, {a, b});
  out.validate(s.robot);
  ASSERT_EQ(out.size(), guess.size());
  EXPECT_FALSE(out.has_tensions());
  for (int j = 0; j < out.size(); ++j) {
    EXPECT_EQ(out.t[j], guess.t[j]);
    // on the route, at the fraction of its length that the fraction of the time says
    EXPECT_LT((out.platform[j] - (a + (j / 10.0) * (b - a))).norm(), 1e-12) << "sample " << j;
    for (int i = 0; i < s.robot.n_aerial(); ++i)
      EXPECT_LT(
          ((out.aerial[i][j] - out.platform[j]) - (guess.aerial[i][j] - guess.platform[j])).norm(),
          1e-12);
    const std::vector<double> taut = winch_lengths(s.robot, out.platform[j]);
    for (int w = 0; w < s.robot.n_ground(); ++w) EXPECT_EQ(out.winch_lengths[w][j], taut[w]);
  }
  // a route of several legs: each sample's point on the leg its arc length falls in
  const std::vector<Vec3> bent{a, a + Vec3(0.0, 0.6, 0.0), b + Vec3(0.0, 0.6, 0.0)};
  const Trajectory along = along_route(s.robot, guess, bent);
  EXPECT_LT((along.platform[5] - bent[1] - Vec3(0.2, 0.0, 0.0)).norm(), 1e-12);  // 0.8 of 1.6 m
  EXPECT_LT((along.platform.back() - bent.back()).norm(), 1e-12);
}

}  // namespace
}  // namespace ctap::sampling
