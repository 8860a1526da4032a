#include "ctap/rl/env.hpp"

#include <gtest/gtest.h>

namespace ctap {
namespace {

Eigen::VectorXf vecf(std::initializer_list<float> v) {
  Eigen::VectorXf x(static_cast<Eigen::Index>(v.size()));
  int k = 0;
  for (float f : v) x[k++] = f;
  return x;
}

std::vector<Eigen::VectorXf> constant_actions(const MultiAgentEnv& env, float v) {
  std::vector<Eigen::VectorXf> a;
  for (int i = 0; i < env.num_agents(); ++i)
    a.push_back(Eigen::VectorXf::Constant(env.action_size(i), v));
  return a;
}

TEST(Env, AgentsAndSizes) {
  const Scenario s = realworld_scenario();
  MultiAgentEnv env(s.robot);
  EXPECT_EQ(env.agents(), (std::vector<std::string>{"aerial_0", "aerial_1", "ground"}));
  // version 2: 22 for the robot, 4 boxes x 10, 6 for the target, 6 + 2 cable directions and
  // slacks, 4 tensions; version 1 (policies trained before it): one obstacle, 45
  EXPECT_EQ(env.observation_size(), 80);
  EXPECT_EQ(env.state_size(), 80);
  EnvConfig v1;
  v1.observation = {1, 1};
  EXPECT_EQ(MultiAgentEnv(s.robot, v1).observation_size(), 45);
  EXPECT_EQ(env.action_size(0), 3);
  EXPECT_EQ(env.action_size(2), 2);
  const auto obs = env.reset(s, 1);
  ASSERT_EQ(obs.size(), 3u);
  for (const auto& o : obs) EXPECT_EQ(o.size(), 80);
  const EnvStep st = env.step(constant_actions(env, 0.0f));
  EXPECT_EQ(st.rewards.size(), 3u);
  EXPECT_EQ(st.observations.size(), 3u);
  EXPECT_EQ(st.info.tensions.size(), 4u);

  Scenario big = s;
  big.robot.aerial_cable_lengths = {1, 1, 1};
  big.robot.ground_anchors = {{1.5, 0, 0}, {-0.75, 1.3, 0}, {-0.75, -1.3, 0}};
  big.start_aerial = default_aerial_placement(big.robot, big.start);
  MultiAgentEnv env3(big.robot);
  EXPECT_EQ(env3.num_agents(), 4);
  EXPECT_EQ(env3.observation_size(), observation_size_for(big.robot));
  EXPECT_EQ(env3.action_size(3), 3);
  EXPECT_THROW(env3.reset(s, 1), std::invalid_argument);  // another robot

  // UAVs alone: no winch agent
  Scenario uavs = s;
  uavs.robot.aerial_cable_lengths = {1, 1, 1};
  uavs.robot.ground_anchors.clear();
  uavs.start_aerial = default_aerial_placement(uavs.robot, uavs.start);
  MultiAgentEnv env30(uavs.robot);
  EXPECT_EQ(env30.agents(), (std::vector<std::string>{"aerial_0", "aerial_1", "aerial_2"}));
  const auto obs30 = env30.reset(uavs, 1);
  ASSERT_EQ(obs30.size(), 3u);
  const EnvStep st30 = env30.step(constant_actions(env30, 0.0f));
  EXPECT_EQ(st30.rewards.size(), 3u);
  EXPECT_EQ(st30.info.tensions.size(), 3u);
}

TEST(Env, DeterministicPerSeedWithNoise) {
  const Scenario s = realworld_scenario();
  EnvConfig c;
  c.observation_noise = 0.01;
  auto run = [&](std::uint64_t seed) {
    MultiAgentEnv env(s.robot, c);
    std::vector<float> trace;
    auto obs = env.reset(s, seed);
    for (int k = 0; k < 20; ++k) {
      const EnvStep st = env.step(constant_actions(env, 0.3f));
      for (const auto& o : st.observations)
        trace.insert(trace.end(), o.data(), o.data() + o.size());
      trace.insert(trace.end(), st.rewards.begin(), st.rewards.end());
    }
    return trace;
  };
  EXPECT_EQ(run(5), run(5));
  EXPECT_NE(run(5), run(6));
  // each agent its own sensors: the noise differs between agents
  MultiAgentEnv env(s.robot, c);
  const auto obs = env.reset(s, 5);
  EXPECT_NE(obs[0], obs[1]);
  EXPECT_LT((obs[0] - obs[1]).cwiseAbs().maxCoeff(), 0.05f);
}

TEST(Env, TruncatedAtTheTimeLimitTerminatedOnReaching) {
  const Scenario s = realworld_scenario();
  EnvConfig c;
  c.time_limit = 0.5;
  MultiAgentEnv env(s.robot, c);
  env.reset(s, 1);
  EnvStep st;
  for (int k = 0; k < 5; ++k) st = env.step(constant_actions(env, 0.0f));
  EXPECT_TRUE(st.truncated[0]);
  EXPECT_FALSE(st.terminated[0]);
  EXPECT_THROW(env.step(constant_actions(env, 0.0f)), std::logic_error);

  Scenario near = s;
  near.obstacles.clear();
  near.target = s.start + Vec3(0.0, 0.0, 0.03);  // already within the tolerance
  env.reset(near, 1);
  st = env.step(constant_actions(env, 0.0f));
  EXPECT_TRUE(st.terminated[0]);
  EXPECT_FALSE(st.truncated[0]);
  EXPECT_TRUE(st.info.reached);
}

TEST(Env, CollisionEndsTheEpisodeWithThePenalty) {
  Scenario s = realworld_scenario();
  s.obstacles = {Obstacle::cuboid({0.9, -0.5, 0.0}, {0.1, 0.2, 0.3})};
  s.target = {0.0, -1.0, 0.5};
  EnvConfig c;
  c.end_on_overload = false;  // the UAVs drag the platform against the winches: about collisions
  MultiAgentEnv env(s.robot, c);
  env.reset(s, 1);
  // everything moves to -y: the +x winch cable sweeps into the low wall
  std::vector<Eigen::VectorXf> a = constant_actions(env, 0.0f);
  a[0] = vecf({0, -1, 0});
  a[1] = vecf({0, -1, 0});
  EnvStep st;
  for (int k = 0; k < 100 && !st.terminated.size(); ++k) {
    st = env.step(a);
    if (!st.terminated[0]) st.terminated.clear();
  }
  ASSERT_FALSE(st.terminated.empty());
  EXPECT_TRUE(st.info.collided);
  EXPECT_LT(st.reward_groups[2][1], -5.0f);  // the ground agent's collision group
}

// With a training margin the same manoeuvre ends earlier, still clear by the judge's rule.
TEST(Env, CollisionMarginEndsTheEpisodeBeforeContact) {
  Scenario s = realworld_scenario();
  s.obstacles = {Obstacle::cuboid({0.9, -0.5, 0.0}, {0.1, 0.2, 0.3})};
  s.target = {0.0, -1.0, 0.5};
  auto steps_to_end = [&](double margin, EnvInfo& last) {
    EnvConfig c;
    c.reward.collision_margin = margin;
    c.end_on_overload = false;
    MultiAgentEnv env(s.robot, c);
    env.reset(s, 1);
    std::vector<Eigen::VectorXf> a = constant_actions(env, 0.0f);
    a[0] = vecf({0, -1, 0});
    a[1] = vecf({0, -1, 0});
    for (int k = 0; k < 100; ++k) {
      const EnvStep st = env.step(a);
      last = st.info;
      if (st.terminated[0]) return k;
    }
    return 100;
  };
  EnvInfo touch, early;
  const int k_touch = steps_to_end(0.0, touch), k_early = steps_to_end(0.03, early);
  ASSERT_LT(k_touch, 100);
  EXPECT_LT(k_early, k_touch);
  EXPECT_TRUE(early.collided);
  EXPECT_GE(early.clearance.value, 0.0);
  EXPECT_LT(early.clearance.value, 0.03);
}

TEST(Env, ObstacleInflationChangesOnlyWhatTheAgentsSee) {
  const Scenario s = realworld_scenario();
  ASSERT_FALSE(s.obstacles.empty());
  EnvConfig plain, inflated;
  inflated.obstacle_inflation = 0.05;
  inflated.obstacle_inflation_top = 0.07;
  MultiAgentEnv a(s.robot, plain), b(s.robot, inflated);
  std::vector<Eigen::VectorXf> oa = a.reset(s, 1), ob = b.reset(s, 1);
  const RobotParams& r = s.robot;
  const int slots = 6 + 6 * r.n_aerial() + 2 * r.n_ground();  // the first box's slot
  // its size follows its flag and position, in every slot a box is in
  auto grown = [&](int j) {
    const int slot = (j - slots) / 10, at = (j - slots) % 10;
    if (j < slots || slot >= static_cast<int>(s.obstacles.size()) || slot >= 4) return 0.0;
    return at == 4 || at == 5 ? 0.1 : at == 6 ? 0.07 : 0.0;
  };
  for (int k = 0; k < 5; ++k) {
    for (int i = 0; i < a.num_agents(); ++i) {
      ASSERT_EQ(oa[i].size(), ob[i].size());
      for (int j = 0; j < oa[i].size(); ++j) {
        const double grow = grown(j);
        EXPECT_NEAR(ob[i][j] - oa[i][j], grow, 1e-6) << "agent " << i << " entry " << j;
      }
    }
    const std::vector<Eigen::VectorXf> act = constant_actions(a, 0.3f);
    const EnvStep sa = a.step(act), sb = b.step(act);
    // the judge and the reward use the true obstacle
    EXPECT_EQ(sa.info.clearance.value, sb.info.clearance.value);
    EXPECT_EQ(sa.rewards, sb.rewards);
    oa = sa.observations;
    ob = sb.observations;
  }
}

// A route moves the target the agents observe to the point kDefaultRouteLookahead ahead of the
// platform's progress along it, and to the target itself over its last stretch; what happens
// (rewards, reaching, the judge's figures) stays with the scenario's target.
TEST(Env, ARouteMovesOnlyTheObservedTarget) {
  const Scenario s = realworld_scenario();
  const Vec3 p = s.start;
  EnvConfig plain, routed;
  routed.route = {p, p + Vec3(1.0, 0.0, 0.0), p + Vec3(1.0, 1.0, 0.0), s.target};
  MultiAgentEnv a(s.robot, plain), b(s.robot, routed);
  const std::vector<Eigen::VectorXf> oa = a.reset(s, 1), ob = b.reset(s, 1);
  const RobotParams& r = s.robot;
  const int target = 6 + 6 * r.n_aerial() + 2 * r.n_ground() + 4 * 10;  // after the boxes
  // the platform settles a little off the start: its progress along the first leg is its x
  const Vec3 at = b.configuration().platform;
  const Vec3 ahead = p + Vec3(at.x() - p.x() + kDefaultRouteLookahead, 0.0, 0.0);
  for (int i = 0; i < b.num_agents(); ++i)
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(oa[i][target + c], s.target[c] / 2.5, 1e-6);
      EXPECT_NEAR(ob[i][target + c], ahead[c] / 2.5, 1e-6) << "agent " << i;
      EXPECT_NEAR(ob[i][target + 3 + c], (ahead[c] - at[c]) / 2.5, 1e-6);
    }
  for (int k = 0; k < 10; ++k) {
    const std::vector<Eigen::VectorXf> act = constant_actions(a, 0.2f);
    const EnvStep sa = a.step(act), sb = b.step(act);
    EXPECT_EQ(sa.rewards, sb.rewards);
    EXPECT_EQ(sa.info.distance, sb.info.distance);
    EXPECT_EQ(sa.info.clearance.value, sb.info.clearance.value);
  }
  // a route shorter than the lookahead shows the target at once
  EnvConfig short_route;
  short_route.route = {p, p + Vec3(0.1, 0.0, 0.0)};
  MultiAgentEnv c(s.robot, short_route);
  const std::vector<Eigen::VectorXf> oc = c.reset(s, 1);
  for (int j = 0; j < 6; ++j) EXPECT_EQ(oc[0][target + j], oa[0][target + j]);
}

TEST(Env, EachRewardGroupSwitchesOff) {
  const Scenario s = realworld_scenario();
  for (int g = 0; g < 3; ++g) {
    EnvConfig c;
    (g == 0 ? c.reward.goal : g == 1 ? c.reward.collision : c.reward.coordination) = false;
    MultiAgentEnv env(s.robot, c);
    env.reset(s, 1);
    bool others_nonzero = false;
    for (int k = 0; k < 30; ++k) {
      const EnvStep st = env.step(constant_actions(env, 0.5f));
      for (int a = 0; a < 3; ++a) {
        EXPECT_EQ(st.reward_groups[a][g], 0.0f) << "group " << g;
        EXPECT_FLOAT_EQ(st.rewards[a],
                        st.reward_groups[a][0] + st.reward_groups[a][1] + st.reward_groups[a][2]);
        for (int h = 0; h < 3; ++h) others_nonzero |= h != g && st.reward_groups[a][h] != 0.0f;
      }
      if (st.terminated[0] || st.truncated[0]) break;
    }
    EXPECT_TRUE(others_nonzero) << "group " << g;
  }
}

// Training's randomized conditions: a UAV set to fail stops responding at its time (and only
// then), in both backends; the next episode's conditions replace the last's.
TEST(Env, AnActuatorSetToFailStopsRespondingAtItsTime) {
  Scenario s = realworld_scenario();
  s.obstacles.clear();
  for (EnvBackend b : {EnvBackend::kQuasiStatic, EnvBackend::kMuJoCo}) {
    EnvConfig c;
    c.backend = b;
    MultiAgentEnv env(s.robot, c);
    env.set_conditions(0, 0.5, 0.0);  // UAV 0 from 0.5 s on
    env.reset(s, 1);
    std::vector<Eigen::VectorXf> a = constant_actions(env, 0.0f);
    a[0] = vecf({0.5f, 0, 0});
    for (int k = 0; k < 5; ++k) env.step(a);  // up to 0.5 s: it moves
    const Vec3 at_failure = env.configuration().aerial[0];
    EXPECT_GT((at_failure - s.start_aerial[0]).norm(), 0.02);
    for (int k = 0; k < 10; ++k) env.step(a);  // then it holds still
    EXPECT_LT((env.configuration().aerial[0] - at_failure).norm(), 0.02);
    env.set_conditions(-1, 0.0, 0.0);  // the next episode: no failure
    env.reset(s, 1);
    for (int k = 0; k < 15; ++k) env.step(a);
    EXPECT_GT((env.configuration().aerial[0] - at_failure).norm(), 0.02);
  }
}

TEST(Env, BackendsAgreeOnAShortManoeuvre) {
  // both backends under the same commands: the platform goes to the same place
  Scenario s = realworld_scenario();
  s.obstacles.clear();
  Eigen::Vector3d end[2];
  for (int b = 0; b < 2; ++b) {
    EnvConfig c;
    c.backend = b == 0 ? EnvBackend::kQuasiStatic : EnvBackend::kMuJoCo;
    MultiAgentEnv env(s.robot, c);
    env.reset(s, 1);
    std::vector<Eigen::VectorXf> a = constant_actions(env, 0.0f);
    a[0] = vecf({0.5f, 0, 0});
    a[1] = vecf({0.5f, 0, 0});
    // winches follow the platform's x motion: reel in +x, pay out -x
    a[2] = vecf({-0.45f, 0.45f});
    for (int k = 0; k < 30; ++k) env.step(a);
    end[b] = env.configuration().platform;
  }
  EXPECT_LT((end[0] - end[1]).norm(), 0.02) << end[0].transpose() << " vs " << end[1].transpose();
  EXPECT_GT(end[0].x(), 0.1);
}

}  // namespace
}  // namespace ctap

