// The optimizer's result as what a planner hands over: solved from a guess (restarted once
// where it stops at a limit), re-checked between knots, started and stopped at rest.
#pragma once

#include <optional>
#include <string>

#include "ctap/optim/optimizer.hpp"
#include "ctap/sim/result.hpp"

namespace ctap::optim {

// optimize(), and when that stops at the iteration or CPU-time limit, once more from the same
// guess with face-plane certificates (another start for the duals); times and iterations add up.
// Not after the deadline.
OptimizerResult optimize_with_restart(const Scenario& scenario, const OptimizerOptions& options,
                                      const std::optional<Trajectory>& guess,
                                      const std::string& guess_name);

// optimize_with_restart from `guess` (made as `kind` says; nullopt: the straight line) as a
// planner outcome (to_outcome), its plan made to start and stop at rest within the actuators'
// accelerations when it is ok (limit_acceleration).
PlanOutcome plan_from(const Scenario& scenario, const OptimizerOptions& options,
                      const std::optional<Trajectory>& guess, Guess kind);

// The solver result as a planner outcome, re-checked: the plan's knots and the swept motion
// between them (forward statics of the interpolated actuators) must clear every obstacle with the
// physical radii, or the outcome is not ok.
PlanOutcome to_outcome(const Scenario& scenario, const OptimizerResult& r);

}  // namespace ctap::optim
