#include "ctap/rl/policy.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "ctap/api/api.hpp"
#include "ctap/model/random.hpp"
#include "ctap/model/scenario.hpp"
#include "ctap/rl/guide.hpp"
#include "ctap/rl/rollout.hpp"
#include "ctap/rl/team.hpp"
#include "ctap/rl/trainer.hpp"

namespace ctap::rl {
namespace {

std::string tmp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("ctap_test_" + name)).string();
}

TEST(Policy, SaveLoadRoundTrip) {
  const Policy p = random_policy(RobotParams{}, {32, 32}, 1);
  const std::string path = tmp_path("roundtrip.ctp");
  save_policy(p, path);
  const Policy q = load_policy(path);
  ASSERT_EQ(q.actors.size(), 3u);
  EXPECT_EQ(q.agents, p.agents);
  Eigen::VectorXf x = Eigen::VectorXf::Random(p.observation_size());
  for (int a = 0; a < 3; ++a) EXPECT_EQ(q.actors[a].forward(x), p.actors[a].forward(x));
  EXPECT_THROW(p.actors[0].forward(Eigen::VectorXf::Zero(45)), std::invalid_argument);  // layout 1
}

TEST(Policy, CorruptOrForeignFilesAreRejectedClearly) {
  const std::string path = tmp_path("corrupt.ctp");
  save_policy(random_policy(RobotParams{}, {32, 32}, 2), path);
  std::string bytes;
  {
    std::ifstream f(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(f), {});
  }
  auto expect_error = [&](const std::string& content, const std::string& what) {
    const std::string p2 = tmp_path("bad.ctp");
    std::ofstream(p2, std::ios::binary) << content;
    try {
      load_policy(p2);
      ADD_FAILURE() << "accepted: " << what;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(p2), std::string::npos) << e.what();
    }
  };
  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x40;
  expect_error(flipped, "checksum mismatch");
  expect_error(bytes.substr(0, bytes.size() - 100), "checksum mismatch");
  expect_error("not a policy at all, just text", "not a ctap policy file");
  try {
    load_policy(tmp_path("missing.ctp"));
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}

