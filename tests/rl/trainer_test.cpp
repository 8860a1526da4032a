#include "ctap/rl/trainer.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "ctap/model/scenario.hpp"
#include "ctap/rl/gae.hpp"
#include "ctap/rl/policy.hpp"
#include "ctap/rl/rollout.hpp"
#include "ctap/rl/team.hpp"

namespace ctap::rl {
namespace {

std::string fresh_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("ctap_train_" + name);
  std::filesystem::remove_all(d);
  return d.string();
}

std::vector<long> logged_steps(const std::string& dir) {
  std::ifstream in(dir + "/train_log.csv");
  std::string line;
  std::getline(in, line);
  std::vector<long> steps;
  while (std::getline(in, line)) steps.push_back(std::atol(line.c_str()));
  return steps;
}

TEST(Trainer, ExportedActorsMatchLibtorch) {
  TrainConfig c;
  EXPECT_LT(max_export_error(c, 200), 1e-5);
  c.hidden = {256, 256, 256};  // the paper's networks
  EXPECT_LT(max_export_error(c, 50), 1e-5);
}

TEST(Trainer, ConfigIsStrict) {
  EXPECT_THROW(TrainConfig::from_json({{"hiden", {64}}}, "cfg.json"), InputError);
  EXPECT_THROW(TrainConfig::from_json({{"batch", "big"}}, "cfg.json"), InputError);
  EXPECT_THROW(TrainConfig::from_json({{"reward", {{"goal", 3}}}}, "cfg.json"), InputError);
  EXPECT_THROW(TrainConfig::from_json({{"backend", "gazebo"}}, "cfg.json"), InputError);
  const TrainConfig c =
      TrainConfig::from_json({{"hidden", {64, 64}}, {"reward", {{"goal", false}}}}, "cfg.json");
  EXPECT_EQ(c.hidden, (std::vector<int>{64, 64}));
  EXPECT_FALSE(c.reward.goal);
  EXPECT_EQ(TrainConfig::from_json(c.to_json(), "round trip").to_json(), c.to_json());
  // sizes that would allocate without bound
  EXPECT_THROW(TrainConfig::from_json({{"hidden", {1000000000}}}, "cfg.json"), InputError);
  EXPECT_THROW(TrainConfig::from_json({{"buffer_size", 1000000000000L}}, "cfg.json"), InputError);
  EXPECT_THROW(TrainConfig::from_json({{"envs", 100000}}, "cfg.json"), InputError);
  // the team, as a scenario's robot
  const TrainConfig team = TrainConfig::from_json(
      {{"robot",
        {{"aerial_cable_lengths", {1.0, 1.0, 1.0}}, {"ground_anchors", nlohmann::json::array()}}}},
      "cfg.json");
  EXPECT_EQ(team.robot.n_aerial(), 3);
  EXPECT_EQ(team.robot.n_ground(), 0);
  EXPECT_EQ(TrainConfig::from_json(team.to_json(), "round trip").to_json(), team.to_json());
  try {
    TrainConfig::from_json({{"robot", {{"aerial_cable_lengths", {1.0, -1.0}}}}}, "cfg.json");
    ADD_FAILURE() << "a negative cable length was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cfg.json: robot.aerial_cable_lengths[1]"),
              std::string::npos)
        << e.what();
  }
  // the randomized conditions and MAPPO's keys are checked like the rest
  for (const char* bad :
       {R"({"failure_probability": 1.5})", R"({"failure_time_range": [5, 2]})",
        R"({"observation_noise_max": -0.01})", R"({"algorithm": "ppo"})", R"({"ppo_clip": 0})",
        R"({"gae_lambda": 2})", R"({"ppo_minibatch": 0})"}) {
    const nlohmann::json j = nlohmann::json::parse(bad);
    try {
      TrainConfig::from_json(j, "cfg.json");
      ADD_FAILURE() << bad << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("cfg.json: " + j.begin().key()), std::string::npos)
          << e.what();
    }
  }
}

// Every training configuration committed under data/ (the shipped policy's, its fine-tunings,
// the ablations') still reads under the strict rules.
TEST(Trainer, CommittedConfigsRead) {
  int read = 0;
  for (const auto& e :
       std::filesystem::recursive_directory_iterator(std::string(CTAP_SOURCE_DIR) + "/data")) {
    const std::string path = e.path().string();
    if (e.path().extension() != ".json" || e.path().filename() == "state.json" ||
        e.path().filename() == "robot.json" || path.find("/scenarios/") != std::string::npos)
      continue;
    EXPECT_NO_THROW(TrainConfig::from_json(parse_json_text(read_text_file(path), path), path))
        << path;
    ++read;
  }
  EXPECT_GE(read, 10);
}

