// `opt-ompl`: the optimizer from the sampling planner's path (the straight line when it finds
// none), for scenes where the straight line runs through the obstacles.
#pragma once

#include "ctap/planners/opt.hpp"
#include "ctap/sampling/sampler.hpp"

namespace ctap {

class OptOmplPlanner : public OptimizationPlanner {
 public:
  // `time_limit_s`: of each plan() call, the sampling included (<= 0 or infinite: none)
  OptOmplPlanner(optim::OptimizerOptions options, sampling::SamplerOptions sampler,
                 double time_limit_s);
};

}  // namespace ctap
