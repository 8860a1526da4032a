#include "ctap/rl/train_config.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <tuple>
#include <type_traits>

#include "ctap/model/scenario.hpp"

namespace ctap::rl {

using nlohmann::json;

json TrainConfig::to_json() const {
  json j;
  j["seed"] = seed;
  j["algorithm"] = algorithm;
  j["hidden"] = hidden;
  j["negative_slope"] = negative_slope;
  j["actor_lr"] = actor_lr;
  j["critic_lr"] = critic_lr;
  j["batch"] = batch;
  j["gamma"] = gamma;
  j["tau"] = tau;
  j["policy_noise"] = policy_noise;
  j["noise_clip"] = noise_clip;
  j["policy_delay"] = policy_delay;
  j["exploration_noise"] = exploration_noise;
  j["exploration_noise_final"] = exploration_noise_final;
  j["buffer_size"] = buffer_size;
  j["warmup_steps"] = warmup_steps;
  j["envs"] = envs;
  j["updates_per_step"] = updates_per_step;
  j["total_steps"] = total_steps;
  j["phase1"] = phase1;
  j["phase2"] = phase2;
  j["curriculum_start"] = curriculum_start;
  j["curriculum_end"] = curriculum_end;
  j["max_boxes"] = max_boxes;
  j["observation_obstacles"] = observation_obstacles;
  j["observation_version"] = observation_version;
  j["eval_seed"] = eval_seed;
  j["episode_time"] = episode_time;
  j["backend"] = backend;
  j["eval_every"] = eval_every;
  j["eval_episodes"] = eval_episodes;
  j["keep_snapshots"] = keep_snapshots;
  j["checkpoint_every"] = checkpoint_every;
  j["obstacle_free"] = obstacle_free;
  j["end_on_overload"] = end_on_overload;
  j["overload_ends_from_phase"] = overload_ends_from_phase;
  j["target_max_distance"] = target_max_distance;
  j["init_from"] = init_from;
  j["guided"] = guided;
  j["guide"] = guide.to_json();
  j["actor_start_steps"] = actor_start_steps;
  j["residual_penalty"] = residual_penalty;
  j["robot"] = ctap::to_json(robot);
  j["failure_probability"] = failure_probability;
  j["failure_time_range"] = failure_time_range;
  j["observation_noise_max"] = observation_noise_max;
  j["ppo_rollout"] = ppo_rollout;
  j["ppo_epochs"] = ppo_epochs;
  j["ppo_minibatch"] = ppo_minibatch;
  j["ppo_clip"] = ppo_clip;
  j["gae_lambda"] = gae_lambda;
  j["entropy_coef"] = entropy_coef;
  j["max_grad_norm"] = max_grad_norm;
  j["reward"] = {{"goal", reward.goal},
                 {"collision", reward.collision},
                 {"coordination", reward.coordination},
                 {"progress", reward.progress},
                 {"reach_bonus", reward.reach_bonus},
                 {"step_cost", reward.step_cost},
                 {"collision_penalty", reward.collision_penalty},
                 {"collision_margin", reward.collision_margin},
                 {"shaping", reward.shaping},
                 {"shaping_margin", reward.shaping_margin},
                 {"slack", reward.slack},
                 {"tension", reward.tension},
                 {"tension_near", reward.tension_near},
                 {"near_rating", reward.near_rating},
                 {"separation", reward.separation},
                 {"blocked_penalty", reward.blocked_penalty},
                 {"broken_penalty", reward.broken_penalty},
                 {"overload_penalty", reward.overload_penalty}};
  return j;
}

namespace {

// whether `v` converts to T without loss of range (nlohmann casts numbers unchecked: a double
// beyond an integer's or a float's range is undefined behaviour, a boolean becomes 0 or 1)
template <class T>
bool representable(const json& v) {
  if constexpr (std::is_same_v<T, bool>) {
    return v.is_boolean();
  } else if constexpr (std::is_integral_v<T>) {
    if (v.is_number_unsigned()) return v.get<std::uint64_t>() <= std::numeric_limits<T>::max();
    if (!v.is_number_integer()) return false;
    const std::int64_t i = v.get<std::int64_t>();
    return std::is_signed_v<T>
               ? i >= std::numeric_limits<T>::min() && i <= std::numeric_limits<T>::max()
               : i >= 0;
  } else if constexpr (std::is_floating_point_v<T>) {
    return v.is_number() && std::abs(v.get<double>()) <= std::numeric_limits<T>::max();
  } else if constexpr (std::is_same_v<T, std::string>) {
    return v.is_string();
  } else {  // std::vector or std::array of the above
    using E = typename T::value_type;
    if (!v.is_array()) return false;
    if constexpr (!std::is_same_v<T, std::vector<E>>)
      if (v.size() != std::tuple_size_v<T>) return false;
    return std::all_of(v.begin(), v.end(), [](const json& e) { return representable<E>(e); });
  }
}

template <class T>
void read_key(const json& j, const std::string& key, T& out, const std::string& where) {
  if (!j.contains(key)) return;
  const json& v = j.at(key);
  if (!representable<T>(v))
    throw InputError(where + ": " + key + ": expected " +
                     (std::is_same_v<T, bool>          ? "true or false"
                      : std::is_same_v<T, std::string> ? "a string"
                      : std::is_arithmetic_v<T>        ? "a number within the key's range"
                                                       : "a list of numbers within range") +
                     ", got " + v.dump().substr(0, 80));
  out = v.get<T>();
}

}  // namespace

TrainConfig TrainConfig::from_json(const json& j, const std::string& source) {
  TrainConfig c;
  if (!j.is_object()) throw InputError(source + ": expected a JSON object");
  const json defaults = c.to_json();
  for (const auto& [k, v] : j.items())
    if (!defaults.contains(k)) throw InputError(source + ": " + k + ": unknown key");
  read_key(j, "seed", c.seed, source);
  read_key(j, "algorithm", c.algorithm, source);
  read_key(j, "failure_probability", c.failure_probability, source);
  read_key(j, "failure_time_range", c.failure_time_range, source);
  read_key(j, "observation_noise_max", c.observation_noise_max, source);
  read_key(j, "ppo_rollout", c.ppo_rollout, source);
  read_key(j, "ppo_epochs", c.ppo_epochs, source);
  read_key(j, "ppo_minibatch", c.ppo_minibatch, source);
  read_key(j, "ppo_clip", c.ppo_clip, source);
  read_key(j, "gae_lambda", c.gae_lambda, source);
  read_key(j, "entropy_coef", c.entropy_coef, source);
  read_key(j, "max_grad_norm", c.max_grad_norm, source);
  read_key(j, "hidden", c.hidden, source);
  read_key(j, "negative_slope", c.negative_slope, source);
  read_key(j, "actor_lr", c.actor_lr, source);
  read_key(j, "critic_lr", c.critic_lr, source);
  read_key(j, "batch", c.batch, source);
  read_key(j, "gamma", c.gamma, source);
  read_key(j, "tau", c.tau, source);
  read_key(j, "policy_noise", c.policy_noise, source);
  read_key(j, "noise_clip", c.noise_clip, source);
  read_key(j, "policy_delay", c.policy_delay, source);
  read_key(j, "exploration_noise", c.exploration_noise, source);
  read_key(j, "exploration_noise_final", c.exploration_noise_final, source);
  read_key(j, "buffer_size", c.buffer_size, source);
  read_key(j, "warmup_steps", c.warmup_steps, source);
  read_key(j, "envs", c.envs, source);
  read_key(j, "updates_per_step", c.updates_per_step, source);
  read_key(j, "total_steps", c.total_steps, source);
  read_key(j, "phase1", c.phase1, source);
  read_key(j, "phase2", c.phase2, source);
  read_key(j, "curriculum_start", c.curriculum_start, source);
  read_key(j, "curriculum_end", c.curriculum_end, source);
  read_key(j, "max_boxes", c.max_boxes, source);
  read_key(j, "observation_obstacles", c.observation_obstacles, source);
  read_key(j, "observation_version", c.observation_version, source);
  read_key(j, "eval_seed", c.eval_seed, source);
  read_key(j, "episode_time", c.episode_time, source);
  read_key(j, "backend", c.backend, source);
  read_key(j, "init_from", c.init_from, source);
  read_key(j, "eval_every", c.eval_every, source);
  read_key(j, "eval_episodes", c.eval_episodes, source);
  read_key(j, "keep_snapshots", c.keep_snapshots, source);
  read_key(j, "checkpoint_every", c.checkpoint_every, source);
  read_key(j, "obstacle_free", c.obstacle_free, source);
  read_key(j, "end_on_overload", c.end_on_overload, source);
  read_key(j, "overload_ends_from_phase", c.overload_ends_from_phase, source);
  read_key(j, "target_max_distance", c.target_max_distance, source);
  read_key(j, "guided", c.guided, source);
  if (j.contains("guide")) c.guide = GuideConfig::from_json(j.at("guide"), source);
  read_key(j, "actor_start_steps", c.actor_start_steps, source);
  read_key(j, "residual_penalty", c.residual_penalty, source);
  if (j.contains("robot")) c.robot = robot_from_json(j.at("robot"), source);
  if (j.contains("reward")) {
    const json& r = j.at("reward");
    const std::string w = source + ": reward";
    if (!r.is_object()) throw InputError(w + ": expected an object");
    for (const auto& [k, v] : r.items())
      if (!defaults["reward"].contains(k)) throw InputError(w + "." + k + ": unknown key");
    read_key(r, "goal", c.reward.goal, w);
    read_key(r, "collision", c.reward.collision, w);
    read_key(r, "coordination", c.reward.coordination, w);
    read_key(r, "progress", c.reward.progress, w);
    read_key(r, "reach_bonus", c.reward.reach_bonus, w);
    read_key(r, "step_cost", c.reward.step_cost, w);
    read_key(r, "collision_penalty", c.reward.collision_penalty, w);
    read_key(r, "collision_margin", c.reward.collision_margin, w);
    read_key(r, "shaping", c.reward.shaping, w);
    read_key(r, "shaping_margin", c.reward.shaping_margin, w);
    read_key(r, "slack", c.reward.slack, w);
    read_key(r, "tension", c.reward.tension, w);
    read_key(r, "tension_near", c.reward.tension_near, w);
    read_key(r, "near_rating", c.reward.near_rating, w);
    read_key(r, "separation", c.reward.separation, w);
    read_key(r, "blocked_penalty", c.reward.blocked_penalty, w);
    read_key(r, "broken_penalty", c.reward.broken_penalty, w);
    read_key(r, "overload_penalty", c.reward.overload_penalty, w);
  }
  auto check = [&](bool ok, const std::string& key, const std::string& expected) {
    if (!ok) throw InputError(source + ": " + key + ": expected " + expected);
  };
  check(!c.hidden.empty() &&
            std::all_of(c.hidden.begin(), c.hidden.end(), [](int h) { return h > 0; }),
        "hidden", "a non-empty list of positive layer widths");
  check(c.batch > 0, "batch", "a positive batch size");
  check(c.algorithm == "matd3" || c.algorithm == "mappo", "algorithm", "\"matd3\" or \"mappo\"");
  check(c.failure_probability >= 0 && c.failure_probability <= 1, "failure_probability",
        "a probability in [0, 1]");
  check(c.failure_time_range.size() == 2 && c.failure_time_range[0] >= 0 &&
            c.failure_time_range[1] >= c.failure_time_range[0],
        "failure_time_range", "[earliest, latest] seconds, 0 <= earliest <= latest");
  check(c.observation_noise_max >= 0 && c.observation_noise_max <= 1, "observation_noise_max",
        "a noise in [0, 1] m");
  check(c.ppo_rollout >= 1 && c.ppo_rollout <= 100000, "ppo_rollout",
        "1 to 100,000 transitions per environment");
  check(c.ppo_epochs >= 1 && c.ppo_epochs <= 100, "ppo_epochs", "1 to 100 passes");
  check(c.ppo_minibatch >= 1 && c.ppo_minibatch <= 1000000, "ppo_minibatch",
        "a minibatch of 1 to 1,000,000 transitions");
  check(c.ppo_clip > 0 && c.ppo_clip < 1, "ppo_clip", "a clip ratio in (0, 1)");
  check(c.gae_lambda >= 0 && c.gae_lambda <= 1, "gae_lambda", "a value in [0, 1]");
  check(c.entropy_coef >= 0, "entropy_coef", "a non-negative weight");
  check(c.max_grad_norm > 0, "max_grad_norm", "a positive gradient norm");
  check(c.exploration_noise > 0 || c.algorithm != "mappo", "exploration_noise",
        "a positive initial standard deviation for mappo");
  check(c.backend == "mujoco" || c.backend == "quasi_static", "backend",
        "\"mujoco\" or \"quasi_static\"");
  check(c.envs > 0, "envs", "a positive number of environments");
  check(c.total_steps > 0, "total_steps", "a positive number of steps");
  check(c.buffer_size >= c.batch, "buffer_size", "at least the batch size");
  check(c.gamma > 0 && c.gamma < 1, "gamma", "a discount in (0, 1)");
  check(c.tau > 0 && c.tau <= 1, "tau", "a value in (0, 1]");
  check(c.policy_delay >= 1, "policy_delay", "at least 1");
  check(c.curriculum_start.size() == 3 && c.curriculum_end.size() == 3, "curriculum_start",
        "3 sizes [length, width, height] (and curriculum_end too)");
  check(c.overload_ends_from_phase >= 1 && c.overload_ends_from_phase <= 3,
        "overload_ends_from_phase", "a phase 1, 2 or 3");
  check(c.observation_version == 2 || c.observation_version == 3, "observation_version", "2 or 3");
  check(c.max_boxes >= 1 && c.max_boxes <= 16, "max_boxes", "1 to 16 boxes");
  check(c.observation_obstacles >= 1 && c.observation_obstacles <= 64, "observation_obstacles",
        "1 to 64 observed boxes");
  check(c.phase1 >= 0 && c.phase2 >= 0 && c.phase1 + c.phase2 <= 1, "phase1",
        "fractions phase1 + phase2 <= 1");
  // sizes that allocate: bounded, so that a typo is an error and not an out-of-memory
  check(c.hidden.size() <= 16 &&
            std::all_of(c.hidden.begin(), c.hidden.end(), [](int h) { return h <= 4096; }),
        "hidden", "at most 16 layers of at most 4096 units");
  check(c.batch <= 65536, "batch", "a batch of at most 65536");
  check(c.envs <= 256, "envs", "at most 256 environments");
  check(c.buffer_size <= 10000000, "buffer_size", "at most 10,000,000 transitions");
  check(c.eval_episodes >= 0 && c.eval_episodes <= 100000, "eval_episodes",
        "0 to 100,000 episodes");
  return c;
}

TrainConfig TrainConfig::recipe(const RobotParams& robot) {
  TrainConfig c;
  c.guided = true;
  c.guide.residual_scale = 0.3;
  c.hidden = {128, 128};
  c.actor_lr = 3e-5;
  c.critic_lr = 1e-3;
  c.gamma = 0.97;
  c.exploration_noise = 0.3;
  c.exploration_noise_final = 0.1;
  c.updates_per_step = 0.25;
  c.total_steps = 400000;
  c.warmup_steps = 10000;
  c.actor_start_steps = 60000;
  c.residual_penalty = 5.0;
  c.phase1 = 0.01;
  c.phase2 = 0.02;
  c.curriculum_start = {0.5, 0.5, 1.0};
  c.backend = "quasi_static";
  c.eval_every = 50000;
  c.eval_episodes = 40;
  c.eval_seed = 2;
  c.keep_snapshots = true;
  c.checkpoint_every = 25000;
  c.reward.collision_penalty = 20;
  c.reward.collision_margin = 0.02;
  c.robot = robot;
  return c;
}

json CheckpointState::to_json() const {
  return {{"step", step},
          {"episodes", episodes},
          {"updates", updates},
          {"update_debt", update_debt},
          {"best_eval", best_eval},
          {"last_eval", last_eval},
          {"wall_s", wall_s},
          {"config", config.to_json()},
          {"rng", rng}};
}

CheckpointState CheckpointState::from_json(const json& j, const std::string& source) {
  if (!j.is_object()) throw InputError(source + ": expected a JSON object");
  CheckpointState s;
  for (const char* key : {"step", "episodes", "updates", "update_debt", "best_eval", "last_eval",
                          "wall_s", "config", "rng"})
    if (!j.contains(key)) throw InputError(source + ": " + key + ": missing key");
  read_key(j, "step", s.step, source);
  read_key(j, "episodes", s.episodes, source);
  read_key(j, "updates", s.updates, source);
  read_key(j, "update_debt", s.update_debt, source);
  read_key(j, "best_eval", s.best_eval, source);
  read_key(j, "last_eval", s.last_eval, source);
  read_key(j, "wall_s", s.wall_s, source);
  read_key(j, "rng", s.rng, source);
  if (s.step < 0 || s.episodes < 0 || s.updates < 0)
    throw InputError(source + ": step, episodes and updates: expected non-negative counts");
  s.config = TrainConfig::from_json(j.at("config"), source + ": config");
  return s;
}

}  // namespace ctap::rl
