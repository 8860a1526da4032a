// Every planner end to end on real scenarios, judged in the MuJoCo simulation.
#include <gtest/gtest.h>

#include "cli/api.hpp"
#include "model/lower_bound.hpp"

namespace ctap {
namespace {

const std::string kData = std::string(CTAP_SOURCE_DIR) + "/tests/data/";

void expect_judged_success(const PlanResult& r, const Scenario& s) {
  EXPECT_TRUE(r.success) << r.planner << ": " << to_string(r.status) << " " << r.note;
  EXPECT_EQ(r.status, PlanStatus::kReached);
  EXPECT_GE(r.min_clearance_m, 0.0);
  EXPECT_LE((r.trajectory.platform.back() - s.target).norm(), s.robot.reach_tolerance);
  // a real path: no shorter than the bound (a little slack for tracking and settling)
  EXPECT_GE(r.path_length_m, r.path_length_lower_bound_m - 0.01);
  EXPECT_GT(r.planning_time_s, 0.0);
}

TEST(Planners, OptimizerSolvesTheRealWorldCaseInSimulation) {
  const Scenario s = realworld_scenario();
  const PlanResult r = solve(s, PlanOptions{});
  expect_judged_success(r, s);
  EXPECT_EQ(r.solver_status, "Solve_Succeeded");
  EXPECT_GT(r.iterations, 0);
  EXPECT_LT(r.tracking.platform_rms, 0.02);
}

TEST(Planners, OptimizerSolvesFrontAndBackCases) {
  const Suite suite = generate_paper_suite(12, 1);
  int front = 0, back = 0;
  for (const Scenario& s : suite.scenarios) {
    const bool blocked = path_length_lower_bound(s.start, s.target, s.obstacles, 0.08).length >
                         (s.target - s.start).norm() + 1e-6;
    if ((blocked && back >= 2) || (!blocked && front >= 2)) continue;
    (blocked ? back : front)++;
    SCOPED_TRACE(s.name);
    expect_judged_success(solve(s, PlanOptions{}), s);
  }
  EXPECT_EQ(front, 2);
  EXPECT_EQ(back, 2);
}

TEST(Planners, SamplingPlannerSolvesTheRealWorldCase) {
  const Scenario s = realworld_scenario();
  PlanOptions opt;
  opt.planner = "ompl";
  const PlanResult r = solve(s, opt);
  expect_judged_success(r, s);
  EXPECT_EQ(r.solver_status, "Exact solution");
}

TEST(Planners, OptimizerSeededBySamplingSolvesTheRealWorldCase) {
  const Scenario s = realworld_scenario();
  PlanOptions opt;
  opt.planner = "opt-ompl";
  const PlanResult r = solve(s, opt);
  expect_judged_success(r, s);
  EXPECT_EQ(r.initial_guess, "ompl");
}

TEST(Planners, NoSolutionEndsWithAStatusNotASuccess) {
  // the +x winch cable to this target must pass through the wall
  const Scenario s = load_scenario(kData + "no_solution.json");
  for (const std::string planner : {"opt", "ompl"}) {
    PlanOptions opt;
    opt.planner = planner;
    opt.optimizer.max_cpu_time = 5.0;
    const PlanResult r = solve(s, opt);
    EXPECT_FALSE(r.success) << planner;
    EXPECT_TRUE(r.status == PlanStatus::kInfeasible || r.status == PlanStatus::kSolverFailed)
        << planner << ": " << to_string(r.status);
    EXPECT_LT(r.planning_time_s, 8.0) << planner;
  }
}

TEST(Planners, UnknownPlannerIsBadInput) {
  PlanOptions opt;
  opt.planner = "astar";
  EXPECT_THROW(make_planner(opt), InputError);
}

}  // namespace
}  // namespace ctap
