#include "ctap/sim/result.hpp"

#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>

#include "ctap/model/lower_bound.hpp"
#include "ctap/model/quantile.hpp"

namespace ctap {

const char* to_string(Guess g) {
  switch (g) {
    case Guess::kNone:
      return "none";
    case Guess::kStraightLine:
      return "straight line";
    case Guess::kRoute:
      return "route";
    case Guess::kSampling:
      return "ompl";
    case Guess::kRollout:
      return "marl rollout";
    case Guess::kPreviousPlan:
      return "previous plan";
  }
  return "?";
}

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
    case PlanStatus::kOverload:
      return "overload";
    case PlanStatus::kTimeLimit:
      return "time_limit";
    case PlanStatus::kInfeasibleStart:
      return "infeasible_start";
    case PlanStatus::kInfeasibleTarget:
      return "infeasible_target";
  }
  return "solver_failed";
}

namespace {

void record(Trajectory& tr, const SimState& st) {
  tr.push_back(st.time, st.configuration(), st.winch_lengths, st.period.mean);
}

}  // namespace

CableMonitor::CableMonitor(const RobotParams& robot)
    : robot_(robot),
      max_(robot.n_cables(), 0.0),
      peak_(robot.n_cables(), 0.0),
      sum_(robot.n_cables(), 0.0),
      slack_(robot.n_cables(), 0.0),
      sq_plan_(robot.n_cables(), 0.0) {}

void CableMonitor::add(const CablePeriod& period, const std::vector<double>& planned) {
  const int m = robot_.n_cables();
  if (period.duration <= 0.0 || static_cast<int>(period.mean.size()) != m) return;
  time_ += period.duration;
  const bool with_plan = static_cast<int>(planned.size()) == m;
  planned_periods_ += with_plan;
  for (int k = 0; k < m; ++k) {
    const double t = period.mean[k];
    max_[k] = std::max(max_[k], t);
    peak_[k] = std::max(peak_[k], period.peak[k]);
    sum_[k] += t * period.duration;
    slack_[k] += period.slack_fraction[k] * period.duration;
    if (with_plan) sq_plan_[k] += (t - planned[k]) * (t - planned[k]);
    if (!overload_ && t > robot_.overload_limit(k))
      overload_ = Overload{k, robot_.cable_name(k), period.end_time, t, robot_.overload_limit(k)};
  }
}

std::vector<CableReport> CableMonitor::report() const {
  std::vector<CableReport> out;
  if (time_ <= 0.0) return out;
  for (int k = 0; k < robot_.n_cables(); ++k) {
    CableReport c;
    c.name = robot_.cable_name(k);
    c.rating_n = robot_.tension_max(k);
    c.max_n = max_[k];
    c.peak_n = peak_[k];
    c.mean_n = sum_[k] / time_;
    c.slack_fraction = slack_[k] / time_;
    if (planned_periods_ > 0) c.rms_vs_plan_n = std::sqrt(sq_plan_[k] / planned_periods_);
    out.push_back(c);
  }
  return out;
}

Executor::Executor(const Scenario& scenario, const SimOptions& sim)
    : simulator_(scenario, sim),
      executed_(Trajectory::for_robot(scenario.robot)),
      commanded_(Trajectory::for_robot(scenario.robot)),
      cables_(scenario.robot),
      sq_uav_(scenario.robot.n_aerial(), 0.0),
      uav_max_(scenario.robot.n_aerial(), 0.0) {
  record(executed_, simulator_.state());
  worst_ = simulator_.clearance(scenario.robot.physical);
}

