#include "planners/auto.hpp"

#include "optim/planner.hpp"
#include "planners/route.hpp"

namespace ctap {

namespace {

PlanOutcome solve_from(const Scenario& scenario, const optim::OptimizerOptions& options,
                       const std::optional<Trajectory>& guess, const std::string& name) {
  const optim::OptimizerResult r = optim::optimize_with_restart(scenario, options, guess, name);
  PlanOutcome o = optim::to_outcome(scenario, r);
  if (o.ok) o.plan = limit_acceleration(scenario.robot, o.plan);  // start and stop at rest
  return o;
}

// why an attempt failed, for the note of the next
std::string why(const PlanOutcome& o) {
  return o.initial_guess + " failed (" + (o.note.empty() ? o.solver_status : o.note) + ")";
}

PlanOutcome noted(PlanOutcome o, const std::string& before) {
  if (!before.empty()) o.note = o.note.empty() ? before : before + "; " + o.note;
  return o;
}

}  // namespace

PlanOutcome AutoPlanner::plan(const Scenario& scenario) {
  const Deadline deadline = Deadline::after(time_limit_s_);
  optim::OptimizerOptions options = options_;
  options.deadline = deadline;
  std::string note;
  bool tried_line = false;
  if (sampling::straight_line_clear(scenario)) {
    PlanOutcome o = solve_from(scenario, options, std::nullopt, "straight line");
    if (o.ok || o.failure == PlanStatus::kTimeLimit) return o;
    note = why(o);
    tried_line = true;
  }
  PlanOutcome o = plan_from_route(scenario, options, corridor_, deadline);
  if (o.ok || o.failure == PlanStatus::kTimeLimit) return noted(o, note);
  if (o.failure == PlanStatus::kInfeasible && o.iterations < 0)
    return noted(o, note);  // the route search found no way through: there is none to seed
  note = note.empty() ? why(o) : note + "; " + why(o);
  if (!tried_line) {
    o = solve_from(scenario, options, std::nullopt, "straight line");
    if (o.ok || o.failure == PlanStatus::kTimeLimit) return noted(o, note);
    note += "; " + why(o);
  }
  sampling::SamplerOptions sampler = sampler_;
  sampler.deadline = deadline;
  const sampling::SamplerResult sr = sampling::sample_path(scenario, sampler);
  if (!sr.solved) {
    if (sr.out_of_time) o.failure = PlanStatus::kTimeLimit;
    return noted(o, note + "; the sampling planner found no path");
  }
  return noted(solve_from(scenario, options, sr.trajectory, "ompl"), note);
}

}  // namespace ctap
