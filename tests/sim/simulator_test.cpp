#include "ctap/sim/simulator.hpp"

#include <gtest/gtest.h>

#include "ctap/model/random.hpp"
#include "ctap/model/statics.hpp"
#include "ctap/planners/planner.hpp"
#include "ctap/sim/result.hpp"

#include <algorithm>
#include <chrono>
#include <thread>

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

// The simulated robot off its model (the "uncertainty" suite): three UAVs alone hold the
// platform; with every cable 10 % longer it hangs from them at the longer length, and a payload
// 25 % heavier loads the cables 25 % more, while the planners' model is unchanged.
TEST(Simulator, SimulatesThePayloadAndCablesOffTheirModel) {
  Scenario s = realworld_scenario();
  s.obstacles.clear();
  s.robot.aerial_cable_lengths = {1.0, 1.0, 1.0};
  s.robot.ground_anchors.clear();
  s.start_aerial = default_aerial_placement(s.robot, s.start);
  auto at_rest = [&](const SimOptions& o) {
    Simulator sim(s, o);
    sim.settle(3.0);
    EXPECT_LT(sim.state().platform_velocity.norm(), 1e-3);
    EXPECT_EQ(sim.warnings(), 0);
    return sim.state();
  };
  const SimState nominal = at_rest({});
  SimOptions off;
  off.aerial_length_scale = {1.1, 1.1, 1.1};
  off.payload_mass_scale = 1.25;
  const SimState st = at_rest(off);
  double load = 0.0, nominal_load = 0.0;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR((st.aerial[i] - st.platform).norm(), 1.1, 0.01) << i;
    EXPECT_NEAR((nominal.aerial[i] - nominal.platform).norm(), 1.0, 0.01) << i;
    load += st.tensions[i];
    nominal_load += nominal.tensions[i];
  }
  EXPECT_LT(st.platform.z(), nominal.platform.z() - 0.05);
  EXPECT_NEAR(load / nominal_load, 1.25, 0.05);
  off.aerial_length_scale = {1.1};  // one per UAV
  EXPECT_THROW(Simulator(s, off), std::invalid_argument);
}

// The quasi-static model (winch statics) and the simulation at rest: where the platform settles
// and what the cables carry, on random actuator states with all four cables taut.
TEST(Simulator, AgreesWithWinchStaticsAtRest) {
  const Scenario s = realworld_scenario();
  Simulator sim(s);
  Rng rng(21);
  int compared = 0;
  for (int n = 0; n < 80 && compared < 12; ++n) {
    const Vec3 p(rng.uniform(-0.6, 0.6), rng.uniform(-0.6, 0.6), rng.uniform(0.4, 1.0));
    std::vector<Vec3> a;
    for (int i = 0; i < 2; ++i) {
      const double th = rng.uniform(0.2, 0.7), ph = M_PI * i + rng.uniform(-1.0, 1.0);
      a.push_back(p + Vec3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)));
    }
    std::vector<double> l = winch_lengths(s.robot, p), ff;
    for (double& x : l) x += rng.uniform(-0.005, 0.005);
    for (int j = 0; j < 2; ++j) ff.push_back(rng.uniform(1.0, 6.0));
    const WinchStatics ws = winch_statics(s.robot, a, l, ff, p);
    // all four taut, every tension inside its rating: a generic rest state of the robot
    if (ws.tensions.minCoeff() < 0.3 || ws.tensions.head(2).maxCoeff() > 5.0) continue;
    if (ws.tensions.tail(2).maxCoeff() >= s.robot.tension_max_ground - 0.5) continue;
    sim.set_actuators(a, l, ff);
    sim.place_platform(ws.platform);
    sim.settle(3.0);
    const SimState& st = sim.state();
    ASSERT_LT(st.platform_velocity.norm(), 1e-3) << "case " << n << ": not at rest";
    ++compared;
    // the same actuator state in the quasi-static model (a winch that gave way on the way to
    // rest has moved its command)
    const WinchStatics rest = winch_statics(s.robot, a, st.winch_commands, ff, ws.platform);
    EXPECT_LT((st.platform - rest.platform).norm(), 0.003) << "case " << n;
    for (int k = 0; k < 4; ++k)
      EXPECT_NEAR(st.tensions[k], rest.tensions[k], 0.1 * rest.tensions[k])
          << "case " << n << " " << k;
  }
  EXPECT_GE(compared, 10);
  EXPECT_EQ(sim.warnings(), 0);
}