namespace ctap {
namespace {

TEST(VectorEnv, StepsManyTogetherAndThreadsChangeNothing) {
  const Scenario base = realworld_scenario();
  auto source = [&](int k, std::uint64_t episode) {
    Scenario s = base;
    s.obstacles.clear();
    s.target = base.start + Vec3(0.1 * (k + 1), 0.05 * static_cast<double>(episode % 3), 0.1);
    return s;
  };
  EnvConfig c;
  c.time_limit = 2.0;  // short episodes: resets happen
  auto run = [&](int threads) {
    VectorEnv venv(base.robot, 4, c, source, threads);
    std::vector<float> trace;
    int ended = 0;
    for (int t = 0; t < 50; ++t) {
      std::vector<std::vector<Eigen::VectorXf>> a(4);
      for (int k = 0; k < 4; ++k)
        for (int i = 0; i < venv.env(k).num_agents(); ++i)
          a[k].push_back(Eigen::VectorXf::Constant(venv.env(k).action_size(i), 0.2f * (k - 1)));
      for (const EnvStep& st : venv.step(a)) {
        trace.insert(trace.end(), st.rewards.begin(), st.rewards.end());
        ended += st.truncated[0] || st.terminated[0];
      }
    }
    EXPECT_GT(ended, 4);
    return trace;
  };
  EXPECT_EQ(run(1), run(2));
}

}  // namespace
}  // namespace ctap

