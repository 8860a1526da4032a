// MATD3 (Ackermann et al. 2019): TD3's twin critics, target-policy smoothing and delayed updates,
// with centralized critics over the global state and every agent's action; off-policy, from a
// replay buffer.
#include <filesystem>

#include "ctap/rl/trainer_base.hpp"

namespace ctap::rl {

namespace {

namespace fs = std::filesystem;

void soft_update(torch::nn::Module& target, torch::nn::Module& source, double tau) {
  torch::NoGradGuard guard;
  auto tp = target.parameters(), sp = source.parameters();
  for (size_t i = 0; i < tp.size(); ++i) tp[i].mul_(1.0 - tau).add_(sp[i], tau);
}

void hard_copy(torch::nn::Module& target, torch::nn::Module& source) {
  soft_update(target, source, 1.0);
}

struct Agent {
  MlpNet actor{nullptr}, actor_target{nullptr};
  MlpNet q1{nullptr}, q2{nullptr}, q1_target{nullptr}, q2_target{nullptr};
  std::unique_ptr<torch::optim::Adam> actor_opt, critic_opt;
};

// every network and optimizer of an agent with its checkpoint name
template <class F>
void for_each_part(Agent& a, F&& f) {
  f("actor", a.actor);
  f("actor_target", a.actor_target);
  f("q1", a.q1);
  f("q2", a.q2);
  f("q1_target", a.q1_target);
  f("q2_target", a.q2_target);
  f("actor_opt", *a.actor_opt);
  f("critic_opt", *a.critic_opt);
}

// ---------------------------------------------------------------------------------------------
// replay buffer: one global observation (identical for all agents in training), all actions, a
// reward per agent, the next observation and whether the episode terminated

struct Replay {
  long capacity = 0, size = 0, next = 0;
  int obs = 0, act = 0, agents = 0;
  std::vector<float> o, a, r, o2, done;
  void init(long cap, int obs_size, int act_size, int n_agents) {
    capacity = cap;
    obs = obs_size;
    act = act_size;
    agents = n_agents;
    o.assign(cap * obs, 0);
    a.assign(cap * act, 0);
    r.assign(cap * agents, 0);
    o2.assign(cap * obs, 0);
    done.assign(cap, 0);
  }
  void add(const Eigen::VectorXf& ob, const std::vector<float>& ac, const std::vector<float>& rw,
           const Eigen::VectorXf& ob2, bool terminated) {
    std::copy(ob.data(), ob.data() + obs, o.begin() + next * obs);
    std::copy(ac.begin(), ac.end(), a.begin() + next * act);
    std::copy(rw.begin(), rw.end(), r.begin() + next * agents);
    std::copy(ob2.data(), ob2.data() + obs, o2.begin() + next * obs);
    done[next] = terminated ? 1.0f : 0.0f;
    next = (next + 1) % capacity;
    size = std::min(size + 1, capacity);
  }
  void save(const std::string& path) const {
    std::ofstream f(path, std::ios::binary);
    const long header[3] = {capacity, size, next};
    f.write(reinterpret_cast<const char*>(header), sizeof(header));
    for (const auto* v : {&o, &a, &r, &o2, &done})
      f.write(reinterpret_cast<const char*>(v->data()),
              static_cast<std::streamsize>(v->size() * 4));
  }
  void load(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    long header[3];
    f.read(reinterpret_cast<char*>(header), sizeof(header));
    if (!f || header[0] != capacity) throw InputError(path + ": replay buffer of another size");
    size = header[1];
    next = header[2];
    for (auto* v : {&o, &a, &r, &o2, &done})
      f.read(reinterpret_cast<char*>(v->data()), static_cast<std::streamsize>(v->size() * 4));
    if (!f) throw InputError(path + ": truncated replay buffer");
  }
};

class Matd3Trainer : public TrainerBase {
 public:
  Matd3Trainer(const TrainConfig& c, std::string dir) : TrainerBase(c, std::move(dir)) {
    for (size_t i = 0; i < act_sizes_.size(); ++i) {
      Agent a;
      a.actor = MlpNet(obs_, c.hidden, act_sizes_[i], c.negative_slope, true);
      a.actor_target = MlpNet(obs_, c.hidden, act_sizes_[i], c.negative_slope, true);
      a.q1 = MlpNet(obs_ + act_total_, c.hidden, 1, c.negative_slope, false);
      a.q2 = MlpNet(obs_ + act_total_, c.hidden, 1, c.negative_slope, false);
      a.q1_target = MlpNet(obs_ + act_total_, c.hidden, 1, c.negative_slope, false);
      a.q2_target = MlpNet(obs_ + act_total_, c.hidden, 1, c.negative_slope, false);
      if (c.guided) zero_last_layer(a.actor);  // start from the guide: a zero residual
      hard_copy(*a.actor_target, *a.actor);
      hard_copy(*a.q1_target, *a.q1);
      hard_copy(*a.q2_target, *a.q2);
      a.actor_opt = std::make_unique<torch::optim::Adam>(a.actor->parameters(),
                                                         torch::optim::AdamOptions(c.actor_lr));
      std::vector<torch::Tensor> qp = a.q1->parameters();
      for (auto& p : a.q2->parameters()) qp.push_back(p);
      a.critic_opt =
          std::make_unique<torch::optim::Adam>(qp, torch::optim::AdamOptions(c.critic_lr));
      agents_.push_back(std::move(a));
    }
    replay_.init(c.buffer_size, obs_, act_total_, static_cast<int>(agents_.size()));
  }

