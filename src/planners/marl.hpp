// `marl`: the learned planner. The agents run closed-loop in the MuJoCo simulation, each deciding
// alone from what it observes; the episode is the run that is judged.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "ctap/model/stopwatch.hpp"
#include "ctap/planners/learned.hpp"
#include "ctap/planners/planner.hpp"
#include "ctap/rl/env.hpp"
#include "ctap/rl/policy.hpp"

namespace ctap {

// The values of MarlOptions::route.
std::vector<std::string> marl_route_names();

struct MarlOptions {
  // The platform route the agents follow: "ompl" (the straight line where the platform and the
  // winch cables pass clear, else the sampling planner's platform path, string-pulled; its time
  // counts as planning time) or "none" (they head for the target).
  std::string route = "ompl";
  bool threaded = true;  // one thread per agent (false: in turn; the same decisions)
};

class MarlPlanner : public Planner {
 public:
  // Makes the platform route before the episode by the deadline, with the seconds it took; empty
  // when there is none (the agents then head for the target).
  using RouteMaker =
      std::function<std::vector<Vec3>(const Scenario&, const Deadline&, double& seconds)>;
  // `time_limit_s`: of wall time for each episode, simulation included (<= 0 or infinite: none);
  // `route`: unset, no route; `seed`: of plan()'s rollout (solve() takes the simulation's);
  // `name`: what results call it ("guide" for the guide alone)
  MarlPlanner(rl::Policy policy, MarlOptions options, LearnedOptions learned,
              double time_limit_s = 0.0, RouteMaker route = nullptr, std::uint64_t seed = 1,
              std::string name = "marl")
      : policy_(std::move(policy)),
        options_(std::move(options)),
        learned_(std::move(learned)),
        time_limit_s_(time_limit_s),
        route_(std::move(route)),
        seed_(seed),
        name_(std::move(name)) {}
  std::string name() const override { return name_; }
  // The agents rolled out in the quasi-static model, without noise: what they would do.
  PlanOutcome plan(const Scenario& scenario) override;
  PlanResult solve(const Scenario& scenario, const SimOptions& sim) override;

 private:
  // the episode's environment: the agents' margins, the judge's limit, the route (its seconds)
  EnvConfig episode(const Scenario& scenario, const Deadline& deadline, double& route_s) const;

  rl::Policy policy_;
  MarlOptions options_;
  LearnedOptions learned_;
  double time_limit_s_;
  RouteMaker route_;
  std::uint64_t seed_;
  std::string name_;
};

}  // namespace ctap
