// `ompl`: the sampling planner alone (OMPL over the team's configurations, its path
// shortcut), executed as planned.
#pragma once

#include "ctap/planners/planner.hpp"
#include "ctap/sampling/sampler.hpp"

namespace ctap {

class SamplingPlanner : public OfflinePlanner {
 public:
  // `time_limit_s`: of each plan() call (<= 0 or infinite: none)
  explicit SamplingPlanner(sampling::SamplerOptions options = {}, double time_limit_s = 0.0)
      : options_(std::move(options)), time_limit_s_(time_limit_s) {}
  std::string name() const override { return "ompl"; }
  PlanOutcome plan(const Scenario& scenario) override;

 private:
  sampling::SamplerOptions options_;
  double time_limit_s_;
};

}  // namespace ctap
