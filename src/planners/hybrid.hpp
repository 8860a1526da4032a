// `hybrid`: the learned agents' rollout as the optimizer's initial guess. The agents are rolled
// out in the quasi-static model (handing the last straight stretch over), their motion resolved
// for the optimizer's cost, and solved; where the rollout does not reach, the sampling planner's
// path is the guess instead, and where the solve fails, the agents' own rollout is the plan.
#pragma once

#include <string>
#include <vector>

#include "optim/optimizer.hpp"
#include "planners/planner.hpp"
#include "rl/policy.hpp"
#include "sampling/sampler.hpp"

namespace ctap {

// The values of the hybrid's start: "primal" (the guess's point at Ipopt's defaults),
// "estimated" (multipliers estimated for it) or "resolved" (the guess re-chosen for the
// optimizer's cost first, then estimated: the default).
std::vector<std::string> hybrid_start_names();
inline constexpr const char* kDefaultHybridStart = "resolved";
// [m] The hybrid's rollout hands the rest of the way over to the optimizer once it is a straight
// line this clear of every obstacle beyond the planning radii (rl::planning_rollout): the agents
// need not drive the last stretch, nor approach the target within the reach tolerance
inline constexpr double kHybridHandoverClearance = 0.1;

class HybridPlanner : public OfflinePlanner {
 public:
  // `warm` starts from the learned guess, `cold` from the sampling seed; `handover` [m] is the
  // rollout's handover clearance (negative: the agents drive all the way); `time_limit_s` of
  // each plan() call (<= 0 or infinite: none)
  HybridPlanner(rl::Policy policy, double inflation, double inflation_top, double handover,
                optim::OptimizerOptions warm, optim::OptimizerOptions cold,
                sampling::SamplerOptions sampler, double time_limit_s)
      : policy_(std::move(policy)),
        inflation_(inflation),
        inflation_top_(inflation_top),
        handover_(handover),
        warm_(std::move(warm)),
        cold_(std::move(cold)),
        sampler_(std::move(sampler)),
        time_limit_s_(time_limit_s) {}
  std::string name() const override { return "hybrid"; }
  PlanOutcome plan(const Scenario& scenario) override;

 private:
  rl::Policy policy_;
  double inflation_, inflation_top_, handover_;
  optim::OptimizerOptions warm_, cold_;
  sampling::SamplerOptions sampler_;
  double time_limit_s_;
};

}  // namespace ctap