// A winch paid out far beyond where its cable reaches does not let its cable go slack: it reels in
// at its pretension until the cable pulls again; the cable's length is the platform's distance.
TEST(Simulator, PretensionKeepsAnUnloadedGroundCableTaut) {
  const Scenario s = realworld_scenario();
  Simulator sim(s);
  std::vector<double> l = winch_lengths(s.robot, s.start);
  l[0] += 0.2;
  sim.set_actuators(s.start_aerial, l);
  sim.settle(3.0);
  const SimState& st = sim.state();
  EXPECT_GE(st.tensions[2], s.robot.tension_min - 1e-12);
  EXPECT_EQ(st.period.slack_fraction[2], 0.0);
  EXPECT_NEAR(st.winch_lengths[0], (st.platform - s.robot.ground_anchors[0]).norm(), 1e-12);
  EXPECT_LT(st.winch_commands[0], l[0] - 0.15);  // the drum reeled the slack in
  EXPECT_LT(st.platform_velocity.norm(), 1e-3);
}

// An aerial cable whose UAV comes closer than its length carries nothing.
TEST(Simulator, SlackAerialCableCarriesNoTension) {
  const Scenario s = realworld_scenario();
  Simulator sim(s);
  std::vector<Vec3> a = s.start_aerial;
  a[0] = s.start + 0.7 * (a[0] - s.start);
  sim.set_actuators(a, winch_lengths(s.robot, s.start));
  sim.settle(3.0);
  EXPECT_LT(sim.state().tensions[0], 1e-9);
  EXPECT_DOUBLE_EQ(sim.state().period.slack_fraction[0], 1.0);
  EXPECT_GT(sim.state().tensions[1], 0.1);
}

// A UAV pulls the platform away from winch 0: the winch pays cable out instead of pulling harder
// than its rating, and its tension is capped there.
TEST(Simulator, WinchGivesWayAtItsRating) {
  const Scenario s = realworld_scenario();
  Simulator sim(s);
  const double l0 = sim.state().winch_lengths[0];
  double peak = 0.0;
  for (int k = 0; k < 40; ++k) {  // 4 s, both UAVs towards -x at full speed
    sim.step({Vec3(-0.2, 0, 0), Vec3(-0.2, 0, 0)}, {0.0, 0.0});
    peak = std::max(peak, sim.state().period.peak[2]);
  }
  const SimState& st = sim.state();
  EXPECT_LE(peak, s.robot.tension_max_ground + 1e-9);
  EXPECT_NEAR(st.tensions[2], s.robot.tension_max_ground, 1e-9);  // at its rating, paying out
  EXPECT_GT(st.winch_lengths[0], l0 + 0.15);
  EXPECT_GT(st.winch_commands[0], l0 + 0.15);  // the drum turned: the command gave way with it
}

