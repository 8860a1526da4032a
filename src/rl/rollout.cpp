#include "ctap/rl/rollout.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "ctap/model/configuration.hpp"
#include "ctap/model/lower_bound.hpp"
#include "ctap/rl/team.hpp"

namespace ctap::rl {

namespace {

std::string team_mismatch(const Policy& policy, const MultiAgentEnv& env) {
  if (policy.observation_size() == env.observation_size() &&
      static_cast<int>(policy.actors.size()) == env.num_agents())
    return "";
  return "policy: expects " + std::to_string(policy.actors.size()) + " agents with " +
         std::to_string(policy.observation_size()) + " observations; this robot has " +
         std::to_string(env.num_agents()) + " agents with " +
         std::to_string(env.observation_size());
}

}  // namespace

ObservationLayout observation_layout(const Policy& policy) {
  const nlohmann::json* j =
      policy.header.contains("observation") ? &policy.header.at("observation") : nullptr;
  return ObservationLayout::from_json(j, "policy");
}

void configure_for(const Policy& policy, EnvConfig& config) {
  config.observation = observation_layout(policy);
  config.guided = policy.header.contains("guide");
  if (config.guided) config.guide = GuideConfig::from_json(policy.header.at("guide"), "policy");
}

std::string team_mismatch(const Policy& policy, const RobotParams& robot) {
  EnvConfig config;
  config.observation = observation_layout(policy);
  return team_mismatch(policy, MultiAgentEnv(robot, config));
}

std::optional<Trajectory> straight_handover(const Scenario& scenario, const Configuration& q,
                                            double t0, double clearance) {
  const RobotParams& robot = scenario.robot;
  if (clearance < 0.0 || scenario.obstacles_move()) return std::nullopt;
  const Vec3 move = scenario.target - q.platform;
  const double speed = kHandoverSpeed * (robot.n_ground() > 0 ? std::min(robot.max_speed_aerial,
                                                                         robot.max_rate_winch)
                                                              : robot.max_speed_aerial);
  const double dt = robot.control_period;
  const int steps = std::max(1, static_cast<int>(std::ceil(move.norm() / (speed * dt))));
  const BodyRadii radii{robot.planning.platform + clearance, robot.planning.uav + clearance,
                        robot.planning.cable + clearance};
  // the bodies checked at least every 0.05 m and at the end (between samples they move under
  // 0.02 m); the statics are the optimizer's to settle
  const int check_every = std::max(1, static_cast<int>(0.05 / (speed * dt)));
  Trajectory tail = Trajectory::for_robot(robot);
  for (int j = 1; j <= steps; ++j) {
    Configuration s = q;
    const Vec3 d = move * (static_cast<double>(j) / steps);
    s.platform += d;
    for (Vec3& a : s.aerial) a += d;
    // the statics' tensions, mid-range where there are none (as a transcription's initial point);
    // a checked sample's come with its check
    TensionSolution ts;
    if (j % check_every == 0 || j == steps) {
      ConfigurationCheck c = check_configuration(robot, scenario.obstacles, s, radii);
      if (!(c.clearance.value >= 0.0 && c.heights_ok && c.separation_ok && c.in_workspace))
        return std::nullopt;
      ts = std::move(c.statics);
    } else {
      ts = solve_tensions(robot, s.platform, s.aerial);
    }
    std::vector<double> t(robot.n_cables());
    for (int c = 0; c < robot.n_cables(); ++c)
      t[c] = ts.feasible ? ts.tensions[c] : robot.tension_mid(c);
    tail.push_back(t0 + dt * j, s, winch_lengths(robot, s.platform), t);
  }
  return tail;
}

Rollout rollout(const Policy& policy, const Scenario& scenario, const EnvConfig& env_config,
                bool threaded, std::uint64_t seed, const Deadline& deadline,
                double handover_clearance) {
  EnvConfig config = env_config;
  configure_for(policy, config);
  config.guided = false;  // the agents compute their guides themselves (the team)
  MultiAgentEnv env(scenario.robot, config);
  if (const std::string why = team_mismatch(policy, env); !why.empty()) throw InputError(why);
  DecentralizedTeam team(policy, threaded, scenario.robot);
  Rollout r;
  r.trajectory = Trajectory::for_robot(scenario.robot);
  std::vector<Eigen::VectorXf> obs = env.reset(scenario, seed);
  auto record = [&](const std::vector<double>& tensions) {
    r.trajectory.push_back(env.time(), env.configuration(), env.winch_lengths(), tensions);
  };
  record(env.tensions());
  CableMonitor cables(scenario.robot);
  for (int step = 0;; ++step) {
    if (deadline.passed()) {  // no step begun after it
      r.out_of_time = true;
      break;
    }
    const bool near = handover_clearance >= 0.0 &&
                      (env.configuration().platform - scenario.target).norm() < kHandoverNearRadius;
    if (handover_clearance >= 0.0 && step % (near ? kHandoverNearPeriod : kHandoverPeriod) == 0) {
      if (std::optional<Trajectory> tail = straight_handover(
              scenario, env.configuration(), env.time(), near ? 0.0 : handover_clearance)) {
        for (int k = 0; k < tail->size(); ++k) {
          std::vector<double> winch, tensions;
          for (const auto& l : tail->winch_lengths) winch.push_back(l[k]);
          for (const auto& t : tail->tensions) tensions.push_back(t[k]);
          r.trajectory.push_back(tail->t[k], tail->configuration(k), winch, tensions);
        }
        r.handed_over = true;
        r.handover_time_s = env.time();
        break;
      }
    }
    const std::vector<Eigen::VectorXf> actions = team.act(obs);
    EnvStep st = env.step(actions);
    record(st.info.tensions);
    cables.add(st.info.cables);
    r.last = st.info;
    obs = std::move(st.observations);
    if (st.terminated[0] || st.truncated[0]) {
      r.terminated = st.terminated[0];
      r.truncated = st.truncated[0];
      break;
    }
  }
  r.latencies = team.latencies();
  r.cables = cables.report();
  r.overload = cables.overload();
  return r;
}

Rollout planning_rollout(const Policy& policy, const Scenario& scenario, std::uint64_t seed,
                         double obstacle_inflation, double obstacle_inflation_top,
                         const Deadline& deadline, double handover_clearance) {
  EnvConfig env;
  env.backend = EnvBackend::kQuasiStatic;
  env.time_limit = kTimeLimit;
  env.obstacle_inflation = obstacle_inflation;
  env.obstacle_inflation_top = obstacle_inflation_top;
  env.end_on_overload = false;
  Scenario coarse = scenario;
  coarse.robot.control_period *= kPlanningControlStride;
  return rollout(policy, coarse, env, false, seed, deadline, handover_clearance);
}

}  // namespace ctap::rl
