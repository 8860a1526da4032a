// The sampling stage as a planner of its own (`--planner ompl`).
#pragma once

#include "sampling/sampler.hpp"
#include "sim/result.hpp"

namespace ctap::sampling {

class SamplingPlanner : public OfflinePlanner {
 public:
  // `time_limit_s`: of each plan() call (<= 0 or infinite: none)
  explicit SamplingPlanner(SamplerOptions options = {}, double time_limit_s = 0.0)
      : options_(std::move(options)), time_limit_s_(time_limit_s) {}
  std::string name() const override { return "ompl"; }
  PlanOutcome plan(const Scenario& scenario) override {
    SamplerOptions options = options_;
    options.deadline = Deadline::after(time_limit_s_);
    const SamplerResult r = sample_path(scenario, options);
    PlanOutcome o;
    o.ok = r.solved;
    o.failure = r.out_of_time ? PlanStatus::kTimeLimit : PlanStatus::kInfeasible;
    o.plan = r.trajectory;
    o.solver_status = r.status;
    if (!r.shortened) o.note = "shortcutting stopped at the time limit";
    return o;
  }

 private:
  SamplerOptions options_;
  double time_limit_s_;
};

}  // namespace ctap::sampling
