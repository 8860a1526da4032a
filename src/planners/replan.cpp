#include "ctap/planners/replan.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "ctap/model/lower_bound.hpp"
#include "ctap/model/stopwatch.hpp"
#include "ctap/optim/outcome.hpp"
#include "ctap/optim/screening.hpp"
#include "ctap/optim/warm_start.hpp"
#include "ctap/rl/rollout.hpp"

namespace ctap {

Scenario local_problem(const Scenario& scenario, const std::vector<Obstacle>& obstacles_now,
                       const std::vector<Vec3>& velocities, double horizon,
                       const Configuration& q) {
  Scenario s = scenario;
  s.start = q.platform;
  s.start_aerial = q.aerial;
  s.obstacle_velocity = Vec3::Zero();
  s.obstacles.clear();
  for (size_t o = 0; o < obstacles_now.size(); ++o) {
    const Vec3 travel = velocities[o] * horizon;
    if (travel.norm() < 1e-9) {
      s.obstacles.push_back(obstacles_now[o]);
      continue;
    }
    // the box swept by the obstacle (its bounding box, for a mesh) over the horizon
    const Aabb& b = obstacles_now[o].bounds();
    const Vec3 lo = b.lo.cwiseMin(b.lo + travel), hi = b.hi.cwiseMax(b.hi + travel);
    s.obstacles.push_back(
        Obstacle::cuboid(Vec3(0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()), lo.z()), hi - lo));
  }
  return s;
}

namespace {

// The rest of a plan from its time `from` on, starting at time 0.
Trajectory remainder(const RobotParams& robot, const Trajectory& plan, double from) {
  Trajectory out = Trajectory::for_robot(robot);
  out.push_back(0.0, plan.configuration_at(from), plan.winch_lengths_at(from));
  for (size_t k = 0; k < plan.t.size(); ++k)
    if (plan.t[k] > from + 1e-9)
      out.push_back(plan.t[k] - from, plan.configuration_at(plan.t[k]),
                    plan.winch_lengths_at(plan.t[k]));
  if (out.t.size() == 1)
    out.push_back(1.0, plan.configuration_at(from), plan.winch_lengths_at(from));
  return out;
}

}  // namespace

PlanOutcome ReplanningPlanner::plan(const Scenario& scenario) {
  optim::OptimizerOptions first = optimizer_;
  first.deadline = Deadline::after(time_limit_s_);
  const Configuration start{scenario.start, scenario.start_aerial};
  const Scenario now = local_problem(scenario, scenario.obstacles,
                                     std::vector<Vec3>(scenario.obstacles.size(), Vec3::Zero()),
                                     options_.horizon, start);
  PlanOutcome o =
      optim::to_outcome(now, optim::optimize_screened(now, first, std::nullopt, "straight line"));
  o.guess = Guess::kStraightLine;
  if (o.ok || !policy_ || o.failure == PlanStatus::kTimeLimit) return o;
  const rl::Rollout ro = rl::planning_rollout(*policy_, now, seed_, learned_.inflation,
                                              learned_.inflation_top, first.deadline);
  if (!ro.last.reached) return o;
  o = optim::to_outcome(now, optim::optimize_screened(now, first, ro.trajectory, "marl rollout"));
  o.guess = Guess::kRollout;
  o.fell_back_from = {Guess::kStraightLine};
  return o;
}

