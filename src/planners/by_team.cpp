#include "planners/by_team.hpp"

#include "rl/rollout.hpp"

namespace ctap {

void ByTeamPlanner::add(rl::Policy policy, std::unique_ptr<Planner> planner) {
  entries_.push_back({std::move(policy), std::move(planner)});
}

PlanResult ByTeamPlanner::solve(const Scenario& scenario, const SimOptions& sim) {
  for (Entry& e : entries_)
    if (rl::team_mismatch(e.policy, scenario.robot).empty()) return e.planner->solve(scenario, sim);
  return entries_.front().planner->solve(scenario, sim);
}

}  // namespace ctap
