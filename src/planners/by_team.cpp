#include "ctap/planners/by_team.hpp"

#include "ctap/rl/rollout.hpp"

namespace ctap {

void ByTeamPlanner::add(rl::Policy policy, std::unique_ptr<Planner> planner) {
  entries_.push_back({std::move(policy), std::move(planner)});
}

Planner& ByTeamPlanner::planner_for(const Scenario& scenario) {
  for (Entry& e : entries_)
    if (rl::team_mismatch(e.policy, scenario.robot).empty()) return *e.planner;
  return *entries_.front().planner;
}

PlanOutcome ByTeamPlanner::plan(const Scenario& scenario) {
  return planner_for(scenario).plan(scenario);
}

PlanResult ByTeamPlanner::solve(const Scenario& scenario, const SimOptions& sim) {
  return planner_for(scenario).solve(scenario, sim);
}

}  // namespace ctap
