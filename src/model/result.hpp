// Planners, their outcomes, and the judged result of a run (interface.md "Result of one run").
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "model/scenario.hpp"
#include "model/simulator.hpp"
#include "model/trajectory.hpp"

namespace ctap {

enum class PlanStatus { kReached, kCollision, kTimeout, kInfeasible, kSolverFailed };
const char* to_string(PlanStatus s);

// What an offline planner hands over before anything is executed.
struct PlanOutcome {
  bool ok = false;                                 // a plan exists
  PlanStatus failure = PlanStatus::kSolverFailed;  // why not, when !ok
  Trajectory plan;
  double planning_time_s = 0.0;
  int iterations = -1;  // optimizer iterations (-1: not an optimizer)
  std::string solver_status;
  std::string initial_guess;
  std::string note;  // fallbacks taken, etc.
};

struct Tracking {
  double platform_rms = 0.0, platform_max = 0.0;  // |executed - commanded| [m]
  std::vector<double> uav_rms, uav_max;
};

struct PlanResult {
  std::string planner;
  std::string scenario_name;
  bool success = false;
  PlanStatus status = PlanStatus::kSolverFailed;
  double planning_time_s = 0.0;
  std::optional<std::pair<double, double>> decision_time_s;  // mean, max (learned planners)
  double path_length_m = 0.0;
  double planned_path_length_m = 0.0;
  double path_length_lower_bound_m = 0.0;
  double final_error_m = 0.0;
  double min_clearance_m = 0.0;
  std::string min_clearance_body;
  double reach_time_s = -1.0;  // simulated time of first reaching the target
  int iterations = -1;
  std::string solver_status;
  std::string initial_guess;
  std::string note;
  Tracking tracking;
  Trajectory trajectory;  // as executed in the simulation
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
  // collision (or, with stop_at_reach, the target reached). False after a collision.
  bool track(const Trajectory& plan, double t0, double until, bool stop_at_reach = false);
  const Simulator& simulator() const { return simulator_; }
  double time() const { return simulator_.time(); }
  bool collided() const { return collided_; }
  bool reached() const { return reach_time_ >= 0.0; }
  // The judged run so far; `plan` is reported as what was planned.
  PlanResult result(const Trajectory& plan) const;
  // What was commanded at each control step (the plans as executed, switches included).
  const Trajectory& commanded() const { return commanded_; }

 private:
  Simulator simulator_;  // holds the scenario
  Trajectory executed_, commanded_;
  Clearance worst_;
  double sq_platform_ = 0.0;
  std::vector<double> sq_uav_, uav_max_;
  double platform_max_ = 0.0, reach_time_ = -1.0;
  int samples_ = 0;
  bool collided_ = false;
};

// Execute a planned trajectory in the simulation: each UAV tracks its planned positions, each
// winch its planned length (feed-forward with unit-gain position correction at the control
// period), the platform moves only through the cables. Runs until the plan ends plus
// `settle_time`, or the 60 s limit, or a collision.
PlanResult execute_plan(const Scenario& scenario, const Trajectory& plan, const SimOptions& sim,
                        double settle_time = 3.0);

// Plan with an offline planner's outcome, then execute and judge it.
PlanResult judge(const Scenario& scenario, const PlanOutcome& outcome, const std::string& planner,
                 const SimOptions& sim);

class Planner {
 public:
  virtual ~Planner() = default;
  virtual std::string name() const = 0;
  // Plan and execute in the simulation; the result is judged there.
  virtual PlanResult solve(const Scenario& scenario, const SimOptions& sim) = 0;
};

// A planner that computes a whole trajectory first; execution and judging are shared.
class OfflinePlanner : public Planner {
 public:
  virtual PlanOutcome plan(const Scenario& scenario) = 0;
  PlanResult solve(const Scenario& scenario, const SimOptions& sim) override {
    return judge(scenario, plan(scenario), name(), sim);
  }
};

constexpr double kTimeLimit = 60.0;  // simulated seconds (interface.md "Success")

nlohmann::json to_json(const PlanResult& r, const Scenario& s, bool with_trajectory = true);
nlohmann::json to_json(const Trajectory& t);

}  // namespace ctap
