#include "ctap/model/lower_bound.hpp"

#include "ctap/model/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace ctap {

namespace {

struct Blocker {
  Halfspaces h;
  std::vector<std::pair<Vec3, Vec3>> edges;
};

Blocker box_blocker(const Aabb& box) {
  Blocker b;
  b.h.A.resize(6, 3);
  b.h.b.resize(6);
  b.h.A.topRows<3>() = Eigen::Matrix3d::Identity();
  b.h.A.bottomRows<3>() = -Eigen::Matrix3d::Identity();
  b.h.b << box.hi, -box.lo;
  auto corner = [&](int i) {
    return Vec3(i & 1 ? box.hi.x() : box.lo.x(), i & 2 ? box.hi.y() : box.lo.y(),
                i & 4 ? box.hi.z() : box.lo.z());
  };
  for (int i = 0; i < 8; ++i)
    for (int bit : {1, 2, 4})
      if (!(i & bit)) b.edges.emplace_back(corner(i), corner(i | bit));
  return b;
}

Blocker mesh_blocker(const Obstacle& o) {
  Blocker b;
  b.h = o.halfspaces();
  const auto& v = o.mesh_vertices();
  for (const auto& f : o.mesh_faces())
    for (int k = 0; k < 3; ++k) {
      const int i = f[k], j = f[(k + 1) % 3];
      if (i < j) b.edges.emplace_back(v[i], v[j]);
    }
  return b;
}

bool inside_open(const Blocker& b, const Vec3& p, double eps) {
  return ((b.h.A * p - b.h.b).array() < -eps).all();
}

// whether [p, q] passes through the open interior (shrunk by eps) of a convex polytope
bool crosses(const Blocker& b, const Vec3& p, const Vec3& q, double eps) {
  double t0 = 0.0, t1 = 1.0;
  const Vec3 d = q - p;
  for (Eigen::Index k = 0; k < b.h.A.rows(); ++k) {
    const double num = b.h.b[k] - eps - b.h.A.row(k).dot(p);
    const double den = b.h.A.row(k).dot(d);
    if (std::abs(den) < 1e-15) {
      if (num <= 0) return false;
      continue;
    }
    const double t = num / den;
    if (den > 0)
      t1 = std::min(t1, t);
    else
      t0 = std::max(t0, t);
    if (t0 >= t1) return false;
  }
  return true;
}

struct Node {
  Vec3 p;
  int edge = -1;  // index into the edge list, -1 for start and target
  double s = 0.0;
};

}  // namespace

