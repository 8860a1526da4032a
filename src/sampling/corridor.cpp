#include "ctap/sampling/corridor.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <queue>
#include <sstream>

#include "ctap/sampling/sampler.hpp"

namespace ctap::sampling {

namespace {

double horizontal_distance(const Vec3& p, const Aabb& box) {
  const double dx = std::max({box.lo.x() - p.x(), 0.0, p.x() - box.hi.x()});
  const double dy = std::max({box.lo.y() - p.y(), 0.0, p.y() - box.hi.y()});
  return std::hypot(dx, dy);
}

// route_excess against one obstacle, or `cap` when it cannot be less (bounds on the distances
// from the obstacle's box skip the exact ones)
double excess_from(const RobotParams& robot, const Obstacle& o, const Vec3& p, double cap = 1e9) {
  const Aabb& box = o.bounds();
  double e = cap;
  if (point_box_distance(p, box) - robot.planning.platform < e)
    e = std::min(e, o.distance(p) - robot.planning.platform);
  if (spans_uav_height(robot, box))
    e = std::min(e, horizontal_distance(p, box) - robot.planning.uav);
  for (const Vec3& g : robot.ground_anchors) {
    // the segment's own box against the obstacle's: no nearer than that
    const Aabb seg{g.cwiseMin(p), g.cwiseMax(p)};
    const Vec3 gap = (box.lo - seg.hi).cwiseMax(seg.lo - box.hi).cwiseMax(Vec3::Zero());
    if (gap.norm() - robot.planning.cable < e)
      e = std::min(e, segment_box_distance(g, p, box) - robot.planning.cable);
  }
  return e;
}

// the 26 neighbours of a grid cell
constexpr std::array<std::array<int, 3>, 26> kNeighbours = [] {
  std::array<std::array<int, 3>, 26> n{};
  int k = 0;
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz)
        if (dx || dy || dz) n[k++] = {dx, dy, dz};
  return n;
}();

// The search grid over a region of the platform's box, clearances computed when first asked for.
class Grid {
 public:
  // `cap`: excess clearances beyond it are not needed (they count as `cap`)
  Grid(const Scenario& s, const CorridorOptions& options, double cap) : scenario_(s), cap_(cap) {
    const RobotParams& robot = s.robot;
    // the start's and target's box, widened by a margin for detours
    Vec3 lo = s.start.cwiseMin(s.target), hi = s.start.cwiseMax(s.target);
    const double widen = std::max(1.0, 0.5 * (s.target - s.start).norm());
    lo = (lo.array() - widen).max(robot.workspace.lo.array());
    hi = (hi.array() + widen).min(robot.workspace.hi.array());
    lo.z() = std::max(lo.z(), robot.min_height_platform);
    hi = hi.cwiseMax(lo);
    const Vec3 ext = hi - lo;
    const double volume =
        std::max(ext.x(), 1e-3) * std::max(ext.y(), 1e-3) * std::max(ext.z(), 1e-3);
    cell_ = std::max(options.min_cell, std::cbrt(volume / options.max_cells));
    for (int a = 0; a < 3; ++a)
      n_[a] = std::max(1, static_cast<int>(std::ceil(ext[a] / cell_)) + 1);
    lo_ = lo;
    // obstacles that can matter in the region
    double reach = robot.planning.platform + robot.planning.uav;
    for (const Obstacle& o : s.obstacles) {
      const Aabb b = o.bounds().inflated(reach);
      const bool near = robot.n_ground() > 0 ||
                        ((b.hi.array() >= lo.array()).all() && (b.lo.array() <= hi.array()).all());
      if (near) obstacles_.push_back(&o);
    }
    excess_.assign(static_cast<size_t>(n_[0]) * n_[1] * n_[2],
                   std::numeric_limits<float>::quiet_NaN());
  }
  int size() const { return static_cast<int>(excess_.size()); }
  double cell() const { return cell_; }
  std::array<int, 3> index3(int i) const {
    return {i % n_[0], (i / n_[0]) % n_[1], i / (n_[0] * n_[1])};
  }
  bool inside(int x, int y, int z) const {
    return x >= 0 && y >= 0 && z >= 0 && x < n_[0] && y < n_[1] && z < n_[2];
  }
  int index(int x, int y, int z) const { return x + n_[0] * (y + n_[1] * z); }
  // f(j, step length) for each cell j next to cell i
  template <class F>
  void for_each_neighbour(int i, F&& f) const {
    const auto c = index3(i);
    for (const auto& d : kNeighbours) {
      const int x = c[0] + d[0], y = c[1] + d[1], z = c[2] + d[2];
      if (inside(x, y, z))
        f(index(x, y, z), cell_ * std::sqrt(double(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])));
    }
  }
  Vec3 point(int i) const {
    const auto c = index3(i);
    Vec3 p = lo_ + cell_ * Vec3(c[0], c[1], c[2]);
    return p.cwiseMin(scenario_.robot.workspace.hi);
  }
  int nearest(const Vec3& p) const {
    int c[3];
    for (int a = 0; a < 3; ++a)
      c[a] = std::clamp(static_cast<int>(std::lround((p[a] - lo_[a]) / cell_)), 0, n_[a] - 1);
    return index(c[0], c[1], c[2]);
  }
  double excess(int i) {
    float& e = excess_[i];
    if (std::isnan(e)) e = static_cast<float>(excess_at(point(i)));
    return e;
  }
  // route_excess at p, at most `cap_` (beyond it the search does not look)
  double excess_at(const Vec3& p) const {
    double e = cap_;
    for (const Obstacle* o : obstacles_) e = std::min(e, excess_from(scenario_.robot, *o, p, e));
    return e;
  }
  // the obstacles nearest p, by their index in the scenario
  std::vector<int> nearest_obstacles(const Vec3& p, int count) const {
    std::vector<std::pair<double, int>> d;
    for (const Obstacle* o : obstacles_)
      d.push_back({o->distance(p), static_cast<int>(o - scenario_.obstacles.data())});
    std::sort(d.begin(), d.end());
    std::vector<int> out;
    for (int k = 0; k < count && k < static_cast<int>(d.size()); ++k) out.push_back(d[k].second);
    return out;
  }

