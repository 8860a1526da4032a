// The multi-agent environment, in the shape of PettingZoo's parallel API: one agent per UAV
// ("aerial_i", action: its velocity), one for all winches ("ground", action: each winch's rate).
// Actions are in [-1, 1] and scaled to the limits. Two backends behind one interface: the
// quasi-static model (forward statics with torque-limited winches, fast) and the MuJoCo
// simulation; both run the winch law of docs/model.md section 6 (statics.hpp).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "ctap/model/scenario.hpp"
#include "ctap/rl/guide.hpp"
#include "ctap/sim/simulator.hpp"

namespace ctap {

enum class EnvBackend { kQuasiStatic, kMuJoCo };

// The reward of docs/model.md section 5 in three groups, each switchable (the paper's ablation).
struct RewardConfig {
  bool goal = true;          // goal-reaching
  bool collision = true;     // collision-avoidance
  bool coordination = true;  // taut cables, feasible tensions, UAV spacing
  double progress = 10.0;    // per metre of decrease in distance to the target
  double reach_bonus = 10.0;
  double step_cost = 0.02;
  double collision_penalty = 10.0;  // and the episode ends
  // [m] a collision (penalty, end) already below this clearance over the physical radii: a
  // training margin (0: the judge's rule)
  double collision_margin = 0.0;
  double shaping = 0.2;          // per unit of (margin - clearance) / margin, summed
  double shaping_margin = 0.15;  // [m] beyond the planning radius
  double slack = 2.0;            // per metre of slack in the agent's own cables
  double tension = 0.5;          // per cable outside its bounds, by the excess over its
                                 // rating (capped at 1)
  // per cable above this fraction of its rating, rising to 1 at the judge's overload (1.1 x)
  double tension_near = 0.5;
  double near_rating = 0.8;
  double separation = 1.0;         // per metre below the UAV spacing (aerial agents)
  double blocked_penalty = 0.1;    // per step a winch gives way at its rating (pays out)
  double broken_penalty = 10.0;    // the platform leaves the workspace (episode ends)
  double overload_penalty = 10.0;  // a cable over 1.1 x its rating (the judge's overload)
};

// [m] the learned planners' default obstacle inflation at execution (sides, top), chosen for the
// shipped residual policy on the validation generator's seed 2 (not the reported seed 1): none,
// its guide keeps its own distance (data/policy/README.md)
constexpr double kDefaultObstacleInflation = 0.0, kDefaultObstacleInflationTop = 0.0;

// [m] how far ahead along a route the agents' observed target is (EnvConfig::route): chosen for
// the shipped policy among 0.35, 0.5 and 0.7 on the validation generator's seeds 2 and 3
// and the paper generator's seed 2 (data/policy/README.md)
constexpr double kDefaultRouteLookahead = 0.5;

// What the agents observe of the obstacles and cables (a policy file records its layout).
// Version 2: the `obstacles` nearest boxes to the platform, nearest first, each as (present,
// bottom centre relative to the platform / 2.5, size, velocity / v_a), empty slots zero; and every
// cable's tension / its rating. Version 1 (policies trained before it): the scenario's first
// obstacle only, world frame, no flag, no tensions. Version 3: as 2, the boxes nearest the
// platform or any cable, each slot followed by every cable's clearance to that box [m] (minus
// the side inflation, clamped to [-1, 1]; 1 in an empty slot).
struct ObservationLayout {
  int version = 2;
  int obstacles = 4;
  nlohmann::json to_json() const;
  // a policy header's "observation" (absent: version 1); InputError naming `source` when bad
  static ObservationLayout from_json(const nlohmann::json* j, const std::string& source);
  bool operator==(const ObservationLayout& o) const {
    return version == o.version && obstacles == o.obstacles;
  }
};

struct EnvConfig {
  EnvBackend backend = EnvBackend::kQuasiStatic;
  ObservationLayout observation;
  RewardConfig reward;
  double time_limit = 40.0;        // [s] simulated; then truncated
  double observation_noise = 0.0;  // std of noise on observed positions [m], per agent
  // [m] the agents see the obstacle grown by this on each side and by the second on top (a safety
  // margin at execution; the judge and the reward use the true obstacle)
  double obstacle_inflation = 0.0, obstacle_inflation_top = 0.0;
  SimOptions sim;  // MuJoCo backend (and actuator failures for both backends)
  // an overloaded cable ends the episode as the judge ends a run (off for rollouts that only
  // make an initial guess for the optimizer, which re-chooses the tensions)
  bool end_on_overload = true;
  // a residual policy's environment: each agent's action is added to its guide's action
  // (guide.hpp), which the environment computes from the observation it handed that agent
  bool guided = false;
  GuideConfig guide;
  // A route for the platform, start to target (for example a sampling planner's path): the agents
  // observe as their target the point `route_lookahead` ahead along it of the platform's
  // progress (its nearest point on the route, which only moves forward), and the target itself
  // over the route's last stretch. Empty: the target throughout. Reaching, the reward and the
  // judge stay with the scenario's target.
  std::vector<Vec3> route;
  double route_lookahead = kDefaultRouteLookahead;
};

struct EnvInfo {
  Clearance clearance;           // physical radii
  std::vector<double> tensions;  // [N] means over the step
  CablePeriod cables;            // the step's tensions as the judge sees them
  bool reached = false, collided = false, out_of_bounds = false;
  bool overloaded = false;  // a cable's mean tension over 1.1 x its rating
  bool broken = false;      // a winch gave way at its rating (paid out) this step
  // [m] per winch, how far its command had to give way this step (paid out at its rating or
  // reeled in at its pretension): how far the ground agent's command missed its cable
  std::vector<double> winch_give_way;
  double distance = 0.0;  // platform to target [m]
};

struct EnvStep {
  std::vector<Eigen::VectorXf> observations;  // per agent
  std::vector<float> rewards;
  std::vector<bool> terminated, truncated;  // PettingZoo semantics (same for all agents here)
  EnvInfo info;
  // each group's share of each agent's reward, for ablation plots: [agent][group]
  std::vector<std::array<float, 3>> reward_groups;
};

class MultiAgentEnv {
 public:
  // Agents and sizes follow the robot; every scenario given to reset() must have its counts.
  explicit MultiAgentEnv(const RobotParams& robot, EnvConfig config = {});
  ~MultiAgentEnv();
  MultiAgentEnv(MultiAgentEnv&&) noexcept;
  MultiAgentEnv& operator=(MultiAgentEnv&&) noexcept;

