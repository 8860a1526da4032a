#include "ctap/planners/opt.hpp"

#include "ctap/optim/outcome.hpp"

namespace ctap {

PlanOutcome OptimizationPlanner::plan(const Scenario& scenario) {
  optim::OptimizerOptions options = options_;
  options.deadline = Deadline::after(time_limit_s_);
  std::optional<Trajectory> guess;
  std::string guess_name = "straight line";
  std::string note;
  if (guess_) {
    guess = guess_(scenario, options.deadline, guess_name);
    if (!guess) {
      note = guess_name + " gave no initial guess; fell back to the straight line";
      guess_name = "straight line";
    }
  }
  PlanOutcome o = optim::plan_from(scenario, options, guess, guess_name);
  if (!note.empty()) o.note = o.note.empty() ? note : note + "; " + o.note;
  return o;
}

}  // namespace ctap
