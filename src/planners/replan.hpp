// Online replanning: a receding-horizon optimizer that re-solves from where the platform is
// commanded to be, against the obstacles where they are seen to be going.
#pragma once

#include <cstdint>
#include <optional>

#include "ctap/optim/optimizer.hpp"
#include "ctap/planners/learned.hpp"
#include "ctap/planners/planner.hpp"
#include "ctap/rl/policy.hpp"

namespace ctap {

struct ReplanOptions {
  double period = 0.5;   // [s] of simulated time between re-solves
  double horizon = 3.0;  // [s] an obstacle is planned around where it will be over this time
  // re-solves with mu-based bound multipliers and mu0 1e-4 (faster on these small changes); the
  // first solve uses the given options
  bool mu_based_resolves = true;
};

// The receding-horizon planner ("replan"). At t = 0 it knows the obstacles but not how they
// move; each period it estimates their velocities from what it has seen, replaces each by the box
// it sweeps over the horizon, and re-solves from the commanded configuration, warm-started from
// the rest of the previous plan (the learned rollout when that fails, if a policy is given). A
// failed re-solve keeps the previous plan. Solves pause the simulation; their wall times are the
// planning time, and the note gives the re-solve count, mean and maximum solve time.
class ReplanningPlanner : public Planner {
 public:
  // `time_limit_s`: of wall time for each episode, simulation included (<= 0 or infinite: none)
  ReplanningPlanner(optim::OptimizerOptions optimizer, std::optional<rl::Policy> policy,
                    ReplanOptions options = {}, LearnedOptions learned = {},
                    double time_limit_s = 0.0, std::uint64_t seed = 1)
      : optimizer_(std::move(optimizer)),
        policy_(std::move(policy)),
        options_(options),
        learned_(std::move(learned)),
        time_limit_s_(time_limit_s),
        seed_(seed) {}
  std::string name() const override { return "replan"; }
  // The first solve: from the start, every obstacle where it is at time 0 (`seed`: of the
  // learned rollout's, where that is the guess).
  PlanOutcome plan(const Scenario& scenario) override;
  PlanResult solve(const Scenario& scenario, const SimOptions& sim) override;

 private:
  optim::OptimizerOptions optimizer_;
  std::optional<rl::Policy> policy_;
  ReplanOptions options_;
  LearnedOptions learned_;
  double time_limit_s_;
  std::uint64_t seed_;
};

// The scenario a re-solve sees from configuration q: each obstacle where it is now and, moving at
// its velocity, enlarged to the box it sweeps over `horizon` seconds (all static).
Scenario local_problem(const Scenario& scenario, const std::vector<Obstacle>& obstacles_now,
                       const std::vector<Vec3>& velocities, double horizon, const Configuration& q);

}  // namespace ctap
