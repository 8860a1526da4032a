#include "ctap/planners/opt.hpp"

#include "ctap/optim/outcome.hpp"

namespace ctap {

PlanOutcome OptimizationPlanner::plan(const Scenario& scenario) {
  optim::OptimizerOptions options = options_;
  options.deadline = Deadline::after(time_limit_s_);
  std::optional<Trajectory> guess;
  Guess kind = kind_;
  if (guess_) {
    guess = guess_(scenario, options.deadline);
    if (!guess) kind = Guess::kStraightLine;
  }
  PlanOutcome o = optim::plan_from(scenario, options, guess, kind);
  if (kind != kind_) {
    o.fell_back_from.push_back(kind_);
    const std::string note =
        std::string(to_string(kind_)) + " gave no initial guess; fell back to the straight line";
    o.note = o.note.empty() ? note : note + "; " + o.note;
  }
  return o;
}

}  // namespace ctap
