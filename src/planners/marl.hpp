// `marl`: the learned planner. The agents run closed-loop in the MuJoCo simulation, each deciding
// alone from what it observes; the episode is the run that is judged.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "model/stopwatch.hpp"
#include "planners/planner.hpp"
#include "rl/env.hpp"
#include "rl/policy.hpp"

namespace ctap {

// The values of the marl planner's route: "ompl" (the default) or "none".
std::vector<std::string> marl_route_names();
inline constexpr const char* kDefaultMarlRoute = "ompl";

struct MarlOptions {
  bool threaded = true;            // one thread per agent
  double time_limit = 60.0;        // [s] simulated (the judge's limit)
  double wall_time_limit_s = 0.0;  // [s] of wall time for the episode (<= 0: none; PlanOptions)
  double obstacle_inflation = kDefaultObstacleInflation;  // sides and top, EnvConfig
  double obstacle_inflation_top = kDefaultObstacleInflationTop;
  // A platform route for the agents to follow (EnvConfig::route), made before the episode from
  // the scenario by the given deadline, with the seconds it took; empty when it finds none (the
  // agents then head for the target). Unset: no route.
  std::function<std::vector<Vec3>(const Scenario&, const Deadline&, double& seconds)> route;
};

class MarlPlanner : public Planner {
 public:
  MarlPlanner(rl::Policy policy, MarlOptions options = {})
      : policy_(std::move(policy)), options_(options) {}
  std::string name() const override { return "marl"; }
  PlanResult solve(const Scenario& scenario, const SimOptions& sim) override;

 private:
  rl::Policy policy_;
  MarlOptions options_;
};

}  // namespace ctap
