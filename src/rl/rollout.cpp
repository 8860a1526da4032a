#include "ctap/rl/rollout.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "ctap/model/configuration.hpp"
#include "ctap/model/lower_bound.hpp"
#include "ctap/model/scenario.hpp"
#include "ctap/rl/team.hpp"

namespace ctap::rl {

namespace {

// "2 UAVs on 1 m cables + 2 winches", "4 UAVs on 0.5 m cables, no winches"
std::string describe(int n_aerial, int n_ground, const std::vector<double>& lengths) {
  std::string s = std::to_string(n_aerial) + (n_aerial == 1 ? " UAV" : " UAVs");
  if (!lengths.empty()) {
    const auto [lo, hi] = std::minmax_element(lengths.begin(), lengths.end());
    char buf[64];
    if (*hi - *lo < 1e-9)
      std::snprintf(buf, sizeof(buf), " on %g m cables", *lo);
    else
      std::snprintf(buf, sizeof(buf), " on %g-%g m cables", *lo, *hi);
    s += buf;
  }
  if (n_ground == 0) return s + ", no winches";
  return s + " + " + std::to_string(n_ground) + (n_ground == 1 ? " winch" : " winches");
}

// the team a policy was trained for, as its header says
std::string policy_team(const Policy& policy) {
  const nlohmann::json& h = policy.header;
  if (h.contains("robot") && h["robot"].contains("aerial_cable_lengths")) {
    const std::vector<double> lengths = h["robot"]["aerial_cable_lengths"];
    const int ground = h["robot"].contains("ground_anchors")
                           ? static_cast<int>(h["robot"]["ground_anchors"].size())
                           : 2;
    return describe(static_cast<int>(lengths.size()), ground, lengths);
  }
  const int aerial = h.value("n_aerial", 2), ground = h.value("n_ground", 2);
  return describe(aerial, ground, {});
}

std::string team_mismatch(const Policy& policy, const MultiAgentEnv& env,
                          const RobotParams& robot) {
  if (policy.observation_size() == env.observation_size() &&
      static_cast<int>(policy.actors.size()) == env.num_agents())
    return "";
  return "policy: trained for " + policy_team(policy) + " (" +
         std::to_string(policy.actors.size()) + " agents observing " +
         std::to_string(policy.observation_size()) + " values); this scenario's team is " +
         describe(robot.n_aerial(), robot.n_ground(), robot.aerial_cable_lengths) + " (" +
         std::to_string(env.num_agents()) + " agents observing " +
         std::to_string(env.observation_size()) +
         "); train one for it with `ctap train --robot FILE`";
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
  return team_mismatch(policy, MultiAgentEnv(robot, config), robot);
}

int team_fit(const Policy& policy, const RobotParams& robot) {
  if (!team_mismatch(policy, robot).empty()) return -1;
  if (!policy.header.contains("robot")) return 0;
  const nlohmann::json& trained = policy.header["robot"];
  const nlohmann::json here = to_json(robot);
  if (trained == here) return 2;
  for (const char* key : {"aerial_cable_lengths", "ground_anchors"})
    if (trained.value(key, nlohmann::json()) != here.value(key, nlohmann::json())) return 0;
  return 1;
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
  if (const std::string why = team_mismatch(policy, env, scenario.robot); !why.empty())
    throw InputError(why);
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
