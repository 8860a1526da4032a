// What planners hand over, and the judged result of a run (docs/cli.md, "Outputs").
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "ctap/model/scenario.hpp"
#include "ctap/model/trajectory.hpp"
#include "ctap/sim/simulator.hpp"

namespace ctap {

// kTimeout: the run did not reach the target within the judge's 60 s of simulated time;
// kTimeLimit: the planner stopped at its wall-clock time limit (PlanOptions::time_limit_s);
// kInfeasibleStart / kInfeasibleTarget: checked before any planning (infeasible_endpoints).
enum class PlanStatus {
  kReached,
  kCollision,
  kTimeout,
  kInfeasible,
  kSolverFailed,
  kOverload,
  kTimeLimit,
  kInfeasibleStart,
  kInfeasibleTarget
};
const char* to_string(PlanStatus s);

// How a plan's initial guess was made.
enum class Guess {
  kNone,          // no guess: a planner without the optimizer (ompl, marl), or none was reached
  kStraightLine,  // the start's formation carried along the straight line
  kRoute,         // the route seed (sampling/corridor.hpp)
  kSampling,      // the sampling planner's path
  kRollout,       // the learned agents' rollout
  kPreviousPlan,  // replan: the rest of the plan being executed
};
const char* to_string(Guess g);  // "none", "straight line", "route", "ompl", "marl rollout", ...

// What a planner hands over before anything is executed.
struct PlanOutcome {
  bool ok = false;                                 // a plan exists
  PlanStatus failure = PlanStatus::kSolverFailed;  // why not, when !ok
  Trajectory plan;
  double planning_time_s =
      0.0;  // set by OfflinePlanner::solve (planners/planner.hpp): the wall time of plan()
  int iterations = -1;          // optimizer iterations (-1: not an optimizer)
  int coarse_iterations = -1;   // of them, a coarse solve's that seeded the full one (-1: none)
  double solver_time_s = -1.0;  // of planning_time_s, inside the NLP solver (< 0: none)
  std::string solver_status;
  Guess guess = Guess::kNone;         // how the plan's initial guess was made
  std::vector<Guess> fell_back_from;  // guesses tried first, in order: none, or no plan from it
  bool unrefined = false;     // hybrid: the optimizer failed; the agents' rollout is the plan
  std::string initial_guess;  // the guess and its solve, for people
  std::string note;           // fallbacks taken, etc., for people
};

struct Tracking {
  double platform_rms = 0.0, platform_max = 0.0;  // |executed - commanded| [m]
  std::vector<double> uav_rms, uav_max;
};

// What one cable carried over a run, as the judge saw it.
struct CableReport {
  std::string name;             // "aerial0", "ground1"
  double rating_n = 0.0;        // its t_max [N]
  double max_n = 0.0;           // the highest mean over a control period [N] (what is judged)
  double peak_n = 0.0;          // the highest at any time step [N]
  double mean_n = 0.0;          // over the run [N]
  double slack_fraction = 0.0;  // of the run below tension_min / 2
  double rms_vs_plan_n = -1.0;  // RMS of executed minus planned tension [N]; < 0: no plan tensions
};

// The first control period in which a cable's mean tension went over 1.1 x its rating.
struct Overload {
  int cable = -1;
  std::string name;
  double time_s = 0.0, tension_n = 0.0, limit_n = 0.0;
};

// The judge's tension figures: fed one control period at a time.
class CableMonitor {
 public:
  explicit CableMonitor(const RobotParams& robot);
  // One control period; `planned` the plan's tensions at its end (empty: no plan tensions).
  void add(const CablePeriod& period, const std::vector<double>& planned = {});
  const std::optional<Overload>& overload() const { return overload_; }
  std::vector<CableReport> report() const;