PathBound path_length_lower_bound(const Vec3& start, const Vec3& target,
                                  const std::vector<Obstacle>& obstacles, double clearance,
                                  double floor) {
  constexpr double kEps = 1e-9;
  // a path around fewer obstacles is no longer: the nearest ones to the straight line suffice
  // for a bound, and keep the visibility graph small in clutter
  std::vector<const Obstacle*> near;
  for (const Obstacle& o : obstacles) near.push_back(&o);
  if (near.size() > kMaxBoundObstacles) {
    std::vector<std::pair<double, size_t>> by_distance;
    for (size_t i = 0; i < obstacles.size(); ++i)
      by_distance.emplace_back(segment_box_distance(start, target, obstacles[i].bounds()), i);
    std::stable_sort(by_distance.begin(), by_distance.end());
    near.clear();
    for (size_t k = 0; k < kMaxBoundObstacles; ++k)
      near.push_back(&obstacles[by_distance[k].second]);
  }
  std::vector<Blocker> blockers;
  for (const Obstacle* obstacle : near) {
    const Obstacle& o = *obstacle;
    if (!o.is_cuboid()) {
      blockers.push_back(mesh_blocker(o));
      continue;
    }
    const double r2 = std::sqrt(0.5), r3 = std::sqrt(1.0 / 3.0);
    const Vec3 dirs[] = {{1, 0, 0},   {0, 1, 0},   {0, 0, 1},   {r2, r2, 0},
                         {r2, 0, r2}, {0, r2, r2}, {r3, r3, r3}};
    for (const Vec3& v : dirs) blockers.push_back(box_blocker(o.bounds().inflated(clearance * v)));
  }
  auto visible = [&](const Vec3& p, const Vec3& q) {
    for (const Blocker& b : blockers)
      if (crosses(b, p, q, kEps)) return false;
    return true;
  };

  PathBound out;
  if (visible(start, target)) {
    out.length = (target - start).norm();
    out.path = {start, target};
    return out;
  }

  std::vector<std::pair<Vec3, Vec3>> edges;
  std::vector<Node> nodes{{start, -1, 0.0}, {target, -1, 0.0}};
  constexpr int kPerEdge = 9;
  for (const Blocker& b : blockers)
    for (const auto& e : b.edges) {
      const int ei = static_cast<int>(edges.size());
      edges.push_back(e);
      for (int k = 0; k < kPerEdge; ++k) {
        const double s = static_cast<double>(k) / (kPerEdge - 1);
        const Vec3 p = e.first + s * (e.second - e.first);
        if (p.z() < floor) continue;
        bool free = true;
        for (const Blocker& o : blockers) free = free && !inside_open(o, p, kEps);
        if (free) nodes.push_back({p, ei, s});
      }
    }

  // A* from the start (index 0) to the target (index 1), visibility tested on demand; the
  // straight-line distance to the target is a consistent heuristic, so the first time the target
  // is taken from the queue its distance is the shortest
  const int n = static_cast<int>(nodes.size());
  std::vector<double> dist(n, std::numeric_limits<double>::infinity()), to_go(n);
  for (int v = 0; v < n; ++v) to_go[v] = (target - nodes[v].p).norm();
  std::vector<int> prev(n, -1);
  std::vector<bool> done(n, false);
  using Item = std::pair<double, int>;  // distance so far plus to go, node
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  dist[0] = 0.0;
  queue.push({to_go[0], 0});
  while (!queue.empty()) {
    const int u = queue.top().second;
    queue.pop();
    if (done[u]) continue;
    done[u] = true;
    if (u == 1) break;
    const double d = dist[u];
    for (int v = 1; v < n; ++v) {
      if (done[v]) continue;
      const double nd = d + (nodes[v].p - nodes[u].p).norm();
      if (nd >= dist[v]) continue;
      if (!visible(nodes[u].p, nodes[v].p)) continue;
      dist[v] = nd;
      prev[v] = u;
      queue.push({nd + to_go[v], v});
    }
  }
  if (!done[1]) {
    // enclosed target: no bound beyond the straight line
    out.length = (target - start).norm();
    out.path = {start, target};
    return out;
  }
  std::vector<Node> path;
  for (int v = 1; v != -1; v = prev[v]) path.push_back(nodes[v]);
  std::reverse(path.begin(), path.end());

  // slide each bend point along its edge (the length is convex in each parameter)
  std::vector<Node> refined = path;
  for (int sweep = 0; sweep < 60; ++sweep)
    for (size_t i = 1; i + 1 < refined.size(); ++i) {
      const auto& e = edges[refined[i].edge];
      auto cost = [&](double s) {
        const Vec3 p = e.first + s * (e.second - e.first);
        return (p - refined[i - 1].p).norm() + (refined[i + 1].p - p).norm();
      };
      double lo = 0.0, hi = 1.0;
      for (int it = 0; it < 40; ++it) {
        const double m1 = lo + (hi - lo) / 3.0, m2 = hi - (hi - lo) / 3.0;
        if (cost(m1) < cost(m2)) {
          hi = m2;
        } else {
          lo = m1;
        }
      }
      refined[i].s = 0.5 * (lo + hi);
      refined[i].p = e.first + refined[i].s * (e.second - e.first);
    }
  bool ok = true;
  for (size_t i = 0; i + 1 < refined.size(); ++i)
    ok = ok && visible(refined[i].p, refined[i + 1].p);
  const std::vector<Node>& best = ok ? refined : path;
  for (size_t i = 0; i < best.size(); ++i) {
    out.path.push_back(best[i].p);
    if (i > 0) out.length += (best[i].p - best[i - 1].p).norm();
  }
  return out;
}

PathBound path_length_lower_bound(const Scenario& scenario) {
  return path_length_lower_bound(scenario.start, scenario.target, scenario.obstacles,
                                 scenario.robot.planning.platform, scenario.robot.workspace.lo.z());
}

double shortest_duration(const Scenario& scenario, double speed_margin, double at_least) {
  const RobotParams& robot = scenario.robot;
  const double speed =
      speed_margin * (robot.n_ground() > 0 ? std::min(robot.max_speed_aerial, robot.max_rate_winch)
                                           : robot.max_speed_aerial);
  return std::max(at_least, path_length_lower_bound(scenario).length / speed);
}

}  // namespace ctap