Trajectory hold_plan(const Scenario& s, double duration, const Vec3& shift) {
  Trajectory tr = Trajectory::for_robot(s.robot);
  for (int k = 0; k <= 10; ++k) {
    const double f = k / 10.0;
    Configuration q{s.start + f * shift, {}};
    for (const Vec3& a : s.start_aerial) q.aerial.push_back(a + f * shift);
    const TensionSolution ts = solve_tensions(s.robot, q.platform, q.aerial);
    tr.push_back(f * duration, q, winch_lengths(s.robot, q.platform),
                 std::vector<double>(ts.tensions.data(), ts.tensions.data() + ts.tensions.size()));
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

// A planner that reports less planning time than its plan() takes (work after its own clock
// stopped): the result's planning time is the whole call.
class UndercountingPlanner : public OfflinePlanner {
 public:
  explicit UndercountingPlanner(Trajectory plan) : plan_(std::move(plan)) {}
  std::string name() const override { return "undercounting"; }
  PlanOutcome plan(const Scenario&) override {
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
    PlanOutcome o;
    o.ok = true;
    o.plan = plan_;
    o.planning_time_s = 1e-6;
    return o;
  }

 private:
  Trajectory plan_;
};

TEST(Execution, PlanningTimeIsTheWholePlanCall) {
  Scenario s = realworld_scenario();
  s.obstacles.clear();
  s.target = s.start + Vec3(0.3, 0, 0.1);
  UndercountingPlanner planner(hold_plan(s, 6.0, s.target - s.start));
  const PlanResult r = planner.solve(s, SimOptions{});
  EXPECT_TRUE(r.success);
  EXPECT_GE(r.planning_time_s, 0.03);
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

// A low wall that walks into the +x winch cable while the platform barely moves: judged a
// collision where its path takes it, clear where it stays put; the simulation moves it too.
TEST(Execution, AnObstacleOnItsPathHitsACableItWasClearOf) {
  Scenario s = realworld_scenario();
  const Obstacle wall = Obstacle::cuboid({0.9, -0.5, 0.0}, {0.1, 0.2, 0.3});
  ObstacleMotion walk;
  walk.times = {1.0, 3.0};
  walk.offsets = {Vec3::Zero(), Vec3(0, 0.5, 0)};
  s.target = s.start + Vec3(0.0, 0.03, 0);
  s.obstacles = {wall};
  const PlanResult still = execute_plan(s, hold_plan(s, 6.0, Vec3(0, 0.03, 0)), SimOptions{});
  EXPECT_EQ(still.status, PlanStatus::kReached) << to_string(still.status);
  s.obstacles = {wall.moving(walk)};
  const PlanResult walked = execute_plan(s, hold_plan(s, 6.0, Vec3(0, 0.03, 0)), SimOptions{});
  EXPECT_EQ(walked.status, PlanStatus::kCollision) << to_string(walked.status);
  EXPECT_EQ(walked.min_clearance_body, "ground cable 0");
  Simulator sim(s);
  sim.settle(2.0);
  ASSERT_NEAR(sim.time(), 2.0, 1e-6);
  EXPECT_TRUE(sim.obstacles()[0].bottom_center().isApprox(Vec3(0.9, -0.25, 0.0)));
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

// UAVs that pull away from the platform while the plan holds it still: the aerial cables carry
// far more than a UAV can hold, and the run is judged an overload, with the cable named.
TEST(Execution, UavsPullingAwayAreAnOverload) {
  Scenario s = realworld_scenario();
  s.obstacles.clear();
  s.target = s.start + Vec3(0.0, 0.0, 0.1);
  Trajectory tr = Trajectory::for_robot(s.robot);
  for (int k = 0; k <= 10; ++k) {
    Configuration q{s.start, s.start_aerial};
    for (Vec3& a : q.aerial) a += 0.05 * k * (a - s.start).cwiseProduct(Vec3(0, 1, 0));
    tr.push_back(0.5 * k, q, winch_lengths(s.robot, s.start));
  }
  const PlanResult r = execute_plan(s, tr, SimOptions{});
  EXPECT_EQ(r.status, PlanStatus::kOverload);
  EXPECT_FALSE(r.success);
  ASSERT_TRUE(r.overload.has_value());
  EXPECT_EQ(r.overload->name.rfind("aerial", 0), 0u) << r.overload->name;
  EXPECT_GT(r.overload->tension_n, 1.1 * s.robot.tension_max_aerial);
  ASSERT_EQ(r.cables.size(), 4u);
  EXPECT_LT(r.cables[0].rms_vs_plan_n, 0.0);  // the plan had no tensions to compare with
}

// A plan with tensions executed in simulation: every cable within its rating, the ground cables
// never slack, and executed tensions close to the planned ones.
TEST(Execution, ReportsTensionsAgainstThePlan) {
  Scenario s = realworld_scenario();
  s.obstacles.clear();
  s.target = s.start + Vec3(0.3, 0, 0.1);
  const PlanResult r = execute_plan(s, hold_plan(s, 6.0, s.target - s.start), SimOptions{});
  ASSERT_TRUE(r.success) << to_string(r.status);
  ASSERT_EQ(r.cables.size(), 4u);
  for (const CableReport& c : r.cables) {
    EXPECT_LE(c.max_n, 1.1 * c.rating_n) << c.name;
    EXPECT_GE(c.peak_n, c.max_n) << c.name;
    EXPECT_GE(c.rms_vs_plan_n, 0.0) << c.name;
    EXPECT_LT(c.rms_vs_plan_n, 0.15 * (c.rating_n - s.robot.tension_min)) << c.name;
  }
  EXPECT_EQ(r.cables[2].slack_fraction, 0.0);
  EXPECT_EQ(r.cables[3].slack_fraction, 0.0);
  EXPECT_EQ(r.cables[0].name, "aerial0");
  EXPECT_EQ(r.cables[3].name, "ground1");
}

}  // namespace
}  // namespace ctap
