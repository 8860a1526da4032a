// The training run both algorithms share: environments stepped together, the curriculum, logs,
// evaluations on the validation generator, the exported policy, checkpoints and resuming.
#include <filesystem>
#include <limits>
#include <numeric>
#include <set>

#include "ctap/render/svg.hpp"
#include "ctap/rl/trainer_base.hpp"

namespace ctap::rl {

namespace fs = std::filesystem;
using nlohmann::json;

MlpNetImpl::MlpNetImpl(int in, const std::vector<int>& hidden, int out, float slope, bool tanh_out)
    : slope_(slope), tanh_out_(tanh_out) {
  int prev = in;
  for (size_t l = 0; l <= hidden.size(); ++l) {
    const int next = l < hidden.size() ? hidden[l] : out;
    layers.push_back(register_module("fc" + std::to_string(l), torch::nn::Linear(prev, next)));
    prev = next;
  }
}

torch::Tensor MlpNetImpl::forward(torch::Tensor x) {
  for (size_t l = 0; l < layers.size(); ++l) {
    x = layers[l]->forward(x);
    if (l + 1 < layers.size()) x = torch::leaky_relu(x, slope_);
  }
  return tanh_out_ ? torch::tanh(x) : x;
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

void zero_last_layer(MlpNet& net) {
  torch::NoGradGuard guard;
  net->layers.back()->weight.zero_();
  net->layers.back()->bias.zero_();
}

// the curriculum: which scene ranges at a given fraction of training (SceneRanges: starts off the
// origin, targets beside any box or anywhere)
Stage stage_at(const TrainConfig& c, double frac) {
  Stage s;
  s.ranges.name = "train";
  s.ranges = s.ranges.for_team(c.robot);
  s.ranges.target_hi = std::min(s.ranges.target_hi, c.target_max_distance);
  // the curriculum's box sizes are the paper team's, scaled as the team's scenes are
  const double k = s.ranges.length_scale;
  const Vec3 start = k * Vec3(c.curriculum_start[0], c.curriculum_start[1], c.curriculum_start[2]);
  const Vec3 end = k * Vec3(c.curriculum_end[0], c.curriculum_end[1], c.curriculum_end[2]);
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

TrainerBase::TrainerBase(const TrainConfig& c, std::string dir)
    : c_(c), dir_(std::move(dir)), rng_(c.seed) {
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
  offsets_.push_back(0);
  for (int s : act_sizes_) offsets_.push_back(offsets_.back() + s);
}

EnvConfig TrainerBase::env_config() const {
  EnvConfig ec;
  ec.observation = layout();
  ec.reward = c_.reward;
  ec.end_on_overload = c_.end_on_overload;
  ec.backend = c_.backend == "mujoco" ? EnvBackend::kMuJoCo : EnvBackend::kQuasiStatic;
  ec.guided = c_.guided;
  ec.guide = c_.guide;
  return ec;
}

void TrainerBase::export_policy(const std::string& path) {
  Policy p;
  p.agents = names_;
  p.actors = actors();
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

void TrainerBase::evaluate() {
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
      const std::vector<float> a = act_mean(o);
      std::vector<Eigen::VectorXf> acts;
      for (int i = 0; i < agents(); ++i)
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

void TrainerBase::checkpoint() {
  const std::string tmp = dir_ + "/checkpoint.tmp", dst = dir_ + "/checkpoint";
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  save_networks(tmp);
  save_extra(tmp);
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

namespace {
// TrainConfig keys a resumed run may change
const std::set<std::string> kScheduleKeys = {
    "total_steps",      "exploration_noise", "exploration_noise_final",
    "curriculum_start", "curriculum_end",    "eval_every",
    "eval_episodes",    "checkpoint_every",  "keep_snapshots"};
}  // namespace

void TrainerBase::restore() {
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
  load_extra(dst);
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

void TrainerBase::write_plots() {
  // accumulated reward per agent against training steps (the paper's Figures 7-9)
  std::ifstream in(dir_ + "/train_log.csv");
  std::string line;
  std::getline(in, line);
  std::vector<Series> series(agents());
  for (int i = 0; i < agents(); ++i) series[i].name = names_[i];
  Series success{"success rate x 100", {}, {}};
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) v.push_back(std::atof(cell.c_str()));
    if (v.size() < 7 + static_cast<size_t>(agents())) continue;
    for (int i = 0; i < agents(); ++i) {
      series[i].x.push_back(v[0]);
      series[i].y.push_back(v[7 + i]);
    }
  }
  write_text_file_atomic(
      dir_ + "/rewards.svg",
      svg_line_chart("Accumulated reward per agent (mean of the last 100 episodes)",
                     "training step (environment transitions)", "accumulated reward", series));
}

void TrainerBase::run(bool resume, const std::function<void(const TrainProgress&)>& progress) {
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
  returns_now_.assign(c_.envs, std::vector<double>(agents(), 0.0));
  auto start_episode = [&](int k) {
    const Stage st = stage_at(c_, static_cast<double>(step_) / c_.total_steps);
    const Scenario s = draw_scenario(rng_, st.ranges);
    envs_[k].set_end_on_overload(c_.end_on_overload && st.phase >= c_.overload_ends_from_phase);
    // the randomized conditions (drawn only when asked for: other runs keep their random streams)
    int failed = -1;
    double failure_time = std::numeric_limits<double>::infinity(), noise = 0.0;
    if (st.phase == 3 && c_.failure_probability > 0.0 && rng_.uniform() < c_.failure_probability) {
      const int n = c_.robot.n_cables();
      failed = static_cast<int>(rng_.uniform() * n) % n;
      failure_time = rng_.uniform(c_.failure_time_range[0], c_.failure_time_range[1]);
    }
    if (st.phase == 3 && c_.observation_noise_max > 0.0)
      noise = rng_.uniform(0.0, c_.observation_noise_max);
    envs_[k].set_conditions(failed, failure_time, noise);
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
    for (int k = 0; k < c_.envs && step_ < c_.total_steps; ++k) {
      const std::vector<float> a = explore(k, obs_now_[k], frac);
      std::vector<Eigen::VectorXf> acts;
      for (int i = 0; i < agents(); ++i)
        acts.push_back(Eigen::Map<const Eigen::VectorXf>(a.data() + offsets_[i], act_sizes_[i]));
      const EnvStep r = envs_[k].step(acts);
      record(k, obs_now_[k], a, r);
      for (int i = 0; i < agents(); ++i) returns_now_[k][i] += r.rewards[i];
      ++step_;
      if (r.terminated[0] || r.truncated[0]) {
        ++episodes_;
        recent_returns_.push_back(returns_now_[k]);
        if (recent_returns_.size() > 100) recent_returns_.pop_front();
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
    learn();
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
      p.mean_return.assign(agents(), 0.0);
      for (const auto& ret : recent_returns_)
        for (int i = 0; i < agents(); ++i) p.mean_return[i] += ret[i] / recent_returns_.size();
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
  std::unique_ptr<TrainerBase> t =
      config.algorithm == "mappo" ? make_mappo(config, out_dir) : make_matd3(config, out_dir);
  t->run(resume, progress);
}

}  // namespace ctap::rl