// The committed checkpoint's metadata reads strictly and round-trips; a missing or mistyped key
// is bad input naming it (a resume reads nothing unchecked).
TEST(Trainer, CheckpointStateIsStrict) {
  const std::string path = std::string(CTAP_SOURCE_DIR) + "/data/policy/checkpoint/state.json";
  const nlohmann::json j = parse_json_text(read_text_file(path), path);
  const CheckpointState st = CheckpointState::from_json(j, path);
  EXPECT_GT(st.step, 0);
  EXPECT_EQ(CheckpointState::from_json(st.to_json(), "round trip").to_json(), st.to_json());
  nlohmann::json missing = j;
  missing.erase("rng");
  EXPECT_THROW(CheckpointState::from_json(missing, "state.json"), InputError);
  nlohmann::json mistyped = j;
  mistyped["step"] = "many";
  EXPECT_THROW(CheckpointState::from_json(mistyped, "state.json"), InputError);
  mistyped = j;
  mistyped["rng"] = {1, 2};
  EXPECT_THROW(CheckpointState::from_json(mistyped, "state.json"), InputError);
  EXPECT_THROW(CheckpointState::from_json(nlohmann::json::array(), "state.json"), InputError);
}

// A run small enough for a test: checkpoints and evaluations every 2,000 steps.
TrainConfig small_run(long total_steps) {
  TrainConfig c;
  c.hidden = {32, 32};
  c.batch = 64;
  c.buffer_size = 20000;
  c.warmup_steps = 500;
  c.total_steps = total_steps;
  c.checkpoint_every = 2000;
  c.eval_every = 2000;
  c.eval_episodes = 2;
  c.backend = "quasi_static";
  return c;
}

TEST(Trainer, ResumeAfterAKillContinuesFromTheCheckpoint) {
  TrainConfig c = small_run(6000);
  const std::string dir = fresh_dir("resume");
  // the run dies at step 4000, after logging it and before its checkpoint
  struct Killed {};
  EXPECT_THROW(train(c, dir, false,
                     [](const TrainProgress& p) {
                       if (p.step >= 4000) throw Killed{};
                     }),
               Killed);
  ASSERT_TRUE(std::filesystem::exists(dir + "/checkpoint/state.json"));
  EXPECT_EQ(logged_steps(dir).back(), 4000);
  const nlohmann::json st = nlohmann::json::parse(read_text_file(dir + "/checkpoint/state.json"));
  EXPECT_EQ(st["step"], 2000);

  // other networks or rewards are refused; the same run with another schedule (longer, less
  // noise, snapshots kept) resumes
  TrainConfig other = c;
  other.hidden = {16};
  EXPECT_THROW(train(other, dir, true), InputError);
  other = c;
  other.reward.collision_penalty = 5.0;
  EXPECT_THROW(train(other, dir, true), InputError);
  c.total_steps = 8000;
  c.exploration_noise = c.exploration_noise_final = 0.05;
  c.keep_snapshots = true;
  train(c, dir, true);
  EXPECT_EQ(logged_steps(dir), (std::vector<long>{2000, 4000, 6000, 8000}));
  const nlohmann::json end = nlohmann::json::parse(read_text_file(dir + "/checkpoint/state.json"));
  EXPECT_EQ(end["step"], 8000);
  EXPECT_NO_THROW(load_policy(dir + "/policy.ctp"));
  for (int step : {4000, 6000, 8000})
    EXPECT_NO_THROW(load_policy(dir + "/snapshots/policy-" + std::to_string(step) + ".ctp"));
}

// Fine-tuning starts from another run's networks: with no update in between, its exported actors
// are that run's; networks of another shape or a folder without a checkpoint are bad input.
TEST(Trainer, InitFromAnotherRunStartsFromItsNetworks) {
  const TrainConfig c = small_run(2000);
  const std::string a = fresh_dir("init-a"), b = fresh_dir("init-b");
  train(c, a, false);
  TrainConfig ft = c;
  ft.seed = 2;
  ft.init_from = a;
  ft.total_steps = 200;
  ft.warmup_steps = 1000;  // no update before the end
  ft.checkpoint_every = ft.eval_every = 200;
  train(ft, b, false);
  const Policy pa = load_policy(a + "/policy.ctp"), pb = load_policy(b + "/policy.ctp");
  ASSERT_EQ(pa.actors.size(), pb.actors.size());
  for (size_t i = 0; i < pa.actors.size(); ++i)
    for (size_t l = 0; l < pa.actors[i].weights.size(); ++l)
      EXPECT_EQ(pa.actors[i].weights[l], pb.actors[i].weights[l]) << "agent " << i;
  TrainConfig wrong = ft;
  wrong.hidden = {16};
  EXPECT_THROW(train(wrong, fresh_dir("init-c"), false), InputError);
  wrong = ft;
  wrong.init_from = fresh_dir("init-empty");
  EXPECT_THROW(train(wrong, fresh_dir("init-d"), false), InputError);
}

}  // namespace
}  // namespace ctap::rl

