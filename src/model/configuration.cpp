#include "ctap/model/configuration.hpp"

#include <cmath>
#include <sstream>

#include "ctap/model/random.hpp"

namespace ctap {

namespace {

// exact at multiples of 90 degrees, so default placements print as the numbers people write
double cos_deg(double deg) {
  const double r = std::fmod(deg, 360.0);
  if (r == 0.0) return 1.0;
  if (r == 90.0 || r == 270.0) return 0.0;
  if (r == 180.0) return -1.0;
  return std::cos(deg * M_PI / 180.0);
}
double sin_deg(double deg) {
  return cos_deg(deg - 90.0);
}

}  // namespace

std::vector<double> winch_lengths(const RobotParams& robot, const Vec3& platform) {
  std::vector<double> l;
  for (const Vec3& g : robot.ground_anchors) l.push_back((g - platform).norm());
  return l;
}

Clearance clearance(const RobotParams& robot, const std::vector<Obstacle>& obstacles,
                    const Configuration& q, const BodyRadii& radii) {
  Clearance c;
  auto consider = [&](double value, const char* kind, int index, int obstacle) {
    if (value < c.value) {
      c.value = value;
      c.body = index < 0 ? std::string(kind) : std::string(kind) + " " + std::to_string(index);
      c.obstacle = obstacle;
    }
  };
  for (int o = 0; o < static_cast<int>(obstacles.size()); ++o) {
    const Obstacle& obs = obstacles[o];
    consider(obs.distance(q.platform) - radii.platform, "platform", -1, o);
    for (int i = 0; i < robot.n_aerial(); ++i) {
      consider(obs.distance(q.aerial[i]) - radii.uav, "uav", i, o);
      consider(obs.distance(q.aerial[i], q.platform) - radii.cable, "aerial cable", i, o);
    }
    for (int j = 0; j < robot.n_ground(); ++j)
      consider(obs.distance(robot.ground_anchors[j], q.platform) - radii.cable, "ground cable", j,
               o);
  }
  return c;
}

ConfigurationCheck check_configuration(const RobotParams& robot,
                                       const std::vector<Obstacle>& obstacles,
                                       const Configuration& q, const BodyRadii& radii,
                                       double tension_fraction) {
  ConfigurationCheck r;
  r.clearance = clearance(robot, obstacles, q, radii);
  const Aabb& ws = robot.workspace;
  r.in_workspace = ws.contains(q.platform);
  r.heights_ok = q.platform.z() >= robot.min_height_platform;
  for (int i = 0; i < robot.n_aerial(); ++i) {
    r.closure_error = std::max(r.closure_error, std::abs((q.aerial[i] - q.platform).norm() -
                                                         robot.aerial_cable_lengths[i]));
    r.heights_ok = r.heights_ok && q.aerial[i].z() >= robot.min_height_uav;
    r.in_workspace = r.in_workspace && robot.uav_workspace.contains(q.aerial[i]);
    for (int k = i + 1; k < robot.n_aerial(); ++k)
      r.min_uav_distance = std::min(r.min_uav_distance, (q.aerial[i] - q.aerial[k]).norm());
  }
  r.separation_ok = r.min_uav_distance >= robot.min_uav_distance;
  r.statics = solve_tensions_within(robot, q.platform, q.aerial, tension_fraction);
  return r;
}

std::string ConfigurationCheck::reason(const RobotParams& robot, double closure_tol) const {
  std::ostringstream os;
  if (clearance.value < 0.0)
    os << clearance.body << " within its radius of obstacle " << clearance.obstacle
       << " (clearance " << clearance.value << " m); ";
  if (closure_error > closure_tol) os << "aerial cable length off by " << closure_error << " m; ";
  if (!heights_ok) os << "below minimum height; ";
  if (!in_workspace) os << "outside the workspace; ";
  if (!separation_ok)
    os << "UAVs " << min_uav_distance << " m apart (minimum " << robot.min_uav_distance << "); ";
  if (!statics.feasible) os << "no feasible tension distribution; ";
  std::string s = os.str();
  if (s.size() >= 2) s.resize(s.size() - 2);
  return s.empty() ? "ok" : s;
}

std::vector<Vec3> default_aerial_placement(const RobotParams& robot, const Vec3& platform) {
  std::vector<Vec3> a;
  const int na = robot.n_aerial();
  const double s = 0.5, c = std::sqrt(3.0) / 2.0;  // sin and cos of 30 degrees
  for (int i = 0; i < na; ++i) {
    const double phi_deg = 90.0 + 360.0 * i / na;
    a.push_back(platform + robot.aerial_cable_lengths[i] *
                               Vec3(s * cos_deg(phi_deg), s * sin_deg(phi_deg), c));
  }
  return a;
}

std::optional<Configuration> find_placement(const RobotParams& robot,
                                            const std::vector<Obstacle>& obstacles,
                                            const Vec3& platform, std::uint64_t seed, int tries) {
  Rng rng(seed);
  std::optional<Configuration> best;
  double best_slack = -1.0;
  auto consider = [&](Configuration q) {
    const ConfigurationCheck chk = check_configuration(robot, obstacles, q, robot.planning);
    if (chk.valid() && chk.statics.slack > best_slack) {
      best_slack = chk.statics.slack;
      best = std::move(q);
    }
  };
  consider({platform, default_aerial_placement(robot, platform)});
  for (int t = 0; t < tries; ++t) {
    Configuration q{platform, {}};
    for (int i = 0; i < robot.n_aerial(); ++i) {
      // directions in the upper cap, polar angle up to 75 degrees from vertical
      const double cos_theta = rng.uniform(std::cos(75.0 * M_PI / 180.0), 1.0);
      const double sin_theta = std::sqrt(1.0 - cos_theta * cos_theta);
      const double phi = rng.uniform(0.0, 2.0 * M_PI);
      q.aerial.push_back(platform + robot.aerial_cable_lengths[i] * Vec3(sin_theta * std::cos(phi),
                                                                         sin_theta * std::sin(phi),
                                                                         cos_theta));
    }
    consider(std::move(q));
  }
  return best;
}

std::string why_no_placement(const RobotParams& robot, const std::vector<Obstacle>& obstacles,
                             const Vec3& p) {
  const BodyRadii& r = robot.planning;
  std::ostringstream why;
  for (int j = 0; j < robot.n_ground(); ++j)
    for (size_t o = 0; o < obstacles.size(); ++o)
      if (obstacles[o].distance(robot.ground_anchors[j], p) < r.cable) {
        why << "ground cable " << j << " would pass within its planning radius of obstacle " << o;
        return why.str();
      }
  double lift = 0.0;
  for (int i = 0; i < robot.n_aerial(); ++i) {
    const double L = robot.aerial_cable_lengths[i];
    std::vector<const Obstacle*> near;
    for (const Obstacle& o : obstacles)
      if (o.distance(p) < L + r.uav) near.push_back(&o);
    // whether a place within `shrink` of a (every body moved no further) could be clear
    auto could_be_clear = [&](const Vec3& a, double shrink) {
      if (a.z() < robot.min_height_uav - shrink) return false;
      if ((a.array() < robot.uav_workspace.lo.array() - shrink).any() ||
          (a.array() > robot.uav_workspace.hi.array() + shrink).any())
        return false;
      for (const Obstacle* o : near) {
        if (r.uav > shrink && o->distance(a) < r.uav - shrink) return false;
        if (r.cable > shrink && o->distance(p, a) < r.cable - shrink) return false;
      }
      return true;
    };
    // the polar angle (from straight up) of the first row of a grid of directions, rows and
    // columns `step` apart from `from` on, with a place that could be clear; every direction
    // lies within `step` of a grid point (half a step along each), so no clear place is steeper
    // than that row by more than `step`. NaN: none.
    auto first_clear_row = [&](double step, double from) {
      const double shrink = L * step;
      const int columns = static_cast<int>(std::ceil(2 * M_PI / step));
      for (double theta = std::max(0.0, from); theta <= M_PI + 1e-12; theta += step)
        for (int col = 0; col < columns; ++col) {
          const double phi = col * 2 * M_PI / columns;
          const Vec3 u(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                       std::cos(theta));
          if (could_be_clear(p + L * u, shrink)) return theta;
        }
      return std::nan("");
    };
    const double coarse = M_PI / 180, fine = coarse / 4;
    const double first = first_clear_row(coarse, 0.0);
    if (std::isnan(first)) {
      why << "UAV " << i << " has no place on its cable sphere clear of the obstacles, above its "
          << "minimum height and in its workspace";
      return why.str();
    }
    // (no clear direction is more than a coarse step above the coarse row: refined from there)
    const double refined = first_clear_row(fine, first - coarse);
    const double steepest = std::isnan(refined)
                                ? std::cos(first) + coarse
                                : std::min(std::cos(refined) + fine, std::cos(first) + coarse);
    lift += robot.tension_max(i) * std::max(0.0, std::min(1.0, steepest));
  }
  double pull = 0.0;  // the winch cables' least downward pull
  for (int j = 0; j < robot.n_ground(); ++j) {
    const Vec3 w = robot.ground_anchors[j] - p;
    pull += robot.tension_min * std::max(0.0, -w.z() / w.norm());
  }
  const double weight = robot.platform_mass * robot.gravity;
  if (lift < weight + pull) {
    why << "the UAVs' cables, each at its rating and as steep as a clear place allows, lift at "
        << "most " << lift << " N, less than the platform's weight and the winch cables' least "
        << "pull (" << weight + pull << " N)";
    return why.str();
  }
  return "";
}

}  // namespace ctap
