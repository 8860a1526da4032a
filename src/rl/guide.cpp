#include "ctap/rl/guide.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <Eigen/Geometry>

#include "ctap/model/geometry.hpp"
#include "ctap/model/scenario.hpp"
#include "ctap/rl/env.hpp"
#include "ctap/rl/policy.hpp"

namespace ctap {

nlohmann::json GuideConfig::to_json() const {
  return {{"speed", speed},
          {"slow_radius", slow_radius},
          {"influence", influence},
          {"least_influence", least_influence},
          {"push", push},
          {"taut_gain", taut_gain},
          {"aerial_tension", aerial_tension},
          {"ground_tension", ground_tension},
          {"tension_gain", tension_gain},
          {"min_speed", min_speed},
          {"fade_radius", fade_radius},
          {"min_fade", min_fade},
          {"over_height", over_height},
          {"repel", repel},
          {"aerial_repel", aerial_repel},
          {"residual_scale", residual_scale}};
}

GuideConfig GuideConfig::from_json(const nlohmann::json& j, const std::string& source) {
  if (!j.is_object()) throw InputError(source + ": guide: expected an object");
  GuideConfig g;
  auto number = [&](const char* key, double& out, double lo, double hi) {
    if (!j.contains(key)) return;
    const nlohmann::json& v = j.at(key);
    if (!v.is_number() || v.get<double>() < lo || v.get<double>() > hi)
      throw InputError(source + ": guide." + key + ": expected a number in [" + std::to_string(lo) +
                       ", " + std::to_string(hi) + "]");
    out = v.get<double>();
  };
  const nlohmann::json known = GuideConfig{}.to_json();
  for (const auto& [key, value] : j.items())
    if (!known.contains(key)) throw InputError(source + ": guide." + key + ": unknown key");
  number("speed", g.speed, 0.0, 10.0);
  number("slow_radius", g.slow_radius, 1e-3, 10.0);
  number("influence", g.influence, 1e-3, 10.0);
  number("least_influence", g.least_influence, 1e-3, 10.0);
  number("push", g.push, 0.0, 10.0);
  number("taut_gain", g.taut_gain, 0.0, 100.0);
  number("aerial_tension", g.aerial_tension, 0.0, 2.0);
  number("ground_tension", g.ground_tension, 0.0, 2.0);
  number("tension_gain", g.tension_gain, 0.0, 10.0);
  number("residual_scale", g.residual_scale, 0.0, 2.0);
  number("min_speed", g.min_speed, 0.0, 1.0);
  number("fade_radius", g.fade_radius, 1e-3, 10.0);
  number("min_fade", g.min_fade, 0.0, 1.0);
  number("over_height", g.over_height, -10.0, 10.0);
  number("repel", g.repel, 0.0, 10.0);
  number("aerial_repel", g.aerial_repel, 0.0, 10.0);
  return g;
}

namespace {

// What a guide needs of an observation, back in metres (env.hpp's observation layout).
struct Seen {
  Vec3 platform, target;
  std::vector<Vec3> aerial;
  std::vector<Aabb> boxes;
  std::vector<bool> box_moving;  // seen with a velocity
  std::vector<double> tension;   // fraction of each cable's rating
};

Seen parse(const RobotParams& r, const ObservationLayout& layout, const Eigen::VectorXf& o) {
  if (layout.version < 2)
    throw std::invalid_argument("guide_action: observation layout 1 shows too little");
  if (o.size() != observation_size_for(r, layout))
    throw std::invalid_argument("guide_action: observation of another size");
  const int na = r.n_aerial(), ng = r.n_ground(), nc = r.n_cables();
  auto vec = [&](int k, double scale) {
    return Vec3(scale * o[k], scale * o[k + 1], scale * o[k + 2]);
  };
  Seen s;
  int k = 0;
  s.platform = vec(k, 2.5);
  k += 6;
  for (int i = 0; i < na; ++i, k += 6) s.aerial.push_back(vec(k, 2.5));
  k += 2 * ng;
  const int slot = layout.version == 2 ? 10 : 10 + nc;
  for (int b = 0; b < layout.obstacles; ++b, k += slot) {
    if (o[k] < 0.5f) continue;  // empty slot
    const Vec3 bottom = s.platform + vec(k + 1, 2.5), size = vec(k + 4, 1.0);
    const Vec3 half(0.5 * size.x(), 0.5 * size.y(), 0.0);
    s.boxes.push_back({bottom - half, bottom + half + Vec3(0, 0, size.z())});
    s.box_moving.push_back(vec(k + 7, r.max_speed_aerial).squaredNorm() > 0.0);
  }
  s.target = vec(k, 2.5);
  k += 6 + 3 * na + ng;
  for (int c = 0; c < nc; ++c) s.tension.push_back(o[k + c]);
  return s;
}

}  // namespace

Eigen::VectorXf guide_action(const RobotParams& r, const ObservationLayout& layout,
                             const GuideConfig& g, const Eigen::VectorXf& observation, int agent) {
  const Seen s = parse(r, layout, observation);
  const int na = r.n_aerial(), ng = r.n_ground();
  const Vec3& p = s.platform;
  const Vec3 up = Vec3::UnitZ();

  // the push away from a box on a body's point x of radius `radius`, starting at the influence's
  // clearance, or nearer where the body is nearer the box at the target (`at_target`: its
  // clearance there; a winch cable's), so that no push holds the platform off a target that
  // leaves the cable less room
  auto push = [&](const Vec3& x, const Aabb& box, double radius,
                  double at_target = kNoClearance) -> Vec3 {
    const Vec3 d = x - x.cwiseMax(box.lo).cwiseMin(box.hi);
    const double n = d.norm(), clear = n - radius;
    const double start = std::min(g.influence, std::max(at_target, g.least_influence));
    if (clear >= start) return Vec3::Zero();
    const double w = std::min(2.0, (start - clear) / start);
    return g.push * w * w * (n > 1e-9 ? Vec3(d / n) : up);
  };
  Vec3 push_platform = Vec3::Zero();
  std::vector<Vec3> push_aerial(na, Vec3::Zero());
  const Aabb* blocking = nullptr;  // the box pushing the platform hardest
  double strongest = 0.0;
  for (size_t b = 0; b < s.boxes.size(); ++b) {
    const Aabb& box = s.boxes[b];
    const bool moving = s.box_moving[b];
    Vec3 on_platform = push(p, box, r.planning.platform);
    for (int i = 0; i < na; ++i) {
      if (i == agent) push_aerial[i] += push(s.aerial[i], box, r.planning.uav);  // its own only
      double t = 0.0;
      segment_box_distance(p, s.aerial[i], box, &t);
      const Vec3 f = push(p + t * (s.aerial[i] - p), box, r.planning.cable);
      on_platform += (1.0 - t) * f;
      push_aerial[i] += t * f;
    }
    for (int j = 0; j < ng; ++j) {
      // a ground cable's point at t (0 at the anchor) moves by t times the platform's motion
      const Vec3& anchor = r.ground_anchors[j];
      double t = 0.0;
      const double clear = segment_box_distance(anchor, p, box, &t) - r.planning.cable;
      if (clear >= g.influence) continue;  // no push, however near the target leaves it
      // (a moving box may yet come nearer the target: its push starts at the influence)
      const double at_target =
          moving ? kNoClearance : segment_box_distance(anchor, s.target, box) - r.planning.cable;
      on_platform +=
          push(anchor + t * (p - anchor), box, r.planning.cable, at_target) / std::max(t, 0.33);
    }
    push_platform += on_platform;
    if (on_platform.norm() > strongest) {
      strongest = on_platform.norm();
      blocking = &box;
    }
  }

  // the platform's intent: toward the target, slid along what pushes back, then pushed
  const Vec3 e = s.target - p;
  const double dist = e.norm();
  Vec3 u = dist > 1e-9
               ? Vec3(g.speed * std::clamp(dist / g.slow_radius, g.min_speed, 1.0) * e / dist)
               : Vec3::Zero();
  // the target is clear: near it the boxes push less (else the push holds the platform off it)
  const double fade = std::clamp(dist / g.fade_radius, g.min_fade, 1.0);
  push_platform *= fade;
  for (Vec3& f : push_aerial) f *= fade;
  const double pushed = push_platform.norm();
  if (pushed > 1e-9) {
    const Vec3 n = push_platform / pushed;
    const double into = u.dot(n);
    if (into < 0.0) {
      const double share = std::min(1.0, pushed / (0.25 * g.push));
      const double before = u.norm();
      u -= share * into * n;
      // head-on: go over the box when its top is near, else around it by its nearer edge (the
      // side of its centre the platform is on; the target's side when in line)
      const double left = before > 1e-9 ? 1.0 - u.norm() / before : 0.0;
      Vec3 escape = up - up.dot(n) * n;
      if (blocking && blocking->hi.z() > p.z() + g.over_height) {
        const Vec3 side = up.cross(n), centre = 0.5 * (blocking->lo + blocking->hi);
        double where = side.dot(p - centre);
        if (std::abs(where) < 0.05) where = side.dot(s.target - centre);
        escape = where < 0.0 ? Vec3(-side) : side;
      }
      if (escape.norm() > 1e-9) u += share * left * g.speed * escape.normalized();
    }
    u += g.repel * push_platform;
  }
  if (u.norm() > g.speed) u *= g.speed / u.norm();

  Eigen::VectorXf action;
  if (agent < na) {
    const int i = agent;
    const Vec3 rel = s.aerial[i] - p;
    Vec3 dir = rel.norm() > 1e-9 ? Vec3(rel.normalized()) : up;
    if (dir.z() < 0.3) dir = (dir + (0.3 - dir.z()) * up).normalized();  // stay above
    const double L = r.aerial_cable_lengths[i];
    Vec3 v = u + g.taut_gain * (p + L * dir - s.aerial[i]);
    if (const double pushed_uav = push_aerial[i].norm(); pushed_uav > 1e-9) {
      // as the platform: no motion into the box, plus a share of the push
      const Vec3 n = push_aerial[i] / pushed_uav;
      const double into = v.dot(n);
      if (into < 0.0) v -= std::min(1.0, pushed_uav / (0.25 * g.push)) * into * n;
      v += g.aerial_repel * push_aerial[i];
    }
    v -= g.tension_gain * std::max(0.0, s.tension[i] - g.aerial_tension) * dir;
    const double spacing = r.min_uav_distance + 0.15;
    for (int l = 0; l < na; ++l) {
      const Vec3 d = s.aerial[i] - s.aerial[l];
      if (l != i && d.norm() < spacing && d.norm() > 1e-9)
        v += 0.5 * (spacing - d.norm()) * d.normalized();
    }
    v.z() += 0.5 * std::max(0.0, r.min_height_uav + 0.1 - s.aerial[i].z());
    action = (v / r.max_speed_aerial).cwiseMax(-1.0).cwiseMin(1.0).cast<float>();
  } else {
    action.resize(ng);
    for (int j = 0; j < ng; ++j) {
      const Vec3 out = p - r.ground_anchors[j];
      double rate = out.norm() > 1e-9 ? out.normalized().dot(u) : 0.0;
      rate += g.tension_gain * (s.tension[na + j] - g.ground_tension);
      action[j] = static_cast<float>(std::clamp(rate / r.max_rate_winch, -1.0, 1.0));
    }
  }
  return action;
}

Eigen::VectorXf residual_action(const RobotParams& robot, const ObservationLayout& layout,
                                const GuideConfig& config, const Eigen::VectorXf& observation,
                                int agent, const Eigen::VectorXf& residual) {
  const Eigen::VectorXf base = guide_action(robot, layout, config, observation, agent);
  if (residual.size() != base.size())
    throw std::invalid_argument("residual_action: an action of another size");
  return (base +
          static_cast<float>(config.residual_scale) * residual.cwiseMax(-1.0f).cwiseMin(1.0f))
      .cwiseMax(-1.0f)
      .cwiseMin(1.0f);
}

rl::Policy guide_policy(const RobotParams& robot, const GuideConfig& config) {
  const ObservationLayout layout;
  const int obs = observation_size_for(robot, layout);
  rl::Policy p;
  auto add = [&](const std::string& name, int actions) {
    rl::Mlp zero;  // one layer, all zero: tanh(0) = 0, no correction
    zero.weights.push_back(Eigen::MatrixXf::Zero(actions, obs));
    zero.biases.push_back(Eigen::VectorXf::Zero(actions));
    p.agents.push_back(name);
    p.actors.push_back(std::move(zero));
  };
  for (int i = 0; i < robot.n_aerial(); ++i) add("aerial_" + std::to_string(i), 3);
  if (robot.n_ground() > 0) add("ground", robot.n_ground());
  p.header["observation"] = layout.to_json();
  p.header["guide"] = config.to_json();
  p.header["n_aerial"] = robot.n_aerial();
  p.header["n_ground"] = robot.n_ground();
  p.header["robot"] = to_json(robot);
  p.header["training"] = {{"guide_only", true}};
  return p;
}

}  // namespace ctap
