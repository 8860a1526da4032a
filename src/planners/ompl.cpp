#include "ctap/planners/ompl.hpp"

namespace ctap {

PlanOutcome SamplingPlanner::plan(const Scenario& scenario) {
  sampling::SamplerOptions options = options_;
  options.deadline = Deadline::after(time_limit_s_);
  const sampling::SamplerResult r = sampling::sample_path(scenario, options);
  PlanOutcome o;
  o.ok = r.solved;
  o.failure = r.out_of_time ? PlanStatus::kTimeLimit : PlanStatus::kInfeasible;
  o.plan = r.trajectory;
  o.solver_status = r.status;
  if (!r.shortened) o.note = "shortcutting stopped at the time limit";
  return o;
}

}  // namespace ctap