  void load_networks(const std::string& dir) override {
    for (size_t i = 0; i < agents_.size(); ++i)
      for_each_part(agents_[i], [&](const std::string& part, auto& x) {
        load_part(dir, "agent" + std::to_string(i) + "_" + part, x);
      });
  }

 protected:
  std::vector<float> explore(int /*env*/, const Eigen::VectorXf& obs, double frac) override {
    const double noise =
        c_.exploration_noise + (c_.exploration_noise_final - c_.exploration_noise) * frac;
    return act(obs, noise, step_ < c_.warmup_steps);
  }
  std::vector<float> act_mean(const Eigen::VectorXf& obs) override { return act(obs, 0.0, false); }
  void record(int /*env*/, const Eigen::VectorXf& obs, const std::vector<float>& a,
              const EnvStep& r) override {
    replay_.add(obs, a, r.rewards, r.observations[0], r.terminated[0]);
  }
  void learn() override {
    if (step_ < c_.warmup_steps || replay_.size < c_.batch) return;
    update_debt_ += c_.updates_per_step * c_.envs;
    while (update_debt_ >= 1.0) {
      update();
      update_debt_ -= 1.0;
    }
  }
  std::vector<Mlp> actors() override {
    std::vector<Mlp> m;
    for (Agent& a : agents_) m.push_back(to_eigen(a.actor, c_.negative_slope));
    return m;
  }
  void save_networks(const std::string& dir) override {
    for (size_t i = 0; i < agents_.size(); ++i)
      for_each_part(agents_[i], [&](const std::string& part, auto& x) {
        save_part(dir, "agent" + std::to_string(i) + "_" + part, x);
      });
  }
  void save_extra(const std::string& dir) override { replay_.save(dir + "/replay.bin"); }
  // the replay buffer is large and may be left out of a shipped checkpoint: then it refills
  void load_extra(const std::string& dir) override {
    if (fs::exists(dir + "/replay.bin")) replay_.load(dir + "/replay.bin");
  }

 private:
  std::vector<float> act(const Eigen::VectorXf& obs, double noise, bool random);
  void update();

