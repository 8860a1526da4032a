// `opt-route`: the optimizer from the route seed (sampling/corridor.hpp): the way through found
// first, the team's formation placed along it, then solved. Where no way exists it ends
// `infeasible` at once, its note naming the passage that is too narrow; where the search is
// inconclusive (a passage narrower than its grid can tell), from the straight line instead.
#pragma once

#include <string>

#include "ctap/optim/optimizer.hpp"
#include "ctap/planners/planner.hpp"
#include "ctap/sampling/corridor.hpp"

namespace ctap {

// The route seed solved by the optimizer by `deadline` (the seed's search included). Without a
// seed: `infeasible` with the search's reason, and `*no_way` (when given) says whether the search
// showed there is no way (else it was inconclusive or out of time).
PlanOutcome plan_from_route(const Scenario& scenario, optim::OptimizerOptions options,
                            sampling::CorridorOptions corridor, const Deadline& deadline,
                            bool* no_way = nullptr);

class RoutePlanner : public OfflinePlanner {
 public:
  // `time_limit_s`: of each plan() call (<= 0 or infinite: none)
  RoutePlanner(optim::OptimizerOptions options, sampling::CorridorOptions corridor,
               double time_limit_s)
      : options_(std::move(options)), corridor_(corridor), time_limit_s_(time_limit_s) {}
  std::string name() const override { return "opt-route"; }
  PlanOutcome plan(const Scenario& scenario) override;

 private:
  optim::OptimizerOptions options_;
  sampling::CorridorOptions corridor_;
  double time_limit_s_;
};

}  // namespace ctap
