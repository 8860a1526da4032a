// The optimizer as a planner: any initial guess in, a judged result out.
#pragma once

#include <functional>
#include <optional>

#include "optim/optimizer.hpp"
#include "sim/result.hpp"

namespace ctap::optim {

// Produces an initial guess for a scenario (e.g. the sampling planner) by the deadline, or nullopt
// when it cannot; the string names it in the result.
using GuessProvider =
    std::function<std::optional<Trajectory>(const Scenario&, const Deadline&, std::string& name)>;

class OptimizationPlanner : public OfflinePlanner {
 public:
  // `time_limit_s`: of each plan() call, guess included (<= 0 or infinite: none)
  explicit OptimizationPlanner(OptimizerOptions options = {}, GuessProvider guess = nullptr,
                               std::string name = "opt", double time_limit_s = 0.0)
      : options_(std::move(options)),
        guess_(std::move(guess)),
        name_(std::move(name)),
        time_limit_s_(time_limit_s) {}
  std::string name() const override { return name_; }
  // A failed guess falls back to the straight line (noted in the result).
  PlanOutcome plan(const Scenario& scenario) override;

 private:
  OptimizerOptions options_;
  GuessProvider guess_;
  std::string name_;
  double time_limit_s_;
};

// optimize(), and when that stops at the iteration or CPU-time limit, once more from the same
// guess with face-plane certificates (another start for the duals); times and iterations add up.
// Not after the deadline.
OptimizerResult optimize_with_restart(const Scenario& scenario, const OptimizerOptions& options,
                                      const std::optional<Trajectory>& guess,
                                      const std::string& guess_name);

// optimize_with_restart from `guess` as a planner outcome (to_outcome), its plan made to start
// and stop at rest within the actuators' accelerations when it is ok (limit_acceleration).
PlanOutcome plan_from(const Scenario& scenario, const OptimizerOptions& options,
                      const std::optional<Trajectory>& guess, const std::string& guess_name);

// The solver result as a planner outcome, re-checked: the plan's knots and the swept motion
// between them (forward statics of the interpolated actuators) must clear every obstacle with the
// physical radii, or the outcome is not ok.
PlanOutcome to_outcome(const Scenario& scenario, const OptimizerResult& r);

}  // namespace ctap::optim
