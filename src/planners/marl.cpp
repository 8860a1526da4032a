#include "ctap/planners/marl.hpp"

#include <algorithm>

#include "ctap/model/lower_bound.hpp"
#include "ctap/rl/env.hpp"
#include "ctap/rl/rollout.hpp"

namespace ctap {

std::vector<std::string> marl_route_names() {
  return {"ompl", "none"};
}

EnvConfig MarlPlanner::episode(const Scenario& scenario, const Deadline& deadline,
                               double& route_s) const {
  EnvConfig env;
  env.time_limit = kTimeLimit;
  env.obstacle_inflation = learned_.inflation;
  env.obstacle_inflation_top = learned_.inflation_top;
  route_s = 0.0;
  if (route_) env.route = route_(scenario, deadline, route_s);
  return env;
}

PlanOutcome MarlPlanner::plan(const Scenario& scenario) {
  const Deadline deadline = Deadline::after(time_limit_s_);
  double route_s = 0.0;
  EnvConfig env = episode(scenario, deadline, route_s);
  env.backend = EnvBackend::kQuasiStatic;
  const rl::Rollout ro = rl::rollout(policy_, scenario, env, false, seed_, deadline);
  PlanOutcome o;
  o.plan = ro.trajectory;
  o.ok = ro.last.reached && !ro.last.collided && !ro.overload;
  o.failure = ro.last.collided ? PlanStatus::kCollision
              : ro.overload    ? PlanStatus::kOverload
              : ro.out_of_time ? PlanStatus::kTimeLimit
                               : PlanStatus::kTimeout;
  o.initial_guess = "marl rollout";
  if (route_ && env.route.empty())
    o.note = "no platform route found: the agents headed for the target";
  return o;
}

PlanResult MarlPlanner::solve(const Scenario& scenario, const SimOptions& sim) {
  if (auto bad = infeasible_endpoints(scenario, name())) return *bad;
  const Deadline deadline = Deadline::after(time_limit_s_);
  double route_s = 0.0;
  EnvConfig env = episode(scenario, deadline, route_s);
  env.backend = EnvBackend::kMuJoCo;
  env.sim = sim;
  env.observation_noise = sim.sensor_noise;
  const bool no_route = route_ && env.route.empty();
  const rl::Rollout ro = rl::rollout(policy_, scenario, env, options_.threaded, sim.seed, deadline);

  PlanResult r;
  r.planner = name();
  r.scenario_name = scenario.name;
  r.trajectory = ro.trajectory;
  double sum = 0.0, worst = 0.0;
  size_t count = 0;
  for (const auto& agent : ro.latencies)
    for (double l : agent) {
      sum += l;
      worst = std::max(worst, l);
      ++count;
    }
  r.planning_time_s = route_s + sum;  // the route and all decisions of all agents
  r.decision_time_s = std::make_pair(count ? sum / count : 0.0, worst);
  const RobotParams& robot = scenario.robot;
  const TrajectoryMetrics m = measure(robot, scenario.obstacles, scenario.obstacle_velocity,
                                      scenario.target, r.trajectory, robot.physical);
  r.path_length_m = m.path_length;
  r.final_error_m = m.final_error;
  r.min_clearance_m = m.min_clearance.value;
  r.min_clearance_body = m.min_clearance.body;
  r.path_length_lower_bound_m = path_length_lower_bound(scenario).length;
  r.cables = ro.cables;
  r.overload = ro.overload;
  if (ro.last.collided) {
    r.status = PlanStatus::kCollision;
  } else if (ro.overload) {
    r.status = PlanStatus::kOverload;
  } else if (ro.last.reached) {
    r.status = PlanStatus::kReached;
    r.reach_time_s = r.trajectory.t.back();
  } else if (ro.out_of_time) {
    r.status = PlanStatus::kTimeLimit;
    r.note = "the episode stopped at the time limit";
  } else {
    r.status = PlanStatus::kTimeout;
    if (ro.last.out_of_bounds) r.note = "the platform left the workspace";
  }
  r.success = r.status == PlanStatus::kReached;
  if (no_route) {
    const std::string why = "no platform route found: the agents headed for the target";
    r.note = r.note.empty() ? why : r.note + "; " + why;
  }
  return r;
}

}  // namespace ctap
