#include "ctap/planners/replan.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <utility>

#include "ctap/model/lower_bound.hpp"
#include "ctap/model/stopwatch.hpp"
#include "ctap/optim/outcome.hpp"
#include "ctap/optim/screening.hpp"
#include "ctap/optim/warm_start.hpp"
#include "ctap/planners/auto.hpp"
#include "ctap/rl/rollout.hpp"

namespace ctap {

namespace {
// [s] a horizon halved below this is none: the obstacle is planned around where it is
constexpr double kShortestHorizon = 0.05;

// The scenario from q with no obstacles yet (they are the caller's to add).
Scenario from_here(const Scenario& scenario, const Configuration& q) {
  Scenario s = scenario;
  s.start = q.platform;
  s.start_aerial = q.aerial;
  s.obstacle_velocity = Vec3::Zero();
  s.obstacles.clear();
  return s;
}
}  // namespace

Scenario predicted_problem(const Scenario& scenario, const std::vector<Obstacle>& obstacles_now,
                           const std::vector<Vec3>& velocities, const Configuration& q) {
  Scenario s = from_here(scenario, q);
  for (size_t o = 0; o < obstacles_now.size(); ++o) {
    ObstacleMotion m;
    m.velocity = velocities[o];
    s.obstacles.push_back(obstacles_now[o].moving(m));
  }
  return s;
}

Scenario local_problem(const Scenario& scenario, const std::vector<Obstacle>& obstacles_now,
                       const std::vector<Vec3>& velocities, double horizon,
                       const Configuration& q) {
  Scenario s = from_here(scenario, q);
  for (size_t o = 0; o < obstacles_now.size(); ++o) {
    // the box swept by the obstacle (its bounding box, for a mesh) over the horizon, or over the
    // longest of its halves that leaves the robot at q clear (where it will be later, the robot
    // can still leave in time)
    const Aabb& b = obstacles_now[o].bounds();
    auto swept = [&](double h) {
      const Vec3 travel = velocities[o] * h;
      const Vec3 lo = b.lo.cwiseMin(b.lo + travel), hi = b.hi.cwiseMax(b.hi + travel);
      return Obstacle::cuboid(Vec3(0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()), lo.z()),
                              hi - lo);
    };
    double h = horizon;
    while (h > kShortestHorizon && clearance(s.robot, {swept(h)}, q, s.robot.planning).value < 0.0)
      h *= 0.5;
    if ((velocities[o] * h).norm() < 1e-9 || h <= kShortestHorizon)
      s.obstacles.push_back(obstacles_now[o]);
    else
      s.obstacles.push_back(swept(h));
  }
  return s;
}

namespace {

// A time-limited solve's iterate is kept as the plan within this constraint violation.
constexpr double kFeasibleViolation = 1e-6;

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

// Standing at q (the robot at rest there).
Trajectory held(const RobotParams& robot, const Configuration& q) {
  std::vector<double> winch;
  for (const Vec3& g : robot.ground_anchors) winch.push_back((g - q.platform).norm());
  Trajectory out = Trajectory::for_robot(robot);
  out.push_back(0.0, q, winch);
  out.push_back(1.0, q, winch);
  return out;
}

}  // namespace

ReplanningPlanner::ReplanningPlanner(optim::OptimizerOptions optimizer,
                                     std::optional<rl::Policy> policy, ReplanOptions options,
                                     LearnedOptions learned, double time_limit_s,
                                     std::uint64_t seed, std::unique_ptr<Planner> first)
    : optimizer_(std::move(optimizer)),
      first_(first ? std::move(first)
                   : std::make_unique<AutoPlanner>(optimizer_, sampling::CorridorOptions{},
                                                   sampling::SamplerOptions{}, time_limit_s)),
      policy_(std::move(policy)),
      options_(options),
      learned_(std::move(learned)),
      time_limit_s_(time_limit_s),
      seed_(seed) {}

