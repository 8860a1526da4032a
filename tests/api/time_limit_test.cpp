// PlanOptions::time_limit_s: every planner stops at it with status time_limit. These test the
// behaviour, not the speed: the bounds leave room for a loaded machine (each case runs for
// several seconds without a limit); benchmarks/README.md has the measured stopping times.
#include <thread>
#include <tuple>

#include <gtest/gtest.h>

#include "ctap/api/api.hpp"
#include "ctap/model/stopwatch.hpp"

namespace ctap {
namespace {

const std::string kData = std::string(CTAP_SOURCE_DIR) + "/tests/data/";

// 64 small boxes: the optimizer runs about 0.5 s on it (screened)
Scenario clutter64() {
  return generate_clutter_suite(1, 64, 1).scenarios.front();
}

PlanResult solve_within(const Scenario& s, const std::string& planner, double limit) {
  PlanOptions o;
  o.planner = planner;
  o.time_limit_s = limit;
  return solve(s, o);
}

TEST(TimeLimit, DeadlineCountsDown) {
  EXPECT_FALSE(Deadline().set());
  EXPECT_FALSE(Deadline().passed());
  EXPECT_FALSE(Deadline::after(0.0).set());  // none
  EXPECT_FALSE(Deadline::after(-1.0).set());
  const Deadline d = Deadline::after(3600.0);
  EXPECT_TRUE(d.set());
  EXPECT_FALSE(d.passed());
  EXPECT_GT(d.remaining_s(), 3000.0);
  const Deadline soon = Deadline::after(1e-3);
  std::this_thread::sleep_for(std::chrono::milliseconds(2));
  EXPECT_TRUE(soon.passed());
  EXPECT_EQ(soon.remaining_s(), 0.0);
  EXPECT_TRUE(soon.min(d).passed());  // the earlier one
  EXPECT_TRUE(d.min(soon).passed());
  EXPECT_FALSE(Deadline().min(d).passed());
  EXPECT_TRUE(Deadline().min(d).set());
}

TEST(TimeLimit, OptimizerPlannersStopWithTheBestTheyHave) {
  const Scenario s = clutter64();
  for (const char* planner : {"opt", "opt-ompl", "hybrid"}) {
    // opt and the hybrid plan this scene in about 0.03 s, opt-ompl in 0.1 s (OMPL's part)
    const PlanResult r =
        solve_within(s, planner, std::string(planner) == "opt-ompl" ? 0.05 : 0.005);
    EXPECT_EQ(r.status, PlanStatus::kTimeLimit) << planner << ": " << r.note;
    EXPECT_FALSE(r.success) << planner;
    EXPECT_LT(r.planning_time_s, 3.0) << planner;
    EXPECT_GE(r.planning_time_s, 0.0) << planner;
    EXPECT_FALSE(r.plan.empty()) << planner << ": the iterate (or start) it stopped at";
    EXPECT_TRUE(r.trajectory.empty()) << planner << ": a time-limited plan is not executed";
  }
}

TEST(TimeLimit, SamplingPlannerStopsBeforeItsOwnLimit) {
  // RRT* refines its path for the whole of its 2 s: the limit ends it sooner, with its path
  const Scenario s = realworld_scenario();
  PlanOptions o;
  o.planner = "ompl";
  o.sampler.planner = "rrtstar";
  const PlanResult full = solve(s, o);
  o.time_limit_s = 0.3;
  const PlanResult r = solve(s, o);
  EXPECT_GT(full.planning_time_s, 1.5);
  EXPECT_LT(r.planning_time_s, 1.2);
  EXPECT_TRUE(r.status == PlanStatus::kReached || r.status == PlanStatus::kTimeLimit)
      << to_string(r.status) << " " << r.solver_status;
  // a deadline that passes while it places the goal: time_limit, nothing to execute
  o.time_limit_s = 1e-6;
  const PlanResult none = solve(s, o);
  EXPECT_EQ(none.status, PlanStatus::kTimeLimit) << none.solver_status;
  EXPECT_TRUE(none.trajectory.empty());
}

TEST(TimeLimit, OnlinePlannersEndTheirEpisode) {
  // the learned agents' episode (its MuJoCo model alone takes longer than 1 us to build), the
  // replanner's first solve
  for (const auto& [planner, s, limit] :
       {std::tuple<std::string, Scenario, double>{"marl", realworld_scenario(), 1e-6},
        {"replan", clutter64(), 0.2}}) {
    const auto t0 = std::chrono::steady_clock::now();
    const PlanResult r = solve_within(s, planner, limit);
    const double wall = seconds_since(t0);
    EXPECT_EQ(r.status, PlanStatus::kTimeLimit) << planner << ": " << r.note;
    EXPECT_FALSE(r.success) << planner;
    EXPECT_LT(wall, 4.0) << planner;
  }
}

TEST(TimeLimit, ALimitNotReachedChangesNothing) {
  const Scenario s = realworld_scenario();
  for (const char* planner : {"opt", "ompl"}) {
    const PlanResult a = solve_within(s, planner, 0.0), b = solve_within(s, planner, 600.0);
    EXPECT_EQ(a.status, b.status) << planner;
    EXPECT_EQ(a.iterations, b.iterations) << planner;
    EXPECT_DOUBLE_EQ(a.path_length_m, b.path_length_m) << planner;
    EXPECT_DOUBLE_EQ(a.final_error_m, b.final_error_m) << planner;
  }
}

TEST(TimeLimit, ANegativeLimitIsBadInput) {
  PlanOptions o;
  o.time_limit_s = -1.0;
  EXPECT_THROW(make_planner(o), InputError);
  o.time_limit_s = std::nan("");
  EXPECT_THROW(make_planner(o), InputError);
}

}  // namespace
}  // namespace ctap
