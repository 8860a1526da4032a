// `auto`, the default planner: the optimizer from the straight line where that line is clear for
// the team (sampling::straight_line_clear), else from the route seed (`opt-route`); where that
// solve fails, from the straight line and then from the sampling planner's path (`opt-ompl`).
// A scene with no way through ends `infeasible` at once, as the route search says why.
#pragma once

#include <string>

#include "ctap/optim/optimizer.hpp"
#include "ctap/planners/planner.hpp"
#include "ctap/sampling/corridor.hpp"
#include "ctap/sampling/sampler.hpp"

namespace ctap {

class AutoPlanner : public OfflinePlanner {
 public:
  // `time_limit_s`: of each plan() call, every fallback included (<= 0 or infinite: none)
  AutoPlanner(optim::OptimizerOptions options, sampling::CorridorOptions corridor,
              sampling::SamplerOptions sampler, double time_limit_s)
      : options_(std::move(options)),
        corridor_(corridor),
        sampler_(std::move(sampler)),
        time_limit_s_(time_limit_s) {}
  std::string name() const override { return "auto"; }
  PlanOutcome plan(const Scenario& scenario) override;

 private:
  optim::OptimizerOptions options_;
  sampling::CorridorOptions corridor_;
  sampling::SamplerOptions sampler_;
  double time_limit_s_;
};

}  // namespace ctap
