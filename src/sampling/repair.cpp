// Ceres projection of a configuration onto the feasible set.
#include <ceres/ceres.h>

#include "ctap/sampling/sampler.hpp"

namespace ctap::sampling {

namespace {

template <class T>
T safe_norm(const T* v) {
  using std::sqrt;
  return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + T(1e-12));  // sqrt is singular at 0
}

template <class T>
T hinge(const T& v) {
  return v > T(0) ? v : T(0);
}

// blocks: p (3), aerial (3 n_a), tensions (m)
struct Equilibrium {
  const RobotParams* robot;
  template <class T>
  bool operator()(T const* const* x, T* r) const {
    const T* p = x[0];
    const T* a = x[1];
    const T* t = x[2];
    const int na = robot->n_aerial();
    for (int c = 0; c < 3; ++c) r[c] = T(0);
    r[2] -= T(robot->weight());
    for (int i = 0; i < na; ++i) {
      T d[3] = {a[3 * i] - p[0], a[3 * i + 1] - p[1], a[3 * i + 2] - p[2]};
      const T n = safe_norm(d);
      for (int c = 0; c < 3; ++c) r[c] += t[i] * d[c] / n;
    }
    for (int j = 0; j < robot->n_ground(); ++j) {
      const Vec3& g = robot->ground_anchors[j];
      T d[3] = {T(g.x()) - p[0], T(g.y()) - p[1], T(g.z()) - p[2]};
      const T n = safe_norm(d);
      for (int c = 0; c < 3; ++c) r[c] += t[na + j] * d[c] / n;
    }
    return true;
  }
};

// closure, tension bounds, heights and UAV separation as residuals
struct Limits {
  const RobotParams* robot;
  double weight;
  int residuals() const {
    const int na = robot->n_aerial();
    return na + 2 * robot->n_cables() + 1 + na + na * (na - 1) / 2;
  }
  template <class T>
  bool operator()(T const* const* x, T* r) const {
    const T* p = x[0];
    const T* a = x[1];
    const T* t = x[2];
    const int na = robot->n_aerial();
    int k = 0;
    const T w(weight);
    for (int i = 0; i < na; ++i) {
      T d[3] = {a[3 * i] - p[0], a[3 * i + 1] - p[1], a[3 * i + 2] - p[2]};
      r[k++] = w * (safe_norm(d) - T(robot->aerial_cable_lengths[i]));
    }
    const T margin(0.05);  // aim a little inside the tension bounds
    for (int c = 0; c < robot->n_cables(); ++c) {
      r[k++] = hinge(T(robot->tension_min) + margin - t[c]);
      r[k++] = hinge(t[c] - T(robot->tension_max(c)) + margin);
    }
    r[k++] = w * hinge(T(robot->min_height_platform) - p[2]);
    for (int i = 0; i < na; ++i) r[k++] = w * hinge(T(robot->min_height_uav) - a[3 * i + 2]);
    for (int i = 0; i < na; ++i)
      for (int l = i + 1; l < na; ++l) {
        T d[3] = {a[3 * i] - a[3 * l], a[3 * i + 1] - a[3 * l + 1], a[3 * i + 2] - a[3 * l + 2]};
        r[k++] = w * hinge(T(robot->min_uav_distance) - safe_norm(d));
      }
    return true;
  }
};

// (planning clearance + a little) - distance, hinged, for every body against every obstacle;
// distances are exact but piecewise smooth, so this residual is differentiated numerically
struct ClearanceResidual {
  const RobotParams* robot;
  const std::vector<Obstacle>* obstacles;
  double weight;
  int residuals() const {
    return static_cast<int>(obstacles->size()) * (1 + 2 * robot->n_aerial() + robot->n_ground());
  }
  bool operator()(double const* const* x, double* r) const {
    const Vec3 p(x[0][0], x[0][1], x[0][2]);
    const int na = robot->n_aerial();
    const BodyRadii& rad = robot->planning;
    const double extra = 0.01;
    int k = 0;
    for (const Obstacle& o : *obstacles) {
      r[k++] = weight * std::max(0.0, rad.platform + extra - o.distance(p));
      for (int i = 0; i < na; ++i) {
        const Vec3 a(x[1][3 * i], x[1][3 * i + 1], x[1][3 * i + 2]);
        r[k++] = weight * std::max(0.0, rad.uav + extra - o.distance(a));
        r[k++] = weight * std::max(0.0, rad.cable + extra - o.distance(a, p));
      }
      for (const Vec3& g : robot->ground_anchors)
        r[k++] = weight * std::max(0.0, rad.cable + extra - o.distance(g, p));
    }
    return true;
  }
};

struct Anchor {
  std::vector<double> target;
  double weight;
  bool operator()(double const* const* x, double* r) const {
    for (size_t i = 0; i < target.size(); ++i) r[i] = weight * (x[0][i] - target[i]);
    return true;
  }
};

}  // namespace

