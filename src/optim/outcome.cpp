#include "ctap/optim/outcome.hpp"

#include <sstream>

#include "ctap/model/statics.hpp"
#include "ctap/optim/screening.hpp"

namespace ctap::optim {

PlanOutcome to_outcome(const Scenario& scenario, const OptimizerResult& r) {
  PlanOutcome o;
  o.plan = r.plan;
  o.iterations = r.iterations;
  o.solver_time_s = r.ipopt_time_s;
  o.solver_status = r.ipopt_status;
  o.initial_guess = r.initial_guess;
  if (!r.ok()) {
    o.failure = r.status == SolveStatus::kInfeasible  ? PlanStatus::kInfeasible
                : r.status == SolveStatus::kTimeLimit ? PlanStatus::kTimeLimit
                                                      : PlanStatus::kSolverFailed;
    return o;
  }
  // re-check between knots the way the plan is executed: actuators interpolated linearly, the
  // platform where the cables put it (the winch law, the plan's tensions as feed-forward)
  const RobotParams& robot = scenario.robot;
  const bool timed = r.time_indexed;
  auto obstacles_then = [&](double t) {
    std::vector<Obstacle> then = obstacles_at(scenario.obstacles, scenario.obstacle_velocity, t);
    if (t < r.obstacle_horizon) return then;
    std::vector<Obstacle> still;
    for (size_t i = 0; i < then.size(); ++i)
      if (!scenario.obstacle_moves(i)) still.push_back(then[i]);
    return still;
  };
  Clearance worst;
  const int sub = 8;
  // each equilibrium started from the previous one moved as the plan moves (near the answer:
  // the stiff cables' kinks make Newton backtrack from farther)
  Vec3 planned_before = r.plan.platform.empty() ? Vec3::Zero() : r.plan.platform.front();
  Vec3 settled_before = planned_before;
  for (int k = 0; k + 1 < r.plan.size(); ++k)
    for (int s = 0; s <= sub; ++s) {
      const double t = r.plan.t[k] + (r.plan.t[k + 1] - r.plan.t[k]) * s / sub;
      Configuration q = r.plan.configuration_at(t);
      const std::vector<double> tension = r.plan.tensions_at(t);
      std::vector<double> ff(robot.n_ground(), robot.tension_min);
      if (!tension.empty()) ff.assign(tension.begin() + robot.n_aerial(), tension.end());
      const Vec3 planned = q.platform;
      q.platform = winch_statics(robot, q.aerial, r.plan.winch_lengths_at(t), ff,
                                 settled_before + (planned - planned_before))
                       .platform;
      planned_before = planned;
      settled_before = q.platform;
      // (where the obstacles are then, when the transcription knows how they move; the moving
      // ones within its horizon)
      const Clearance c = timed ? clearance(robot, obstacles_then(t), q, robot.physical)
                                : clearance(robot, scenario.obstacles, q, robot.physical);
      if (c.value < worst.value) worst = c;
    }
  if (worst.value < 0.0) {
    std::ostringstream os;
    os << "solver plan rejected by the exact check: " << worst.body << " clearance " << worst.value
       << " m";
    o.note = os.str();
    o.failure = PlanStatus::kSolverFailed;
    return o;
  }
  o.ok = true;
  return o;
}

OptimizerResult optimize_with_restart(const Scenario& scenario, const OptimizerOptions& options,
                                      const std::optional<Trajectory>& guess,
                                      const std::string& guess_name) {
  OptimizerResult r = optimize_screened(scenario, options, guess, guess_name);
  if (r.status != SolveStatus::kIterationLimit && r.status != SolveStatus::kTimeLimit) return r;
  if (r.deadline_passed) return r;
  OptimizerOptions faces = options;
  faces.transcription.max_margin_certificates = false;
  OptimizerResult again = optimize_screened(scenario, faces, guess, guess_name);
  again.solve_time_s += r.solve_time_s;
  again.ipopt_time_s += r.ipopt_time_s;
  again.iterations += r.iterations;
  again.initial_guess += " (restarted with face certificates)";
  return again;
}

PlanOutcome plan_from(const Scenario& scenario, const OptimizerOptions& options,
                      const std::optional<Trajectory>& guess, Guess kind) {
  const OptimizerResult r = optimize_with_restart(scenario, options, guess, to_string(kind));
  PlanOutcome o = to_outcome(scenario, r);
  o.guess = kind;
  // the transcription's knots fix the path and its speeds, not how velocities change at them:
  // start and stop at rest, and turn no faster than the actuators can
  if (o.ok) o.plan = limit_acceleration(scenario.robot, o.plan);
  return o;
}

}  // namespace ctap::optim