  std::vector<Agent> agents_;
  Replay replay_;
};

std::vector<float> Matd3Trainer::act(const Eigen::VectorXf& obs, double noise, bool random) {
  std::vector<float> a(act_total_);
  if (random && !c_.guided) {  // (a residual policy explores around its guide from the start)
    for (float& x : a) x = static_cast<float>(rng_.uniform(-1, 1));
    return a;
  }
  torch::NoGradGuard guard;
  const torch::Tensor o = torch::from_blob(const_cast<float*>(obs.data()), {1, obs_}).clone();
  for (size_t i = 0; i < agents_.size(); ++i) {
    const torch::Tensor out = agents_[i].actor->forward(o).contiguous();
    for (int k = 0; k < act_sizes_[i]; ++k) {
      const double v = out.data_ptr<float>()[k] + noise * rng_.normal();
      a[offsets_[i] + k] = static_cast<float>(std::clamp(v, -1.0, 1.0));
    }
  }
  return a;
}

void Matd3Trainer::update() {
  const int B = c_.batch, n = static_cast<int>(agents_.size());
  std::vector<float> o(B * obs_), a(B * act_total_), r(B * n), o2(B * obs_), d(B);
  for (int b = 0; b < B; ++b) {
    const long idx = static_cast<long>(rng_.uniform() * replay_.size);
    std::copy_n(replay_.o.begin() + idx * obs_, obs_, o.begin() + b * obs_);
    std::copy_n(replay_.a.begin() + idx * act_total_, act_total_, a.begin() + b * act_total_);
    std::copy_n(replay_.r.begin() + idx * n, n, r.begin() + b * n);
    std::copy_n(replay_.o2.begin() + idx * obs_, obs_, o2.begin() + b * obs_);
    d[b] = replay_.done[idx];
  }
  const torch::Tensor O = torch::from_blob(o.data(), {B, obs_}).clone();
  const torch::Tensor A = torch::from_blob(a.data(), {B, act_total_}).clone();
  const torch::Tensor R = torch::from_blob(r.data(), {B, n}).clone();
  const torch::Tensor O2 = torch::from_blob(o2.data(), {B, obs_}).clone();
  const torch::Tensor D = torch::from_blob(d.data(), {B, 1}).clone();

  // smoothed target actions of every agent, noise drawn per sample and per action component
  torch::Tensor A2;
  {
    torch::NoGradGuard guard;
    std::vector<torch::Tensor> parts;
    for (int i = 0; i < n; ++i) {
      const torch::Tensor mu = agents_[i].actor_target->forward(O2);
      const torch::Tensor eps =
          (torch::randn_like(mu) * c_.policy_noise).clamp(-c_.noise_clip, c_.noise_clip);
      parts.push_back((mu + eps).clamp(-1.0, 1.0));
    }
    A2 = torch::cat(parts, 1);
  }
  const torch::Tensor SA = torch::cat({O, A}, 1), SA2 = torch::cat({O2, A2}, 1);
  const bool delayed = updates_ % c_.policy_delay == 0 && step_ >= c_.actor_start_steps;
  double closs = 0, aloss = 0;
  for (int i = 0; i < n; ++i) {
    Agent& ag = agents_[i];
    torch::Tensor y;
    {
      torch::NoGradGuard guard;
      const torch::Tensor qn = torch::min(ag.q1_target->forward(SA2), ag.q2_target->forward(SA2));
      // no bootstrapping through terminal states; time-limit truncations are not terminal
      y = R.slice(1, i, i + 1) + c_.gamma * (1.0 - D) * qn;
    }
    const torch::Tensor loss =
        torch::mse_loss(ag.q1->forward(SA), y) + torch::mse_loss(ag.q2->forward(SA), y);
    ag.critic_opt->zero_grad();
    loss.backward();
    ag.critic_opt->step();
    closs += loss.item<double>();
    if (delayed) {
      // replace this agent's action by its actor's; the others' from the buffer
      std::vector<torch::Tensor> parts;
      const torch::Tensor own = ag.actor->forward(O);
      for (int j = 0; j < n; ++j)
        parts.push_back(j == i ? own : A.slice(1, offsets_[j], offsets_[j + 1]));
      torch::Tensor aloss_t = -ag.q1->forward(torch::cat({O, torch::cat(parts, 1)}, 1)).mean();
      if (c_.residual_penalty > 0.0) aloss_t = aloss_t + c_.residual_penalty * own.pow(2).mean();
      ag.actor_opt->zero_grad();
      aloss_t.backward();
      ag.actor_opt->step();
      aloss += aloss_t.item<double>();
      soft_update(*ag.actor_target, *ag.actor, c_.tau);
      soft_update(*ag.q1_target, *ag.q1, c_.tau);
      soft_update(*ag.q2_target, *ag.q2, c_.tau);
    }
  }
  critic_loss_ = 0.99 * critic_loss_ + 0.01 * closs / n;
  if (delayed) actor_loss_ = 0.99 * actor_loss_ + 0.01 * aloss / n;
  ++updates_;
}

}  // namespace

std::unique_ptr<TrainerBase> make_matd3(const TrainConfig& c, const std::string& dir) {
  return std::make_unique<Matd3Trainer>(c, dir);
}

}  // namespace ctap::rl
