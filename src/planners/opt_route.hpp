// `opt-route`: the optimizer from the route seed (sampling/corridor.hpp): the way through found
// first, the team's formation placed along it, then solved (among poles and walls on coarse knots
// first, the full solve starting from that plan). Where no way exists it ends
// `infeasible` at once, its note naming the passage that is too narrow; where the search is
// inconclusive (a passage narrower than its grid can tell), from the straight line instead.
#pragma once

#include <string>
#include <vector>

#include "ctap/optim/optimizer.hpp"
#include "ctap/planners/planner.hpp"
#include "ctap/sampling/corridor.hpp"

namespace ctap {

// The route seeds of up to `corridor.ways` ways through: the shortest, then each next one found
// with the ways before it made costly, kept where it leaves them. Where there is none: one
// result, not found, with the search's reason.
std::vector<sampling::CorridorResult> route_candidates(const Scenario& scenario,
                                                       sampling::CorridorOptions corridor);

// What ways race on: way k's Ipopt iterations, plus a handicap of k times the iterations a way
// runs alone before the next joins it.
int raced_iterations(int way, int iterations);

// One route seed solved by the optimizer (its certificate screening widened for a route seed;
// among poles and walls on coarse knots first, PlanOutcome::coarse_iterations saying how long).
PlanOutcome solve_route(const Scenario& scenario, optim::OptimizerOptions options,
                        const sampling::CorridorResult& seed);

// The route seeds solved by the optimizer by `deadline` (the search included), the ways raced on
// threads (each next one joining once the one before has run a while without a plan); the
// outcome of the one with the fewest raced_iterations, as solving them one by one would pick it.
// Without a seed: `infeasible` with the search's reason, and `*no_way` (when given) says whether
// the search showed there is no way (else it was inconclusive or out of time).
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
