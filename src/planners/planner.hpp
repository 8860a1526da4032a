// The planner interface: every planner (one per file in this folder) plans a scenario, and has
// its plan executed and judged in the simulation.
#pragma once

#include <chrono>
#include <optional>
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

// The planner's plan after the start and target checks every planner makes first (their
// failure and its reason, infeasible_endpoints). Its planning time is the wall time of plan(),
// whatever the planner counted: the user waits for all of it (the optimizer's exact re-check of
// its plan and the acceleration limit too).
inline PlanOutcome checked_plan(Planner& planner, const Scenario& scenario) {
  if (std::optional<PlanResult> bad = infeasible_endpoints(scenario, planner.name())) {
    PlanOutcome o;
    o.failure = bad->status;
    o.note = bad->note;
    return o;
  }
  const auto t0 = std::chrono::steady_clock::now();
  PlanOutcome o = planner.plan(scenario);
  o.planning_time_s = seconds_since(t0);
  return o;
}

// A planner that computes a whole trajectory first (checked_plan); execution and judging are
// shared.
class OfflinePlanner : public Planner {
 public:
  PlanResult solve(const Scenario& scenario, const SimOptions& sim) override {
    return judge(scenario, checked_plan(*this, scenario), name(), sim);
  }
};

}  // namespace ctap