#include "ctap/model/random.hpp"
#include "ctap/rl/rollout.hpp"

namespace ctap::rl {
namespace {

int reached(const Policy& p, int cases) {
  CaseRanges ranges;
  ranges.with_obstacle = false;
  ranges.target_max_distance = 0.6;
  Rng rng(777);
  int ok = 0;
  for (int n = 0; n < cases; ++n) {
    std::optional<Scenario> s;
    for (int k = 0; !s; ++k) s = random_case(rng, k, ranges);
    EnvConfig c;
    c.backend = EnvBackend::kQuasiStatic;
    c.time_limit = 15.0;
    c.end_on_overload = false;  // as trained below
    ok += rollout(p, *s, c, false, n).last.reached;
  }
  return ok;
}

// The small task: obstacle-free reaching to nearby targets. Deterministic per seed (single-threaded
// torch, seeded generators), so this is not a flaky test: it fails when learning breaks.
TEST(Trainer, LearnsObstacleFreeReaching) {
  TrainConfig c;
  c.obstacle_free = true;
  // the small task: overloads cost reward but do not end episodes (with them ending episodes,
  // uncoordinated exploration rarely lives long enough to learn to reach in this budget)
  c.end_on_overload = false;
  c.target_max_distance = 0.6;
  c.total_steps = 30000;
  c.warmup_steps = 3000;
  c.eval_every = 10000;
  c.eval_episodes = 20;
  c.episode_time = 10;
  c.backend = "quasi_static";
  c.actor_lr = 1e-4;
  c.critic_lr = 1e-3;
  c.exploration_noise = 0.1;
  c.gamma = 0.95;
  c.hidden = {64, 64};
  c.updates_per_step = 1.0;
  c.batch = 128;
  c.buffer_size = 100000;
  c.checkpoint_every = 100000;
  c.reward.progress = 20;
  const std::string dir = fresh_dir("learns");
  train(c, dir, false);
  const int trained = reached(load_policy(dir + "/policy.ctp"), 20);
  const int untrained = reached(random_policy(RobotParams{}, {64, 64}, 1), 20);
  std::cerr << "reached: trained " << trained << "/20, untrained " << untrained << "/20\n";
  // 6/20 at this budget since the winches are torque-limited (a platform that moves without its
  // winches following pulls them to their rating: the agents must coordinate; 12+ with the old
  // length-controlled winches); an untrained team reaches none
  EXPECT_GE(trained, 5);
  EXPECT_LE(untrained, 1);
}

// MAPPO's advantages against a hand computation (gamma 0.9, lambda 0.8) on five steps with an
// episode ending after the third: nothing crosses the end, the last step bootstraps from V(s_5).
TEST(Mappo, AdvantageEstimateMatchesAHandComputedGae) {
  const std::vector<double> r{1.0, 0.0, 2.0, -1.0, 0.5}, v{0.5, 1.0, 1.5, 0.2, 0.4};
  const std::vector<std::uint8_t> ended{0, 0, 1, 0, 0};
  const double last = 2.0, g = 0.9, l = 0.8;
  // deltas: r_t + g V(s_t+1) (1 - ended_t) - V(s_t)
  const double d4 = 0.5 + 0.9 * 2.0 - 0.4;   // 1.9
  const double d3 = -1.0 + 0.9 * 0.4 - 0.2;  // -0.84
  const double d2 = 2.0 - 1.5;               // 0.5 (the episode ended: no bootstrap)
  const double d1 = 0.0 + 0.9 * 1.5 - 1.0;   // 0.35
  const double d0 = 1.0 + 0.9 * 1.0 - 0.5;   // 1.4
  const double a4 = d4, a3 = d3 + 0.72 * a4, a2 = d2, a1 = d1 + 0.72 * a2, a0 = d0 + 0.72 * a1;
  const std::vector<double> a = gae(r, v, ended, last, g, l);
  ASSERT_EQ(a.size(), 5u);
  const std::vector<double> expected{a0, a1, a2, a3, a4};
  for (int t = 0; t < 5; ++t) EXPECT_NEAR(a[t], expected[t], 1e-12) << t;
  EXPECT_NEAR(a[0], 1.4 + 0.72 * (0.35 + 0.72 * 0.5), 1e-12);
  // lambda 0: one-step TD errors; lambda 1, gamma 1: the return minus the value
  EXPECT_NEAR(gae(r, v, ended, last, g, 0.0)[3], d3, 1e-12);
  EXPECT_NEAR(gae(r, v, ended, last, 1.0, 1.0)[0], 1.0 + 0.0 + 2.0 - 0.5, 1e-12);
  EXPECT_THROW(gae(r, {0.0}, ended, last, g, l), std::invalid_argument);
}

// A few thousand steps for a 3 + 0 team (MATD3) and a 3 + 3 team (MAPPO) run end to end; each
// writes a policy for its team that loads, fits exactly that robot, and acts.
TEST(Trainer, TrainsAnyTeamWithEitherAlgorithm) {
  RobotParams three;
  three.aerial_cable_lengths = {1.0, 1.0, 1.0};
  three.ground_anchors = {};
  RobotParams three_three = three;
  three_three.ground_anchors = {{1.5, 0.0, 0.0}, {-0.75, 1.3, 0.0}, {-0.75, -1.3, 0.0}};
  for (const auto& [robot, algorithm] :
       {std::pair{three, "matd3"}, std::pair{three_three, "mappo"}}) {
    TrainConfig c = TrainConfig::recipe(robot);
    c.algorithm = algorithm;
    c.hidden = {32, 32};
    c.total_steps = 3000;
    c.warmup_steps = 500;
    c.actor_start_steps = 0;
    c.eval_every = c.checkpoint_every = 1500;
    c.eval_episodes = 2;
    c.ppo_rollout = 100;
    c.ppo_minibatch = 200;
    c.keep_snapshots = false;
    const std::string dir = fresh_dir(std::string("team-") + algorithm);
    train(c, dir, false);
    const Policy p = load_policy(dir + "/policy.ctp");
    EXPECT_EQ(team_fit(p, robot), 2) << algorithm;
    EXPECT_EQ(static_cast<int>(p.actors.size()), robot.n_aerial() + (robot.n_ground() > 0));
    EXPECT_EQ(p.header["training"]["config"]["algorithm"], algorithm);
    // trained: some network is no longer the zero residual it started as
    double size = 0.0;
    for (const Mlp& m : p.actors) size += m.weights.back().norm();
    EXPECT_GT(size, 0.0) << algorithm;
    const Suite cases = generate_validation_suite(1, 2, robot);
    EnvConfig env;
    const Rollout ro = rollout(p, cases.scenarios[0], env, false, 1);
    EXPECT_GT(ro.trajectory.size(), 1u) << algorithm;
  }
}

// A MAPPO run stopped at its checkpoint resumes there (its networks, standard deviations and
// optimizer states), and its log continues without a gap.
TEST(Mappo, ResumesFromItsCheckpoint) {
  TrainConfig c = small_run(4000);
  c.algorithm = "mappo";
  c.ppo_rollout = 125;  // an update every 1,000 steps (8 environments)
  c.ppo_minibatch = 250;
  const std::string dir = fresh_dir("mappo-resume");
  struct Killed {};
  EXPECT_THROW(train(c, dir, false,
                     [](const TrainProgress& p) {
                       if (p.step >= 4000) throw Killed{};
                     }),
               Killed);
  EXPECT_EQ(nlohmann::json::parse(read_text_file(dir + "/checkpoint/state.json"))["step"], 2000);
  TrainConfig other = c;
  other.algorithm = "matd3";
  EXPECT_THROW(train(other, dir, true), InputError);
  c.total_steps = 6000;
  train(c, dir, true);
  EXPECT_EQ(logged_steps(dir), (std::vector<long>{2000, 4000, 6000}));
  EXPECT_NO_THROW(load_policy(dir + "/policy.ctp"));
}

// Randomized conditions reach the training episodes: with every episode's actuator failing early
// the same run logs other returns than with it failing long after the episode ends (the same
// random draws either way; and a run is deterministic).
TEST(Trainer, RandomizedFailuresReachTheTrainingEpisodes) {
  auto returns = [](double from, double to, const std::string& name) {
    TrainConfig c = small_run(2000);
    c.phase1 = c.phase2 = 0.0;  // (randomized in phase 3 alone)
    c.failure_probability = 1.0;
    c.failure_time_range = {from, to};
    const std::string dir = fresh_dir(name);
    train(c, dir, false);
    std::ifstream in(dir + "/train_log.csv");
    std::string header, row;
    std::getline(in, header);
    std::getline(in, row);
    return row.substr(0, row.rfind(','));  // (without the wall time)
  };
  const std::string late = returns(1000.0, 1000.5, "late"),
                    again = returns(1000.0, 1000.5, "again");
  EXPECT_EQ(late, again);
  EXPECT_NE(returns(0.0, 0.5, "early"), late);
}

// The built-in recipe is the one the shipped policies' committed configurations hold.
TEST(Trainer, RecipeIsTheShippedPoliciesConfiguration) {
  const std::string path = std::string(CTAP_SOURCE_DIR) + "/data/policy/train-config.json";
  const TrainConfig shipped =
      TrainConfig::from_json(parse_json_text(read_text_file(path), path), path);
  EXPECT_EQ(TrainConfig::recipe(RobotParams{}).to_json(), shipped.to_json());
}

}  // namespace
}  // namespace ctap::rl
