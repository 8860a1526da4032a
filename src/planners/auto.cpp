#include "ctap/planners/auto.hpp"

#include "ctap/optim/outcome.hpp"
#include "ctap/planners/opt_route.hpp"

namespace ctap {

namespace {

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
    PlanOutcome o = optim::plan_from(scenario, options, std::nullopt, "straight line");
    if (o.ok || o.failure == PlanStatus::kTimeLimit) return o;
    note = why(o);
    tried_line = true;
  }
  bool no_way = false;
  PlanOutcome o = plan_from_route(scenario, options, corridor_, deadline, &no_way);
  if (o.ok || o.failure == PlanStatus::kTimeLimit) return noted(o, note);
  if (no_way) return noted(o, note);  // the route search showed there is no way through
  note = note.empty() ? why(o) : note + "; " + why(o);
  if (!tried_line) {
    o = optim::plan_from(scenario, options, std::nullopt, "straight line");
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
  return noted(optim::plan_from(scenario, options, sr.trajectory, "ompl"), note);
}

}  // namespace ctap
