// The sampling stage as a planner of its own (`--planner ompl`).
#pragma once

#include "model/result.hpp"
#include "sampling/sampler.hpp"

namespace ctap::sampling {

class SamplingPlanner : public OfflinePlanner {
 public:
  explicit SamplingPlanner(SamplerOptions options = {}) : options_(std::move(options)) {}
  std::string name() const override { return "ompl"; }
  PlanOutcome plan(const Scenario& scenario) override {
    const SamplerResult r = sample_path(scenario, options_);
    PlanOutcome o;
    o.ok = r.solved;
    o.failure = PlanStatus::kInfeasible;
    o.plan = r.trajectory;
    o.planning_time_s = r.time_s;
    o.solver_status = r.status;
    return o;
  }

 private:
  SamplerOptions options_;
};

}  // namespace ctap::sampling
