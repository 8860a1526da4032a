#include "ctap/optim/transcription.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "ctap/model/lower_bound.hpp"
#include "ctap/model/statics.hpp"

namespace ctap::optim {

namespace {
constexpr double kInf = 1e20;

// The box obstacle o sweeps over [t0, t1] (its motion is linear between waypoints: the box of its
// places at both ends and at the waypoints between).
Obstacle swept_box(const Scenario& s, int o, double t0, double t1) {
  const Obstacle& ob = s.obstacles[o];
  std::vector<double> times{t0, t1};
  for (double t : ob.motion().times)
    if (t > t0 && t < t1) times.push_back(t);
  Aabb box{Vec3::Constant(INFINITY), Vec3::Constant(-INFINITY)};
  for (double t : times) {
    const Vec3 shift = ob.motion().offset(t) + s.obstacle_velocity * t;
    box.lo = box.lo.cwiseMin(ob.bounds().lo + shift);
    box.hi = box.hi.cwiseMax(ob.bounds().hi + shift);
  }
  return Obstacle::cuboid(
      Vec3(0.5 * (box.lo.x() + box.hi.x()), 0.5 * (box.lo.y() + box.hi.y()), box.lo.z()),
      box.hi - box.lo);
}
}  // namespace

int interval_count(const Scenario& scenario, const TranscriptionOptions& options) {
  if (options.intervals > 0) return options.intervals;
  const double per = options.fixed_duration > 0.0
                         ? options.fixed_duration / options.fixed_interval
                         : path_length_lower_bound(scenario).length / options.knot_spacing;
  return std::clamp(static_cast<int>(std::ceil(per)), options.min_intervals, options.max_intervals);
}

Transcription::Transcription(const Scenario& scenario, const TranscriptionOptions& options,
                             const std::vector<char>& certified)
    : scenario_(scenario), options_(options) {
  const RobotParams& robot = scenario.robot;
  layout_.n_aerial = robot.n_aerial();
  layout_.n_ground = robot.n_ground();
  layout_.intervals = interval_count(scenario, options);
  const Layout& L = layout_;
  const int N = L.intervals;

  // where each obstacle is: for all time, or (time-indexed, at a fixed duration) the box it
  // sweeps over each interval, the last one's until the settling after it
  const bool timed = options.fixed_duration > 0.0 && scenario.obstacles_move();
  const int n_obstacles = static_cast<int>(scenario.obstacles.size());
  if (!timed) {
    geometries_ = scenario.obstacles;
  } else {
    const double T = options.fixed_duration;
    for (int o = 0; o < n_obstacles; ++o)
      for (int k = 0; k < N; ++k)
        geometries_.push_back(swept_box(scenario, o, k * T / N,
                                        k + 1 < N ? (k + 1) * T / N : T + options.settle_time));
  }

  // swept bodies: every body over every interval against every obstacle (those certified)
  int dual = L.duals_begin();
  size_t whole = 0;  // index among all
  for (int o = 0; o < n_obstacles; ++o) {
    const bool moves = scenario.obstacle_moves(o);
    for (int k = 0; k < N; ++k) {
      if (timed && moves && k * options.fixed_duration / N >= options.obstacle_horizon) break;
      const int geometry = timed ? o * N + k : o;
      const int F = static_cast<int>(geometries_[geometry].halfspaces().A.rows());
      auto add = [&](int kind, int index, double margin, std::vector<PointRef> pts) {
        if (certified.empty() || (whole < certified.size() && certified[whole])) {
          bodies_.push_back({o, geometry, k, kind, index, margin, std::move(pts), dual});
          dual += F;
        }
        ++whole;
      };
      const PointRef p0{L.p(k)}, p1{L.p(k + 1)};
      add(0, 0, robot.planning.platform, {p0, p1});
      for (int i = 0; i < L.n_aerial; ++i) {
        const PointRef a0{L.a(i, k)}, a1{L.a(i, k + 1)};
        add(1, i, robot.planning.uav, {a0, a1});
        add(2, i, robot.planning.cable, {a0, p0, a1, p1});
      }
      for (int j = 0; j < L.n_ground; ++j)
        add(3, j, robot.planning.cable, {PointRef{-1, robot.ground_anchors[j]}, p0, p1});
    }
  }

  // variables and their bounds
  nlp_.n = dual;
  nlp_.x_lo = Eigen::VectorXd::Constant(nlp_.n, -kInf);
  nlp_.x_hi = Eigen::VectorXd::Constant(nlp_.n, kInf);
  const Aabb& ws = robot.workspace;
  for (int k = 0; k <= N; ++k) {
    for (int c = 0; c < 3; ++c) {
      nlp_.x_lo[L.p(k) + c] = ws.lo[c];
      nlp_.x_hi[L.p(k) + c] = ws.hi[c];
      for (int i = 0; i < L.n_aerial; ++i) {
        nlp_.x_lo[L.a(i, k) + c] = robot.uav_workspace.lo[c];
        nlp_.x_hi[L.a(i, k) + c] = robot.uav_workspace.hi[c];
      }
    }
    nlp_.x_lo[L.p(k) + 2] = std::max(ws.lo.z(), robot.min_height_platform);
    for (int i = 0; i < L.n_aerial; ++i)
      nlp_.x_lo[L.a(i, k) + 2] = std::max(robot.uav_workspace.lo.z(), robot.min_height_uav);
    for (int c = 0; c < robot.n_cables(); ++c) {
      nlp_.x_lo[L.t(c, k)] = robot.tension_min;
      // within the planning margin of each rating: executed tensions wander around the planned
      // ones, and the judge fails a cable over 1.1 x its rating
      nlp_.x_hi[L.t(c, k)] = robot.planning_tension_max(c);
    }
  }
  for (int c = 0; c < 3; ++c) {
    nlp_.x_lo[L.p(0) + c] = nlp_.x_hi[L.p(0) + c] = scenario.start[c];
    nlp_.x_lo[L.p(N) + c] = nlp_.x_hi[L.p(N) + c] = scenario.target[c];
    for (int i = 0; i < L.n_aerial; ++i)
      nlp_.x_lo[L.a(i, 0) + c] = nlp_.x_hi[L.a(i, 0) + c] = scenario.start_aerial[i][c];
  }
  nlp_.x_lo[L.time()] = 0.5;
  nlp_.x_hi[L.time()] = options.max_time;
  if (options.fixed_duration > 0.0)
    nlp_.x_lo[L.time()] = nlp_.x_hi[L.time()] = options.fixed_duration;
  for (int v = L.duals_begin(); v < nlp_.n; ++v) nlp_.x_lo[v] = 0.0;
  // a box's planes all have certificates in [0, 1]^6 (n = lambda+ - lambda-): bounding them cuts
  // off no plane, only the degenerate growth of opposite pairs
  for (const SweptBody& s : bodies_)
    if (geometries_[s.geometry].is_cuboid())
      for (int f = 0; f < 6; ++f) nlp_.x_hi[s.dual + f] = 1.0;

  // constraints and costs
  const double margin = options.speed_margin;
  nlp_.blocks.push_back(make_closure(L, robot));
  nlp_.blocks.push_back(make_equilibrium(L, robot));
  nlp_.blocks.push_back(make_uav_speed(L, margin * robot.max_speed_aerial));
  nlp_.blocks.push_back(make_winch_rate(L, robot, margin * robot.max_rate_winch));
  if (L.n_aerial > 1) nlp_.blocks.push_back(make_uav_separation(L, robot.min_uav_distance));
  if (!bodies_.empty()) nlp_.blocks.push_back(make_obstacle_avoidance(bodies_, geometries_));
  const CostWeights& w = options.weights;
  nlp_.costs.push_back(make_path_cost(L, w.path));
  nlp_.costs.push_back(make_aerial_cost(L, w.aerial));
  nlp_.costs.push_back(make_tension_cost(L, robot, w.tension));
  nlp_.costs.push_back(make_time_cost(L, w.time));
}

Trajectory Transcription::straight_line_guess() const {
  const RobotParams& robot = scenario_.robot;
  Trajectory tr = Trajectory::for_robot(robot);
  const int N = layout_.intervals;
  const double duration = (scenario_.target - scenario_.start).norm() /
                          (options_.speed_margin * robot.max_speed_aerial);
  for (int k = 0; k <= N; ++k) {
    const double s = static_cast<double>(k) / N;
    Configuration q{scenario_.start + s * (scenario_.target - scenario_.start), {}};
    for (int i = 0; i < robot.n_aerial(); ++i)
      q.aerial.push_back(q.platform + (scenario_.start_aerial[i] - scenario_.start));
    tr.push_back(s * std::max(duration, 1.0), q, winch_lengths(robot, q.platform));
  }
  return tr;
}

Eigen::VectorXd Transcription::initial_point(const Trajectory& guess) const {
  const RobotParams& robot = scenario_.robot;
  const Layout& L = layout_;
  const int N = L.intervals;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(nlp_.n);
  const double t0 = guess.t.front(), dur = std::max(guess.duration(), 1e-6);
  for (int k = 0; k <= N; ++k) {
    Configuration q = guess.configuration_at(t0 + dur * k / N);
    // keep the UAVs on their cable spheres
    for (int i = 0; i < L.n_aerial; ++i) {
      Vec3 d = q.aerial[i] - q.platform;
      if (d.norm() < 1e-9) d = Vec3::UnitZ();
      q.aerial[i] = q.platform + robot.aerial_cable_lengths[i] * d.normalized();
    }
    x.segment<3>(L.p(k)) = q.platform;
    for (int i = 0; i < L.n_aerial; ++i) x.segment<3>(L.a(i, k)) = q.aerial[i];
    const TensionSolution ts = solve_tensions(robot, q.platform, q.aerial);
    for (int c = 0; c < robot.n_cables(); ++c) {
      x[L.t(c, k)] = ts.feasible ? ts.tensions[c] : robot.tension_mid(c);
    }
  }
  // T: the guess's duration, but no less than the speed limits need for these knots
  double T = guess.duration();
  for (int k = 0; k < N; ++k) {
    for (int i = 0; i < L.n_aerial; ++i)
      T = std::max(T, N * (x.segment<3>(L.a(i, k + 1)) - x.segment<3>(L.a(i, k))).norm() /
                          (options_.speed_margin * robot.max_speed_aerial));
    for (int j = 0; j < L.n_ground; ++j) {
      const Vec3& g = robot.ground_anchors[j];
      const double dl =
          (g - Vec3(x.segment<3>(L.p(k + 1)))).norm() - (g - Vec3(x.segment<3>(L.p(k)))).norm();
      T = std::max(T, N * std::abs(dl) / (options_.speed_margin * robot.max_rate_winch));
    }
  }
  x[L.time()] = std::clamp(T, nlp_.x_lo[L.time()], nlp_.x_hi[L.time()]);
  // respect the variable bounds (fixed start and target included)
  x = x.cwiseMax(nlp_.x_lo).cwiseMin(nlp_.x_hi);
  set_duals_from_geometry(x);
  return x;
}

namespace {

// The separating plane of largest margin between points and an axis-aligned box, as a box
// certificate lambda (rows +x +y +z -x -y -z): maximise m(n) = min_j n.e_j - max_{y in box} n.y
// over unit n. Apart, the maximiser is the direction of the shortest vector between the points'
// hull and the box (hull_box_distance, exact); where they meet, supergradient ascent (m is
// concave) from the best face normal gives the plane of least penetration. Interior-point solvers
// converge much faster from this plane than from a face normal: the optimum's certificates are
// mostly edge and corner planes.
Eigen::Matrix<double, 6, 1> box_certificate(const std::vector<Vec3>& pts, const Aabb& box, Vec3 n) {
  Vec3 best = n;
  if (!(hull_box_distance(pts.data(), static_cast<int>(pts.size()), box, &best) > 0.0)) {
    auto margin = [&](const Vec3& d, Vec3* grad) {
      const Vec3 y = (d.array() > 0).select(box.hi, box.lo);  // the box's support point
      double m = kInf;
      for (const Vec3& e : pts)
        if (d.dot(e) < m) {
          m = d.dot(e);
          if (grad) *grad = e - y;
        }
      return m - d.dot(y);
    };
    Vec3 g = Vec3::Zero();
    double best_m = margin(n, &g);  // g: a supergradient at n, kept for the next step
    for (int it = 0; it < 40; ++it) {
      const Vec3 step = n + (0.5 / (it + 1)) * g / std::max(g.norm(), 1e-12);
      if (step.norm() < 1e-12) break;
      n = step.normalized();
      const double m = margin(n, &g);
      if (m > best_m) {
        best_m = m;
        best = n;
      }
    }
  }
  // just inside |A^T lambda| <= 1, so the solver does not start on that constraint
  best *= 0.98;
  Eigen::Matrix<double, 6, 1> lambda;
  lambda << best.cwiseMax(0.0), (-best).cwiseMax(0.0);
  return lambda;
}

}  // namespace

void Transcription::set_duals_from_geometry(Eigen::VectorXd& x) const {
  std::vector<Vec3> pts;
  for (const SweptBody& s : bodies_) {
    const Obstacle& obstacle = geometries_[s.geometry];
    const Halfspaces& h = obstacle.halfspaces();
    const int F = static_cast<int>(h.A.rows());
    pts.clear();
    for (const PointRef& e : s.points) pts.push_back(e.eval(x.data()));
    // the face whose plane best separates all points of the body
    int best = 0;
    double best_sep = -kInf;
    for (int f = 0; f < F; ++f) {
      double sep = kInf;
      for (const Vec3& e : pts) sep = std::min(sep, h.A.row(f).dot(e) - h.b[f]);
      if (sep > best_sep) {
        best_sep = sep;
        best = f;
      }
    }
    x.segment(s.dual, F).setZero();
    if (obstacle.is_cuboid() && options_.max_margin_certificates) {
      x.segment<6>(s.dual) = box_certificate(pts, obstacle.bounds(), h.A.row(best).transpose());
    } else {
      x[s.dual + best] = 1.0;  // convex meshes: the best face's plane
    }
  }
}

namespace {

// hess^-1 g for the barrier's Hessian (positive definite on the set): Cholesky in loops (a box's
// 6 x 6 system; Eigen's pivoting LDLT took a third of the centring)
template <class Mat, class Vec>
Vec newton_step(const Mat& hess, const Vec& g) {
  const int n = static_cast<int>(g.size());
  Mat H = hess;
  Vec x = g;
  for (int j = 0; j < n; ++j) {
    double d = H(j, j);
    for (int p = 0; p < j; ++p) d -= H(j, p) * H(j, p);
    if (!(d > 0.0)) return hess.ldlt().solve(g);  // rounding: the pivoting factorization
    H(j, j) = std::sqrt(d);
    const double inv = 1.0 / H(j, j);
    for (int i = j + 1; i < n; ++i) {
      double v = H(i, j);
      for (int p = 0; p < j; ++p) v -= H(i, p) * H(j, p);
      H(i, j) = v * inv;
    }
  }
  for (int j = 0; j < n; ++j) {  // L y = g, then L^T x = y
    for (int p = 0; p < j; ++p) x[j] -= H(j, p) * x[p];
    x[j] /= H(j, j);
  }
  for (int j = n; j-- > 0;) {
    for (int i = j + 1; i < n; ++i) x[j] -= H(i, j) * x[i];
    x[j] /= H(j, j);
  }
  return x;
}

// One body's certificate moved to the analytic centre of its feasible set (see
// center_certificates) in vectors of at most MaxF faces (fixed capacity: no heap allocation for
// boxes, which the centring meets most), for a body's points against the obstacle's faces h.
// False: no strictly feasible start near lambda.
template <int MaxF>
bool center_certificate(const Halfspaces& h, const std::vector<Vec3>& points, double margin,
                        bool boxed, Eigen::Ref<Eigen::VectorXd> lambda) {
  using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, MaxF, 1>;
  using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, MaxF, MaxF>;
  const int F = static_cast<int>(h.A.rows());
  std::vector<Vec> c;  // A e - b at each point
  for (const Vec3& e : points) c.push_back(h.A * e - h.b);
  const Mat M = h.A * h.A.transpose();
  // the barrier of the set {lambda > 0 (< 1), |A^T lambda|^2 < 1, c_q . lambda > margin}
  auto barrier = [&](const Vec& l, Vec* grad, Mat* hess) {
    if ((l.array() <= 0.0).any() || (boxed && (l.array() >= 1.0).any())) return kInf;
    const Vec Ml = M * l;
    const double q = 1.0 - l.dot(Ml);
    if (q <= 0.0) return kInf;
    double phi = -std::log(q);
    for (const Vec& cq : c) {
      const double sq = cq.dot(l) - margin;
      if (sq <= 0.0) return kInf;
      phi -= std::log(sq);
    }
    for (int f = 0; f < F; ++f) phi -= std::log(l[f]) + (boxed ? std::log(1.0 - l[f]) : 0.0);
    if (grad) {
      *grad = 2.0 * Ml / q;
      *hess = 2.0 * M / q + 4.0 * Ml * Ml.transpose() / (q * q);
      for (const Vec& cq : c) {
        const double sq = cq.dot(l) - margin;
        *grad -= cq / sq;
        *hess += cq * cq.transpose() / (sq * sq);
      }
      for (int f = 0; f < F; ++f) {
        (*grad)[f] -= 1.0 / l[f];
        (*hess)(f, f) += 1.0 / (l[f] * l[f]);
        if (boxed) {
          (*grad)[f] += 1.0 / (1.0 - l[f]);
          (*hess)(f, f) += 1.0 / ((1.0 - l[f]) * (1.0 - l[f]));
        }
      }
    }
    return phi;
  };
  // a strictly feasible start: the plane shrunk a little, every component lifted a little
  Vec l;
  double phi = kInf;
  for (double shrink : {0.95, 0.99, 0.999})
    for (double lift : {1e-2, 1e-3, 1e-4, 1e-5, 1e-6}) {
      if (phi < kInf) break;
      l = (shrink * lambda).array() + lift;
      phi = barrier(l, nullptr, nullptr);
    }
  if (phi >= kInf) return false;
  // damped Newton on the barrier (smooth, strictly convex on the set)
  Vec grad;
  Mat hess;
  for (int it = 0; it < 50; ++it) {
    barrier(l, &grad, &hess);
    const Vec d = -newton_step(hess, grad);
    const double decrement = -grad.dot(d);
    if (!(decrement > 1e-12)) break;
    double a = 1.0, trial = kInf;
    for (; a > 1e-8; a *= 0.5) {
      trial = barrier(l + a * d, nullptr, nullptr);
      if (trial <= phi - 0.25 * a * decrement) break;
    }
    if (a <= 1e-8) break;
    l += a * d;
    phi = trial;
  }
  lambda = l;
  return true;
}

}  // namespace

int Transcription::center_certificates(Eigen::VectorXd& x) const {
  int centered = 0;
  std::vector<Vec3> points;
  for (const SweptBody& s : bodies_) {
    const Obstacle& obstacle = geometries_[s.geometry];
    const Halfspaces& h = obstacle.halfspaces();
    const int F = static_cast<int>(h.A.rows());
    points.clear();
    for (const PointRef& e : s.points) points.push_back(e.eval(x.data()));
    auto lambda = x.segment(s.dual, F);
    const bool boxed = obstacle.is_cuboid();  // certificates also <= 1
    centered += F <= 6 ? center_certificate<6>(h, points, s.margin, boxed, lambda)
                       : center_certificate<Eigen::Dynamic>(h, points, s.margin, boxed, lambda);
  }
  return centered;
}

Trajectory Transcription::trajectory(const Eigen::VectorXd& x) const {
  const RobotParams& robot = scenario_.robot;
  const Layout& L = layout_;
  Trajectory tr = Trajectory::for_robot(robot);
  const double T = x[L.time()];
  for (int k = 0; k <= L.intervals; ++k) {
    Configuration q{x.segment<3>(L.p(k)), {}};
    for (int i = 0; i < L.n_aerial; ++i) q.aerial.push_back(x.segment<3>(L.a(i, k)));
    std::vector<double> t;
    for (int c = 0; c < robot.n_cables(); ++c) t.push_back(x[L.t(c, k)]);
    tr.push_back(T * k / L.intervals, q, winch_lengths(robot, q.platform), t);
  }
  return tr;
}

}  // namespace ctap::optim
