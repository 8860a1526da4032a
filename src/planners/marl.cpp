#include "planners/marl.hpp"

#include <algorithm>

#include "model/lower_bound.hpp"
#include "rl/rollout.hpp"

namespace ctap {

std::vector<std::string> marl_route_names() {
  return {"ompl", "none"};
}

PlanResult MarlPlanner::solve(const Scenario& scenario, const SimOptions& sim) {
  if (auto bad = infeasible_endpoints(scenario, name())) return *bad;
  EnvConfig env;
  env.backend = EnvBackend::kMuJoCo;
  env.sim = sim;
  env.observation_noise = sim.sensor_noise;
  env.time_limit = options_.time_limit;
  env.obstacle_inflation = options_.obstacle_inflation;
  env.obstacle_inflation_top = options_.obstacle_inflation_top;
  const Deadline deadline = Deadline::after(options_.wall_time_limit_s);
  double route_s = 0.0;
  if (options_.route) env.route = options_.route(scenario, deadline, route_s);
  const bool no_route = options_.route && env.route.empty();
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
