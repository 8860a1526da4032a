// MATD3 (Ackermann et al. 2019): TD3's twin critics, target-policy smoothing and delayed updates,
// with centralized critics over the global state and every agent's action.
#include "ctap/rl/matd3.hpp"

#include <torch/torch.h>

#include <chrono>
#include <deque>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <set>

#include "ctap/model/random.hpp"
#include "ctap/model/scenario.hpp"
#include "ctap/render/svg.hpp"
#include "ctap/rl/policy.hpp"

namespace ctap::rl {

namespace fs = std::filesystem;
using nlohmann::json;

// ---------------------------------------------------------------------------------------------
// networks

namespace {

struct MlpNetImpl : torch::nn::Module {
  MlpNetImpl(int in, const std::vector<int>& hidden, int out, float slope, bool tanh_out)
      : slope_(slope), tanh_out_(tanh_out) {
    int prev = in;
    for (size_t l = 0; l <= hidden.size(); ++l) {
      const int next = l < hidden.size() ? hidden[l] : out;
      layers.push_back(register_module("fc" + std::to_string(l), torch::nn::Linear(prev, next)));
      prev = next;
    }
  }
  torch::Tensor forward(torch::Tensor x) {
    for (size_t l = 0; l < layers.size(); ++l) {
      x = layers[l]->forward(x);
      if (l + 1 < layers.size()) x = torch::leaky_relu(x, slope_);
    }
    return tanh_out_ ? torch::tanh(x) : x;
  }
  std::vector<torch::nn::Linear> layers;
  float slope_;
  bool tanh_out_;
};
TORCH_MODULE(MlpNet);

void soft_update(torch::nn::Module& target, torch::nn::Module& source, double tau) {
  torch::NoGradGuard guard;
  auto tp = target.parameters(), sp = source.parameters();
  for (size_t i = 0; i < tp.size(); ++i) tp[i].mul_(1.0 - tau).add_(sp[i], tau);
}

void hard_copy(torch::nn::Module& target, torch::nn::Module& source) {
  soft_update(target, source, 1.0);
}

Mlp to_eigen(MlpNet& net, float slope) {
  Mlp m;
  m.negative_slope = slope;
  for (auto& layer : net->layers) {
    const torch::Tensor W = layer->weight.detach().contiguous();
    const torch::Tensor b = layer->bias.detach().contiguous();
    Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> Wm(W.size(0), W.size(1));
    std::memcpy(Wm.data(), W.data_ptr<float>(), sizeof(float) * W.numel());
    Eigen::VectorXf bv(b.size(0));
    std::memcpy(bv.data(), b.data_ptr<float>(), sizeof(float) * b.numel());
    m.weights.push_back(Wm);
    m.biases.push_back(bv);
  }
  return m;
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

// the curriculum: which scene ranges at a given fraction of training (SceneRanges: starts off the
// origin, targets beside any box or anywhere)
struct Stage {
  int phase;
  double scale;  // phase 3 progress in [0, 1]
  SceneRanges ranges;
};

Stage stage_at(const TrainConfig& c, double frac) {
  Stage s;
  s.ranges.name = "train";
  s.ranges.robot = c.robot;
  s.ranges.target_hi = std::min(s.ranges.target_hi, c.target_max_distance);
  const Vec3 start(c.curriculum_start[0], c.curriculum_start[1], c.curriculum_start[2]);
  const Vec3 end(c.curriculum_end[0], c.curriculum_end[1], c.curriculum_end[2]);
  s.ranges.size_lo = s.ranges.size_lo.cwiseMin(start);
  if (c.obstacle_free || frac < c.phase1) {
    s.phase = 1;
    s.scale = 0;
    s.ranges.boxes_lo = s.ranges.boxes_hi = 0;
  } else if (frac < c.phase1 + c.phase2) {
    s.phase = 2;
    s.scale = 0;
    s.ranges.boxes_lo = s.ranges.boxes_hi = 1;
    s.ranges.size_hi = start;
  } else {
    s.phase = 3;
    const double rest = std::max(1e-9, 1.0 - c.phase1 - c.phase2);
    // the largest size and the most boxes reach the end at 80% of phase 3, then stay
    s.scale = std::min(1.0, (frac - c.phase1 - c.phase2) / (0.8 * rest));
    s.ranges.size_hi = start + s.scale * (end - start);
    s.ranges.boxes_lo = 1;
    s.ranges.boxes_hi = 1 + static_cast<int>(std::lround(s.scale * (c.max_boxes - 1)));
  }
  return s;
}

Scenario draw_scenario(Rng& rng, const SceneRanges& ranges) {
  for (int attempt = 0;; ++attempt) {
    if (auto s = scene_case(rng, attempt, ranges)) return *s;
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// training

namespace {

class Trainer {
 public:
  Trainer(const TrainConfig& c, std::string dir) : c_(c), dir_(std::move(dir)), rng_(c.seed) {
    torch::manual_seed(static_cast<std::uint64_t>(c.seed));
    const RobotParams& robot = c.robot;
    n_aerial_ = robot.n_aerial();
    obs_ = observation_size_for(robot, layout());
    for (int i = 0; i < robot.n_aerial(); ++i) {
      act_sizes_.push_back(3);
      names_.push_back("aerial_" + std::to_string(i));
    }
    if (robot.n_ground() > 0) {  // one agent for all the winches
      act_sizes_.push_back(robot.n_ground());
      names_.push_back("ground");
    }
    act_total_ = std::accumulate(act_sizes_.begin(), act_sizes_.end(), 0);
    for (size_t i = 0; i < act_sizes_.size(); ++i) {
      Agent a;
      a.actor = MlpNet(obs_, c.hidden, act_sizes_[i], c.negative_slope, true);
      a.actor_target = MlpNet(obs_, c.hidden, act_sizes_[i], c.negative_slope, true);
      a.q1 = MlpNet(obs_ + act_total_, c.hidden, 1, c.negative_slope, false);
      a.q2 = MlpNet(obs_ + act_total_, c.hidden, 1, c.negative_slope, false);
      a.q1_target = MlpNet(obs_ + act_total_, c.hidden, 1, c.negative_slope, false);
      a.q2_target = MlpNet(obs_ + act_total_, c.hidden, 1, c.negative_slope, false);
      if (c.guided) {  // start from the guide: a zero residual
        torch::NoGradGuard guard;
        a.actor->layers.back()->weight.zero_();
        a.actor->layers.back()->bias.zero_();
      }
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
    offsets_.push_back(0);
    for (int s : act_sizes_) offsets_.push_back(offsets_.back() + s);
  }

  void run(bool resume, const std::function<void(const TrainProgress&)>& progress);
  void load_networks(const std::string& checkpoint_dir);

 private:
  std::vector<float> act(const Eigen::VectorXf& obs, double noise, bool random);
  void update();
  void evaluate();
  ObservationLayout layout() const { return {c_.observation_version, c_.observation_obstacles}; }
  EnvConfig env_config() const {
    EnvConfig ec;
    ec.observation = layout();
    ec.reward = c_.reward;
    ec.end_on_overload = c_.end_on_overload;
    ec.backend = c_.backend == "mujoco" ? EnvBackend::kMuJoCo : EnvBackend::kQuasiStatic;
    ec.guided = c_.guided;
    ec.guide = c_.guide;
    return ec;
  }
  void checkpoint();
  void restore();
  void export_policy(const std::string& path);
  void log_episode(int env_index);
  void write_plots();

  TrainConfig c_;
  std::string dir_;
  Rng rng_;
  int obs_ = 0, act_total_ = 0, n_aerial_ = 0;
  std::vector<int> act_sizes_, offsets_;
  std::vector<std::string> names_;
  std::vector<Agent> agents_;
  Replay replay_;
  std::vector<MultiAgentEnv> envs_;
  std::vector<Eigen::VectorXf> obs_now_;
  std::vector<std::vector<double>> returns_now_;
  std::deque<std::vector<double>> recent_returns_;
  std::deque<int> recent_outcome_;  // 0 timeout, 1 reached, 2 collision, 3 broken/out
  long step_ = 0, episodes_ = 0, updates_ = 0;
  double update_debt_ = 0.0;
  double critic_loss_ = 0.0, actor_loss_ = 0.0;
  double best_eval_ = -1.0, last_eval_ = -1.0;
  double wall_before_ = 0.0;  // wall time of earlier sessions (resume)
  std::chrono::steady_clock::time_point t0_;
  std::ofstream log_, eval_log_;
  Suite eval_cases_;
};

std::vector<float> Trainer::act(const Eigen::VectorXf& obs, double noise, bool random) {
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

void Trainer::update() {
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

void Trainer::export_policy(const std::string& path) {
  Policy p;
  p.agents = names_;
  for (Agent& a : agents_) p.actors.push_back(to_eigen(a.actor, c_.negative_slope));
  p.header["training"] = {
      {"config", c_.to_json()},
      {"steps", step_},
      {"episodes", episodes_},
      {"updates", updates_},
      {"eval_success", last_eval_},
      {"wall_time_s",
       wall_before_ +
           std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count()}};
  p.header["observation"] = layout().to_json();
  if (c_.guided) p.header["guide"] = c_.guide.to_json();
  p.header["n_aerial"] = n_aerial_;
  p.header["n_ground"] = c_.robot.n_ground();
  p.header["robot"] = ctap::to_json(c_.robot);  // the team it was trained for
  save_policy(p, path);
}

void Trainer::evaluate() {
  // the validation generator's cases (seed eval_seed: apart from training's scenes and from the
  // reported validation suite, seed 1), judged as in training: reached, no collision, no overload;
  // obstacle-free runs: seeded cases of their own stage
  const Stage st = stage_at(c_, static_cast<double>(step_) / c_.total_steps);
  if (eval_cases_.scenarios.empty())
    eval_cases_ = c_.obstacle_free
                      ? Suite{}
                      : generate_validation_suite(c_.eval_episodes, c_.eval_seed, c_.robot);
  Rng vrng(Rng::derive(c_.seed, 424242));
  int ok = 0;
  for (int e = 0; e < c_.eval_episodes; ++e) {
    const Scenario s = c_.obstacle_free ? draw_scenario(vrng, st.ranges) : eval_cases_.scenarios[e];
    EnvConfig ec = env_config();
    ec.time_limit = 45.0;
    MultiAgentEnv env(s.robot, ec);
    Eigen::VectorXf o = env.reset(s, e)[0];
    for (;;) {
      const std::vector<float> a = act(o, 0.0, false);
      std::vector<Eigen::VectorXf> acts;
      for (size_t i = 0; i < agents_.size(); ++i)
        acts.push_back(Eigen::Map<const Eigen::VectorXf>(a.data() + offsets_[i], act_sizes_[i]));
      EnvStep r = env.step(acts);
      o = r.observations[0];
      if (r.terminated[0] || r.truncated[0]) {
        ok += r.info.reached;
        break;
      }
    }
  }
  last_eval_ = static_cast<double>(ok) / c_.eval_episodes;
  eval_log_ << step_ << "," << st.phase << "," << st.scale << "," << last_eval_ << "\n";
  eval_log_.flush();
  if (c_.keep_snapshots) {
    fs::create_directories(dir_ + "/snapshots");
    export_policy(dir_ + "/snapshots/policy-" + std::to_string(step_) + ".ctp");
  }
  // keep the best policy of the final stage (curriculum complete); before that, the latest
  if (st.phase < 3 || st.scale < 1.0 || last_eval_ >= best_eval_) {
    if (st.phase == 3 && st.scale >= 1.0) best_eval_ = last_eval_;
    export_policy(dir_ + "/policy.ctp");
  }
}

void Trainer::log_episode(int k) {
  ++episodes_;
  recent_returns_.push_back(returns_now_[k]);
  if (recent_returns_.size() > 100) recent_returns_.pop_front();
}

void Trainer::checkpoint() {
  const std::string tmp = dir_ + "/checkpoint.tmp", dst = dir_ + "/checkpoint";
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  for (size_t i = 0; i < agents_.size(); ++i)
    for_each_part(agents_[i], [&](const std::string& part, auto& x) {
      torch::save(x, tmp + "/agent" + std::to_string(i) + "_" + part + ".pt");
    });
  replay_.save(tmp + "/replay.bin");
  CheckpointState st;
  st.step = step_;
  st.episodes = episodes_;
  st.updates = updates_;
  st.update_debt = update_debt_;
  st.best_eval = best_eval_;
  st.last_eval = last_eval_;
  st.wall_s =
      wall_before_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  st.config = c_;
  // the generator state, so noise and sampling continue as they would have
  st.rng = rng_.state();
  // environments restart fresh episodes on resume (their in-flight episodes are dropped)
  {
    std::ofstream f(tmp + "/state.json");
    f << st.to_json().dump();
  }
  fs::remove_all(dst + ".old");
  if (fs::exists(dst)) fs::rename(dst, dst + ".old");
  fs::rename(tmp, dst);
  fs::remove_all(dst + ".old");
}

void Trainer::load_networks(const std::string& dir) {
  for (size_t i = 0; i < agents_.size(); ++i)
    for_each_part(agents_[i], [&](const std::string& part, auto& x) {
      const std::string path = dir + "/agent" + std::to_string(i) + "_" + part + ".pt";
      if (!fs::exists(path)) throw InputError(path + ": missing (not a checkpoint of this robot)");
      try {
        torch::load(x, path);
      } catch (const c10::Error& e) {
        throw InputError(path + ": does not fit this configuration's networks (hidden sizes?)");
      }
    });
}

namespace {
// TrainConfig keys a resumed run may change
const std::set<std::string> kScheduleKeys = {
    "total_steps",      "exploration_noise", "exploration_noise_final",
    "curriculum_start", "curriculum_end",    "eval_every",
    "eval_episodes",    "checkpoint_every",  "keep_snapshots"};
}  // namespace

void Trainer::restore() {
  const std::string dst = dir_ + "/checkpoint";
  if (!fs::exists(dst + "/state.json"))
    throw InputError(dst + ": no checkpoint to resume from (state.json missing)");
  const CheckpointState st = CheckpointState::from_json(
      parse_json_text(read_text_file(dst + "/state.json"), dst + "/state.json"),
      dst + "/state.json");
  // the same run: only its schedule may change (training for longer, with less noise, at the
  // final obstacle sizes, evaluated and kept differently); networks, rewards, learning and seeds
  // may not (keys added to TrainConfig since the checkpoint take their defaults)
  json saved = st.config.to_json();
  json now = c_.to_json();
  std::string changed;
  for (const auto& [key, value] : now.items()) {
    if (saved.contains(key) && saved[key] == value) continue;
    if (kScheduleKeys.count(key)) continue;
    changed += (changed.empty() ? "" : ", ") + key;
  }
  if (!changed.empty())
    throw InputError(dst + "/state.json: the checkpoint was made with another " + changed +
                     " (on resume only the schedule may change: total_steps, exploration noise, "
                     "curriculum, evaluation, checkpoints, snapshots)");
  load_networks(dst);
  // the replay buffer is large and may be left out of a shipped checkpoint: then it refills
  if (fs::exists(dst + "/replay.bin")) replay_.load(dst + "/replay.bin");
  step_ = st.step;
  episodes_ = st.episodes;
  updates_ = st.updates;
  update_debt_ = st.update_debt;
  best_eval_ = st.best_eval;
  last_eval_ = st.last_eval;
  wall_before_ = st.wall_s;
  rng_.set_state(st.rng);
  torch::manual_seed(static_cast<std::uint64_t>(c_.seed + step_));
  // drop log rows written after the checkpoint by the run that stopped
  for (const char* name : {"/train_log.csv", "/eval_log.csv"}) {
    const std::string path = dir_ + name;
    if (!fs::exists(path)) continue;
    std::ifstream in(path);
    std::string line, kept;
    for (bool header = true; std::getline(in, line); header = false)
      if (header || std::atol(line.c_str()) <= step_) kept += line + "\n";
    in.close();
    write_text_file_atomic(path, kept);
  }
}

void Trainer::write_plots() {
  // accumulated reward per agent against training steps (the paper's Figures 7-9)
  std::ifstream in(dir_ + "/train_log.csv");
  std::string line;
  std::getline(in, line);
  std::vector<Series> series(agents_.size());
  for (size_t i = 0; i < agents_.size(); ++i) series[i].name = names_[i];
  Series success{"success rate x 100", {}, {}};
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) v.push_back(std::atof(cell.c_str()));
    if (v.size() < 7 + agents_.size()) continue;
    for (size_t i = 0; i < agents_.size(); ++i) {
      series[i].x.push_back(v[0]);
      series[i].y.push_back(v[7 + i]);
    }
  }
  write_text_file_atomic(
      dir_ + "/rewards.svg",
      svg_line_chart("Accumulated reward per agent (mean of the last 100 episodes)",
                     "training step (environment transitions)", "accumulated reward", series));
}

void Trainer::run(bool resume, const std::function<void(const TrainProgress&)>& progress) {
  fs::create_directories(dir_);
  if (resume) {
    restore();
  } else if (!c_.init_from.empty()) {
    load_networks(c_.init_from + "/checkpoint");
  }
  t0_ = std::chrono::steady_clock::now();
  write_text_file_atomic(dir_ + "/config.json", c_.to_json().dump(2) + "\n");
  const bool fresh_log = !resume || !fs::exists(dir_ + "/train_log.csv");
  log_.open(dir_ + "/train_log.csv", fresh_log ? std::ios::trunc : std::ios::app);
  eval_log_.open(dir_ + "/eval_log.csv", fresh_log ? std::ios::trunc : std::ios::app);
  if (fresh_log) {
    log_ << "step,episodes,phase,obstacle_scale,success_rate,collision_rate,broken_rate";
    for (const auto& n : names_) log_ << ",return_" << n;
    log_ << ",critic_loss,actor_loss,wall_s\n";
    eval_log_ << "step,phase,obstacle_scale,success_rate\n";
  }

  const RobotParams& robot = c_.robot;
  EnvConfig ec = env_config();
  ec.time_limit = c_.episode_time;
  envs_.clear();
  obs_now_.clear();
  returns_now_.assign(c_.envs, std::vector<double>(agents_.size(), 0.0));
  auto start_episode = [&](int k) {
    const Stage st = stage_at(c_, static_cast<double>(step_) / c_.total_steps);
    const Scenario s = draw_scenario(rng_, st.ranges);
    envs_[k].set_end_on_overload(c_.end_on_overload && st.phase >= c_.overload_ends_from_phase);
    obs_now_[k] = envs_[k].reset(s, rng_.next())[0];
    std::fill(returns_now_[k].begin(), returns_now_[k].end(), 0.0);
  };
  for (int k = 0; k < c_.envs; ++k) {
    envs_.emplace_back(robot, ec);
    obs_now_.emplace_back();
    start_episode(k);
  }
  long next_log = (step_ / 2000 + 1) * 2000,
       next_eval = (step_ / c_.eval_every + 1) * c_.eval_every;
  long next_ckpt = (step_ / c_.checkpoint_every + 1) * c_.checkpoint_every;
  const long session_start = step_;
  while (step_ < c_.total_steps) {
    const double frac = static_cast<double>(step_) / c_.total_steps;
    const double noise =
        c_.exploration_noise + (c_.exploration_noise_final - c_.exploration_noise) * frac;
    for (int k = 0; k < c_.envs && step_ < c_.total_steps; ++k) {
      const bool random = step_ < c_.warmup_steps;
      const std::vector<float> a = act(obs_now_[k], noise, random);
      std::vector<Eigen::VectorXf> acts;
      for (size_t i = 0; i < agents_.size(); ++i)
        acts.push_back(Eigen::Map<const Eigen::VectorXf>(a.data() + offsets_[i], act_sizes_[i]));
      const EnvStep r = envs_[k].step(acts);
      replay_.add(obs_now_[k], a, r.rewards, r.observations[0], r.terminated[0]);
      for (size_t i = 0; i < agents_.size(); ++i) returns_now_[k][i] += r.rewards[i];
      ++step_;
      if (r.terminated[0] || r.truncated[0]) {
        log_episode(k);
        recent_outcome_.push_back(r.info.reached         ? 1
                                  : r.info.collided      ? 2
                                  : r.info.out_of_bounds ? 3
                                                         : 0);
        if (recent_outcome_.size() > 100) recent_outcome_.pop_front();
        start_episode(k);
      } else {
        obs_now_[k] = r.observations[0];
      }
    }
    if (step_ >= c_.warmup_steps && replay_.size >= c_.batch) {
      update_debt_ += c_.updates_per_step * c_.envs;
      while (update_debt_ >= 1.0) {
        update();
        update_debt_ -= 1.0;
      }
    }
    if (step_ >= next_log || step_ >= c_.total_steps) {
      next_log += 2000;
      TrainProgress p;
      p.step = step_;
      p.total = c_.total_steps;
      p.episodes = episodes_;
      const Stage st = stage_at(c_, static_cast<double>(step_) / c_.total_steps);
      p.phase = st.phase;
      p.obstacle_scale = st.scale;
      int reached = 0, collided = 0, broken = 0;
      for (int o : recent_outcome_) {
        reached += o == 1;
        collided += o == 2;
        broken += o == 3;
      }
      const double nrec = std::max<size_t>(1, recent_outcome_.size());
      p.success_rate = reached / nrec;
      p.collision_rate = collided / nrec;
      p.mean_return.assign(agents_.size(), 0.0);
      for (const auto& ret : recent_returns_)
        for (size_t i = 0; i < agents_.size(); ++i)
          p.mean_return[i] += ret[i] / recent_returns_.size();
      p.eval_success = last_eval_;
      p.critic_loss = critic_loss_;
      p.actor_loss = actor_loss_;
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
      p.wall_s = wall_before_ + wall;
      p.steps_per_s = (step_ - session_start) / std::max(1e-9, wall);
      log_ << step_ << "," << episodes_ << "," << p.phase << "," << p.obstacle_scale << ","
           << p.success_rate << "," << p.collision_rate << "," << broken / nrec;
      for (double m : p.mean_return) log_ << "," << m;
      log_ << "," << critic_loss_ << "," << actor_loss_ << "," << p.wall_s << "\n";
      log_.flush();
      if (progress) progress(p);
    }
    if (step_ >= next_eval || step_ >= c_.total_steps) {
      next_eval += c_.eval_every;
      evaluate();
      write_plots();
    }
    if (step_ >= next_ckpt || step_ >= c_.total_steps) {
      next_ckpt += c_.checkpoint_every;
      checkpoint();
    }
  }
}

}  // namespace

double max_export_error(const TrainConfig& config, int samples) {
  torch::manual_seed(config.seed);
  const int obs = observation_size_for(RobotParams{});
  double worst = 0.0;
  for (int out : {3, 2}) {
    MlpNet net(obs, config.hidden, out, config.negative_slope, true);
    const Mlp m = to_eigen(net, config.negative_slope);
    torch::NoGradGuard guard;
    const torch::Tensor x = torch::randn({samples, obs}) * 2.0;
    const torch::Tensor y = net->forward(x).contiguous();
    for (int k = 0; k < samples; ++k) {
      const Eigen::VectorXf xe =
          Eigen::Map<const Eigen::VectorXf>(x[k].contiguous().data_ptr<float>(), obs);
      const Eigen::VectorXf ye = m.forward(xe);
      for (int c = 0; c < out; ++c)
        worst = std::max(worst, static_cast<double>(std::abs(ye[c] - y[k][c].item<float>())));
    }
  }
  return worst;
}

void train(const TrainConfig& config, const std::string& out_dir, bool resume,
           const std::function<void(const TrainProgress&)>& progress) {
  torch::set_num_threads(1);  // two cores: OpenBLAS and torch threads fight otherwise
  Trainer t(config, out_dir);
  t.run(resume, progress);
}

}  // namespace ctap::rl