  const std::vector<std::string>& agents() const { return agents_; }
  int num_agents() const { return static_cast<int>(agents_.size()); }
  int observation_size() const;
  int action_size(int agent) const;
  int state_size() const { return observation_size(); }

  // Start an episode on `scenario`; `seed` drives the observation noise.
  std::vector<Eigen::VectorXf> reset(const Scenario& scenario, std::uint64_t seed);
  EnvStep step(const std::vector<Eigen::VectorXf>& actions);
  // The noise-free global observation, for centralized critics.
  Eigen::VectorXf state() const;

  double time() const { return time_; }
  const Scenario& scenario() const { return scenario_; }
  // whether an overload ends the episode from now on (a training schedule's switch)
  void set_end_on_overload(bool on) { config_.end_on_overload = on; }
  // What the next episodes meet (training's randomization): actuator `failed_actuator` (as
  // SimOptions numbers them; -1: none) stops responding at `failure_time` [s], and `noise` [m]
  // of noise on every position the agents observe.
  void set_conditions(int failed_actuator, double failure_time, double noise) {
    config_.sim.failed_actuator = failed_actuator;
    config_.sim.failure_time = failure_time;
    config_.observation_noise = noise;
  }
  Configuration configuration() const { return {platform_, aerial_}; }
  const std::vector<double>& winch_lengths() const { return winch_; }  // the cables' lengths
  const std::vector<double>& winch_commands() const { return winch_cmd_; }
  const std::vector<double>& tensions() const { return tensions_; }

 private:
  // the observation, with noise drawn from `noise` when given
  Eigen::VectorXf observe(class Rng* noise) const;
  // which boxes the observation shows (layouts 2, 3), once per reset and step
  void rank_obstacles();
  Vec3 obstacle_shift(size_t b) const;  // obstacle b's offset from its place at t = 0, now
  // the target the agents observe: the point ahead on the route (EnvConfig::route), else the target
  void update_goal();
  Vec3 goal_ = Vec3::Zero();
  std::vector<double> route_arc_;  // [m] the route's length up to each of its points
  double route_progress_ = 0.0;    // [m] along the route
  std::vector<int> nearest_;
  std::vector<Eigen::VectorXf> seen_;      // what each agent was handed last (the guide's input)
  std::vector<double> nearest_clearance_;  // [slot][cable], layout 3
  EnvConfig config_;
  RobotParams robot_;
  Scenario scenario_;
  std::vector<std::string> agents_;
  std::unique_ptr<Simulator> sim_;  // MuJoCo backend
  std::unique_ptr<class Rng> rng_;
  double time_ = 0.0;
  Vec3 platform_ = Vec3::Zero(), platform_velocity_ = Vec3::Zero();
  std::vector<Vec3> aerial_, aerial_velocity_;
  std::vector<double> winch_, winch_rate_, tensions_;
  std::vector<double> winch_cmd_,
      winch_ff_;  // quasi-static: the winch law's command and feed-forward
  double distance_ = 0.0;
  bool done_ = true;
};

// Many environments stepped together (training throughput): each one resets itself from
// `next_scenario` when its episode ends; the steps run on `threads` threads.
class VectorEnv {
 public:
  using ScenarioSource = std::function<Scenario(int env_index, std::uint64_t episode)>;
  VectorEnv(const RobotParams& robot, int count, EnvConfig config, ScenarioSource next_scenario,
            int threads = 1);
  int size() const { return static_cast<int>(envs_.size()); }
  MultiAgentEnv& env(int k) { return envs_[k]; }
  // the current observations of every environment: [env][agent]
  const std::vector<std::vector<Eigen::VectorXf>>& observations() const { return obs_; }
  // one step of every environment with its agents' actions; an environment whose episode ended
  // is reset (its EnvStep still reports the ending step; observations() holds the new episode's)
  std::vector<EnvStep> step(const std::vector<std::vector<Eigen::VectorXf>>& actions);

 private:
  std::vector<MultiAgentEnv> envs_;
  std::vector<std::vector<Eigen::VectorXf>> obs_;
  ScenarioSource next_;
  std::vector<std::uint64_t> episodes_;
  int threads_;
};

// Observation layout (every agent the same content, normalised): platform position / 2.5 and
// velocity / v_a; per UAV position / 2.5 and velocity / v_a; per winch length / 3 and rate / v_l;
// the obstacles (ObservationLayout); the target / 2.5 and (target - platform) / 2.5; per UAV
// (UAV - platform) / cable length; per winch its slack / 0.1 m (clamped to [-1, 1]); in version
// 2, per cable tension / rating.
int observation_size_for(const RobotParams& robot, const ObservationLayout& layout = {});

}  // namespace ctap
