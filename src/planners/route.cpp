#include "planners/route.hpp"

#include "optim/planner.hpp"

namespace ctap {

namespace {

// [m] The certificate screening distance from a route seed (OptimizerOptions::certificate_
// screening; 0 there, every body, is kept): the seed runs along the margins of the gaps, and the
// solution's bodies move farther from their seed's places than from a straight line's (chosen
// on forest seed 2: docs/tuning.md)
constexpr double kRouteCertificateScreening = 0.3;

}  // namespace

PlanOutcome plan_from_route(const Scenario& scenario, optim::OptimizerOptions options,
                            sampling::CorridorOptions corridor, const Deadline& deadline) {
  corridor.deadline = deadline;
  options.deadline = deadline;
  if (options.certificate_screening > 0.0)
    options.certificate_screening = kRouteCertificateScreening;
  const sampling::CorridorResult seed = sampling::corridor_guess(scenario, corridor);
  if (!seed.found) {
    PlanOutcome o;
    o.failure = seed.out_of_time ? PlanStatus::kTimeLimit : PlanStatus::kInfeasible;
    o.initial_guess = "route";
    o.note = seed.reason;
    return o;
  }
  const optim::OptimizerResult r =
      optim::optimize_with_restart(scenario, options, seed.guess, "route");
  PlanOutcome o = optim::to_outcome(scenario, r);
  if (o.ok) o.plan = limit_acceleration(scenario.robot, o.plan);  // start and stop at rest
  if (seed.placements_invalid > 0) {
    const std::string why = "the route seed has " + std::to_string(seed.placements_invalid) +
                            " waypoints without a valid formation";
    o.note = o.note.empty() ? why : why + "; " + o.note;
  }
  return o;
}

}  // namespace ctap
