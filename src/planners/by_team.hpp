// A learned planner for every team: one planner per shipped policy, each scenario handed to the
// one whose policy was trained for its team (the first when none was).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "ctap/planners/planner.hpp"
#include "ctap/rl/policy.hpp"

namespace ctap {

class ByTeamPlanner : public Planner {
 public:
  void add(rl::Policy policy, std::unique_ptr<Planner> planner);
  std::string name() const override { return entries_.front().planner->name(); }
  PlanOutcome plan(const Scenario& scenario) override;
  PlanResult solve(const Scenario& scenario, const SimOptions& sim) override;

 private:
  // the planner for the scenario's team
  Planner& planner_for(const Scenario& scenario);
  struct Entry {
    rl::Policy policy;
    std::unique_ptr<Planner> planner;
  };
  std::vector<Entry> entries_;
};

}  // namespace ctap
