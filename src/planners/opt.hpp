// `opt`: the optimizer from an initial guess, the straight line unless a guess provider is given
// (opt-ompl's sampling seed, for one).
#pragma once

#include <functional>
#include <optional>
#include <string>

#include "ctap/optim/optimizer.hpp"
#include "ctap/planners/planner.hpp"

namespace ctap {

// Produces an initial guess for a scenario (e.g. the sampling planner) by the deadline, or nullopt
// when it cannot.
using GuessProvider = std::function<std::optional<Trajectory>(const Scenario&, const Deadline&)>;

class OptimizationPlanner : public OfflinePlanner {
 public:
  // `time_limit_s`: of each plan() call, guess included (<= 0 or infinite: none)
  // `guess` makes guesses of kind `kind` (none: the straight line)
  explicit OptimizationPlanner(optim::OptimizerOptions options = {}, GuessProvider guess = nullptr,
                               Guess kind = Guess::kStraightLine, std::string name = "opt",
                               double time_limit_s = 0.0)
      : options_(std::move(options)),
        guess_(std::move(guess)),
        kind_(guess_ ? kind : Guess::kStraightLine),
        name_(std::move(name)),
        time_limit_s_(time_limit_s) {}
  std::string name() const override { return name_; }
  // A failed guess falls back to the straight line (noted in the result).
  PlanOutcome plan(const Scenario& scenario) override;

 private:
  optim::OptimizerOptions options_;
  GuessProvider guess_;
  Guess kind_;
  std::string name_;
  double time_limit_s_;
};

}  // namespace ctap
