// The training run's configuration (the JSON of `ctap train --config`), without libtorch.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ctap/rl/env.hpp"

namespace ctap::rl {

// Every hyper-parameter in one place. Defaults: the paper where it says (learning rates, batch,
// leaky-ReLU MLPs with tanh output, phases, curriculum), ours where it does not.
struct TrainConfig {
  std::uint64_t seed = 1;
  // "matd3" (off-policy, a replay buffer: the paper's choice) or "mappo" (on-policy: a clipped
  // surrogate, GAE, a centralized value function per agent; the keys ppo_* and gae_lambda)
  std::string algorithm = "matd3";
  std::vector<int> hidden{128, 128, 128};  // paper: 3 x 256; narrower fits this 2-core budget
  float negative_slope = 0.01f;
  double actor_lr = 1e-3, critic_lr = 1e-4;  // paper
  int batch = 256;                           // paper
  double gamma = 0.98;
  double tau = 0.005;                           // soft target updates
  double policy_noise = 0.2, noise_clip = 0.5;  // target-policy smoothing, in action units
  int policy_delay = 2;                         // actor and target updates every 2 critic updates
  double exploration_noise = 0.2;               // Gaussian, in action units, decays to the final
  double exploration_noise_final = 0.05;
  long buffer_size = 400000;
  long warmup_steps = 5000;             // random actions before learning
  int envs = 8;                         // environments stepped together
  double updates_per_step = 0.25;       // gradient updates per environment transition
  long total_steps = 1000000;           // environment transitions
  double phase1 = 0.15, phase2 = 0.15;  // fractions: no obstacle, then small obstacles
  // curriculum of phase 3: the largest box grows from the first size to the second and the number
  // of boxes from 1 to max_boxes (SceneRanges)
  std::vector<double> curriculum_start{0.2, 0.2, 0.3}, curriculum_end{0.8, 0.8, 1.5};
  int max_boxes = 4;
  int observation_obstacles = 4;  // the nearest boxes each agent observes (ObservationLayout)
  int observation_version = 2;    // ObservationLayout's version (2 or 3)
  double episode_time = 30.0;     // [s] per training episode (then truncated)
  // the MuJoCo simulation (the judge itself; cables slightly elastic) or the quasi-static model
  // (exact statics; motions the cables forbid are blocked)
  std::string backend = "mujoco";
  RewardConfig reward;
  long eval_every = 50000;      // transitions between evaluations
  int eval_episodes = 40;       // cases of the validation generator, in the training backend
  std::uint64_t eval_seed = 2;  // their seed (the reported validation suite is seed 1)
  // also export the actors at every evaluation as snapshots/policy-STEP.ctp (to choose among them
  // on a larger validation suite afterwards)
  bool keep_snapshots = false;
  long checkpoint_every = 50000;
  bool obstacle_free = false;  // train on phase 1 only (the small-task test)
  // an overloaded cable ends the episode as the judge ends a run (false: only the tension
  // reward sees it, a gentler task for early training)
  bool end_on_overload = true;
  // ... from this phase on (before it, only the tension reward sees overloads: exploration that
  // cannot yet coordinate the cables lives long enough to learn to reach)
  int overload_ends_from_phase = 1;
  double target_max_distance = 1e9;  // targets within this of the start [m]
  // fine-tuning: start from the networks (and optimizer states) of this run folder's checkpoint
  // instead of a random initialization ("" : random, from `seed`)
  std::string init_from;
  // a residual policy (guide.hpp): each agent's network corrects its guide's action; the actors'
  // last layers start at zero, so training starts from the guide
  bool guided = false;
  GuideConfig guide;
  long actor_start_steps = 0;     // no actor update before this step (the critics learn first)
  double residual_penalty = 0.0;  // actor loss + this x the mean squared network output
  // the team trained for, as a scenario's "robot" (default: the paper's two UAVs and two
  // winches); a team without winches has no winch agent
  RobotParams robot;
  // Randomized conditions of the training episodes (phase 3, the obstacle curriculum): with
  // this probability one actuator (UAV or winch, uniformly) stops responding at a time drawn
  // from failure_time_range [s]; the noise on what the agents observe is drawn from
  // [0, observation_noise_max] [m] per episode. The evaluations stay without either.
  double failure_probability = 0.0;
  std::vector<double> failure_time_range{2.0, 10.0};
  double observation_noise_max = 0.0;
  // MAPPO: each iteration collects ppo_rollout transitions per environment, then runs ppo_epochs
  // passes over them in minibatches of ppo_minibatch; the Gaussian policy's standard deviation
  // starts at exploration_noise and is learned; actor_lr and critic_lr as for MATD3
  int ppo_rollout = 256;
  int ppo_epochs = 5;
  int ppo_minibatch = 512;
  double ppo_clip = 0.2;
  double gae_lambda = 0.95;
  double entropy_coef = 0.0;
  double max_grad_norm = 0.5;

  // The recipe the shipped policies were trained with, for `robot`'s team: a residual policy
  // (guide + 0.3 x network, 2 x 128) trained 400,000 steps in the quasi-static environment, the
  // critics alone for the first 60,000. What `ctap train` runs without --config.
  static TrainConfig recipe(const RobotParams& robot);

  nlohmann::json to_json() const;
  // Strict: unknown keys and wrong types are InputError naming `source` and the key.
  static TrainConfig from_json(const nlohmann::json& j, const std::string& source);
};

// A checkpoint's metadata (checkpoint/state.json): the run's configuration and where it stopped.
struct CheckpointState {
  TrainConfig config;
  long step = 0, episodes = 0, updates = 0;
  double update_debt = 0.0, best_eval = -1.0, last_eval = -1.0, wall_s = 0.0;
  std::array<std::uint64_t, 4> rng{};  // the trainer's generator

  nlohmann::json to_json() const;
  // Strict: every key required, with its type; InputError naming `source` and the key.
  static CheckpointState from_json(const nlohmann::json& j, const std::string& source);
};

}  // namespace ctap::rl
