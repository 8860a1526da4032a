// Online replanning: a receding-horizon optimizer that re-solves from where the platform is
// commanded to be, against the obstacles where they are seen to be going.
#pragma once

#include <optional>

#include "optim/optimizer.hpp"
#include "planners/planner.hpp"
#include "rl/env.hpp"
#include "rl/policy.hpp"

namespace ctap {

struct ReplanOptions {
  double period = 0.5;   // [s] of simulated time between re-solves
  double horizon = 3.0;  // [s] an obstacle is planned around where it will be over this time
  // re-solves with mu-based bound multipliers and mu0 1e-4 (faster on these small changes: the
  // warm-start study in benchmarks/README.md); the first solve uses the given options
  bool mu_based_resolves = true;
  // the learned rollout's obstacle margins (EnvConfig)
  double obstacle_inflation = kDefaultObstacleInflation;
  double obstacle_inflation_top = kDefaultObstacleInflationTop;
  double time_limit_s = 0.0;  // [s] of wall time for the episode, simulation included (<= 0: none)
};

// The receding-horizon planner ("replan"). At t = 0 it knows the obstacles but not how they
// move; each period it estimates their velocities from what it has seen, replaces each by the box
// it sweeps over the horizon, and re-solves from the commanded configuration, warm-started from
// the rest of the previous plan (the learned rollout when that fails, if a policy is given). A
// failed re-solve keeps the previous plan. Solves pause the simulation; their wall times are the
// planning time, and the note gives the re-solve count, mean and maximum solve time.
class ReplanningPlanner : public Planner {
 public:
  ReplanningPlanner(optim::OptimizerOptions optimizer, std::optional<rl::Policy> policy,
                    ReplanOptions options = {})
      : optimizer_(std::move(optimizer)), policy_(std::move(policy)), options_(options) {}
  std::string name() const override { return "replan"; }
  PlanResult solve(const Scenario& scenario, const SimOptions& sim) override;

 private:
  optim::OptimizerOptions optimizer_;
  std::optional<rl::Policy> policy_;
  ReplanOptions options_;
};

// The scenario a re-solve sees from configuration q: each obstacle where it is now and, moving at
// its velocity, enlarged to the box it sweeps over `horizon` seconds (all static).
Scenario local_problem(const Scenario& scenario, const std::vector<Obstacle>& obstacles_now,
                       const std::vector<Vec3>& velocities, double horizon, const Configuration& q);

}  // namespace ctap
