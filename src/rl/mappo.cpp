// MAPPO (Yu et al. 2022): PPO's clipped surrogate for every agent's Gaussian policy, with a
// centralized value function per agent over the global state and generalized advantage
// estimation; on-policy: each iteration learns from the transitions it has just collected, then
// drops them.
#include <cmath>

#include "ctap/rl/gae.hpp"
#include "ctap/rl/trainer_base.hpp"

namespace ctap::rl {

namespace {

struct PpoAgent {
  MlpNet actor{nullptr};  // the mean action (tanh), what the exported policy computes
  torch::Tensor log_std;  // one per action component, learned
  MlpNet value{nullptr};  // V(s) of this agent's reward, from the global observation
  std::unique_ptr<torch::optim::Adam> actor_opt, value_opt;
};

// What an iteration collects from one environment: per step the observation, every agent's
// (unclamped) sampled action, its log-probability and value, its reward, and whether the episode
// ended there.
struct EnvRollout {
  std::vector<float> obs, act;
  std::vector<double> logp, value, reward;  // [step * agents + agent]
  std::vector<std::uint8_t> ended;
  void clear() {
    obs.clear();
    act.clear();
    logp.clear();
    value.clear();
    reward.clear();
    ended.clear();
  }
};

constexpr double kLogSqrt2Pi = 0.91893853320467274;  // log(sqrt(2 pi))

class MappoTrainer : public TrainerBase {
 public:
  MappoTrainer(const TrainConfig& c, std::string dir) : TrainerBase(c, std::move(dir)) {
    for (int i = 0; i < agents(); ++i) {
      PpoAgent a;
      a.actor = MlpNet(obs_, c.hidden, act_sizes_[i], c.negative_slope, true);
      if (c.guided) zero_last_layer(a.actor);  // start from the guide: a zero residual
      a.log_std =
          torch::full({act_sizes_[i]}, std::log(c.exploration_noise), torch::requires_grad());
      a.value = MlpNet(obs_, c.hidden, 1, c.negative_slope, false);
      std::vector<torch::Tensor> ap = a.actor->parameters();
      ap.push_back(a.log_std);
      a.actor_opt = std::make_unique<torch::optim::Adam>(ap, torch::optim::AdamOptions(c.actor_lr));
      a.value_opt = std::make_unique<torch::optim::Adam>(a.value->parameters(),
                                                         torch::optim::AdamOptions(c.critic_lr));
      agents_.push_back(std::move(a));
    }
    rollouts_.resize(c.envs);
  }

  void load_networks(const std::string& dir) override {
    for (int i = 0; i < agents(); ++i) {
      for_each_part(i, [&](const std::string& name, auto& x) { load_part(dir, name, x); });
      torch::Tensor log_std;
      load_part(dir, "agent" + std::to_string(i) + "_log_std", log_std);
      torch::NoGradGuard guard;
      agents_[i].log_std.copy_(log_std);
    }
    for (EnvRollout& r : rollouts_) r.clear();  // its episodes restart
  }

 protected:
  std::vector<float> explore(int env, const Eigen::VectorXf& obs, double /*frac*/) override {
    torch::NoGradGuard guard;
    const torch::Tensor o = observation(obs);
    std::vector<float> sample(act_total_);
    EnvRollout& r = rollouts_[env];
    r.obs.insert(r.obs.end(), obs.data(), obs.data() + obs_);
    for (int i = 0; i < agents(); ++i) {
      const torch::Tensor mu = agents_[i].actor->forward(o).contiguous();
      const torch::Tensor sd = agents_[i].log_std.exp().contiguous();
      double logp = 0.0;
      for (int k = 0; k < act_sizes_[i]; ++k) {
        const double z = rng_.normal();
        const double s = sd.data_ptr<float>()[k];
        sample[offsets_[i] + k] = static_cast<float>(mu.data_ptr<float>()[k] + s * z);
        logp += -0.5 * z * z - std::log(s) - kLogSqrt2Pi;
      }
      r.logp.push_back(logp);
      r.value.push_back(agents_[i].value->forward(o).item<double>());
    }
    r.act.insert(r.act.end(), sample.begin(), sample.end());
    // the environment takes the sample clamped to the action range (the log-probability is the
    // unclamped sample's, as the policy drew it)
    std::vector<float> a = sample;
    for (float& x : a) x = std::clamp(x, -1.0f, 1.0f);
    return a;
  }

