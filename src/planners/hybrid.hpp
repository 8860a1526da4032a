// `hybrid`: the learned agents' rollout as the optimizer's initial guess. The agents are rolled
// out in the quasi-static model (handing the last straight stretch over), their motion resolved
// for the optimizer's cost, and solved; where the rollout does not reach, the sampling planner's
// path is the guess instead, and where the solve fails, the agents' own rollout is the plan.
#pragma once

#include <string>
#include <vector>

#include "ctap/optim/optimizer.hpp"
#include "ctap/planners/learned.hpp"
#include "ctap/planners/planner.hpp"
#include "ctap/rl/policy.hpp"
#include "ctap/sampling/sampler.hpp"

namespace ctap {

// The values of HybridOptions::start.
std::vector<std::string> hybrid_start_names();

struct HybridOptions {
  // How Ipopt starts from the learned guess: "resolved" (the guess string-pulled where it
  // detours, its UAV placements, tensions, duration and platform path re-chosen for the
  // optimizer's cost, multipliers estimated), "primal" (the guess's point at Ipopt's defaults) or
  // "estimated" (the point with multipliers estimated). The sampling fallback always starts primal.
  std::string start = "resolved";
  // [m] The rollout hands the rest of the way over to the optimizer once it is a straight line
  // this clear of every obstacle beyond the planning radii; negative: the agents drive all the way.
  double handover = 0.1;
};

class HybridPlanner : public OfflinePlanner {
 public:
  // `optimizer` for the solve (the learned guess's start made as `hybrid.start` says), `sampler`
  // for the fallback; `time_limit_s` of each plan() call (<= 0 or infinite: none)
  HybridPlanner(rl::Policy policy, LearnedOptions learned, HybridOptions hybrid,
                optim::OptimizerOptions optimizer, sampling::SamplerOptions sampler,
                double time_limit_s);
  std::string name() const override { return "hybrid"; }
  PlanOutcome plan(const Scenario& scenario) override;

 private:
  rl::Policy policy_;
  LearnedOptions learned_;
  HybridOptions hybrid_;
  optim::OptimizerOptions warm_, cold_;  // from the learned guess; from the sampling seed
  sampling::SamplerOptions sampler_;
  double time_limit_s_;
};

}  // namespace ctap