// A well-formed file (magic, version, checksum) around a hostile header: what a fuzzer or a
// careless tool writes. Sizes that would allocate without bound, deep nesting, wrong types.
TEST(Policy, HostileHeadersInValidFilesAreBadInput) {
  auto file = [](const std::string& header, size_t weight_bytes) {
    std::string b("CTAPPOL\0", 8);
    const std::uint32_t version = 1, len = static_cast<std::uint32_t>(header.size());
    b.append(reinterpret_cast<const char*>(&version), 4);
    b.append(reinterpret_cast<const char*>(&len), 4);
    b += header;
    b += std::string(weight_bytes, '\0');
    const std::uint64_t h = policy_checksum(b);
    b.append(reinterpret_cast<const char*>(&h), 8);
    return b;
  };
  const std::string path = tmp_path("hostile.ctp");
  auto expect_error = [&](const std::string& header, size_t weight_bytes, const std::string& what) {
    std::ofstream(path, std::ios::binary) << file(header, weight_bytes);
    try {
      load_policy(path);
      ADD_FAILURE() << "accepted: " << header.substr(0, 80);
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  // 2^31 - 1 squared times four bytes wraps a 64-bit size: refused before multiplying
  expect_error(
      R"({"negative_slope":0.01,"agents":[{"name":"a","layers":[2147483647,2147483647]}]})", 64,
      "a layer size beyond the file's size");
  expect_error(R"({"negative_slope":0.01,"agents":[{"name":"a","layers":[3,2]}]})", 4,
               "weights end before");
  expect_error(std::string(100, '[') + std::string(100, ']'), 0, "nested deeper than 64");
  expect_error(R"({"negative_slope":"x","agents":[]})", 0, "negative_slope: expected a slope");
  expect_error(R"({"negative_slope":0.01,"agents":[{"name":"a","layers":[45,1e30]}]})", 0,
               "layers: expected a list of positive integer sizes");
  expect_error(R"({"agents":[]})", 0, "header lacks a field");
  expect_error("{not json", 0, "malformed JSON");
}

TEST(Team, ThreadedAgentsActExactlyAsSequentialOnes) {
  const Policy p = random_policy(RobotParams{}, {32, 32}, 3);
  DecentralizedTeam threaded(p, true), sequential(p, false);
  Rng rng(4);
  for (int k = 0; k < 200; ++k) {
    std::vector<Eigen::VectorXf> obs;
    for (int a = 0; a < 3; ++a) {
      Eigen::VectorXf o(p.observation_size());
      for (int i = 0; i < o.size(); ++i) o[i] = static_cast<float>(rng.uniform(-1, 1));
      obs.push_back(o);  // each agent its own observation
    }
    EXPECT_EQ(threaded.act(obs), sequential.act(obs));
  }
  for (const auto& l : threaded.latencies()) EXPECT_EQ(l.size(), 200u);
}

TEST(Team, RolloutInBothBackendsRunsToAnEnd) {
  const Policy p = random_policy(RobotParams{}, {32, 32}, 5);
  const Scenario s = realworld_scenario();
  for (EnvBackend b : {EnvBackend::kQuasiStatic, EnvBackend::kMuJoCo}) {
    EnvConfig c;
    c.backend = b;
    c.time_limit = 3.0;
    const Rollout r = rollout(p, s, c, true, 1);
    EXPECT_TRUE(r.terminated || r.truncated);
    EXPECT_GE(r.trajectory.size(), 2);
    EXPECT_EQ(r.latencies.size(), 3u);
  }
}

// A residual policy's agents compute their guides themselves: the rollout (agents in threads,
// an unguided environment) equals the guided environment stepped with the networks' outputs.
TEST(Team, AResidualPolicysAgentsAddTheirNetworkToTheirOwnGuide) {
  Policy p = random_policy(RobotParams{}, {16}, 8);
  for (Mlp& m : p.actors) m.weights.back() *= 0.1f;  // a small residual
  p.header["guide"] = GuideConfig{}.to_json();
  const Scenario s = realworld_scenario();
  EnvConfig c;
  c.time_limit = 45.0;
  const Rollout r = rollout(p, s, c, true, 1);
  ASSERT_GT(r.trajectory.t.back(), 10.0);  // a real episode to compare, however it ends
  EnvConfig guided = c;
  configure_for(p, guided);
  ASSERT_TRUE(guided.guided);
  MultiAgentEnv env(s.robot, guided);
  std::vector<Eigen::VectorXf> obs = env.reset(s, 1);
  for (int k = 1; k < r.trajectory.size(); ++k) {
    std::vector<Eigen::VectorXf> residual;
    for (int i = 0; i < env.num_agents(); ++i) residual.push_back(p.actors[i].forward(obs[i]));
    const EnvStep st = env.step(residual);
    ASSERT_EQ(env.configuration().platform, r.trajectory.configuration(k).platform) << k;
    obs = st.observations;
  }
  p.header["guide"] = {{"speed", -1}};
  EXPECT_THROW(rollout(p, s, c, false, 1), InputError);
}

TEST(Team, MismatchedPolicyIsBadInput) {
  Scenario s = realworld_scenario();
  s.robot.aerial_cable_lengths = {1, 1, 1};
  s.robot.ground_anchors = {{1.5, 0, 0}, {-0.75, 1.3, 0}, {-0.75, -1.3, 0}};
  s.start_aerial = default_aerial_placement(s.robot, s.start);
  EXPECT_THROW(rollout(random_policy(RobotParams{}, {32, 32}, 6), s, EnvConfig{}, false, 1),
               InputError);
}

// coltrans-planning's four UAVs on 0.5 m cables
RobotParams coltrans_team() {
  const std::string path = std::string(CTAP_SOURCE_DIR) + "/data/policy-4uav-coltrans/robot.json";
  return robot_from_json(parse_json_text(read_text_file(path), path), path, "");
}

// A policy trained for another team is refused with both teams named, and the way to get one.
TEST(Team, APolicyForAnotherTeamIsRefusedNamingBothTeams) {
  const Scenario s = load_scenario(std::string(CTAP_SOURCE_DIR) + "/tests/data/team_3_3.json");
  PlanOptions o;
  o.planner = "marl";
  o.learned.policy = std::string(CTAP_SOURCE_DIR) + "/data/policy/policy.ctp";
  try {
    solve(s, o);
    FAIL() << "the paper team's policy drove a 3 + 3 team";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("trained for 2 UAVs + 2 winches"), std::string::npos) << what;
    EXPECT_NE(what.find("team is 3 UAVs on 1 m cables + 3 winches"), std::string::npos) << what;
    EXPECT_NE(what.find("ctap train --robot"), std::string::npos) << what;
  }
}

// The guide alone as a policy: every agent's decision is its guide's, for any team.
TEST(Team, GuidePolicyActsAsItsGuide) {
  const RobotParams robot = coltrans_team();
  const Suite cases = generate_validation_suite(3, 2, robot);
  const GuideConfig guide;
  const Policy p = guide_policy(robot, guide);
  EXPECT_EQ(team_fit(p, robot), 2);
  DecentralizedTeam team(p, false, robot);
  EnvConfig config;
  configure_for(p, config);
  for (const Scenario& s : cases.scenarios) {
    MultiAgentEnv env(robot, config);
    const std::vector<Eigen::VectorXf> obs = env.reset(s, 1);
    const std::vector<Eigen::VectorXf> acts = team.act(obs);
    for (int i = 0; i < 4; ++i)
      EXPECT_TRUE(acts[i].isApprox(guide_action(robot, config.observation, guide, obs[i], i)));
  }
}

// How well a policy fits: its exact robot, then its cables and anchors, then its agents.
TEST(Team, FitPrefersThePolicyTrainedForTheRobot) {
  const RobotParams robot = coltrans_team();
  const Policy p = guide_policy(robot);
  EXPECT_EQ(team_fit(p, robot), 2);
  RobotParams heavier = robot;
  heavier.platform_mass *= 2;
  EXPECT_EQ(team_fit(p, heavier), 1);
  RobotParams longer = robot;
  longer.aerial_cable_lengths = {1, 1, 1, 1};
  EXPECT_EQ(team_fit(p, longer), 0);
  EXPECT_EQ(team_fit(p, RobotParams{}), -1);
  Policy untold = p;
  untold.header.erase("robot");
  EXPECT_EQ(team_fit(untold, robot), 0);
}

// The learned planners look in the user's policy folder before the shipped ones, and take for
// each scenario the policy that fits its team best.
TEST(Team, LearnedPlannersTakeTheUsersPolicyForItsTeam) {
  const auto dir = std::filesystem::temp_directory_path() / "ctap_user_policies";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const char* before = std::getenv("CTAP_POLICY_DIR");
  const std::string saved = before ? before : "";
  setenv("CTAP_POLICY_DIR", dir.c_str(), 1);
  const RobotParams robot = coltrans_team();
  save_policy(guide_policy(robot), (dir / "4uav.ctp").string());
  const std::vector<std::string> paths = policy_paths();
  ASSERT_GE(paths.size(), 3u);
  EXPECT_EQ(paths.front(), (dir / "4uav.ctp").string());
  // the user's guide and the shipped policy for this team fit it alike: the user's is taken
  const Scenario scene = generate_validation_suite(1, 2, robot).scenarios[0];
  PlanOptions o;
  o.planner = "marl";
  o.marl.route = "none";
  const PlanResult chosen = solve(scene, o);
  o.learned.policy = (dir / "4uav.ctp").string();
  const PlanResult user = solve(scene, o);
  o.learned.policy = std::string(CTAP_SOURCE_DIR) + "/data/policy-4uav-coltrans/policy.ctp";
  const PlanResult shipped = solve(scene, o);
  ASSERT_GT(chosen.trajectory.size(), 1);
  EXPECT_EQ(chosen.trajectory.platform, user.trajectory.platform);
  EXPECT_NE(chosen.trajectory.platform, shipped.trajectory.platform);
  if (before)
    setenv("CTAP_POLICY_DIR", saved.c_str(), 1);
  else
    unsetenv("CTAP_POLICY_DIR");
}

TEST(Team, RolloutObservesInThePolicysLayout) {
  // a policy file without an "observation" header was trained on layout 1 (one obstacle, 45)
  Policy p = random_policy(RobotParams{}, {16}, 7);
  EXPECT_EQ(observation_layout(p), (ObservationLayout{2, 4}));
  EXPECT_EQ(team_mismatch(p, RobotParams{}), "");
  Policy old = p;
  old.header.erase("observation");
  EXPECT_EQ(observation_layout(old), (ObservationLayout{1, 1}));
  EXPECT_NE(team_mismatch(old, RobotParams{}), "");  // 80 inputs, layout 1 has 45
  old.header["observation"] = {{"version", 2}, {"obstacles", 3}};
  EXPECT_NE(team_mismatch(old, RobotParams{}), "");  // 80 inputs, 3 boxes make 70
  for (const char* bad : {R"({"version": 4, "obstacles": 4})", R"({"version": 2})",
                          R"({"version": 1, "obstacles": 4})", R"([2, 4])"}) {
    Policy b = p;
    b.header["observation"] = nlohmann::json::parse(bad);
    EXPECT_THROW(observation_layout(b), InputError) << bad;
  }
  const Rollout r = rollout(p, realworld_scenario(), EnvConfig{}, false, 1);
  EXPECT_GE(r.trajectory.size(), 2);
}

}  // namespace
}  // namespace ctap::rl