  std::vector<float> act_mean(const Eigen::VectorXf& obs) override {
    torch::NoGradGuard guard;
    const torch::Tensor o = observation(obs);
    std::vector<float> a(act_total_);
    for (int i = 0; i < agents(); ++i) {
      const torch::Tensor mu = agents_[i].actor->forward(o).contiguous();
      for (int k = 0; k < act_sizes_[i]; ++k) a[offsets_[i] + k] = mu.data_ptr<float>()[k];
    }
    return a;
  }

  void record(int env, const Eigen::VectorXf& /*obs*/, const std::vector<float>& /*action*/,
              const EnvStep& step) override {
    EnvRollout& r = rollouts_[env];
    const bool cut = step.truncated[0] && !step.terminated[0];
    std::vector<double> bootstrap(agents(), 0.0);
    if (cut) {  // a time limit, not an end: the value of where it was cut off
      torch::NoGradGuard guard;
      const torch::Tensor o = observation(step.observations[0]);
      for (int i = 0; i < agents(); ++i) bootstrap[i] = agents_[i].value->forward(o).item<double>();
    }
    for (int i = 0; i < agents(); ++i)
      r.reward.push_back(step.rewards[i] + c_.gamma * bootstrap[i]);
    r.ended.push_back(step.terminated[0] || step.truncated[0] ? 1 : 0);
  }

  void learn() override {
    for (const EnvRollout& r : rollouts_)
      if (static_cast<int>(r.ended.size()) < c_.ppo_rollout) return;
    update();
    for (EnvRollout& r : rollouts_) r.clear();
  }

  std::vector<Mlp> actors() override {
    std::vector<Mlp> m;
    for (PpoAgent& a : agents_) m.push_back(to_eigen(a.actor, c_.negative_slope));
    return m;
  }

  void save_networks(const std::string& dir) override {
    for (int i = 0; i < agents(); ++i) {
      for_each_part(i, [&](const std::string& name, auto& x) { save_part(dir, name, x); });
      torch::Tensor log_std = agents_[i].log_std.detach().clone();
      save_part(dir, "agent" + std::to_string(i) + "_log_std", log_std);
    }
  }

 private:
  torch::Tensor observation(const Eigen::VectorXf& obs) const {
    return torch::from_blob(const_cast<float*>(obs.data()), {1, obs_}).clone();
  }
  void update();
  // agent i's networks and optimizer states with their checkpoint names
  template <class F>
  void for_each_part(int i, F&& f) {
    const std::string a = "agent" + std::to_string(i) + "_";
    f(a + "actor", agents_[i].actor);
    f(a + "value", agents_[i].value);
    f(a + "actor_opt", *agents_[i].actor_opt);
    f(a + "value_opt", *agents_[i].value_opt);
  }