RepairResult repair_configuration(const RobotParams& robot, const std::vector<Obstacle>& obstacles,
                                  const Configuration& q0, bool fix_platform) {
  const int na = robot.n_aerial(), m = robot.n_cables();
  std::vector<double> p(q0.platform.data(), q0.platform.data() + 3), a, t(m);
  for (const Vec3& v : q0.aerial) a.insert(a.end(), v.data(), v.data() + 3);
  const TensionSolution ts = solve_tensions(robot, q0.platform, q0.aerial);
  for (int c = 0; c < m; ++c) t[c] = ts.feasible ? ts.tensions[c] : robot.tension_mid(c);
  const std::vector<double*> blocks{p.data(), a.data(), t.data()};
  const std::vector<int> sizes{3, 3 * na, m};

  ceres::Problem problem;
  auto add_auto = [&](auto functor, int residuals) {
    using F = decltype(functor);
    auto* cost = new ceres::DynamicAutoDiffCostFunction<F, 8>(new F(functor));
    for (int s : sizes) cost->AddParameterBlock(s);
    cost->SetNumResiduals(residuals);
    problem.AddResidualBlock(cost, nullptr, blocks);
  };
  add_auto(Equilibrium{&robot}, 3);
  const Limits limits{&robot, 10.0};
  add_auto(limits, limits.residuals());
  const ClearanceResidual clr{&robot, &obstacles, 10.0};
  if (clr.residuals() > 0) {  // (none without obstacles)
    auto* ccost = new ceres::DynamicNumericDiffCostFunction<ClearanceResidual, ceres::CENTRAL>(
        new ClearanceResidual(clr));
    ccost->AddParameterBlock(3);
    ccost->AddParameterBlock(3 * na);
    ccost->SetNumResiduals(clr.residuals());
    problem.AddResidualBlock(ccost, nullptr, p.data(), a.data());
  }
  // stay near the given configuration
  auto* anchor = new ceres::DynamicNumericDiffCostFunction<Anchor>(new Anchor{a, 0.05});
  anchor->AddParameterBlock(3 * na);
  anchor->SetNumResiduals(3 * na);
  problem.AddResidualBlock(anchor, nullptr, a.data());
  if (fix_platform) {
    problem.SetParameterBlockConstant(p.data());
  } else {
    auto* pa = new ceres::DynamicNumericDiffCostFunction<Anchor>(new Anchor{p, 0.2});
    pa->AddParameterBlock(3);
    pa->SetNumResiduals(3);
    problem.AddResidualBlock(pa, nullptr, p.data());
  }

  ceres::Solver::Options options;
  options.max_num_iterations = 100;
  options.linear_solver_type = ceres::DENSE_QR;
  options.logging_type = ceres::SILENT;
  options.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);

  RepairResult out;
  out.q.platform = Vec3(p[0], p[1], p[2]);
  for (int i = 0; i < na; ++i) {
    // exactly on the cable sphere
    Vec3 d = Vec3(a[3 * i], a[3 * i + 1], a[3 * i + 2]) - out.q.platform;
    out.q.aerial.push_back(out.q.platform + robot.aerial_cable_lengths[i] * d.normalized());
  }
  out.final_cost = summary.final_cost;
  out.iterations = static_cast<int>(summary.iterations.size());
  out.valid = check_configuration(robot, obstacles, out.q, robot.planning).valid();
  return out;
}

}  // namespace ctap::sampling
