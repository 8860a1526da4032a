// A learned planner for every team: one planner per policy, each scenario handed to the one whose
// policy fits its team best (trained for exactly this robot, else for its cables and anchors, else
// for its agents and observations; the first policy when none fits).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ctap/planners/planner.hpp"
#include "ctap/rl/policy.hpp"

namespace ctap {

class ByTeamPlanner : public Planner {
 public:
  using MakePlanner = std::function<std::unique_ptr<Planner>(rl::Policy)>;
  using PolicyForTeam = std::function<rl::Policy(const RobotParams&)>;
  // make: the learned planner over a policy; for_team (optional): the policy for a team that no
  // added policy fits (the guide alone is made for any team)
  ByTeamPlanner(std::string name, MakePlanner make, PolicyForTeam for_team = {});
  void add(rl::Policy policy);
  std::string name() const override { return name_; }
  PlanOutcome plan(const Scenario& scenario) override;
  PlanResult solve(const Scenario& scenario, const SimOptions& sim) override;

 private:
  Planner& planner_for(const Scenario& scenario);
  struct Entry {
    rl::Policy policy;
    std::unique_ptr<Planner> planner;
  };
  std::string name_;
  MakePlanner make_;
  PolicyForTeam for_team_;
  std::vector<Entry> entries_;
};

}  // namespace ctap