  std::vector<PpoAgent> agents_;
  std::vector<EnvRollout> rollouts_;
};

void MappoTrainer::update() {
  const int n = agents();
  // advantages and value targets per environment and agent, from the value of where each
  // environment stands now
  std::vector<float> O, A, logp_old, adv, ret;
  std::vector<std::vector<float>> adv_agent(n), ret_agent(n), logp_agent(n);
  for (int e = 0; e < c_.envs; ++e) {
    const EnvRollout& r = rollouts_[e];
    const int T = static_cast<int>(r.ended.size());
    O.insert(O.end(), r.obs.begin(), r.obs.end());
    A.insert(A.end(), r.act.begin(), r.act.end());
    torch::NoGradGuard guard;
    const torch::Tensor now = observation(obs_now_[e]);
    for (int i = 0; i < n; ++i) {
      std::vector<double> rw(T), v(T);
      for (int t = 0; t < T; ++t) {
        rw[t] = r.reward[t * n + i];
        v[t] = r.value[t * n + i];
      }
      const std::vector<double> a = gae(
          rw, v, r.ended, agents_[i].value->forward(now).item<double>(), c_.gamma, c_.gae_lambda);
      for (int t = 0; t < T; ++t) {
        adv_agent[i].push_back(static_cast<float>(a[t]));
        ret_agent[i].push_back(static_cast<float>(a[t] + v[t]));
        logp_agent[i].push_back(static_cast<float>(r.logp[t * n + i]));
      }
    }
  }
  const long N = static_cast<long>(adv_agent[0].size());
  const torch::Tensor Ot = torch::from_blob(O.data(), {N, obs_}).clone();
  const torch::Tensor At = torch::from_blob(A.data(), {N, act_total_}).clone();
  const bool actors_learn = step_ >= c_.actor_start_steps;
  double closs = 0.0, aloss = 0.0;
  int batches = 0;
  for (int i = 0; i < n; ++i) {
    PpoAgent& ag = agents_[i];
    torch::Tensor Adv = torch::from_blob(adv_agent[i].data(), {N}).clone();
    Adv = (Adv - Adv.mean()) / (Adv.std() + 1e-8);
    const torch::Tensor Ret = torch::from_blob(ret_agent[i].data(), {N, 1}).clone();
    const torch::Tensor Lp = torch::from_blob(logp_agent[i].data(), {N}).clone();
    const torch::Tensor Ai = At.slice(1, offsets_[i], offsets_[i + 1]);
    for (int epoch = 0; epoch < c_.ppo_epochs; ++epoch) {
      // minibatches in a seeded order (the trainer's generator)
      std::vector<long> order(N);
      for (long k = 0; k < N; ++k) order[k] = k;
      for (long k = N - 1; k > 0; --k)
        std::swap(order[k], order[static_cast<long>(rng_.uniform() * (k + 1)) % (k + 1)]);
      const torch::Tensor perm = torch::from_blob(order.data(), {N}, torch::kLong).clone();
      for (long b0 = 0; b0 < N; b0 += c_.ppo_minibatch) {
        const torch::Tensor idx = perm.slice(0, b0, std::min(N, b0 + c_.ppo_minibatch));
        const torch::Tensor o = Ot.index_select(0, idx);
        const torch::Tensor vloss = torch::mse_loss(ag.value->forward(o), Ret.index_select(0, idx));
        ag.value_opt->zero_grad();
        vloss.backward();
        torch::nn::utils::clip_grad_norm_(ag.value->parameters(), c_.max_grad_norm);
        ag.value_opt->step();
        closs += vloss.item<double>();
        ++batches;
        if (!actors_learn) continue;
        const torch::Tensor mu = ag.actor->forward(o);
        const torch::Tensor z = (Ai.index_select(0, idx) - mu) / ag.log_std.exp();
        const torch::Tensor logp =
            (-0.5 * z.pow(2) - ag.log_std - kLogSqrt2Pi).sum(1);  // the Gaussian's log density
        const torch::Tensor ratio = (logp - Lp.index_select(0, idx)).exp();
        const torch::Tensor adv_b = Adv.index_select(0, idx);
        const torch::Tensor surrogate =
            torch::min(ratio * adv_b, ratio.clamp(1.0 - c_.ppo_clip, 1.0 + c_.ppo_clip) * adv_b);
        const torch::Tensor entropy = (ag.log_std + 0.5 + kLogSqrt2Pi).sum();
        torch::Tensor loss = -surrogate.mean() - c_.entropy_coef * entropy;
        if (c_.residual_penalty > 0.0) loss = loss + c_.residual_penalty * mu.pow(2).mean();
        ag.actor_opt->zero_grad();
        loss.backward();
        std::vector<torch::Tensor> params = ag.actor->parameters();
        params.push_back(ag.log_std);
        torch::nn::utils::clip_grad_norm_(params, c_.max_grad_norm);
        ag.actor_opt->step();
        aloss += loss.item<double>();
        ++updates_;
      }
    }
  }
  critic_loss_ = closs / std::max(1, batches);
  if (actors_learn) actor_loss_ = aloss / std::max(1, batches);
}

}  // namespace

std::unique_ptr<TrainerBase> make_mappo(const TrainConfig& c, const std::string& dir) {
  return std::make_unique<MappoTrainer>(c, dir);
}

}  // namespace ctap::rl
