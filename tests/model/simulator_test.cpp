#include "model/simulator.hpp"

#include <gtest/gtest.h>

#include "model/random.hpp"
#include "model/result.hpp"
#include "model/statics.hpp"

namespace ctap {
namespace {

TEST(Simulator, BuildsAnyRobotAndStartsAtRest) {
  Scenario s = realworld_scenario();
  s.robot.aerial_cable_lengths = {1.0, 1.0, 1.0};
  s.robot.ground_anchors = {{1.5, 0, 0}, {-0.75, 1.3, 0}, {-0.75, -1.3, 0}};
  s.start_aerial = default_aerial_placement(s.robot, s.start);
  Simulator sim(s);
  EXPECT_EQ(sim.state().aerial.size(), 3u);
  EXPECT_EQ(sim.state().tensions.size(), 6u);
  EXPECT_LT((sim.state().platform - s.start).norm(), 0.01);
  EXPECT_LT(sim.state().platform_velocity.norm(), 1e-3);
  EXPECT_EQ(sim.warnings(), 0);
}

// The quasi-static model and the simulation: where the platform rests and what the cables carry.
// Random actuator states give generic configurations (at most three taut cables), whose rest
// position and tensions are unique.
TEST(Simulator, AgreesWithForwardStatics) {
  const Scenario s = realworld_scenario();
  Simulator sim(s);
  Rng rng(21);
  int compared = 0;
  for (int n = 0; n < 60 && compared < 20; ++n) {
    const Vec3 p(rng.uniform(-0.8, 0.8), rng.uniform(-0.8, 0.8), rng.uniform(0.3, 1.2));
    std::vector<Vec3> a;
    for (int i = 0; i < 2; ++i) {
      const double th = rng.uniform(0.2, 0.8), ph = rng.uniform(0, 2 * M_PI);
      a.push_back(p + Vec3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)));
    }
    std::vector<double> l = winch_lengths(s.robot, p);
    for (double& x : l) x += rng.uniform(-0.02, 0.05);
    const ForwardStatics fs = forward_statics(s.robot, a, l);
    if (!fs.feasible || fs.tensions.maxCoeff() > 8.0) continue;
    sim.set_actuators(a, l);
    sim.settle(4.0);
    const SimState& st = sim.state();
    if (st.platform_velocity.norm() > 1e-3) continue;  // still swinging: not a rest state
    ++compared;
    EXPECT_LT((st.platform - fs.platform).norm(), 0.01) << "case " << n;
    for (int k = 0; k < 4; ++k) {
      if (fs.tensions[k] < 0.05) {
        EXPECT_LT(st.tensions[k], 0.05) << "case " << n << " cable " << k;  // slack: no tension
      } else {
        EXPECT_NEAR(st.tensions[k], fs.tensions[k], 0.05 * fs.tensions[k] + 0.01)
            << "case " << n << " cable " << k;
      }
    }
  }
  EXPECT_GE(compared, 10);
}

TEST(Simulator, SlackCableCarriesNoTension) {
  const Scenario s = realworld_scenario();
  Simulator sim(s);
  std::vector<double> l = winch_lengths(s.robot, s.start);
  l[0] += 0.2;
  sim.set_actuators(s.start_aerial, l);
  sim.settle(3.0);
  EXPECT_LT(sim.state().tensions[2], 1e-9);
  EXPECT_GT(sim.state().tensions[0], 0.1);
}

Trajectory hold_plan(const Scenario& s, double duration, const Vec3& shift) {
  Trajectory tr = Trajectory::for_robot(s.robot);
  for (int k = 0; k <= 10; ++k) {
    const double f = k / 10.0;
    Configuration q{s.start + f * shift, {}};
    for (const Vec3& a : s.start_aerial) q.aerial.push_back(a + f * shift);
    tr.push_back(f * duration, q, winch_lengths(s.robot, q.platform));
  }
  return tr;
}

TEST(Execution, ReachedWhenThePlanArrives) {
  Scenario s = realworld_scenario();
  s.obstacles.clear();
  s.target = s.start + Vec3(0.3, 0, 0.1);
  const PlanResult r = execute_plan(s, hold_plan(s, 6.0, s.target - s.start), SimOptions{});
  EXPECT_EQ(r.status, PlanStatus::kReached);
  EXPECT_TRUE(r.success);
  EXPECT_LT(r.final_error_m, 0.02);
  EXPECT_NEAR(r.path_length_m, 0.316, 0.03);
  EXPECT_LT(r.tracking.platform_rms, 0.02);
}

TEST(Execution, TimeoutWhenThePlanStopsShort) {
  Scenario s = realworld_scenario();
  s.obstacles.clear();
  s.target = s.start + Vec3(0.6, 0, 0.0);
  const PlanResult r = execute_plan(s, hold_plan(s, 4.0, Vec3(0.2, 0, 0)), SimOptions{});
  EXPECT_EQ(r.status, PlanStatus::kTimeout);
  EXPECT_FALSE(r.success);
}

TEST(Execution, CableThroughABuildingIsACollision) {
  // moving along -y drags the +x winch cable through a low wall the platform never touches
  Scenario s = realworld_scenario();
  s.obstacles = {Obstacle::cuboid({0.9, -0.5, 0.0}, {0.1, 0.2, 0.3})};
  s.target = s.start + Vec3(0, -1.0, 0);
  const PlanResult r = execute_plan(s, hold_plan(s, 6.0, Vec3(0, -1.0, 0)), SimOptions{});
  EXPECT_EQ(r.status, PlanStatus::kCollision);
  EXPECT_EQ(r.min_clearance_body, "ground cable 0");
  EXPECT_LT(r.min_clearance_m, 0.0);
}

TEST(Execution, FailedActuatorHoldsStill) {
  Scenario s = realworld_scenario();
  s.obstacles.clear();
  s.target = s.start + Vec3(0.3, 0, 0.1);
  SimOptions opt;
  opt.failed_actuator = 0;
  opt.failure_time = 0.0;
  const PlanResult healthy = execute_plan(s, hold_plan(s, 6.0, s.target - s.start), SimOptions{});
  const PlanResult r = execute_plan(s, hold_plan(s, 6.0, s.target - s.start), opt);
  EXPECT_LT((r.trajectory.aerial[0].back() - s.start_aerial[0]).norm(), 1e-9);
  EXPECT_GT(r.tracking.platform_max, healthy.tracking.platform_max + 0.02);
}

}  // namespace
}  // namespace ctap
