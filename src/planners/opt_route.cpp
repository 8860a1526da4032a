#include "ctap/planners/opt_route.hpp"

#include "ctap/optim/outcome.hpp"

namespace ctap {

namespace {

// [m] The certificate screening distance from a route seed (OptimizerOptions::certificate_
// screening; 0 there, every body, is kept): the seed runs along the margins of the gaps, and the
// solution's bodies move farther from their seed's places than from a straight line's (chosen
// on forest seed 2: docs/tuning.md)
constexpr double kRouteCertificateScreening = 0.3;

}  // namespace

PlanOutcome plan_from_route(const Scenario& scenario, optim::OptimizerOptions options,
                            sampling::CorridorOptions corridor, const Deadline& deadline,
                            bool* no_way) {
  corridor.deadline = deadline;
  options.deadline = deadline;
  if (options.certificate_screening > 0.0)
    options.certificate_screening = kRouteCertificateScreening;
  const sampling::CorridorResult seed = sampling::corridor_guess(scenario, corridor);
  if (no_way) *no_way = seed.no_way;
  if (!seed.found) {
    PlanOutcome o;
    o.failure = seed.out_of_time ? PlanStatus::kTimeLimit : PlanStatus::kInfeasible;
    o.initial_guess = "route";
    o.guess = Guess::kRoute;
    o.note = seed.reason;
    return o;
  }
  PlanOutcome o = optim::plan_from(scenario, options, seed.guess, Guess::kRoute);
  if (seed.placements_invalid > 0) {
    const std::string why = "the route seed has " + std::to_string(seed.placements_invalid) +
                            " waypoints without a valid formation";
    o.note = o.note.empty() ? why : why + "; " + o.note;
  }
  return o;
}

PlanOutcome RoutePlanner::plan(const Scenario& scenario) {
  const Deadline deadline = Deadline::after(time_limit_s_);
  bool no_way = false;
  PlanOutcome o = plan_from_route(scenario, options_, corridor_, deadline, &no_way);
  if (o.ok || no_way || o.failure == PlanStatus::kTimeLimit || o.iterations >= 0) return o;
  // the search could not tell: the optimizer from the straight line
  const std::string why = o.note;
  optim::OptimizerOptions options = options_;
  options.deadline = deadline;
  o = optim::plan_from(scenario, options, std::nullopt, Guess::kStraightLine);
  o.fell_back_from.push_back(Guess::kRoute);
  o.note = o.note.empty() ? why + "; solved from the straight line" : why + "; " + o.note;
  return o;
}

}  // namespace ctap
