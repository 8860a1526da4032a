// Training the decentralized planner, with MATD3 or MAPPO (TrainConfig::algorithm); libtorch
// stays inside the trainer's sources.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ctap/rl/env.hpp"
#include "ctap/rl/train_config.hpp"

namespace ctap::rl {

struct TrainProgress {
  long step = 0, total = 0, episodes = 0;
  int phase = 1;
  double obstacle_scale = 0.0;  // curriculum position in [0, 1]
  double success_rate = 0.0;    // of the last 100 training episodes
  double collision_rate = 0.0;
  std::vector<double> mean_return;  // per agent, last 100 episodes
  double eval_success = -1.0;       // last evaluation
  double critic_loss = 0.0, actor_loss = 0.0;
  double wall_s = 0.0, steps_per_s = 0.0;
};

// Train into `out_dir`: checkpoint/ (written atomically), train_log.csv, eval_log.csv,
// policy.ctp (the best evaluated actors), config.json, rewards.svg. With resume, continue from
// out_dir/checkpoint exactly where it stopped. `progress` is called every few thousand steps.
void train(const TrainConfig& config, const std::string& out_dir, bool resume,
           const std::function<void(const TrainProgress&)>& progress = {});

// The largest difference between libtorch's actors (freshly initialised from config.seed) and
// their export to the Eigen runtime, over `samples` random observations.
double max_export_error(const TrainConfig& config, int samples);

}  // namespace ctap::rl
