// What the MATD3 and MAPPO trainers share (libtorch; internal to the trainer): the networks, the
// curriculum, and a training run's loop, logs, evaluations, policy export and checkpoints. An
// algorithm supplies how agents act while exploring, what it keeps of each transition, when it
// learns and which networks it saves.
#pragma once

#include <torch/torch.h>

#include <chrono>
#include <deque>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "ctap/model/random.hpp"
#include "ctap/model/scenario.hpp"
#include "ctap/rl/env.hpp"
#include "ctap/rl/policy.hpp"
#include "ctap/rl/train_config.hpp"
#include "ctap/rl/trainer.hpp"

namespace ctap::rl {

// A multilayer perceptron: leaky-ReLU hidden layers, tanh output or none (critics).
struct MlpNetImpl : torch::nn::Module {
  MlpNetImpl(int in, const std::vector<int>& hidden, int out, float slope, bool tanh_out);
  torch::Tensor forward(torch::Tensor x);
  std::vector<torch::nn::Linear> layers;
  float slope_;
  bool tanh_out_;
};
TORCH_MODULE(MlpNet);

// The network as the Eigen runtime evaluates it.
Mlp to_eigen(MlpNet& net, float slope);
// Zero the last layer (a residual policy starts from its guide).
void zero_last_layer(MlpNet& net);

// The curriculum: which scene ranges at a given fraction of training.
struct Stage {
  int phase;
  double scale;  // phase 3 progress in [0, 1]
  SceneRanges ranges;
};
Stage stage_at(const TrainConfig& c, double frac);
Scenario draw_scenario(Rng& rng, const SceneRanges& ranges);

class TrainerBase {
 public:
  TrainerBase(const TrainConfig& c, std::string dir);
  virtual ~TrainerBase() = default;
  void run(bool resume, const std::function<void(const TrainProgress&)>& progress);
  // init_from: the networks (and optimizer states) of another run's checkpoint folder
  virtual void load_networks(const std::string& checkpoint_dir) = 0;

 protected:
  // every agent's action, concatenated, for environment `env` observing `obs` at training
  // fraction `frac` (exploration included)
  virtual std::vector<float> explore(int env, const Eigen::VectorXf& obs, double frac) = 0;
  // the deterministic actions (evaluation, export)
  virtual std::vector<float> act_mean(const Eigen::VectorXf& obs) = 0;
  // the transition environment `env` just made (before its episode restarts)
  virtual void record(int env, const Eigen::VectorXf& obs, const std::vector<float>& action,
                      const EnvStep& step) = 0;
  // after every environment has stepped once: learn if it is time
  virtual void learn() = 0;
  virtual std::vector<Mlp> actors() = 0;
  virtual void save_networks(const std::string& dir) = 0;
  // the algorithm's other state a resumed run needs (MATD3's replay buffer), optional
  virtual void save_extra(const std::string& /*dir*/) {}
  virtual void load_extra(const std::string& /*dir*/) {}

  ObservationLayout layout() const { return {c_.observation_version, c_.observation_obstacles}; }
  EnvConfig env_config() const;
  int agents() const { return static_cast<int>(act_sizes_.size()); }
  // load every named part saved by save_part, as InputError when it is missing or does not fit
  template <class T>
  void load_part(const std::string& dir, const std::string& name, T& x) const;
  template <class T>
  void save_part(const std::string& dir, const std::string& name, T& x) const {
    torch::save(x, dir + "/" + name + ".pt");
  }

  TrainConfig c_;
  std::string dir_;
  Rng rng_;
  int obs_ = 0, act_total_ = 0, n_aerial_ = 0;
  std::vector<int> act_sizes_, offsets_;
  std::vector<std::string> names_;
  std::vector<Eigen::VectorXf> obs_now_;  // each environment's current observation
  long step_ = 0, episodes_ = 0, updates_ = 0;
  double update_debt_ = 0.0;
  double critic_loss_ = 0.0, actor_loss_ = 0.0;

 private:
  void evaluate();
  void checkpoint();
  void restore();
  void export_policy(const std::string& path);
  void write_plots();

  std::vector<MultiAgentEnv> envs_;
  std::vector<std::vector<double>> returns_now_;
  std::deque<std::vector<double>> recent_returns_;
  std::deque<int> recent_outcome_;  // 0 timeout, 1 reached, 2 collision, 3 broken/out
  double best_eval_ = -1.0, last_eval_ = -1.0;
  double wall_before_ = 0.0;  // wall time of earlier sessions (resume)
  std::chrono::steady_clock::time_point t0_;
  std::ofstream log_, eval_log_;
  Suite eval_cases_;
};

template <class T>
void TrainerBase::load_part(const std::string& dir, const std::string& name, T& x) const {
  const std::string path = dir + "/" + name + ".pt";
  if (!std::ifstream(path).good())
    throw InputError(path + ": missing (not a checkpoint of this robot and algorithm)");
  try {
    torch::load(x, path);
  } catch (const c10::Error&) {
    throw InputError(path + ": does not fit this configuration's networks (hidden sizes?)");
  }
}

// The trainers (matd3.cpp, mappo.cpp).
std::unique_ptr<TrainerBase> make_matd3(const TrainConfig& c, const std::string& dir);
std::unique_ptr<TrainerBase> make_mappo(const TrainConfig& c, const std::string& dir);

}  // namespace ctap::rl