PlanOutcome ReplanningPlanner::plan(const Scenario& scenario) {
  optim::OptimizerOptions first = optimizer_;
  first.deadline = Deadline::after(time_limit_s_);
  const Configuration start{scenario.start, scenario.start_aerial};
  const Scenario now = local_problem(scenario, scenario.obstacles,
                                     std::vector<Vec3>(scenario.obstacles.size(), Vec3::Zero()),
                                     options_.horizon, start);
  PlanOutcome o = first_->plan(now);
  if (o.ok || !policy_ || o.failure == PlanStatus::kTimeLimit) return o;
  const rl::Rollout ro = rl::planning_rollout(*policy_, now, seed_, learned_.inflation,
                                              learned_.inflation_top, first.deadline);
  if (!ro.last.reached) return o;
  std::vector<Guess> tried = o.fell_back_from;
  tried.push_back(o.guess);
  o = optim::to_outcome(now, optim::optimize_screened(now, first, ro.trajectory, "marl rollout"));
  o.guess = Guess::kRollout;
  o.fell_back_from = tried;
  return o;
}

std::vector<std::string> replan_timing_names() {
  return {"fixed", "wall", "paused"};
}

std::vector<std::string> replan_obstacle_names() {
  return {"swept", "timed"};
}

PlanResult ReplanningPlanner::solve(const Scenario& scenario, const SimOptions& sim) {
  const Deadline deadline = Deadline::after(time_limit_s_);  // the whole episode's
  if (auto bad = infeasible_endpoints(scenario, name())) return *bad;
  const RobotParams& robot = scenario.robot;
  Executor ex(scenario, sim);
  std::vector<Obstacle> seen = ex.simulator().obstacles();
  std::vector<Vec3> velocity(seen.size(), Vec3::Zero());
  double seen_at = 0.0;

  // a re-solve's plan takes effect `latency` after the moment it is asked for (paused: at once)
  const bool paused = options_.timing == "paused", wall = options_.timing == "wall";
  const double dt = robot.control_period;
  const double latency =
      paused ? 0.0 : std::max(1.0, std::ceil(options_.cycle_budget / dt - 1e-9)) * dt;
  Replanning stats;
  stats.timing = options_.timing;
  stats.latency_s = latency;

  double solve_total = 0.0, solve_max = 0.0, ipopt_total = 0.0;
  int solves = 0, iterations = 0;
  std::string last_status;
  bool out_of_time = false;  // the deadline stopped a solve or the episode
  optim::OptimizerOptions first = optimizer_;
  first.deadline = deadline;
  optim::OptimizerOptions resolve = first;
  resolve.max_iterations = options_.iterations;
  if (options_.mu_based_resolves) {
    optim::WarmStart& start = optim::edit_warm_start(resolve);
    start.mu_based_bound_multipliers = true;
    start.mu_init = 1e-4;
  }
  // one solve of the problem seen (obstacles `lead` seconds on) from q (the robot at rest there,
  // `from_rest`), or nullopt; guess "marl
  // rollout" rolls the policy out from q (the straight line when there is no policy or the
  // rollout fails). A solve stopped by a cycle's budget (not the episode's deadline) keeps its
  // iterate where that is feasible.
  auto tally = [&](double seconds, double ipopt_s, int solve_iterations,
                   const std::string& status) {
    solve_total += seconds;
    ipopt_total += std::max(0.0, ipopt_s);
    solve_max = std::max(solve_max, seconds);
    ++solves;
    iterations += std::max(0, solve_iterations);
    last_status = status;
  };
  auto plan_from = [&](const optim::OptimizerOptions& solver, const Configuration& q, double lead,
                       bool from_rest, const std::optional<Trajectory>& guess,
                       const std::string& guess_name) -> std::optional<Trajectory> {
    std::vector<Obstacle> ahead = seen;
    if (lead > 0.0)
      for (size_t o = 0; o < ahead.size(); ++o) ahead[o] = seen[o].translated(velocity[o] * lead);
    const bool timed =
        options_.obstacles == "timed" &&
        std::any_of(velocity.begin(), velocity.end(), [](const Vec3& v) { return !v.isZero(); });
    const Scenario local = timed ? predicted_problem(scenario, ahead, velocity, q)
                                 : local_problem(scenario, ahead, velocity, options_.horizon, q);
    const auto t0 = std::chrono::steady_clock::now();
    std::optional<Trajectory> g = guess;
    std::string name = guess_name;
    if (!g && policy_ && guess_name == "marl rollout") {
      const rl::Rollout ro = rl::planning_rollout(*policy_, local, sim.seed, learned_.inflation,
                                                  learned_.inflation_top, solver.deadline);
      if (ro.last.reached) g = ro.trajectory;
      name = "marl rollout";
    }
    optim::OptimizerResult r;
    if (!timed) {
      r = optim::optimize_screened(local, solver, g, name);
    } else {
      // the duration fixed (the guess's, at least the fastest the actuators allow), once more
      // half as long again where that fails, each moving obstacle predicted all the way; where
      // both fail, predicted over the horizon only (far ahead, a box walking on at the velocity
      // seen may cross a winch's anchor, and no plan would then exist)
      const double T0 = std::max(g ? g->duration() : 0.0, shortest_duration(local));
      const std::pair<double, double> attempts[] = {
          {T0, INFINITY}, {1.5 * T0, INFINITY}, {T0, options_.horizon}};
      int attempts_iterations = 0;
      double attempts_ipopt = 0.0;
      for (const auto& [T, horizon] : attempts) {
        optim::OptimizerOptions timed_solver = solver;
        timed_solver.transcription.fixed_duration = T;
        timed_solver.transcription.obstacle_horizon = horizon;
        r = optim::optimize(local, timed_solver, g, name);
        attempts_iterations += r.iterations;
        attempts_ipopt += r.ipopt_time_s;
        if (r.ok() || r.deadline_passed) break;
      }
      r.iterations = attempts_iterations;
      r.ipopt_time_s = attempts_ipopt;
    }
    const bool budget_ran_out = r.deadline_passed && !deadline.passed();
    out_of_time = out_of_time || (r.deadline_passed && !budget_ran_out);
    if (budget_ran_out && r.x.size() > 0 && r.constraint_violation <= kFeasibleViolation)
      r.status = optim::SolveStatus::kAcceptable;  // the best feasible iterate (re-checked below)
    const PlanOutcome o = optim::to_outcome(local, r);
    tally(seconds_since(t0), r.ipopt_time_s, r.iterations, r.ipopt_status);
    if (!o.ok) return std::nullopt;
    // the knots fix the path and its speeds, not how velocities change at them: no faster than
    // the actuators can, to rest at the end (and from rest at the start, the robot's first plan)
    if (timed) return o.plan;  // (its timing is what keeps it clear)
    return limit_acceleration(robot, o.plan, 0.05, from_rest);
  };

  // the first plan: from the start, obstacles where they are (their motion not yet seen); the
  // robot waits for it at rest
  const Configuration start{scenario.start, scenario.start_aerial};
  std::optional<Trajectory> plan;
  const auto t0 = std::chrono::steady_clock::now();
  const PlanOutcome planned =
      first_->plan(local_problem(scenario, seen, velocity, options_.horizon, start));
  tally(seconds_since(t0), planned.solver_time_s, planned.iterations, planned.solver_status);
  out_of_time = planned.failure == PlanStatus::kTimeLimit;
  if (planned.ok) plan = planned.plan;
  Guess first_guess = planned.guess;
  std::vector<Guess> first_fell_back = planned.fell_back_from;
  if (!plan && policy_ && !out_of_time) {
    first_fell_back.push_back(first_guess);
    plan = plan_from(first, start, 0.0, true, std::nullopt, "marl rollout");
    first_guess = Guess::kRollout;
  }
  // no plan around the obstacles where they stand: the robot holds its start and looks again,
  // once it has seen them move (a box standing on the way may walk off it)
  bool holding = false;
  if (!plan && !out_of_time && !deadline.passed()) {
    plan = held(robot, start);
    holding = true;
  }
  PlanResult r;
  if (!plan) {
    r.scenario_name = scenario.name;
    r.status = out_of_time ? PlanStatus::kTimeLimit : PlanStatus::kSolverFailed;
    r.solver_status = last_status;
  } else {
    double plan_t0 = 0.0;
    double stale_since = -1.0;  // since when the plan executed is older than the last look
    while (true) {
      const double until = std::min(kTimeLimit, ex.time() + options_.period);
      if (!ex.track(*plan, plan_t0, until, true) || ex.reached() || ex.time() >= kTimeLimit - 1e-9)
        break;
      if (deadline.passed()) out_of_time = true;
      if (out_of_time) break;
      // what the planner sees now: obstacle velocities from the last period
      const double t_c = ex.time();
      const std::vector<Obstacle> now = ex.simulator().obstacles();
      for (size_t o = 0; o < now.size(); ++o)
        velocity[o] = (now[o].bounds().lo - seen[o].bounds().lo) / (t_c - seen_at);
      seen = now;
      seen_at = t_c;
      if (holding &&
          std::all_of(velocity.begin(), velocity.end(), [](const Vec3& v) { return v.isZero(); }))
        break;  // nothing moves: the scene that had no plan will have none
      // re-solve from where the robot is commanded to be when the new plan takes effect, on the
      // plan it keeps executing meanwhile (consistent with the cables)
      const double t_plan = t_c + latency - plan_t0;
      const Configuration q = plan->configuration_at(t_plan);
      if ((q.platform - scenario.target).norm() < robot.reach_tolerance) continue;
      if (stale_since < 0.0) stale_since = t_c;
      optim::OptimizerOptions cycle = resolve;
      if (wall) cycle.deadline = deadline.min(Deadline::after(options_.cycle_budget));
      const double before = solve_total;
      std::optional<Trajectory> next =
          holding ? plan_from(cycle, q, latency, true, std::nullopt, "straight line")
                  : plan_from(cycle, q, latency, false, remainder(robot, *plan, t_plan),
                              "previous plan");
      if (!next && policy_ && !out_of_time && !cycle.deadline.passed())
        next = plan_from(cycle, q, latency, false, std::nullopt, "marl rollout");
      const double compute = solve_total - before;
      stats.asked_times_s.push_back(t_c);
      stats.compute_s.push_back(compute);
      if (!paused && compute > latency) ++stats.late;
      if (!next) {
        ++stats.kept;
        continue;
      }
      // the robot keeps to the old plan until the new one takes effect
      const double switch_at = std::min(kTimeLimit, t_c + latency);
      if (latency > 0.0 &&
          (!ex.track(*plan, plan_t0, switch_at, true) || ex.reached() || switch_at >= kTimeLimit))
        break;
      plan = next;
      holding = false;
      plan_t0 = ex.time();
      stats.switch_times_s.push_back(plan_t0);
      stats.stale_s += plan_t0 - stale_since;
      stale_since = -1.0;
    }
    if (stale_since >= 0.0) stats.stale_s += ex.time() - stale_since;
    // settle at the end as an offline plan would (the judge's rule: reached and no collision)
    if (!ex.collided() && ex.reached())
      ex.track(*plan, plan_t0, std::min(kTimeLimit, ex.time() + 1.0));
    r = ex.result(ex.commanded());
    r.solver_status = last_status;
    if (out_of_time && r.status == PlanStatus::kTimeout) r.status = PlanStatus::kTimeLimit;
    // (no plan was ever found: a failure of the planner, not of a plan)
    if (holding && !ex.collided())
      r.status = out_of_time ? PlanStatus::kTimeLimit : PlanStatus::kSolverFailed;
  }
  r.planner = name();
  r.planning_time_s = solve_total;
  r.solver_time_s = ipopt_total;
  r.iterations = iterations;
  r.initial_guess = "previous plan";
  r.guess = first_guess;  // (of the first plan; each re-solve starts from the previous plan)
  r.fell_back_from = first_fell_back;
  char note[240];
  std::snprintf(note, sizeof note,
                "%d re-solves every %.2f s of motion (%s timing, %d kept the previous plan, %d "
                "late), solve time mean %.3f s, max %.3f s",
                static_cast<int>(stats.compute_s.size()), options_.period, options_.timing.c_str(),
                stats.kept, stats.late, solves ? solve_total / solves : 0.0, solve_max);
  r.note = note;
  if (out_of_time) r.note += "; the episode stopped at the time limit";
  r.replanning = std::move(stats);
  r.path_length_lower_bound_m = path_length_lower_bound(scenario).length;
  return r;
}

}  // namespace ctap