 private:
  RobotParams robot_;
  std::vector<double> max_, peak_, sum_, slack_, sq_plan_;
  double time_ = 0.0;
  int planned_periods_ = 0;
  std::optional<Overload> overload_;
};

// How an online planner met the clock: each re-solve's compute time, when its plan took effect,
// and how long the robot moved on a plan older than what it had last seen.
struct Replanning {
  std::string timing;                  // ReplanOptions::timing
  double latency_s = 0.0;              // the declared latency (fixed timing)
  std::vector<double> asked_times_s;   // simulated times each re-solve after the first was asked
  std::vector<double> compute_s;       // ... and its wall time
  std::vector<double> switch_times_s;  // simulated times a re-solved plan took effect
  int kept = 0;          // re-solves that failed or ran out of budget: the previous plan kept
  int late = 0;          // re-solves whose compute took longer than the declared latency
  double stale_s = 0.0;  // [s] simulated, between a cycle's observation and its plan's switch
};

struct PlanResult {
  std::string planner;
  std::string scenario_name;
  std::uint64_t seed = 1;  // of the run (PlanOptions::seed)
  bool success = false;
  PlanStatus status = PlanStatus::kSolverFailed;
  double planning_time_s = 0.0;
  std::optional<std::pair<double, double>> decision_time_s;  // mean, max (learned planners)
  double path_length_m = 0.0;
  double planned_path_length_m = 0.0;
  double path_length_lower_bound_m = 0.0;
  double final_error_m = 0.0;
  double min_clearance_m = 0.0;  // (kNoClearance: nothing to clear, no obstacles)
  std::string min_clearance_body;
  double reach_time_s = -1.0;  // simulated time of first reaching the target
  int iterations = -1;
  int coarse_iterations = -1;   // of them, on coarse knots (PlanOutcome::coarse_iterations)
  double solver_time_s = -1.0;  // of planning_time_s, inside the NLP solver (< 0: none)
  std::string solver_status;
  Guess guess = Guess::kNone;  // as PlanOutcome has them
  std::vector<Guess> fell_back_from;
  bool unrefined = false;
  std::string initial_guess;
  std::string note;
  Tracking tracking;
  std::vector<CableReport> cables;  // executed tensions, per cable (empty: nothing executed)
  std::optional<Overload> overload;
  std::optional<Replanning> replanning;  // online re-solving planners (replan)
  Trajectory trajectory;  // as executed in the simulation (tensions: means over each period)
  Trajectory plan;        // as planned (offline planners)
};

// Tracks plans in the simulation and keeps the judge's figures: each UAV tracks its commanded
// position, each winch its commanded length (feed-forward with unit-gain position correction at
// the control period); the platform moves only through the cables. Shared by execute_plan and
// online planners that switch plans while the platform moves.
class Executor {
 public:
  Executor(const Scenario& scenario, const SimOptions& sim);
  // Track `plan`, whose time 0 is simulation time `t0`, until simulation time `until` or a
  // collision or an overload (or, with stop_at_reach, the target reached). The winches take the
  // plan's tensions as feed-forward where it has them. False after a collision or an overload.
  bool track(const Trajectory& plan, double t0, double until, bool stop_at_reach = false);
  const Simulator& simulator() const { return simulator_; }
  double time() const { return simulator_.time(); }
  bool collided() const { return collided_; }
  bool overloaded() const { return cables_.overload().has_value(); }
  bool reached() const { return reach_time_ >= 0.0; }
  // The judged run so far; `plan` is reported as what was planned.
  PlanResult result(const Trajectory& plan) const;
  // What was commanded at each control step (the plans as executed, switches included).
  const Trajectory& commanded() const { return commanded_; }

 private:
  Simulator simulator_;  // holds the scenario
  Trajectory executed_, commanded_;
  Clearance worst_;
  CableMonitor cables_;
  double sq_platform_ = 0.0;
  std::vector<double> sq_uav_, uav_max_;
  double platform_max_ = 0.0, reach_time_ = -1.0;
  int samples_ = 0;
  bool collided_ = false;
};

// Execute a planned trajectory in the simulation: each UAV tracks its planned positions, each
// winch its planned length (feed-forward with unit-gain position correction at the control
// period) with the plan's tension as feed-forward, the platform moves only through the cables.
// Runs until the plan ends plus `settle_time`, or the 60 s limit, or a collision or overload.
PlanResult execute_plan(const Scenario& scenario, const Trajectory& plan, const SimOptions& sim,
                        double settle_time = 3.0);

// Plan with an offline planner's outcome, then execute and judge it.
PlanResult judge(const Scenario& scenario, const PlanOutcome& outcome, const std::string& planner,
                 const SimOptions& sim);

// Every planner's first check: the start configuration must pass the planning check (planning
// radii, heights, separation, workspace, a feasible tension distribution) and the platform must
// fit at the target (in the workspace, above its minimum height, its planning radius clear of
// every obstacle). The failed run, with the reason as its note (which body, which obstacle, which
// bound), or nullopt when both hold.
std::optional<PlanResult> infeasible_endpoints(const Scenario& scenario,
                                               const std::string& planner);

constexpr double kTimeLimit = 60.0;  // simulated seconds (docs/model.md section 6, the judge)

nlohmann::json to_json(const PlanResult& r, const Scenario& s, bool with_trajectory = true);
nlohmann::json to_json(const Trajectory& t);

}  // namespace ctap