PlanResult ReplanningPlanner::solve(const Scenario& scenario, const SimOptions& sim) {
  const Deadline deadline = Deadline::after(time_limit_s_);  // the whole episode's
  if (auto bad = infeasible_endpoints(scenario, name())) return *bad;
  const RobotParams& robot = scenario.robot;
  Executor ex(scenario, sim);
  std::vector<Obstacle> seen = ex.simulator().obstacles();
  std::vector<Vec3> velocity(seen.size(), Vec3::Zero());
  double seen_at = 0.0;

  double solve_total = 0.0, solve_max = 0.0, ipopt_total = 0.0;
  int solves = 0, failed = 0, iterations = 0;
  std::string last_status;
  bool out_of_time = false;  // the deadline stopped a solve or the episode
  // one solve of the problem seen from q, or nullopt; guess "marl rollout" rolls the policy out
  // from q (the straight line when there is no policy or the rollout fails)
  optim::OptimizerOptions first = optimizer_;
  first.deadline = deadline;
  optim::OptimizerOptions resolve = first;
  if (options_.mu_based_resolves) {
    optim::WarmStart& start = optim::edit_warm_start(resolve);
    start.mu_based_bound_multipliers = true;
    start.mu_init = 1e-4;
  }
  auto plan_from = [&](const optim::OptimizerOptions& solver, const Configuration& q,
                       const std::optional<Trajectory>& guess,
                       const std::string& guess_name) -> std::optional<Trajectory> {
    const Scenario local = local_problem(scenario, seen, velocity, options_.horizon, q);
    const auto t0 = std::chrono::steady_clock::now();
    std::optional<Trajectory> g = guess;
    std::string name = guess_name;
    if (!g && policy_ && guess_name == "marl rollout") {
      const rl::Rollout ro = rl::planning_rollout(*policy_, local, sim.seed, learned_.inflation,
                                                  learned_.inflation_top, deadline);
      if (ro.last.reached) g = ro.trajectory;
      name = "marl rollout";
    }
    const optim::OptimizerResult r = optim::optimize_screened(local, solver, g, name);
    out_of_time = out_of_time || r.deadline_passed;
    const PlanOutcome o = optim::to_outcome(local, r);
    const double s = seconds_since(t0);
    solve_total += s;
    ipopt_total += r.ipopt_time_s;
    solve_max = std::max(solve_max, s);
    ++solves;
    iterations += r.iterations;
    last_status = r.ipopt_status;
    if (!o.ok) return std::nullopt;
    return o.plan;
  };

  // the first plan: from the start, obstacles where they are (their motion not yet seen)
  const Configuration start{scenario.start, scenario.start_aerial};
  std::optional<Trajectory> plan = plan_from(first, start, std::nullopt, "straight line");
  Guess first_guess = Guess::kStraightLine;
  if (!plan && policy_ && !out_of_time) {
    plan = plan_from(first, start, std::nullopt, "marl rollout");
    first_guess = Guess::kRollout;
  }
  PlanResult r;
  if (!plan) {
    r.scenario_name = scenario.name;
    r.status = out_of_time ? PlanStatus::kTimeLimit : PlanStatus::kSolverFailed;
    r.solver_status = last_status;
  } else {
    double plan_t0 = 0.0;
    while (true) {
      const double until = std::min(kTimeLimit, ex.time() + options_.period);
      if (!ex.track(*plan, plan_t0, until, true) || ex.reached() || ex.time() >= kTimeLimit - 1e-9)
        break;
      if (deadline.passed()) out_of_time = true;
      if (out_of_time) break;
      // what the planner sees now: obstacle velocities from the last period
      const std::vector<Obstacle> now = ex.simulator().obstacles();
      for (size_t o = 0; o < now.size(); ++o)
        velocity[o] = (now[o].bounds().lo - seen[o].bounds().lo) / (ex.time() - seen_at);
      seen = now;
      seen_at = ex.time();
      // re-solve from where the platform is commanded to be (consistent with the cables)
      const double t_plan = ex.time() - plan_t0;
      const Configuration q = plan->configuration_at(t_plan);
      if ((q.platform - scenario.target).norm() < robot.reach_tolerance) continue;
      std::optional<Trajectory> next =
          plan_from(resolve, q, remainder(robot, *plan, t_plan), "previous plan");
      if (!next && policy_ && !out_of_time)
        next = plan_from(resolve, q, std::nullopt, "marl rollout");
      if (next) {
        plan = next;
        plan_t0 = ex.time();
      } else {
        ++failed;
      }
    }
    // settle at the end as an offline plan would (the judge's rule: reached and no collision)
    if (!ex.collided() && ex.reached())
      ex.track(*plan, plan_t0, std::min(kTimeLimit, ex.time() + 1.0));
    r = ex.result(ex.commanded());
    r.solver_status = last_status;
    if (out_of_time && r.status == PlanStatus::kTimeout) r.status = PlanStatus::kTimeLimit;
  }
  r.planner = name();
  r.planning_time_s = solve_total;
  r.solver_time_s = ipopt_total;
  r.iterations = iterations;
  r.initial_guess = "previous plan";
  r.guess = first_guess;  // (of the first plan; each re-solve starts from the previous plan)
  if (first_guess == Guess::kRollout) r.fell_back_from = {Guess::kStraightLine};
  char note[200];
  std::snprintf(note, sizeof note,
                "%d solves every %.2f s of motion (%d failed, previous plan kept), solve time mean "
                "%.3f s, max %.3f s",
                solves, options_.period, failed, solves ? solve_total / solves : 0.0, solve_max);
  r.note = note;
  if (out_of_time) r.note += "; the episode stopped at the time limit";
  r.path_length_lower_bound_m = path_length_lower_bound(scenario).length;
  return r;
}

}  // namespace ctap
