#include "model/result.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

#include "model/lower_bound.hpp"

namespace ctap {

const char* to_string(PlanStatus s) {
  switch (s) {
    case PlanStatus::kReached:
      return "reached";
    case PlanStatus::kCollision:
      return "collision";
    case PlanStatus::kTimeout:
      return "timeout";
    case PlanStatus::kInfeasible:
      return "infeasible";
    case PlanStatus::kSolverFailed:
      return "solver_failed";
  }
  return "solver_failed";
}

namespace {

void record(Trajectory& tr, const SimState& st) {
  tr.push_back(st.time, st.configuration(), st.winch_lengths, st.tensions);
}

}  // namespace

PlanResult execute_plan(const Scenario& scenario, const Trajectory& plan, const SimOptions& sim,
                        double settle_time) {
  const RobotParams& robot = scenario.robot;
  PlanResult r;
  r.scenario_name = scenario.name;
  r.plan = plan;
  Simulator simulator(scenario, sim);
  const double dt = robot.control_period;
  const double t_end = std::min(kTimeLimit, plan.t.back() + settle_time);
  r.trajectory = Trajectory::for_robot(robot);
  record(r.trajectory, simulator.state());
  Clearance worst = simulator.clearance(robot.physical);
  double sq_platform = 0.0;
  std::vector<double> sq_uav(robot.n_aerial(), 0.0);
  r.tracking.uav_max.assign(robot.n_aerial(), 0.0);
  int samples = 0;
  bool collided = false;
  while (simulator.time() < t_end - 1e-9) {
    const double t_next = simulator.time() + dt;
    const Configuration want = plan.configuration_at(t_next);
    const std::vector<double> want_l = plan.winch_lengths_at(t_next);
    const SimState& now = simulator.state();
    std::vector<Vec3> v(robot.n_aerial());
    std::vector<double> rate(robot.n_ground());
    for (int i = 0; i < robot.n_aerial(); ++i) v[i] = (want.aerial[i] - now.aerial[i]) / dt;
    for (int j = 0; j < robot.n_ground(); ++j) rate[j] = (want_l[j] - now.winch_lengths[j]) / dt;
    simulator.step(v, rate, dt);
    const SimState& st = simulator.state();
    record(r.trajectory, st);

    // tracking against the plan at the same instant
    const Configuration cmd = plan.configuration_at(st.time);
    const double ep = (st.platform - cmd.platform).norm();
    sq_platform += ep * ep;
    r.tracking.platform_max = std::max(r.tracking.platform_max, ep);
    for (int i = 0; i < robot.n_aerial(); ++i) {
      const double ea = (st.aerial[i] - cmd.aerial[i]).norm();
      sq_uav[i] += ea * ea;
      r.tracking.uav_max[i] = std::max(r.tracking.uav_max[i], ea);
    }
    ++samples;

    const Clearance c = simulator.clearance(robot.physical);
    if (c.value < worst.value) worst = c;
    if (r.reach_time_s < 0 && (st.platform - scenario.target).norm() <= robot.reach_tolerance)
      r.reach_time_s = st.time;
    if (c.value < 0.0) {
      collided = true;
      break;
    }
  }
  if (samples > 0) {
    r.tracking.platform_rms = std::sqrt(sq_platform / samples);
    for (double s : sq_uav) r.tracking.uav_rms.push_back(std::sqrt(s / samples));
  }
  const TrajectoryMetrics m = measure(robot, scenario.obstacles, scenario.obstacle_velocity,
                                      scenario.target, r.trajectory, robot.physical);
  r.path_length_m = m.path_length;
  r.planned_path_length_m = path_length(plan.platform);
  r.final_error_m = m.final_error;
  r.min_clearance_m = worst.value;
  r.min_clearance_body = worst.body;
  r.status = collided ? PlanStatus::kCollision
                      : (r.reach_time_s >= 0 ? PlanStatus::kReached : PlanStatus::kTimeout);
  r.success = r.status == PlanStatus::kReached;
  return r;
}

PlanResult judge(const Scenario& scenario, const PlanOutcome& outcome, const std::string& planner,
                 const SimOptions& sim) {
  PlanResult r;
  if (outcome.ok) {
    r = execute_plan(scenario, outcome.plan, sim);
  } else {
    r.status = outcome.failure;
    r.plan = outcome.plan;
    r.scenario_name = scenario.name;
  }
  r.planner = planner;
  r.planning_time_s = outcome.planning_time_s;
  r.iterations = outcome.iterations;
  r.solver_status = outcome.solver_status;
  r.initial_guess = outcome.initial_guess;
  r.note = outcome.note;
  r.path_length_lower_bound_m =
      path_length_lower_bound(scenario.start, scenario.target, scenario.obstacles,
                              scenario.robot.planning.platform)
          .length;
  return r;
}

nlohmann::json to_json(const Trajectory& t) {
  using nlohmann::json;
  auto pts = [](const std::vector<Vec3>& v) {
    json a = json::array();
    for (const Vec3& p : v) a.push_back({p.x(), p.y(), p.z()});
    return a;
  };
  json j;
  j["t"] = t.t;
  j["platform"] = pts(t.platform);
  j["aerial"] = json::array();
  for (const auto& a : t.aerial) j["aerial"].push_back(pts(a));
  j["winch_lengths"] = t.winch_lengths;
  j["tensions"] = t.tensions;
  return j;
}

nlohmann::json to_json(const PlanResult& r, const Scenario& s, bool with_trajectory) {
  using nlohmann::json;
  json j;
  j["planner"] = r.planner;
  j["scenario"] = to_json(s);
  j["success"] = r.success;
  j["status"] = to_string(r.status);
  j["planning_time_s"] = r.planning_time_s;
  if (r.decision_time_s)
    j["decision_time_s"] = {{"mean", r.decision_time_s->first}, {"max", r.decision_time_s->second}};
  j["path_length_m"] = r.path_length_m;
  j["planned_path_length_m"] = r.planned_path_length_m;
  j["path_length_lower_bound_m"] = r.path_length_lower_bound_m;
  j["final_error_m"] = r.final_error_m;
  j["min_clearance_m"] = r.min_clearance_m;
  j["min_clearance_body"] = r.min_clearance_body;
  j["reach_time_s"] = r.reach_time_s;
  if (r.iterations >= 0 || !r.solver_status.empty())
    j["solver"] = {{"iterations", r.iterations}, {"status", r.solver_status}};
  if (!r.initial_guess.empty()) j["initial_guess"] = r.initial_guess;
  if (!r.note.empty()) j["note"] = r.note;
  j["tracking"] = {{"platform_rms_m", r.tracking.platform_rms},
                   {"platform_max_m", r.tracking.platform_max},
                   {"uav_rms_m", r.tracking.uav_rms},
                   {"uav_max_m", r.tracking.uav_max}};
  if (with_trajectory) {
    j["trajectory"] = to_json(r.trajectory);
    j["plan"] = to_json(r.plan);
  }
  return j;
}

}  // namespace ctap