bool Executor::track(const Trajectory& plan, double t0, double until, bool stop_at_reach) {
  const Scenario& scenario = simulator_.scenario();
  const RobotParams& robot = scenario.robot;
  const double dt = robot.control_period;
  while (!collided_ && !overloaded() && simulator_.time() < until - 1e-9 &&
         !(stop_at_reach && reached())) {
    const double t_next = simulator_.time() + dt;
    const Configuration want = plan.configuration_at(t_next - t0);
    const std::vector<double> want_l = plan.winch_lengths_at(t_next - t0);
    const SimState& now = simulator_.state();
    std::vector<Vec3> v(robot.n_aerial());
    std::vector<double> rate(robot.n_ground());
    for (int i = 0; i < robot.n_aerial(); ++i) v[i] = (want.aerial[i] - now.aerial[i]) / dt;
    for (int j = 0; j < robot.n_ground(); ++j) rate[j] = (want_l[j] - now.winch_commands[j]) / dt;
    // the plan's winch tensions as feed-forward (ground cables follow the aerial ones)
    const std::vector<double> planned = plan.tensions_at(t_next - t0);
    std::vector<double> ff;
    if (!planned.empty()) ff.assign(planned.begin() + robot.n_aerial(), planned.end());
    simulator_.step(v, rate, dt, ff);
    const SimState& st = simulator_.state();
    record(executed_, st);
    cables_.add(st.period, planned);

    // tracking against the plan at the same instant
    const Configuration cmd = plan.configuration_at(st.time - t0);
    commanded_.push_back(st.time, cmd, plan.winch_lengths_at(st.time - t0));
    const double ep = (st.platform - cmd.platform).norm();
    sq_platform_ += ep * ep;
    platform_max_ = std::max(platform_max_, ep);
    for (int i = 0; i < robot.n_aerial(); ++i) {
      const double ea = (st.aerial[i] - cmd.aerial[i]).norm();
      sq_uav_[i] += ea * ea;
      uav_max_[i] = std::max(uav_max_[i], ea);
    }
    ++samples_;

    const Clearance c = simulator_.clearance(robot.physical);
    if (c.value < worst_.value) worst_ = c;
    if (reach_time_ < 0 && (st.platform - scenario.target).norm() <= robot.reach_tolerance)
      reach_time_ = st.time;
    collided_ = c.value < 0.0;
  }
  return !collided_ && !overloaded();
}

PlanResult Executor::result(const Trajectory& plan) const {
  const Scenario& scenario = simulator_.scenario();
  const RobotParams& robot = scenario.robot;
  PlanResult r;
  r.scenario_name = scenario.name;
  r.plan = plan;
  r.trajectory = executed_;
  r.reach_time_s = reach_time_;
  r.tracking.uav_max = uav_max_;
  r.tracking.platform_max = platform_max_;
  if (samples_ > 0) {
    r.tracking.platform_rms = std::sqrt(sq_platform_ / samples_);
    for (double s : sq_uav_) r.tracking.uav_rms.push_back(std::sqrt(s / samples_));
  }
  const TrajectoryMetrics m = measure(robot, scenario.obstacles, scenario.obstacle_velocity,
                                      scenario.target, executed_, robot.physical);
  r.path_length_m = m.path_length;
  r.planned_path_length_m = path_length(plan.platform);
  r.final_error_m = m.final_error;
  r.min_clearance_m = worst_.value;
  r.min_clearance_body = worst_.body;
  r.cables = cables_.report();
  r.overload = cables_.overload();
  r.status = collided_      ? PlanStatus::kCollision
             : overloaded() ? PlanStatus::kOverload
                            : (reached() ? PlanStatus::kReached : PlanStatus::kTimeout);
  r.success = r.status == PlanStatus::kReached;
  return r;
}

PlanResult execute_plan(const Scenario& scenario, const Trajectory& plan, const SimOptions& sim,
                        double settle_time) {
  Executor ex(scenario, sim);
  ex.track(plan, 0.0, std::min(kTimeLimit, plan.t.back() + settle_time));
  return ex.result(plan);
}

