#include "ctap/model/trajectory.hpp"

#include <algorithm>
#include <stdexcept>

namespace ctap {

Trajectory Trajectory::for_robot(const RobotParams& robot) {
  Trajectory tr;
  tr.aerial.resize(robot.n_aerial());
  tr.winch_lengths.resize(robot.n_ground());
  tr.tensions.resize(robot.n_cables());
  return tr;
}

void Trajectory::push_back(double time, const Configuration& q, const std::vector<double>& winch,
                           const std::vector<double>& cable_tensions) {
  t.push_back(time);
  platform.push_back(q.platform);
  for (size_t i = 0; i < aerial.size(); ++i) aerial[i].push_back(q.aerial.at(i));
  for (size_t j = 0; j < winch_lengths.size(); ++j) winch_lengths[j].push_back(winch.at(j));
  if (!cable_tensions.empty())
    for (size_t k = 0; k < tensions.size(); ++k) tensions[k].push_back(cable_tensions.at(k));
}

Configuration Trajectory::configuration(int k) const {
  Configuration q{platform.at(k), {}};
  for (const auto& a : aerial) q.aerial.push_back(a.at(k));
  return q;
}

namespace {

// index k and weight w with time between t[k] and t[k+1]
std::pair<int, double> locate(const std::vector<double>& t, double time) {
  if (t.size() < 2 || time <= t.front()) return {0, 0.0};
  if (time >= t.back()) return {static_cast<int>(t.size()) - 2, 1.0};
  const auto it = std::upper_bound(t.begin(), t.end(), time);
  const int k = static_cast<int>(it - t.begin()) - 1;
  return {k, (time - t[k]) / (t[k + 1] - t[k])};
}

}  // namespace

Configuration Trajectory::configuration_at(double time) const {
  if (t.size() < 2) return configuration(0);
  const auto [k, w] = locate(t, time);
  Configuration q{(1 - w) * platform[k] + w * platform[k + 1], {}};
  for (const auto& a : aerial) q.aerial.push_back((1 - w) * a[k] + w * a[k + 1]);
  return q;
}

std::vector<double> Trajectory::winch_lengths_at(double time) const {
  std::vector<double> l;
  if (t.size() < 2) {
    for (const auto& w : winch_lengths) l.push_back(w.at(0));
    return l;
  }
  const auto [k, w] = locate(t, time);
  for (const auto& wl : winch_lengths) l.push_back((1 - w) * wl[k] + w * wl[k + 1]);
  return l;
}

bool Trajectory::has_tensions() const {
  if (tensions.empty() || t.empty()) return false;
  for (const auto& c : tensions)
    if (c.size() != t.size()) return false;
  return true;
}

std::vector<double> Trajectory::tensions_at(double time) const {
  std::vector<double> out;
  if (!has_tensions()) return out;
  if (t.size() < 2) {
    for (const auto& c : tensions) out.push_back(c[0]);
    return out;
  }
  const auto [k, w] = locate(t, time);
  for (const auto& c : tensions) out.push_back((1 - w) * c[k] + w * c[k + 1]);
  return out;
}

void Trajectory::validate(const RobotParams& robot) const {
  const size_t n = t.size();
  auto fail = [](const std::string& what) { throw std::invalid_argument("trajectory: " + what); };
  if (platform.size() != n) fail("platform has a different number of samples than t");
  if (static_cast<int>(aerial.size()) != robot.n_aerial()) fail("expected one list per UAV");
  if (static_cast<int>(winch_lengths.size()) != robot.n_ground())
    fail("expected one list per winch");
  for (const auto& a : aerial)
    if (a.size() != n) fail("a UAV list has a different number of samples than t");
  for (const auto& w : winch_lengths)
    if (w.size() != n) fail("a winch list has a different number of samples than t");
  for (const auto& c : tensions)
    if (!c.empty() && c.size() != n) fail("a tension list has a different number of samples");
  for (size_t k = 1; k < n; ++k)
    if (!(t[k] > t[k - 1])) fail("times must increase");
}

double path_length(const std::vector<Vec3>& points) {
  double len = 0.0;
  for (size_t k = 1; k < points.size(); ++k) len += (points[k] - points[k - 1]).norm();
  return len;
}

namespace {

double magnitude(const Vec3& v) {
  return v.norm();
}
double magnitude(double v) {
  return std::abs(v);
}

// Stretches segment durations `step` (segment k joins samples k and k+1) until no actuator's
// velocity (the UAVs', the winches' rates, the platform's) changes faster than
// robot.max_acceleration between two segments, nor between rest and the last segment (and the
// first, `from_rest`).
// Velocity changes scale as 1/s^2 when the segments around them stretch by s; repeated until no
// pair needs it.
void stretch_for_acceleration(const RobotParams& robot, const std::vector<Configuration>& q,
                              const std::vector<std::vector<double>>& lengths,
                              std::vector<double>& step, bool from_rest) {
  const int segments = static_cast<int>(step.size());
  if (segments == 0) return;
  const double a_max = robot.max_acceleration;
  // the largest velocity change of any actuator from segment k to k + 1 (k = -1 and k = segments
  // - 1: from and to rest), per second of the time between the segments' midpoints
  auto change = [&](int k) {
    double worst = 0.0;
    // one actuator's velocity change from segment k to k + 1, positions given by `at(sample)`
    auto track = [&](auto at) {
      using V = decltype(at(0));
      const V v0 = k >= 0 ? V((at(k + 1) - at(k)) / step[k]) : V(0.0 * at(0));
      const V v1 = k + 1 < segments ? V((at(k + 2) - at(k + 1)) / step[k + 1]) : V(0.0 * at(0));
      worst = std::max(worst, magnitude(v1 - v0));
    };
    for (int i = 0; i < robot.n_aerial(); ++i) track([&](int n) { return Vec3(q[n].aerial[i]); });
    track([&](int n) { return Vec3(q[n].platform); });
    for (int j = 0; j < robot.n_ground(); ++j) track([&](int n) { return lengths[n][j]; });
    const double between =
        0.5 * ((k >= 0 ? step[k] : 0.0) + (k + 1 < segments ? step[k + 1] : 0.0));
    return worst / between;
  };
  for (int pass = 0; pass < 2000; ++pass) {
    bool changed = false;
    for (int k = from_rest ? -1 : 0; k < segments; ++k) {
      const double a = change(k);
      if (a <= a_max * (1.0 + 1e-9)) continue;
      const double s = std::min(1.5, std::sqrt(a / a_max));
      if (k >= 0) step[k] *= s;
      if (k + 1 < segments) step[k + 1] *= s;
      changed = true;
    }
    if (!changed) break;
  }
}

}  // namespace

Trajectory time_parameterize(const RobotParams& robot, const std::vector<Configuration>& path,
                             double speed_margin, double min_step) {
  const int n = static_cast<int>(path.size());
  std::vector<std::vector<double>> lengths;
  for (const Configuration& q : path) lengths.push_back(winch_lengths(robot, q.platform));
  // each segment at the speed its slowest actuator allows, then slower where velocities would
  // change faster than the actuators can (corners, turning back, starting and stopping)
  std::vector<double> step(std::max(0, n - 1), min_step);
  for (int k = 0; k + 1 < n; ++k) {
    for (int i = 0; i < robot.n_aerial(); ++i)
      step[k] = std::max(step[k], (path[k + 1].aerial[i] - path[k].aerial[i]).norm() /
                                      (speed_margin * robot.max_speed_aerial));
    for (int j = 0; j < robot.n_ground(); ++j)
      step[k] = std::max(step[k], std::abs(lengths[k + 1][j] - lengths[k][j]) /
                                      (speed_margin * robot.max_rate_winch));
  }
  stretch_for_acceleration(robot, path, lengths, step, true);
  Trajectory tr = Trajectory::for_robot(robot);
  double time = 0.0;
  for (int k = 0; k < n; ++k) {
    if (k > 0) time += step[k - 1];
    // within the planning margin where possible, so that execution has room around the plan
    TensionSolution ts = solve_tensions_within(robot, path[k].platform, path[k].aerial,
                                               robot.planning_tension_fraction);
    if (!ts.feasible) ts = solve_tensions(robot, path[k].platform, path[k].aerial);
    std::vector<double> t;
    if (ts.feasible)
      t.assign(ts.tensions.data(), ts.tensions.data() + ts.tensions.size());
    else
      t.assign(robot.n_cables(), 0.0);
    tr.push_back(time, path[k], lengths[k], t);
  }
  return tr;
}

Trajectory limit_acceleration(const RobotParams& robot, const Trajectory& plan, double spacing,
                              bool from_rest) {
  if (plan.size() < 2) return plan;
  // the plan's own samples and, between them, points at most `spacing` apart on its segments
  Trajectory fine = Trajectory::for_robot(robot);
  const bool tensions = plan.has_tensions();
  std::vector<Configuration> q;
  std::vector<std::vector<double>> lengths;
  auto add = [&](double t) {
    q.push_back(plan.configuration_at(t));
    lengths.push_back(plan.winch_lengths_at(t));
    fine.push_back(t, q.back(), lengths.back(),
                   tensions ? plan.tensions_at(t) : std::vector<double>{});
  };
  for (int k = 0; k + 1 < plan.size(); ++k) {
    const int pieces =
        std::max(1, static_cast<int>(std::ceil((plan.t[k + 1] - plan.t[k]) / spacing)));
    for (int p = 0; p < pieces; ++p) add(plan.t[k] + (plan.t[k + 1] - plan.t[k]) * p / pieces);
  }
  add(plan.t.back());
  std::vector<double> step;
  for (int k = 1; k < fine.size(); ++k) step.push_back(fine.t[k] - fine.t[k - 1]);
  stretch_for_acceleration(robot, q, lengths, step, from_rest);
  for (int k = 1; k < fine.size(); ++k) fine.t[k] = fine.t[k - 1] + step[k - 1];
  return fine;
}

std::vector<Obstacle> obstacles_at(const std::vector<Obstacle>& obstacles, const Vec3& velocity,
                                   double time) {
  const bool moving =
      !velocity.isZero() || std::any_of(obstacles.begin(), obstacles.end(),
                                        [](const Obstacle& o) { return o.motion().moves(); });
  if (!moving) return obstacles;
  std::vector<Obstacle> moved;
  for (const Obstacle& o : obstacles)
    moved.push_back(velocity.isZero() ? o.at(time) : o.at(time).translated(velocity * time));
  return moved;
}

TrajectoryMetrics measure(const RobotParams& robot, const std::vector<Obstacle>& obstacles,
                          const Vec3& obstacle_velocity, const Vec3& target, const Trajectory& traj,
                          const BodyRadii& radii) {
  TrajectoryMetrics m;
  if (traj.empty()) return m;
  m.path_length = path_length(traj.platform);
  m.final_error = (traj.platform.back() - target).norm();
  bool any_tension = false;
  for (int k = 0; k < traj.size(); ++k) {
    const auto obs = obstacles_at(obstacles, obstacle_velocity, traj.t[k]);
    const Clearance c = clearance(robot, obs, traj.configuration(k), radii);
    if (c.value < m.min_clearance.value) m.min_clearance = c;
    if (k > 0) {
      const double dt = traj.t[k] - traj.t[k - 1];
      for (const auto& a : traj.aerial)
        m.max_uav_speed = std::max(m.max_uav_speed, (a[k] - a[k - 1]).norm() / dt);
      for (const auto& w : traj.winch_lengths)
        m.max_winch_rate = std::max(m.max_winch_rate, std::abs(w[k] - w[k - 1]) / dt);
    }
  }
  for (const auto& c : traj.tensions)
    for (double v : c) {
      m.tension_min = any_tension ? std::min(m.tension_min, v) : v;
      m.tension_max = any_tension ? std::max(m.tension_max, v) : v;
      any_tension = true;
    }
  return m;
}

}  // namespace ctap