 private:
  const Scenario& scenario_;
  double cap_;
  Vec3 lo_;
  double cell_ = 0.02;
  int n_[3] = {1, 1, 1};
  std::vector<const Obstacle*> obstacles_;
  std::vector<float> excess_;
};

}  // namespace

bool spans_uav_height(const RobotParams& robot, const Aabb& box) {
  return robot.n_aerial() > 0 && box.hi.z() >= robot.uav_workspace.hi.z() &&
         box.lo.z() <= std::max(robot.uav_workspace.lo.z(), robot.min_height_uav);
}

double distance_to_route(const std::vector<Vec3>& route, const Vec3& p) {
  double d = route.empty() ? 1e9 : (route.front() - p).norm();
  for (size_t k = 0; k + 1 < route.size(); ++k) {
    const Vec3 s = route[k + 1] - route[k];
    const double t =
        s.squaredNorm() > 0 ? std::clamp((p - route[k]).dot(s) / s.squaredNorm(), 0.0, 1.0) : 0.0;
    d = std::min(d, (route[k] + t * s - p).norm());
  }
  return d;
}

namespace {

// What a cell's excess must be to pass: 0, or near the start (target) no less than the start's
// (target's) own less a cell, within `reach` of it: a start beside a pole is the scenario's, and
// the way out of it may not go nearer.
struct Need {
  Vec3 start, target;
  double start_need, target_need, reach;
  double operator()(const Vec3& p) const {
    double need = 0.0;
    if ((p - start).norm() <= reach) need = std::min(need, start_need);
    if ((p - target).norm() <= reach) need = std::min(need, target_need);
    return need;
  }
};

// A* from the start's cell to the target's over cells whose excess meets `need`: the shortest
// way (an optimizer's solution hugs its margins too, and starts nearest it from the same side of
// every obstacle). Empty when there is none.
std::vector<int> search(Grid& grid, const Scenario& s, const Need& need,
                        const CorridorOptions& options, bool* out_of_time) {
  const Deadline& deadline = options.deadline;
  // the cost of a step into p: its length, times avoid_factor near the route to avoid
  auto weight = [&](const Vec3& p) {
    for (const std::vector<Vec3>& route : options.avoid)
      if (distance_to_route(route, p) < options.avoid_radius) return options.avoid_factor;
    return 1.0;
  };
  const int start = grid.nearest(s.start), goal = grid.nearest(s.target);
  const Vec3 goal_p = grid.point(goal);
  std::vector<float> g(grid.size(), std::numeric_limits<float>::infinity());
  std::vector<int> parent(grid.size(), -1);
  std::vector<char> closed(grid.size(), 0);
  using Item = std::pair<float, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  g[start] = 0.0f;
  open.push({static_cast<float>((grid.point(start) - goal_p).norm()), start});
  auto passable = [&](int i) { return grid.excess(i) >= need(grid.point(i)); };
  int expanded = 0;
  while (!open.empty()) {
    const auto [f, i] = open.top();
    open.pop();
    if (closed[i]) continue;
    closed[i] = 1;
    if (i == goal) break;
    if ((++expanded & 1023) == 0 && deadline.passed()) {
      *out_of_time = true;
      return {};
    }
    grid.for_each_neighbour(i, [&](int j, double len) {
      if (closed[j] || !passable(j)) return;
      const float gj = g[i] + static_cast<float>(len * weight(grid.point(j)));
      if (gj < g[j]) {
        g[j] = gj;
        parent[j] = i;
        open.push({gj + static_cast<float>((grid.point(j) - goal_p).norm()), j});
      }
    });
  }
  if (parent[goal] < 0 && goal != start) return {};
  std::vector<int> path{goal};
  while (path.back() != start) path.push_back(parent[path.back()]);
  std::reverse(path.begin(), path.end());
  return path;
}

// The widest way: the path from start to target whose least excess is largest (a bottleneck
// Dijkstra), its least excess beyond `need` and where it is.
std::pair<double, Vec3> widest_bottleneck(Grid& grid, const Scenario& s, const Need& need) {
  const int start = grid.nearest(s.start), goal = grid.nearest(s.target);
  std::vector<float> best(grid.size(), -std::numeric_limits<float>::infinity());
  std::vector<int> parent(grid.size(), -1);
  std::vector<char> closed(grid.size(), 0);
  std::priority_queue<std::pair<float, int>> open;  // largest bottleneck first
  auto excess = [&](int i) { return grid.excess(i) - need(grid.point(i)); };
  best[start] = std::numeric_limits<float>::infinity();
  open.push({best[start], start});
  while (!open.empty()) {
    const auto [b, i] = open.top();
    open.pop();
    if (closed[i]) continue;
    closed[i] = 1;
    if (i == goal) break;
    grid.for_each_neighbour(i, [&](int j, double) {
      if (closed[j]) return;
      const float bj = std::min(b, static_cast<float>(excess(j)));
      if (bj > best[j]) {
        best[j] = bj;
        parent[j] = i;
        open.push({bj, j});
      }
    });
  }
  // where the bottleneck is along that path
  double least = 1e9;
  Vec3 where = s.start;
  for (int i = goal; i >= 0 && i != start; i = parent[i])
    if (excess(i) < least) {
      least = excess(i);
      where = grid.point(i);
    }
  return {least, where};
}

// The cells' path string-pulled: from each kept point the farthest next point reached by a
// segment that keeps the excess the path had there (up to `spread`).
std::vector<Vec3> pull(Grid& grid, const std::vector<Vec3>& path, const std::vector<double>& e,
                       double spread) {
  std::vector<Vec3> out{path.front()};
  const size_t last = path.size() - 1;
  auto clear = [&](size_t i, size_t j) {
    double need = spread;
    for (size_t k = i; k <= j; ++k) need = std::min(need, e[k]);
    const double len = (path[j] - path[i]).norm();
    const int steps = std::max(1, static_cast<int>(std::ceil(len / (0.5 * grid.cell()))));
    for (int k = 1; k < steps; ++k)
      if (grid.excess_at(path[i] + (path[j] - path[i]) * (double(k) / steps)) < need - 1e-9)
        return false;
    return true;
  };
  size_t i = 0;
  while (i < last) {
    size_t j = i + 1;
    while (j < last && clear(i, j + 1)) ++j;
    out.push_back(path[j]);
    i = j;
  }
  return out;
}

// The UAVs in a line along the horizontal direction d, in the vertical plane through p, spaced
// for the separation; in the order of their start offsets' projections on `order` (one order for
// the whole route). Empty when the line would tilt a UAV beyond `max_polar` from vertical.
std::vector<Vec3> line_formation(const RobotParams& robot, const Vec3& p, const Vec3& d,
                                 const std::vector<Vec3>& offsets, const Vec3& order_dir,
                                 double max_polar) {
  const int n = robot.n_aerial();
  double L = 0.0;
  for (double l : robot.aerial_cable_lengths) L += l / n;
  const double chord = 1.1 * robot.min_uav_distance / (2.0 * L);
  if (chord >= 1.0) return {};
  const double step = 2.0 * std::asin(chord);
  if (0.5 * (n - 1) * step > max_polar) return {};
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return offsets[a].dot(order_dir) < offsets[b].dot(order_dir); });
  std::vector<Vec3> aerial(n);
  for (int slot = 0; slot < n; ++slot) {
    const int i = order[slot];
    const double theta = (slot - 0.5 * (n - 1)) * step;
    aerial[i] =
        p + robot.aerial_cable_lengths[i] * (std::sin(theta) * d + std::cos(theta) * Vec3::UnitZ());
  }
  return aerial;
}

}  // namespace