std::optional<PlanResult> infeasible_endpoints(const Scenario& scenario,
                                               const std::string& planner) {
  const RobotParams& robot = scenario.robot;
  std::ostringstream why;
  PlanStatus status = PlanStatus::kInfeasibleStart;
  const ConfigurationCheck start = check_configuration(
      robot, scenario.obstacles, scenario.start_configuration(), robot.planning);
  if (!start.valid()) {
    why << "the start is infeasible: " << start.reason(robot);
  } else {
    status = PlanStatus::kInfeasibleTarget;
    const Vec3& p = scenario.target;
    // the target against the obstacles that stay where they are (a moving one may have left by
    // the time the robot arrives)
    const bool moving = scenario.obstacles_move();
    if (!robot.workspace.contains(p)) {
      why << "the target is outside the platform's workspace";
    } else if (p.z() < robot.min_height_platform) {
      why << "the target is below the platform's minimum height (" << robot.min_height_platform
          << " m)";
    } else {
      for (size_t o = 0; o < scenario.obstacles.size(); ++o) {
        if (scenario.obstacle_moves(o)) continue;
        const double c = scenario.obstacles[o].distance(p) - robot.planning.platform;
        if (c < 0.0) {
          why << "the target is within the platform's planning radius of obstacle " << o
              << " (clearance " << c << " m)";
          break;
        }
      }
      // no configuration there can pass the planning check (shown without a search: where the
      // default placement passes, there is one; among static obstacles only)
      if (why.str().empty() && !moving &&
          !check_configuration(robot, scenario.obstacles, {p, default_aerial_placement(robot, p)},
                               robot.planning)
               .valid())
        if (const std::string none = why_no_placement(robot, scenario.obstacles, p); !none.empty())
          why << "no configuration at the target passes the planning check: " << none;
    }
  }
  if (why.str().empty()) return std::nullopt;
  PlanResult r;
  r.planner = planner;
  r.scenario_name = scenario.name;
  r.status = status;
  r.note = why.str();
  r.path_length_lower_bound_m = path_length_lower_bound(scenario).length;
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
  r.coarse_iterations = outcome.coarse_iterations;
  r.solver_time_s = outcome.solver_time_s;
  r.solver_status = outcome.solver_status;
  r.guess = outcome.guess;
  r.fell_back_from = outcome.fell_back_from;
  r.unrefined = outcome.unrefined;
  r.initial_guess = outcome.initial_guess;
  r.note = outcome.note;
  r.path_length_lower_bound_m = path_length_lower_bound(scenario).length;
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
  j["seed"] = r.seed;
  j["success"] = r.success;
  j["status"] = to_string(r.status);
  j["planning_time_s"] = r.planning_time_s;
  if (r.decision_time_s)
    j["decision_time_s"] = {{"mean", r.decision_time_s->first}, {"max", r.decision_time_s->second}};
  j["path_length_m"] = r.path_length_m;
  j["planned_path_length_m"] = r.planned_path_length_m;
  j["path_length_lower_bound_m"] = r.path_length_lower_bound_m;
  j["final_error_m"] = r.final_error_m;
  // (null: no obstacles to clear)
  j["min_clearance_m"] = r.min_clearance_m >= kNoClearance ? json() : json(r.min_clearance_m);
  j["min_clearance_body"] = r.min_clearance_body;
  j["reach_time_s"] = r.reach_time_s;
  if (r.iterations >= 0 || !r.solver_status.empty()) {
    j["solver"] = {{"iterations", r.iterations}, {"status", r.solver_status}};
    if (r.solver_time_s >= 0.0) j["solver"]["time_s"] = r.solver_time_s;
    if (r.coarse_iterations >= 0) j["solver"]["coarse_iterations"] = r.coarse_iterations;
  }
  if (r.replanning) {
    const Replanning& p = *r.replanning;
    json& rp = j["replanning"];
    rp["timing"] = p.timing;
    if (p.timing == "fixed") rp["latency_s"] = p.latency_s;
    rp["resolves"] = p.compute_s.size();
    rp["kept_previous"] = p.kept;
    rp["late"] = p.late;
    rp["stale_time_s"] = p.stale_s;
    rp["compute_s"] = {{"median", quantile(p.compute_s, 0.5)},
                       {"p95", quantile(p.compute_s, 0.95)},
                       {"max", quantile(p.compute_s, 1.0)}};
    rp["switch_times_s"] = p.switch_times_s;
    rp["each_compute_s"] = p.compute_s;
  }
  if (!r.initial_guess.empty()) j["initial_guess"] = r.initial_guess;
  j["guess"] = to_string(r.guess);
  if (!r.fell_back_from.empty()) {
    j["fell_back_from"] = json::array();
    for (Guess g : r.fell_back_from) j["fell_back_from"].push_back(to_string(g));
  }
  if (r.unrefined) j["unrefined"] = true;
  if (!r.note.empty()) j["note"] = r.note;
  j["tracking"] = {{"platform_rms_m", r.tracking.platform_rms},
                   {"platform_max_m", r.tracking.platform_max},
                   {"uav_rms_m", r.tracking.uav_rms},
                   {"uav_max_m", r.tracking.uav_max}};
  if (!r.cables.empty()) {
    j["cables"] = json::array();
    for (const CableReport& c : r.cables) {
      json e = {{"name", c.name},     {"rating_n", c.rating_n},
                {"max_n", c.max_n},   {"peak_n", c.peak_n},
                {"mean_n", c.mean_n}, {"slack_fraction", c.slack_fraction}};
      if (c.rms_vs_plan_n >= 0) e["rms_vs_plan_n"] = c.rms_vs_plan_n;
      j["cables"].push_back(e);
    }
  }
  if (r.overload)
    j["overload"] = {{"cable", r.overload->name},
                     {"time_s", r.overload->time_s},
                     {"tension_n", r.overload->tension_n},
                     {"limit_n", r.overload->limit_n}};
  if (with_trajectory) {
    j["trajectory"] = to_json(r.trajectory);
    j["plan"] = to_json(r.plan);
  }
  return j;
}

}  // namespace ctap
