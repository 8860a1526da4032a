// Online replanning: a receding-horizon optimizer that re-solves from where the platform is
// commanded to be, against the obstacles where they are seen to be going.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ctap/optim/optimizer.hpp"
#include "ctap/planners/learned.hpp"
#include "ctap/planners/planner.hpp"
#include "ctap/rl/policy.hpp"

namespace ctap {

struct ReplanOptions {
  double period = 0.5;  // [s] of simulated time between re-solves
  // [s] how far ahead a moving obstacle is swept over ("swept"), or planned around where
  // predicting it all the way leaves no plan ("timed")
  double horizon = 3.0;
  // re-solves with mu-based bound multipliers and mu0 1e-4 (faster on these small changes); the
  // first solve uses the given options
  bool mu_based_resolves = true;
  // How re-solves meet the clock (replan_timing_names()): "fixed", the robot keeps executing its
  // plan while a re-solve runs, and the new plan, made from where the robot will be then, takes
  // effect cycle_budget later (rounded up to the control period; deterministic: the solve is not
  // stopped, and one that takes longer is counted late); "wall", the same with the solve stopped
  // at cycle_budget of wall time (its iterate kept where feasible, else the previous plan);
  // "paused", the simulation waits for every solve.
  std::string timing = "fixed";
  // How a re-solve sees a moving obstacle (replan_obstacle_names()): "timed", moving on at the
  // velocity seen, the re-solve's duration fixed (the previous plan's rest, else half as long
  // again) and each interval kept clear of where the obstacle is then (time-indexed), where that
  // fails over the horizon only (later re-solves will see it); "swept", the box it sweeps over
  // the horizon, static.
  std::string obstacles = "timed";
  double cycle_budget = 0.1;  // [s] of compute per re-solve
  int iterations = 100;       // Ipopt's iteration limit per re-solve attempt (not the first plan)
};

std::vector<std::string> replan_timing_names();
std::vector<std::string> replan_obstacle_names();

// The receding-horizon planner ("replan"). At t = 0 it knows the obstacles but not how they
// move: its first plan is the default planner's around them where they stand. Each period it
// estimates their velocities from what it has seen and re-solves from the commanded
// configuration, warm-started from the rest of the previous plan (the learned rollout when that
// fails, if a policy is given), each moving obstacle kept clear of where it is predicted to be
// (ReplanOptions::obstacles). A failed re-solve keeps the previous plan. Unless paused,
// the robot moves on while a re-solve runs (ReplanOptions::timing). The solves' wall times are the
// planning time; the result's `replanning` has each re-solve's compute time, when its plan took
// effect and the time spent on stale plans.
class ReplanningPlanner : public Planner {
 public:
  // `time_limit_s`: of wall time for each episode, simulation included (<= 0 or infinite: none);
  // `first`: makes the first plan, the obstacles where they stand at t = 0 (nullptr: the default
  // planner, `auto`, at its default settings)
  ReplanningPlanner(optim::OptimizerOptions optimizer, std::optional<rl::Policy> policy,
                    ReplanOptions options = {}, LearnedOptions learned = {},
                    double time_limit_s = 0.0, std::uint64_t seed = 1,
                    std::unique_ptr<Planner> first = nullptr);
  std::string name() const override { return "replan"; }
  // The first solve: from the start, every obstacle where it is at time 0 (`seed`: of the
  // learned rollout's, where that is the guess).
  PlanOutcome plan(const Scenario& scenario) override;
  PlanResult solve(const Scenario& scenario, const SimOptions& sim) override;

 private:
  optim::OptimizerOptions optimizer_;
  std::unique_ptr<Planner> first_;
  std::optional<rl::Policy> policy_;
  ReplanOptions options_;
  LearnedOptions learned_;
  double time_limit_s_;
  std::uint64_t seed_;
};

// The scenario a timed re-solve sees from q: each obstacle where it is now, moving on at its
// velocity.
Scenario predicted_problem(const Scenario& scenario, const std::vector<Obstacle>& obstacles_now,
                           const std::vector<Vec3>& velocities, const Configuration& q);

// The scenario a re-solve sees from configuration q: each obstacle where it is now and, moving at
// its velocity, enlarged to the box it sweeps over `horizon` seconds, or over the longest of its
// halves that leaves q clear (all static).
Scenario local_problem(const Scenario& scenario, const std::vector<Obstacle>& obstacles_now,
                       const std::vector<Vec3>& velocities, double horizon, const Configuration& q);

}  // namespace ctap
