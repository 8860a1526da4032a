#include "optim/redundancy.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "model/statics.hpp"

namespace ctap::optim {

namespace {

double mid_tension(const RobotParams& robot, int c) {
  return 0.5 * (robot.tension_min + robot.tension_max(c));
}
double half_range(const RobotParams& robot, int c) {
  return 0.5 * (robot.tension_max(c) - robot.tension_min);
}

}  // namespace

Eigen::VectorXd regular_tensions(const RobotParams& robot, const Vec3& platform,
                                 const std::vector<Vec3>& aerial, bool* feasible) {
  const int m = robot.n_cables();
  const Matrix3X W = cable_directions(robot, platform, aerial);
  Eigen::VectorXd mid(m), w(m);  // w: the cost's weights 1 / half^2
  for (int c = 0; c < m; ++c) {
    mid[c] = mid_tension(robot, c);
    w[c] = 1.0 / (half_range(robot, c) * half_range(robot, c));
  }
  const TensionSolution ts = solve_tensions(robot, platform, aerial);
  *feasible = ts.feasible;
  if (ts.feasible && ts.closed_form) {
    // minimise sum w (t0 + lambda n - mid)^2 over the feasible segment
    const Eigen::VectorXd& n = ts.null_vector;
    const double lambda = -n.cwiseProduct(w).dot(ts.t0 - mid) / n.cwiseProduct(w).dot(n);
    return ts.t0 + std::clamp(lambda, ts.lambda_lo, ts.lambda_hi) * n;
  }
  // unconstrained: t = mid + D W^T (W D W^T)^-1 (f - W mid), D = diag(1 / w)
  const Eigen::VectorXd d = w.cwiseInverse();
  const Vec3 f(0.0, 0.0, robot.weight());
  const Eigen::Matrix3d S = W * d.asDiagonal() * W.transpose();
  const Eigen::VectorXd t = mid + d.asDiagonal() * W.transpose() * S.ldlt().solve(f - W * mid);
  if (!ts.feasible) return t;
  for (int c = 0; c < m; ++c)
    if (t[c] < robot.tension_min || t[c] > robot.tension_max(c)) return ts.tensions;
  return t;
}

RedundancyProblem::RedundancyProblem(const Transcription& tr, const Eigen::VectorXd& x)
    : tr_(tr), robot_(tr.scenario().robot) {
  const Layout& L = tr.layout();
  const TranscriptionOptions& opt = tr.options();
  N_ = L.intervals;
  n_aerial_ = L.n_aerial;
  m_ = robot_.n_cables();
  motion_scale_ = std::sqrt(opt.weights.aerial * N_);
  tension_scale_.resize(m_);
  mid_.resize(m_);
  for (int c = 0; c < m_; ++c) {
    mid_[c] = mid_tension(robot_, c);
    tension_scale_[c] = std::sqrt(opt.weights.tension / (m_ * L.knots())) / half_range(robot_, c);
  }
  time_weight_ = opt.weights.time;
  step_per_second_ = opt.speed_margin * robot_.max_speed_aerial / N_;
  start_.u.assign(N_ + 1, std::vector<Vec3>(n_aerial_));
  for (int k = 0; k <= N_; ++k) {
    platform_.push_back(x.segment<3>(L.p(k)));
    for (int i = 0; i < n_aerial_; ++i) {
      const Vec3 d = Vec3(x.segment<3>(L.a(i, k))) - platform_[k];
      start_.u[k][i] = d.norm() > 1e-9 ? Vec3(d.normalized()) : Vec3::UnitZ();
    }
  }
  // the winches follow the platform path, so their rate limit bounds T from below
  T_min_ = tr.nlp().x_lo[L.time()];
  T_max_ = tr.nlp().x_hi[L.time()];
  const double winch_rate = opt.speed_margin * robot_.max_rate_winch;
  for (int k = 0; k < N_; ++k)
    for (const Vec3& g : robot_.ground_anchors)
      T_min_ = std::max(
          T_min_,
          N_ * std::abs((g - platform_[k + 1]).norm() - (g - platform_[k]).norm()) / winch_rate);
  start_.T = std::clamp(x[L.time()], T_min_, std::max(T_min_, T_max_));
}

Vec3 RedundancyProblem::aerial(const State& s, int k, int i) const {
  return platform_[k] + robot_.aerial_cable_lengths[i] * s.u[k][i];
}

void RedundancyProblem::tangent_basis(const Vec3& u, Vec3& b1, Vec3& b2) const {
  b1 = u.unitOrthogonal();
  b2 = u.cross(b1);
}

Eigen::VectorXd RedundancyProblem::tension_residuals(int k, const std::vector<Vec3>& uk) const {
  std::vector<Vec3> a(n_aerial_);
  for (int i = 0; i < n_aerial_; ++i) a[i] = platform_[k] + robot_.aerial_cable_lengths[i] * uk[i];
  bool feasible = false;
  const Eigen::VectorXd t = regular_tensions(robot_, platform_[k], a, &feasible);
  return tension_scale_.cwiseProduct(t - mid_);
}

RedundancyProblem::State RedundancyProblem::retract(const State& s,
                                                    const Eigen::VectorXd& d) const {
  State out = s;
  for (int k = 1; k <= N_; ++k)
    for (int i = 0; i < n_aerial_; ++i) {
      Vec3 b1, b2;
      tangent_basis(s.u[k][i], b1, b2);
      const int c = column(k, i);
      out.u[k][i] = (s.u[k][i] + d[c] * b1 + d[c + 1] * b2).normalized();
    }
  out.T = std::clamp(s.T + d[dimension() - 1], T_min_, std::max(T_min_, T_max_));
  return out;
}

double RedundancyProblem::cost(const State& s) const {
  double f = time_weight_ * s.T;
  for (int k = 0; k < N_; ++k)
    for (int i = 0; i < n_aerial_; ++i) {
      const double step = (aerial(s, k + 1, i) - aerial(s, k, i)).norm();
      const double over = std::max(0.0, step - step_per_second_ * s.T);
      f += motion_scale_ * motion_scale_ * step * step +
           speed_penalty_ * speed_penalty_ * over * over;
    }
  for (int k = 1; k <= N_; ++k) f += tension_residuals(k, s.u[k]).squaredNorm();
  return f;
}

void RedundancyProblem::linearize(const State& s, Eigen::VectorXd& gradient,
                                  std::vector<Eigen::Triplet<double>>& hessian) const {
  const int n = dimension(), tcol = n - 1;
  gradient = Eigen::VectorXd::Zero(n);
  hessian.clear();
  std::vector<std::vector<Vec3>> basis(N_ + 1, std::vector<Vec3>(2 * n_aerial_));
  for (int k = 1; k <= N_; ++k)
    for (int i = 0; i < n_aerial_; ++i)
      tangent_basis(s.u[k][i], basis[k][2 * i], basis[k][2 * i + 1]);
  // adds residuals r with Jacobian J (columns `cols`, -1 for fixed) as 2 J^T r, 2 J^T J
  auto add = [&](const Eigen::VectorXd& r, const Eigen::MatrixXd& J, const std::vector<int>& cols) {
    for (size_t a = 0; a < cols.size(); ++a) {
      if (cols[a] < 0) continue;
      gradient[cols[a]] += 2.0 * J.col(a).dot(r);
      for (size_t b = 0; b < cols.size(); ++b)
        if (cols[b] >= 0) hessian.emplace_back(cols[a], cols[b], 2.0 * J.col(a).dot(J.col(b)));
    }
  };
  gradient[tcol] += time_weight_;
  // UAV motion and the speed penalty, per UAV and interval: columns (k: 2, k+1: 2, T)
  for (int k = 0; k < N_; ++k)
    for (int i = 0; i < n_aerial_; ++i) {
      const double Li = robot_.aerial_cable_lengths[i];
      const Vec3 step = aerial(s, k + 1, i) - aerial(s, k, i);
      std::vector<int> cols{k >= 1 ? column(k, i) : -1, k >= 1 ? column(k, i) + 1 : -1,
                            column(k + 1, i), column(k + 1, i) + 1, tcol};
      Eigen::Matrix<double, 3, 5> dstep = Eigen::Matrix<double, 3, 5>::Zero();
      if (k >= 1) {
        dstep.col(0) = -Li * basis[k][2 * i];
        dstep.col(1) = -Li * basis[k][2 * i + 1];
      }
      dstep.col(2) = Li * basis[k + 1][2 * i];
      dstep.col(3) = Li * basis[k + 1][2 * i + 1];
      add(motion_scale_ * step, motion_scale_ * dstep, cols);
      const double len = step.norm(), over = len - step_per_second_ * s.T;
      if (over > 0.0 && len > 1e-12) {
        Eigen::Matrix<double, 1, 5> J = (step / len).transpose() * dstep;
        J[4] = -step_per_second_;
        add(Eigen::VectorXd::Constant(1, speed_penalty_ * over), speed_penalty_ * J, cols);
      }
    }
  // tension regularity per knot: central differences along the knot's tangent coordinates (the
  // regular tensions have no closed-form derivative where a bound is active)
  const double h = 1e-6;
  for (int k = 1; k <= N_; ++k) {
    const Eigen::VectorXd r = tension_residuals(k, s.u[k]);
    Eigen::MatrixXd J(m_, 2 * n_aerial_);
    std::vector<int> cols;
    for (int i = 0; i < n_aerial_; ++i)
      for (int j = 0; j < 2; ++j) {
        std::vector<Vec3> plus = s.u[k], minus = s.u[k];
        plus[i] = (s.u[k][i] + h * basis[k][2 * i + j]).normalized();
        minus[i] = (s.u[k][i] - h * basis[k][2 * i + j]).normalized();
        J.col(2 * i + j) = (tension_residuals(k, plus) - tension_residuals(k, minus)) / (2 * h);
        cols.push_back(column(k, i) + j);
      }
    add(r, J, cols);
  }
}

std::vector<char> RedundancyProblem::feasible_knots(const State& s) const {
  std::vector<char> ok(N_ + 1);
  for (int k = 0; k <= N_; ++k) {
    std::vector<Vec3> a(n_aerial_);
    for (int i = 0; i < n_aerial_; ++i) a[i] = aerial(s, k, i);
    ok[k] = solve_tensions(robot_, platform_[k], a).feasible;
  }
  return ok;
}

void RedundancyProblem::write(const State& s, Eigen::VectorXd& x) const {
  const Layout& L = tr_.layout();
  double need = T_min_;
  for (int k = 0; k <= N_; ++k) {
    std::vector<Vec3> a(n_aerial_);
    for (int i = 0; i < n_aerial_; ++i) {
      a[i] = aerial(s, k, i);
      x.segment<3>(L.a(i, k)) = a[i];
      if (k > 0) need = std::max(need, (a[i] - aerial(s, k - 1, i)).norm() / step_per_second_);
    }
    bool feasible = false;
    Eigen::VectorXd t = regular_tensions(robot_, platform_[k], a, &feasible);
    for (int c = 0; c < m_; ++c)
      x[L.t(c, k)] = std::clamp(t[c], robot_.tension_min, robot_.tension_max(c));
  }
  x[L.time()] = std::min(need, T_max_);
}

RedundancyResult resolve_redundancy(const Transcription& tr, Eigen::VectorXd& x,
                                    int max_iterations) {
  const RedundancyProblem problem(tr, x);
  RedundancyProblem::State s = problem.start();
  const std::vector<char> feasible0 = problem.feasible_knots(s);
  RedundancyResult result;
  double f = problem.cost(s), damping = 1e-3;
  result.cost_before = f;
  Eigen::VectorXd g;
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
  const int n = problem.dimension();
  for (int it = 0; it < max_iterations; ++it) {
    problem.linearize(s, g, entries);
    Eigen::SparseMatrix<double> H(n, n);
    H.setFromTriplets(entries.begin(), entries.end());
    const Eigen::VectorXd diag = H.diagonal();
    bool accepted = false;
    for (int attempt = 0; attempt < 8 && !accepted; ++attempt) {
      Eigen::SparseMatrix<double> A = H;
      for (int j = 0; j < n; ++j) A.coeffRef(j, j) += damping * (1.0 + diag[j]);
      ldlt.compute(A);
      if (ldlt.info() != Eigen::Success) {
        damping *= 4.0;
        continue;
      }
      const RedundancyProblem::State trial = problem.retract(s, -ldlt.solve(g));
      // a knot with feasible tensions keeps them: the solve's equilibrium stays satisfiable
      const std::vector<char> feasible = problem.feasible_knots(trial);
      bool keeps = true;
      for (size_t k = 0; k < feasible.size(); ++k) keeps = keeps && (feasible[k] || !feasible0[k]);
      const double ft = keeps ? problem.cost(trial) : f;
      if (ft < f) {
        accepted = true;
        const double decrease = (f - ft) / f;
        s = trial;
        f = ft;
        damping = std::max(damping / 3.0, 1e-9);
        ++result.iterations;
        if (decrease < 1e-6) it = max_iterations;
      } else {
        damping *= 4.0;
      }
    }
    if (!accepted) break;
  }
  result.cost_after = f;
  problem.write(s, x);
  return result;
}

}  // namespace ctap::optim
