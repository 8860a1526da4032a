#include "ctap/planners/by_team.hpp"

#include "ctap/rl/rollout.hpp"

namespace ctap {

ByTeamPlanner::ByTeamPlanner(std::string name, MakePlanner make, PolicyForTeam for_team)
    : name_(std::move(name)), make_(std::move(make)), for_team_(std::move(for_team)) {}

void ByTeamPlanner::add(rl::Policy policy) {
  std::unique_ptr<Planner> planner = make_(policy);
  entries_.push_back({std::move(policy), std::move(planner)});
}

Planner& ByTeamPlanner::planner_for(const Scenario& scenario) {
  Entry* best = nullptr;
  int best_fit = -1;
  for (Entry& e : entries_) {
    const int fit = rl::team_fit(e.policy, scenario.robot);
    if (fit > best_fit) {
      best = &e;
      best_fit = fit;
    }
  }
  if (best) return *best->planner;
  if (for_team_) {
    add(for_team_(scenario.robot));
    return *entries_.back().planner;
  }
  return *entries_.front().planner;  // (its planner says why the policy does not fit)
}

PlanOutcome ByTeamPlanner::plan(const Scenario& scenario) {
  return planner_for(scenario).plan(scenario);
}

PlanResult ByTeamPlanner::solve(const Scenario& scenario, const SimOptions& sim) {
  return planner_for(scenario).solve(scenario, sim);
}

}  // namespace ctap
