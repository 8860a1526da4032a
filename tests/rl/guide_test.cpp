#include "ctap/rl/guide.hpp"

#include <gtest/gtest.h>

#include "ctap/model/scenario.hpp"
#include "ctap/rl/env.hpp"

namespace ctap {
namespace {

std::vector<Eigen::VectorXf> zero_actions(const MultiAgentEnv& env) {
  std::vector<Eigen::VectorXf> a;
  for (int i = 0; i < env.num_agents(); ++i) a.push_back(Eigen::VectorXf::Zero(env.action_size(i)));
  return a;
}

// Runs the guide alone (a zero residual) until the episode ends.
EnvStep run_guide(const Scenario& s, EnvBackend backend, double* min_clearance = nullptr) {
  EnvConfig c;
  c.backend = backend;
  c.guided = true;
  c.time_limit = 45.0;
  MultiAgentEnv env(s.robot, c);
  env.reset(s, 1);
  EnvStep st;
  double least = 1e9;
  do {
    st = env.step(zero_actions(env));
    least = std::min(least, st.info.clearance.value);
  } while (!st.terminated[0] && !st.truncated[0]);
  if (min_clearance) *min_clearance = least;
  return st;
}

TEST(Guide, ReachesAnOpenTargetAloneInBothBackends) {
  Scenario s = realworld_scenario();
  s.obstacles.clear();
  s.target = {0.6, 0.4, 0.9};
  for (EnvBackend b : {EnvBackend::kQuasiStatic, EnvBackend::kMuJoCo}) {
    const EnvStep st = run_guide(s, b);
    EXPECT_TRUE(st.info.reached) << "distance " << st.info.distance;
    EXPECT_FALSE(st.info.overloaded);
  }
}

// The paper's real-world case: the box stands between start and target; the guide alone goes
// around it clear of the planning margin's push and within every rating.
TEST(Guide, GoesAroundTheRealWorldBox) {
  double clearance = 0.0;
  const EnvStep st = run_guide(realworld_scenario(), EnvBackend::kQuasiStatic, &clearance);
  EXPECT_TRUE(st.info.reached) << "distance " << st.info.distance;
  EXPECT_FALSE(st.info.collided);
  EXPECT_GT(clearance, 0.0);
}

// Three UAVs and three winches (the 3 + 3 team): at the target, winch 0's cable passes 5 cm
// beside a tall box standing by its anchor, nearer than the push's influence. The push starts
// no farther out than the target itself leaves the cable, so the guide reaches the target
// (with the push starting at the influence it stalled 0.7 m off it), clear of every box.
TEST(Guide, ReachesATargetWhoseWinchCableRunsCloseBesideABox) {
  const Scenario s = load_scenario(std::string(CTAP_SOURCE_DIR) +
                                   "/tests/data/winch_cable_beside_box_at_target.json");
  ASSERT_EQ(s.robot.n_ground(), 3);
  double clearance = 0.0;
  const EnvStep st = run_guide(s, EnvBackend::kQuasiStatic, &clearance);
  EXPECT_TRUE(st.info.reached) << "distance " << st.info.distance;
  EXPECT_FALSE(st.info.collided);
  EXPECT_FALSE(st.info.overloaded);
  EXPECT_GT(clearance, 0.0);
}

// An agent's guide reads nothing but the observation handed to it: the environment's guided
// step is the unguided step with guide + scale x residual, clamped.
TEST(Guide, AResidualPolicysStepIsItsGuidePlusTheScaledResidual) {
  const Scenario s = realworld_scenario();
  EnvConfig guided;
  guided.guided = true;
  guided.observation_noise = 0.01;  // each agent's guide sees its own noisy observation
  MultiAgentEnv a(s.robot, guided), b(s.robot, [&] {
    EnvConfig c = guided;
    c.guided = false;
    return c;
  }());
  std::vector<Eigen::VectorXf> obs = a.reset(s, 7);
  ASSERT_EQ(b.reset(s, 7).size(), obs.size());
  for (int k = 0; k < 20; ++k) {
    std::vector<Eigen::VectorXf> residual, total;
    for (int i = 0; i < a.num_agents(); ++i) {
      residual.push_back(Eigen::VectorXf::Constant(a.action_size(i), k % 2 ? 0.8f : -0.3f));
      const Eigen::VectorXf g = guide_action(s.robot, guided.observation, guided.guide, obs[i], i);
      ASSERT_EQ(g.size(), a.action_size(i));
      EXPECT_LE(g.cwiseAbs().maxCoeff(), 1.0f);
      total.push_back((g + 0.5f * residual.back()).cwiseMax(-1.0f).cwiseMin(1.0f));
    }
    const EnvStep sa = a.step(residual), sb = b.step(total);
    EXPECT_EQ(sa.info.tensions, sb.info.tensions);
    EXPECT_EQ(a.configuration().platform, b.configuration().platform);
    obs = sa.observations;
    if (sa.terminated[0]) break;
  }
}

TEST(Guide, ConfigIsStrict) {
  const GuideConfig d;
  const GuideConfig r = GuideConfig::from_json(d.to_json(), "t");
  EXPECT_EQ(r.to_json(), d.to_json());
  EXPECT_EQ(GuideConfig::from_json({{"speed", 0.1}}, "t").speed, 0.1);
  auto message = [](const nlohmann::json& j) {
    try {
      GuideConfig::from_json(j, "policy.ctp");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message({{"sped", 0.1}}), "policy.ctp: guide.sped: unknown key");
  EXPECT_EQ(message({{"speed", "fast"}}),
            "policy.ctp: guide.speed: expected a number in [0.000000, 10.000000]");
  EXPECT_EQ(message(nlohmann::json::array()), "policy.ctp: guide: expected an object");
  // layout 1 shows one box in the world frame and no tensions: too little for a guide
  EXPECT_THROW(guide_action(RobotParams{}, {1, 1}, d, Eigen::VectorXf::Zero(45), 0),
               std::invalid_argument);
}

}  // namespace
}  // namespace ctap