double route_excess(const Scenario& scenario, const Vec3& p) {
  double e = 1e9;
  for (const Obstacle& o : scenario.obstacles) e = std::min(e, excess_from(scenario.robot, o, p));
  return e;
}

bool straight_line_clear(const Scenario& scenario, double step) {
  const Vec3 a = scenario.start, b = scenario.target;
  const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
  const RobotParams& robot = scenario.robot;
  Configuration q = scenario.start_configuration();
  // the ends may sit nearer than the planning radii ask (a start beside a pole is the
  // scenario's); the line must not come nearer than they do
  const double need = std::min({0.0, clearance(robot, scenario.obstacles, q, robot.planning).value,
                                route_excess(scenario, a), route_excess(scenario, b)});
  for (int k = 1; k <= steps; ++k) {
    const Vec3 p = a + (b - a) * (double(k) / steps);
    for (size_t i = 0; i < q.aerial.size(); ++i) q.aerial[i] = scenario.start_aerial[i] + (p - a);
    q.platform = p;
    if (std::min(route_excess(scenario, p),
                 clearance(robot, scenario.obstacles, q, robot.planning).value) < need - 1e-9)
      return false;
  }
  return true;
}

CorridorResult corridor_guess(const Scenario& scenario, const CorridorOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  CorridorResult result;
  auto finish = [&]() {
    result.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return result;
  };
  const RobotParams& robot = scenario.robot;
  const std::vector<Vec3>& start_aerial = scenario.start_aerial;
  // the formation's horizontal spread at the start: where the way has less room, the UAVs line up
  double spread = 0.0;
  for (const Vec3& a : start_aerial)
    spread = std::max(spread, Vec3(a - scenario.start).head<2>().norm());
  spread = std::clamp(spread, 0.05, 0.5);
  const double reach = spread + robot.planning.uav + robot.planning.platform;
  // the search on the grid, and where it finds no way by less than the grid's resolution once
  // more on one of half the spacing: a passage narrower than a cell may still be there
  CorridorOptions fine = options;
  std::unique_ptr<Grid> grid_at;
  std::vector<int> cells;
  for (int level = 0; level < 2; ++level) {
    grid_at = std::make_unique<Grid>(scenario, fine, spread);
    Grid& grid = *grid_at;
    const Need need{scenario.start, scenario.target,
                    route_excess(scenario, scenario.start) - grid.cell(),
                    route_excess(scenario, scenario.target) - grid.cell(), reach};
    bool out_of_time = false;
    cells = search(grid, scenario, need, options, &out_of_time);
    if (!cells.empty()) break;
    result.out_of_time = out_of_time;
    if (out_of_time) {
      result.reason = "the route search stopped at the time limit";
      return finish();
    }
    const auto [least, where] = widest_bottleneck(grid, scenario, need);
    // the excess is 1-Lipschitz: a way with excess >= 0 passes within half a cell diagonal of
    // grid points whose excess is at least minus that
    result.no_way = least < -0.87 * grid.cell();
    if (result.no_way || level == 1) {
      std::ostringstream os;
      os.precision(3);
      if (result.no_way)
        os << "no way through: the widest passage from start to target is " << -least
           << " m too narrow";
      else
        os << "no way found: the widest passage from start to target is " << -least
           << " m too narrow on the route search's grid, within its resolution (" << grid.cell()
           << " m)";
      os << " at (" << where.x() << ", " << where.y() << ", " << where.z() << "), near obstacle";
      const std::vector<int> near = grid.nearest_obstacles(where, 2);
      if (near.size() > 1) os << "s";
      for (size_t k = 0; k < near.size(); ++k) os << (k ? " and " : " ") << near[k];
      os << " (the platform needs " << robot.planning.platform << " m of clearance";
      if (robot.n_aerial() > 0)
        os << ", a UAV " << robot.planning.uav << " m beside a pole or wall";
      if (robot.n_ground() > 0) os << ", each winch cable " << robot.planning.cable << " m";
      os << ")";
      result.reason = os.str();
      return finish();
    }
    fine.min_cell = 0.5 * grid.cell();
    fine.max_cells = 8 * options.max_cells;
  }
  Grid& grid = *grid_at;
  std::vector<Vec3> path;
  std::vector<double> excess;
  for (int i : cells) {
    path.push_back(grid.point(i));
    excess.push_back(grid.excess(i));
  }
  if (path.size() == 1) {  // start and target in one cell
    path.push_back(path.front());
    excess.push_back(excess.front());
  }
  path.front() = scenario.start;
  path.back() = scenario.target;
  excess.front() = excess.back() = spread;  // the ends are the scenario's
  result.route = pull(grid, path, excess, spread);
  result.narrowest = 1e9;
  for (size_t k = 1; k + 1 < excess.size(); ++k)
    result.narrowest = std::min(result.narrowest, excess[k]);
  if (!options.place_formation) {
    result.found = true;
    return finish();
  }

  // the formation along the route: the start's where the way is open, the UAVs lined up along
  // it where it narrows, blended in between (so that no UAV jumps), repaired where that does not
  // fit
  std::vector<Vec3> waypoints{result.route.front()};
  for (size_t k = 1; k < result.route.size(); ++k) {
    const Vec3 a = result.route[k - 1], b = result.route[k];
    if ((b - a).norm() < 1e-9) continue;  // (a trajectory's times must increase)
    const int steps =
        std::max(1, static_cast<int>(std::ceil((b - a).norm() / options.waypoint_spacing)));
    for (int j = 1; j <= steps; ++j) waypoints.push_back(a + (b - a) * (double(j) / steps));
  }
  const int n = static_cast<int>(waypoints.size());
  std::vector<double> along(n, 0.0), lined(n, 0.0);
  for (int k = 1; k < n; ++k) along[k] = along[k - 1] + (waypoints[k] - waypoints[k - 1]).norm();
  for (int k = 0; k < n; ++k) lined[k] = grid.excess_at(waypoints[k]) < spread ? 1.0 : 0.0;
  // lined up ahead of a narrow stretch and for a while after it, ramped in and out over kRamp
  constexpr double kRamp = 0.4;  // [m]
  std::vector<double> blend(n, 0.0);
  for (int k = 0; k < n; ++k) {
    for (int j = 0; j < n; ++j)
      if (lined[j] > 0.0)
        blend[k] =
            std::max(blend[k], 1.0 - std::max(0.0, std::abs(along[k] - along[j]) - kRamp) / kRamp);
    blend[k] = std::min(blend[k], along[k] / kRamp);  // from the start's own formation
  }
  std::vector<Vec3> offsets;
  for (const Vec3& a : start_aerial) offsets.push_back(a - scenario.start);
  Vec3 overall = scenario.target - scenario.start;
  overall.z() = 0.0;
  overall = overall.norm() > 1e-9 ? Vec3(overall.normalized()) : Vec3::UnitX();
  const double max_polar = 75.0 * M_PI / 180.0;
  // planning radii a little larger for the repair: a start with every body on its margin leaves
  // the interior-point solve no slack
  RobotParams cushioned = robot;
  cushioned.planning.platform += 0.01;
  cushioned.planning.uav += 0.02;
  cushioned.planning.cable += 0.01;
  std::vector<Configuration> configs{scenario.start_configuration()};
  Vec3 heading = overall;
  double longest = 0.0;
  for (double l : robot.aerial_cable_lengths) longest = std::max(longest, l);
  const double reach_uav = longest + cushioned.planning.uav + cushioned.planning.cable + 0.1;
  const double reach_cable = cushioned.planning.cable + 0.1;
  const int look = std::max(1, static_cast<int>(std::lround(0.2 / options.waypoint_spacing)));
  for (int k = 1; k < n; ++k) {
    const Vec3 p = waypoints[k];
    Vec3 d = waypoints[std::min(k + look, n - 1)] - waypoints[std::max(k - look, 0)];
    d.z() = 0.0;
    if (d.norm() > 1e-9) heading = d.normalized();
    Configuration q{p, {}};
    const std::vector<Vec3> line = line_formation(robot, p, heading, offsets, overall, max_polar);
    for (int i = 0; i < robot.n_aerial(); ++i) {
      const double L = robot.aerial_cable_lengths[i];
      Vec3 u = offsets[i] / L;
      if (!line.empty()) {
        const Vec3 v = (1.0 - blend[k]) * u + blend[k] * (line[i] - p) / L;
        u = v.norm() > 0.3 ? Vec3(v.normalized()) : Vec3((line[i] - p) / L);
      }
      q.aerial.push_back(p + L * u);
    }
    // the obstacles a body can reach here: near the UAVs' spheres or a winch cable
    std::vector<Obstacle> near;
    for (const Obstacle& o : scenario.obstacles) {
      bool close = point_box_distance(p, o.bounds()) <= reach_uav;
      for (size_t j = 0; j < robot.ground_anchors.size() && !close; ++j)
        close = segment_box_distance(robot.ground_anchors[j], p, o.bounds()) <= reach_cable;
      if (close) near.push_back(o);
    }
    const auto valid = [&](const Configuration& c) {
      return check_configuration(robot, near, c, robot.planning, robot.planning_tension_fraction)
          .valid(1e-6);
    };
    if (!valid(q)) {
      const RepairResult rep = repair_configuration(cushioned, near, q, true);
      if (rep.valid || valid(rep.q))
        q = rep.q;
      else
        ++result.placements_invalid;
    }
    configs.push_back(q);
    if ((k & 7) == 0 && options.deadline.passed()) {
      result.out_of_time = true;
      result.reason = "placing the formation stopped at the time limit";
      return finish();
    }
  }
  result.guess = time_parameterize(robot, configs, options.speed_margin);
  // the platform at a constant speed over the same duration: an optimizer samples its start
  // uniformly in time, and the knots should fall evenly along the way, not bunch where the
  // formation reshapes
  if (along.back() > 0.0)
    for (int k = 0; k < n; ++k)
      result.guess.t[k] = result.guess.duration() * along[k] / along.back();
  result.found = true;
  return finish();
}

}  // namespace ctap::sampling
