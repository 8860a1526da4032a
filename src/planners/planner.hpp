// The planner interface: every planner (one per file in this folder) plans a scenario, and has
// its plan executed and judged in the simulation.
#pragma once

#include <chrono>
#include <string>

#include "ctap/model/stopwatch.hpp"
#include "ctap/sim/result.hpp"

namespace ctap {

class Planner {
 public:
  virtual ~Planner() = default;
  virtual std::string name() const = 0;
  // The plan alone, nothing executed. An online planner gives what it would do open loop.
  virtual PlanOutcome plan(const Scenario& scenario) = 0;
  // Plan and execute in the simulation; the result is judged there.
  virtual PlanResult solve(const Scenario& scenario, const SimOptions& sim) = 0;
};

// A planner that computes a whole trajectory first; execution and judging are shared. Its
// planning time is the wall time of plan(), whatever the planner counted: the user waits for all
// of it (the optimizer's exact re-check of its plan and the acceleration limit too).
class OfflinePlanner : public Planner {
 public:
  PlanResult solve(const Scenario& scenario, const SimOptions& sim) override {
    if (auto bad = infeasible_endpoints(scenario, name())) return *bad;
    const auto t0 = std::chrono::steady_clock::now();
    PlanOutcome outcome = plan(scenario);
    outcome.planning_time_s = seconds_since(t0);
    return judge(scenario, outcome, name(), sim);
  }
};

}  // namespace ctap