namespace ctap {
namespace {

// The training environment runs the judge's winch law: UAVs that drag the platform away from
// winch 0 while the winches are told to hold make it give way at its rating (paying out), the
// aerial cables then carry more than a UAV can hold, and the episode ends as an overload.
TEST(Env, QuasiStaticWinchGivesWayAndOverloadEndsTheEpisode) {
  Scenario s = realworld_scenario();
  s.obstacles.clear();
  s.target = {-1.0, 0.0, 0.5};
  auto drag = [&](bool end_on_overload, bool& gave_way, bool& overloaded) {
    EnvConfig c;
    c.end_on_overload = end_on_overload;
    MultiAgentEnv env(s.robot, c);
    env.reset(s, 1);
    const double command0 = env.winch_commands()[0];
    std::vector<Eigen::VectorXf> a = constant_actions(env, 0.0f);
    a[0] = vecf({-1, 0, 0});
    a[1] = vecf({-1, 0, 0});
    EnvStep st;
    gave_way = overloaded = false;
    for (int k = 0; k < 40; ++k) {
      st = env.step(a);
      gave_way = gave_way || st.info.broken;
      overloaded = overloaded || st.info.overloaded;
      EXPECT_LE(st.info.tensions[2], s.robot.tension_max_ground + 1e-9);
      if (st.terminated[0]) break;
    }
    if (!end_on_overload) {
      EXPECT_GT(env.winch_commands()[0], command0 + 0.1);  // paid out
    }
    return st;
  };
  bool gave_way = false, overloaded = false;
  drag(false, gave_way, overloaded);
  EXPECT_TRUE(gave_way);
  EXPECT_TRUE(overloaded);
  const EnvStep st = drag(true, gave_way, overloaded);
  ASSERT_TRUE(st.terminated[0]);
  EXPECT_TRUE(st.info.overloaded);
  EXPECT_LT(st.reward_groups[0][2], -5.0f);  // the overload penalty, coordination group
}

TEST(Env, ObservesTheNearestBoxesNearestFirstPadded) {
  Scenario s = realworld_scenario();
  // a far box first and a near one second: the near one takes the first slot
  s.obstacles = {Obstacle::cuboid({2.0, 2.0, 0.0}, {0.2, 0.3, 0.4}),
                 Obstacle::cuboid({s.start.x() + 0.6, s.start.y(), 0.0}, {0.1, 0.2, 0.3})};
  MultiAgentEnv env(s.robot);
  const Eigen::VectorXf o = env.reset(s, 1)[0];
  const RobotParams& r = s.robot;
  const int slot = 6 + 6 * r.n_aerial() + 2 * r.n_ground();
  const Vec3 p = env.configuration().platform;
  EXPECT_EQ(o[slot], 1.0f);
  EXPECT_NEAR(o[slot + 1], (s.start.x() + 0.6 - p.x()) / 2.5, 1e-6);
  EXPECT_NEAR(o[slot + 4], 0.1, 1e-6);
  EXPECT_NEAR(o[slot + 6], 0.3, 1e-6);
  EXPECT_EQ(o[slot + 10], 1.0f);
  EXPECT_NEAR(o[slot + 14], 0.2, 1e-6);
  for (int j = slot + 20; j < slot + 40; ++j) EXPECT_EQ(o[j], 0.0f) << j;  // empty slots
  // the tensions close the observation, over their ratings
  const int n = static_cast<int>(o.size());
  for (int c = 0; c < r.n_cables(); ++c)
    EXPECT_NEAR(o[n - r.n_cables() + c], env.tensions()[c] / r.tension_max(c), 1e-6);
}

TEST(Env, Layout3AddsEachCablesClearanceToEachBox) {
  Scenario s = realworld_scenario();
  // a box far from the platform but just under ground cable 0's line: first in layout 3
  const Vec3 anchor = s.robot.ground_anchors[0];
  const Vec3 under = anchor + 0.6 * (s.start - anchor);
  s.obstacles = {Obstacle::cuboid({s.start.x() + 0.5, s.start.y() + 0.5, 0.0}, {0.2, 0.2, 0.2}),
                 Obstacle::cuboid({under.x(), under.y(), 0.0}, {0.1, 0.1, under.z() - 0.1})};
  EnvConfig c;
  c.observation = {3, 2};
  MultiAgentEnv env(s.robot, c);
  const RobotParams& r = s.robot;
  const int slot = 6 + 6 * r.n_aerial() + 2 * r.n_ground(), width = 10 + r.n_cables();
  EXPECT_EQ(env.observation_size(), observation_size_for(r, {2, 2}) + 2 * r.n_cables());
  const Eigen::VectorXf o = env.reset(s, 1)[0];
  EXPECT_NEAR(o[slot + 4], 0.1, 1e-6);  // the box under the cable comes first
  const Vec3 p = env.configuration().platform;
  for (int k = 0; k < r.n_cables(); ++k) {
    const Vec3 end = k < r.n_aerial() ? env.configuration().aerial[k] : r.ground_anchors[k - 2];
    EXPECT_NEAR(o[slot + 10 + k], std::clamp(s.obstacles[1].distance(end, p), -1.0, 1.0), 1e-6);
  }
  EXPECT_NEAR(o[slot + 10 + r.n_aerial()], 0.1, 0.11);  // ground cable 0 passes just above it
  EXPECT_EQ(o[slot + width], 1.0f);                     // the second slot: the other box
}

}  // namespace
}  // namespace ctap
