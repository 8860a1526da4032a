#include "ctap/rl/env.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <thread>

#include "ctap/model/random.hpp"
#include "ctap/model/statics.hpp"

namespace ctap {

nlohmann::json ObservationLayout::to_json() const {
  return {{"version", version}, {"obstacles", obstacles}};
}

ObservationLayout ObservationLayout::from_json(const nlohmann::json* j, const std::string& source) {
  ObservationLayout l;
  if (!j) return {1, 1};
  auto integer = [&](const char* key, int lo, int hi) {
    const nlohmann::json* v = j->is_object() && j->contains(key) ? &j->at(key) : nullptr;
    if (!v || !v->is_number_integer() || v->get<std::int64_t>() < lo || v->get<std::int64_t>() > hi)
      throw InputError(source + ": observation." + key + ": expected an integer in [" +
                       std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return v->get<int>();
  };
  l.version = integer("version", 1, 3);
  l.obstacles = integer("obstacles", 1, 64);
  if (l.version == 1 && l.obstacles != 1)
    throw InputError(source + ": observation.obstacles: version 1 observes 1 obstacle");
  return l;
}

int observation_size_for(const RobotParams& r, const ObservationLayout& layout) {
  const int slot = layout.version == 2 ? 10 : 10 + r.n_cables();
  const int obstacles = layout.version == 1 ? 9 : slot * layout.obstacles;
  const int tensions = layout.version == 1 ? 0 : r.n_cables();
  return 6 + 6 * r.n_aerial() + 2 * r.n_ground() + obstacles + 6 + 3 * r.n_aerial() + r.n_ground() +
         tensions;
}

MultiAgentEnv::MultiAgentEnv(const RobotParams& robot, EnvConfig config)
    : config_(std::move(config)), robot_(robot), rng_(std::make_unique<Rng>(1)) {
  for (int i = 0; i < robot.n_aerial(); ++i) agents_.push_back("aerial_" + std::to_string(i));
  if (robot.n_ground() > 0) agents_.push_back("ground");  // one agent for all the winches
}

MultiAgentEnv::~MultiAgentEnv() = default;
MultiAgentEnv::MultiAgentEnv(MultiAgentEnv&&) noexcept = default;
MultiAgentEnv& MultiAgentEnv::operator=(MultiAgentEnv&&) noexcept = default;

int MultiAgentEnv::observation_size() const {
  return observation_size_for(robot_, config_.observation);
}

int MultiAgentEnv::action_size(int agent) const {
  return agent < robot_.n_aerial() ? 3 : robot_.n_ground();
}

std::vector<Eigen::VectorXf> MultiAgentEnv::reset(const Scenario& scenario, std::uint64_t seed) {
  if (scenario.robot.n_aerial() != robot_.n_aerial() ||
      scenario.robot.n_ground() != robot_.n_ground())
    throw std::invalid_argument(
        "MultiAgentEnv::reset: the scenario's robot has other actuator "
        "counts than the environment's");
  scenario_ = scenario;
  robot_ = scenario.robot;
  *rng_ = Rng(seed);
  time_ = 0.0;
  done_ = false;
  aerial_ = scenario.start_aerial;
  aerial_velocity_.assign(robot_.n_aerial(), Vec3::Zero());
  winch_rate_.assign(robot_.n_ground(), 0.0);
  platform_velocity_.setZero();
  if (config_.backend == EnvBackend::kMuJoCo) {
    sim_ = std::make_unique<Simulator>(scenario, config_.sim);
    const SimState& st = sim_->state();
    platform_ = st.platform;
    tensions_ = st.tensions;
    winch_ = st.winch_lengths;
    winch_cmd_ = st.winch_commands;
    winch_ff_ = sim_->winch_feedforward();
  } else {
    // as the simulator: the winches start at the start's tension distribution
    winch_cmd_ = ctap::winch_lengths(robot_, scenario.start);
    winch_ff_ = start_winch_feedforward(robot_, scenario.start, scenario.start_aerial);
    const WinchStatics ws = winch_statics(robot_, aerial_, winch_cmd_, winch_ff_, scenario.start);
    platform_ = ws.platform;
    winch_ = ws.winch_lengths;
    tensions_.assign(ws.tensions.data(), ws.tensions.data() + ws.tensions.size());
  }
  distance_ = (platform_ - scenario.target).norm();
  route_arc_.assign(config_.route.size(), 0.0);
  for (size_t q = 1; q < config_.route.size(); ++q)
    route_arc_[q] = route_arc_[q - 1] + (config_.route[q] - config_.route[q - 1]).norm();
  route_progress_ = 0.0;
  update_goal();
  std::vector<Eigen::VectorXf> obs;
  rank_obstacles();
  for (int a = 0; a < num_agents(); ++a) obs.push_back(observe(rng_.get()));
  seen_ = obs;
  return obs;
}

void MultiAgentEnv::update_goal() {
  const std::vector<Vec3>& route = config_.route;
  goal_ = scenario_.target;
  if (route.size() < 2) return;
  const double total = route_arc_.back();
  // the nearest point of the route within two lookaheads beyond the progress so far
  const double window = route_progress_ + 2.0 * config_.route_lookahead;
  double best = std::numeric_limits<double>::infinity(), at = route_progress_;
  for (size_t q = 0; q + 1 < route.size() && route_arc_[q] <= window; ++q) {
    if (route_arc_[q + 1] < route_progress_) continue;
    const Vec3 d = route[q + 1] - route[q];
    const double len2 = d.squaredNorm();
    const double u = len2 > 0.0 ? std::clamp((platform_ - route[q]).dot(d) / len2, 0.0, 1.0) : 0.0;
    const double dist = (route[q] + u * d - platform_).norm();
    if (dist < best) {
      best = dist;
      at = route_arc_[q] + u * (route_arc_[q + 1] - route_arc_[q]);
    }
  }
  route_progress_ = std::max(route_progress_, at);
  const double ahead = route_progress_ + config_.route_lookahead;
  if (ahead >= total) return;
  const size_t q =
      std::upper_bound(route_arc_.begin(), route_arc_.end(), ahead) - route_arc_.begin();
  const double span = route_arc_[q] - route_arc_[q - 1];
  const double u = span > 0.0 ? (ahead - route_arc_[q - 1]) / span : 0.0;
  goal_ = route[q - 1] + u * (route[q] - route[q - 1]);
}

Vec3 MultiAgentEnv::obstacle_shift(size_t b) const {
  return scenario_.obstacle_velocity * time_ + scenario_.obstacles[b].motion().offset(time_);
}

void MultiAgentEnv::rank_obstacles() {
  // the nearest boxes, nearest first (ties by index: deterministic): to the platform; in version
  // 3 to the platform or any cable, with each cable's clearance to each box (minus the side
  // inflation)
  nearest_.clear();
  nearest_clearance_.clear();
  if (config_.observation.version < 2) return;
  const RobotParams& r = robot_;
  const bool cables = config_.observation.version >= 3;
  const int nc = cables ? r.n_cables() : 0;
  std::vector<double> clearance(scenario_.obstacles.size() * nc);
  std::vector<std::pair<double, int>> near;
  for (size_t b = 0; b < scenario_.obstacles.size(); ++b) {
    const Obstacle& box = scenario_.obstacles[b];
    const Vec3 shift = obstacle_shift(b);
    double d = box.distance(platform_ - shift);
    for (int c = 0; c < nc; ++c) {
      const Vec3 end = c < r.n_aerial() ? aerial_[c] : r.ground_anchors[c - r.n_aerial()];
      clearance[b * nc + c] =
          box.distance(end - shift, platform_ - shift) - config_.obstacle_inflation;
      d = std::min(d, clearance[b * nc + c]);
    }
    near.emplace_back(d, static_cast<int>(b));
  }
  const size_t slots = std::min(static_cast<size_t>(config_.observation.obstacles), near.size());
  std::partial_sort(near.begin(), near.begin() + slots, near.end());
  for (size_t slot = 0; slot < slots; ++slot) {
    nearest_.push_back(near[slot].second);
    for (int c = 0; c < nc; ++c)
      nearest_clearance_.push_back(clearance[near[slot].second * nc + c]);
  }
}

Eigen::VectorXf MultiAgentEnv::observe(Rng* noise) const {
  const RobotParams& r = robot_;
  Eigen::VectorXf o(observation_size());
  int k = 0;
  const double sigma = noise ? config_.observation_noise : 0.0;
  auto put_pos = [&](const Vec3& v, double scale) {
    for (int c = 0; c < 3; ++c)
      o[k++] = static_cast<float>((v[c] + (sigma > 0 ? sigma * noise->normal() : 0.0)) / scale);
  };
  auto put = [&](const Vec3& v, double scale) {
    for (int c = 0; c < 3; ++c) o[k++] = static_cast<float>(v[c] / scale);
  };
  const double va = r.max_speed_aerial, vl = r.max_rate_winch;
  put_pos(platform_, 2.5);
  put(platform_velocity_, va);
  for (int i = 0; i < r.n_aerial(); ++i) {
    put_pos(aerial_[i], 2.5);
    put(aerial_velocity_[i], va);
  }
  for (int j = 0; j < r.n_ground(); ++j) {
    o[k++] = static_cast<float>(winch_[j] / 3.0);
    o[k++] = static_cast<float>(winch_rate_[j] / vl);
  }
  const double m = config_.obstacle_inflation;
  const Vec3 grow(2 * m, 2 * m, config_.obstacle_inflation_top);
  if (config_.observation.version == 1) {
    if (!scenario_.obstacles.empty()) {
      const Obstacle& o0 = scenario_.obstacles[0];
      put_pos(o0.bottom_center() + obstacle_shift(0), 2.5);
      put(o0.size() + grow, 1.0);
      put(scenario_.obstacle_velocity_at(0, time_), va);
    } else {
      for (int c = 0; c < 9; ++c) o[k++] = 0.0f;
    }
  } else {
    // the boxes ranked once per step (rank_obstacles), the same for every agent
    const bool cables = config_.observation.version >= 3;
    const int nc = cables ? r.n_cables() : 0;
    for (size_t slot = 0; slot < static_cast<size_t>(config_.observation.obstacles); ++slot) {
      if (slot >= nearest_.size()) {
        for (int c = 0; c < 10; ++c) o[k++] = 0.0f;
        for (int c = 0; c < nc; ++c) o[k++] = 1.0f;  // no box: far
        continue;
      }
      const Obstacle& box = scenario_.obstacles[nearest_[slot]];
      o[k++] = 1.0f;
      put_pos(box.bottom_center() + obstacle_shift(nearest_[slot]) - platform_, 2.5);
      put(box.size() + grow, 1.0);
      put(scenario_.obstacle_velocity_at(nearest_[slot], time_), va);
      for (int c = 0; c < nc; ++c)
        o[k++] = static_cast<float>(std::clamp(nearest_clearance_[slot * nc + c], -1.0, 1.0));
    }
  }
  put(goal_, 2.5);
  put(goal_ - platform_, 2.5);
  // derived from the above, given explicitly: each cable's direction and each winch's slack
  for (int i = 0; i < r.n_aerial(); ++i) put(aerial_[i] - platform_, r.aerial_cable_lengths[i]);
  for (int j = 0; j < r.n_ground(); ++j)
    o[k++] = static_cast<float>(
        std::clamp((winch_[j] - (r.ground_anchors[j] - platform_).norm()) / 0.1, -1.0, 1.0));
  if (config_.observation.version >= 2)
    for (int c = 0; c < r.n_cables(); ++c)
      o[k++] = static_cast<float>(std::min(2.0, tensions_[c] / r.tension_max(c)));
  return o;
}

Eigen::VectorXf MultiAgentEnv::state() const {
  return observe(nullptr);
}

EnvStep MultiAgentEnv::step(const std::vector<Eigen::VectorXf>& actions) {
  if (done_) throw std::logic_error("MultiAgentEnv::step after the episode ended; call reset()");
  const RobotParams& r = robot_;
  const int na = r.n_aerial(), ng = r.n_ground();
  const double dt = r.control_period;
  std::vector<Vec3> v(na);
  std::vector<double> rate(ng);
  std::vector<Eigen::VectorXf> guided;
  if (config_.guided) {
    // guide + scale x residual, each agent from its own observation
    for (int a = 0; a < num_agents(); ++a)
      guided.push_back(
          residual_action(r, config_.observation, config_.guide, seen_[a], a, actions.at(a)));
  }
  const std::vector<Eigen::VectorXf>& act = config_.guided ? guided : actions;
  for (int i = 0; i < na; ++i) {
    const Eigen::VectorXf& a = act.at(i);
    v[i] =
        r.max_speed_aerial * Vec3(std::clamp<double>(a[0], -1, 1), std::clamp<double>(a[1], -1, 1),
                                  std::clamp<double>(a[2], -1, 1));
    if (v[i].norm() > r.max_speed_aerial) v[i] *= r.max_speed_aerial / v[i].norm();
  }
  for (int j = 0; j < ng; ++j)
    rate[j] = r.max_rate_winch * std::clamp<double>(act.at(na)[j], -1, 1);
  const bool failed = time_ >= config_.sim.failure_time;
  for (int i = 0; i < na; ++i)
    if (failed && config_.sim.failed_actuator == i) v[i].setZero();
  for (int j = 0; j < ng; ++j)
    if (failed && config_.sim.failed_actuator == na + j) rate[j] = 0.0;

  EnvInfo info;
  info.winch_give_way.assign(ng, 0.0);
  const Vec3 p_old = platform_;
  if (sim_) {
    std::vector<double> expected = winch_cmd_;  // where the commands go unless a winch gives way
    for (int j = 0; j < ng; ++j) expected[j] = std::max(0.0, expected[j] + dt * rate[j]);
    sim_->step(v, rate, dt);
    const SimState& st = sim_->state();
    platform_ = st.platform;
    platform_velocity_ = st.platform_velocity;
    aerial_ = st.aerial;
    aerial_velocity_ = st.aerial_velocity;
    for (int j = 0; j < ng; ++j) winch_rate_[j] = (st.winch_lengths[j] - winch_[j]) / dt;
    winch_ = st.winch_lengths;
    winch_cmd_ = st.winch_commands;
    for (int j = 0; j < ng; ++j) {
      info.winch_give_way[j] = std::abs(winch_cmd_[j] - expected[j]);
      info.broken = info.broken || winch_cmd_[j] > expected[j] + 1e-9;
    }
    tensions_ = st.period.mean;
    info.cables = st.period;
  } else {
    // the commanded actuator states, then where the platform rests under the winch law; a winch
    // at a tension bound gives way (its command follows the cable)
    for (int i = 0; i < na; ++i) {
      aerial_[i] =
          (aerial_[i] + dt * v[i]).cwiseMax(r.uav_workspace.lo).cwiseMin(r.uav_workspace.hi);
      aerial_velocity_[i] = v[i];
    }
    for (int j = 0; j < ng; ++j) winch_cmd_[j] = std::max(0.05, winch_cmd_[j] + dt * rate[j]);
    const WinchStatics ws = winch_statics(r, aerial_, winch_cmd_, winch_ff_, platform_);
    platform_ = ws.platform;
    for (int j = 0; j < ng; ++j) {
      winch_rate_[j] = (ws.winch_lengths[j] - winch_[j]) / dt;
      winch_[j] = ws.winch_lengths[j];
      const double given = winch_give_way(r, winch_[j], winch_cmd_[j], winch_ff_[j]);
      info.broken = info.broken || given > winch_cmd_[j];  // paid out at its rating
      info.winch_give_way[j] = std::abs(given - winch_cmd_[j]);
      winch_cmd_[j] = given;
    }
    for (int k = 0; k < r.n_cables(); ++k) tensions_[k] = ws.tensions[k];
    platform_velocity_ = (platform_ - p_old) / dt;
    CablePeriod& c = info.cables;
    c.end_time = time_ + dt;
    c.duration = dt;
    c.mean = c.peak = tensions_;
    for (double t : tensions_) c.slack_fraction.push_back(t < 0.5 * r.tension_min ? 1.0 : 0.0);
  }
  time_ += dt;

  const auto obstacles = obstacles_at(scenario_.obstacles, scenario_.obstacle_velocity, time_);
  const Configuration q{platform_, aerial_};
  info.clearance = clearance(r, obstacles, q, r.physical);
  info.collided = info.clearance.value < config_.reward.collision_margin;
  info.tensions = tensions_;
  info.out_of_bounds = !r.workspace.contains(platform_);
  const double d = (platform_ - scenario_.target).norm();
  info.distance = d;
  info.reached = d <= r.reach_tolerance;
  for (int k = 0; k < r.n_cables(); ++k)
    info.overloaded = info.overloaded || tensions_[k] > r.overload_limit(k);

  // rewards per agent, three groups
  const RewardConfig& w = config_.reward;
  EnvStep out;
  const int n = num_agents();
  out.reward_groups.assign(n, {0.0f, 0.0f, 0.0f});
  const double progress = distance_ - d;
  distance_ = d;
  // clearance shaping within a margin beyond the planning radius, per body
  auto shaping = [&](double dist, double planning_radius) {
    const double c = dist - planning_radius;
    return c < w.shaping_margin ? (w.shaping_margin - c) / w.shaping_margin : 0.0;
  };
  double shape_platform = 0.0;
  std::vector<double> shape_uav(na, 0.0), shape_ground(ng, 0.0);
  for (const Obstacle& o : obstacles) {
    shape_platform += shaping(o.distance(platform_), r.planning.platform);
    for (int i = 0; i < na; ++i)
      shape_uav[i] += shaping(o.distance(aerial_[i]), r.planning.uav) +
                      shaping(o.distance(aerial_[i], platform_), r.planning.cable);
    for (int j = 0; j < ng; ++j)
      shape_ground[j] += shaping(o.distance(r.ground_anchors[j], platform_), r.planning.cable);
  }
  auto tension_excess = [&](int k) {
    const double t = tensions_[k];
    // a slack cable reads 0: counted as slack, not as a tension violation
    if (t <= 1e-9) return 0.0;
    // relative to the rating and capped: an over-stretched cable in MuJoCo reads thousands of N
    const double excess = std::max(0.0, r.tension_min - t) + std::max(0.0, t - r.tension_max(k));
    return std::min(1.0, excess / r.tension_max(k));
  };
  // rising from near_rating x the rating to 1 at the judge's overload limit
  auto tension_near = [&](int k) {
    const double from = w.near_rating * r.tension_max(k), to = r.overload_limit(k);
    return std::clamp((tensions_[k] - from) / std::max(1e-9, to - from), 0.0, 1.0);
  };
  for (int a = 0; a < n; ++a) {
    std::array<float, 3>& g = out.reward_groups[a];
    if (w.goal) {
      double goal = w.progress * progress - w.step_cost;
      if (info.reached) goal += w.reach_bonus;
      g[0] = static_cast<float>(goal);
    }
    if (w.collision) {
      double col = -w.shaping * shape_platform;
      if (a < na)
        col -= w.shaping * shape_uav[a];
      else
        for (double s : shape_ground) col -= w.shaping * s;
      if (info.collided) col -= w.collision_penalty;
      g[1] = static_cast<float>(col);
    }
    if (w.coordination) {
      double coord = 0.0;
      const double eps = 0.005;
      if (a < na) {
        const double slack = r.aerial_cable_lengths[a] - (aerial_[a] - platform_).norm() - eps;
        coord -= w.slack * std::max(0.0, slack) + w.tension * tension_excess(a) +
                 w.tension_near * tension_near(a);
        for (int l = 0; l < na; ++l)
          if (l != a)
            coord -=
                w.separation * std::max(0.0, r.min_uav_distance - (aerial_[a] - aerial_[l]).norm());
        coord -= w.separation * std::max(0.0, r.min_height_uav - aerial_[a].z());
      } else {
        // a winch cable cannot go slack (the winch reels in at its pretension): what the
        // ground agent's command missed by is how far the winch had to give way
        for (int j = 0; j < ng; ++j)
          coord -= w.slack * info.winch_give_way[j] + w.tension * tension_excess(na + j) +
                   w.tension_near * tension_near(na + j);
      }
      if (info.broken) coord -= w.blocked_penalty;
      if (info.out_of_bounds) coord -= w.broken_penalty;
      if (info.overloaded && config_.end_on_overload) coord -= w.overload_penalty;
      g[2] = static_cast<float>(coord);
    }
    out.rewards.push_back(g[0] + g[1] + g[2]);
  }
  const bool overload_ends = info.overloaded && config_.end_on_overload;
  const bool terminated = info.reached || info.collided || info.out_of_bounds || overload_ends;
  const bool truncated = !terminated && time_ >= config_.time_limit - 1e-9;
  done_ = terminated || truncated;
  out.terminated.assign(n, terminated);
  out.truncated.assign(n, truncated);
  update_goal();
  rank_obstacles();
  for (int a = 0; a < n; ++a) out.observations.push_back(observe(rng_.get()));
  seen_ = out.observations;
  out.info = std::move(info);
  return out;
}

}  // namespace ctap

namespace ctap {

VectorEnv::VectorEnv(const RobotParams& robot, int count, EnvConfig config,
                     ScenarioSource next_scenario, int threads)
    : next_(std::move(next_scenario)), episodes_(count, 0), threads_(std::max(1, threads)) {
  for (int k = 0; k < count; ++k) {
    envs_.emplace_back(robot, config);
    obs_.push_back(envs_[k].reset(next_(k, 0), Rng::derive(k, 0)));
  }
}

std::vector<EnvStep> VectorEnv::step(const std::vector<std::vector<Eigen::VectorXf>>& actions) {
  std::vector<EnvStep> out(envs_.size());
  auto work = [&](int first, int stride) {
    for (int k = first; k < size(); k += stride) {
      out[k] = envs_[k].step(actions.at(k));
      if (out[k].terminated[0] || out[k].truncated[0]) {
        ++episodes_[k];
        obs_[k] = envs_[k].reset(next_(k, episodes_[k]), Rng::derive(k, episodes_[k]));
      } else {
        obs_[k] = out[k].observations;
      }
    }
  };
  if (threads_ == 1) {
    work(0, 1);
  } else {
    std::vector<std::thread> pool;
    for (int t = 0; t < threads_; ++t) pool.emplace_back(work, t, threads_);
    for (auto& th : pool) th.join();
  }
  return out;
}

}  // namespace ctap
