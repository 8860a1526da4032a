#include "ctap/optim/redundancy.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include "ctap/model/statics.hpp"

namespace ctap::optim {

namespace {

// The separating plane of a body's certificate in x: normal . e >= offset (+ the body's margin)
// for every point e of the body on its side.
struct CertificatePlane {
  Vec3 normal;
  double offset;
};
CertificatePlane certificate_plane(const Transcription& tr, const SweptBody& body,
                                   const Eigen::VectorXd& x) {
  const Halfspaces& hs = tr.geometries()[body.geometry].halfspaces();
  const Eigen::VectorXd lambda = x.segment(body.dual, hs.A.rows());
  return {hs.A.transpose() * lambda, hs.b.dot(lambda)};
}

// Four cables with no feasible tensions: the point of t0 + lambda n nearest the bounds (least
// squared violation; convex and piecewise quadratic in lambda, so the root of its derivative on
// the piece where it changes sign).
Eigen::Vector4d least_violation(const TensionSegment& seg, const Eigen::Vector4d& lo,
                                const Eigen::Vector4d& hi) {
  const Eigen::Vector4d &t0 = seg.t0, &n = seg.n;
  std::array<double, 8> breaks;
  int nb = 0;
  for (int c = 0; c < 4; ++c)
    if (std::abs(n[c]) > 1e-12) {
      breaks[nb++] = (lo[c] - t0[c]) / n[c];
      breaks[nb++] = (hi[c] - t0[c]) / n[c];
    }
  for (int j = 1; j < nb; ++j)  // insertion sort of at most 8
    for (int q = j; q > 0 && breaks[q] < breaks[q - 1]; --q) std::swap(breaks[q], breaks[q - 1]);
  auto violation = [&](double lambda) {
    const Eigen::Vector4d t = t0 + lambda * n;
    return ((lo - t).cwiseMax(0.0) + (t - hi).cwiseMax(0.0)).squaredNorm();
  };
  if (nb == 0) return t0;  // n = 0 cannot be: W has rank 3
  double best = breaks[0], best_v = violation(best);
  for (int j = 0; j <= nb; ++j) {
    const double a = j == 0 ? breaks[0] - 1e6 : breaks[j - 1];
    const double b = j == nb ? breaks[nb - 1] + 1e6 : breaks[j];
    const Eigen::Vector4d tm = t0 + 0.5 * (a + b) * n;  // the piece's active bounds
    double num = 0.0, den = 0.0;
    for (int c = 0; c < 4; ++c) {
      if (tm[c] >= lo[c] && tm[c] <= hi[c]) continue;
      num += n[c] * (t0[c] - (tm[c] < lo[c] ? lo[c] : hi[c]));
      den += n[c] * n[c];
    }
    if (den <= 0.0) continue;
    const double lambda = std::clamp(-num / den, a, b);
    const double v = violation(lambda);
    if (v < best_v) {
      best_v = v;
      best = lambda;
    }
  }
  return t0 + best * n;
}

// Four cables' regular tensions, fixed-size (the resolve evaluates these thousands of times),
// with what their derivatives need.
struct Regular4 {
  Eigen::Matrix<double, 3, 4> W;  // unit cable directions from the platform
  Eigen::Vector4d t;
  bool feasible = false;
  Eigen::Vector4d n;    // feasible: the segment's direction (W n = 0) ...
  bool at_end = false;  // ... and whether t is at one of its ends, not inside
  Eigen::Vector4d d;    // D: the squared half-ranges
  // set by derivative_data: the cable held at a bound at an end of the segment (-1: inside);
  // K = (W D W^T)^-1 inside, else the inverse of W without the active column; inside, the
  // equilibrium's multiplier nu, t = mid + D W^T nu
  int active = -1;
  Eigen::Matrix3d K;
  Vec3 nu;
};

// false: W is rank-deficient, use the general path
bool regular_tensions4(const RobotParams& robot, const Vec3& platform, const Vec3* aerial,
                       Regular4& out) {
  Eigen::Matrix<double, 3, 4>& W = out.W;
  Eigen::Vector4d lo, hi, mid, w;
  const int na = robot.n_aerial();
  for (int c = 0; c < 4; ++c) {
    const Vec3 anchor = c < na ? aerial[c] : robot.ground_anchors[c - na];
    W.col(c) = (anchor - platform).normalized();
    lo[c] = robot.tension_min;
    hi[c] = robot.planning_tension_max(c);
    mid[c] = robot.tension_mid(c);
    out.d[c] = robot.tension_half_range(c) * robot.tension_half_range(c);
    w[c] = 1.0 / out.d[c];
  }
  const TensionSegment seg = tension_segment(W, robot.weight(), lo, hi);
  if (!seg.valid) return false;
  out.feasible = seg.feasible();
  if (!out.feasible) {
    out.t = least_violation(seg, lo, hi);
    return true;
  }
  // minimise sum w (t0 + lambda n - mid)^2 over the feasible segment
  const double free = -seg.n.cwiseProduct(w).dot(seg.t0 - mid) / seg.n.cwiseProduct(w).dot(seg.n);
  const double lambda = std::clamp(free, seg.lambda_lo, seg.lambda_hi);
  out.t = seg.t0 + lambda * seg.n;
  out.n = seg.n;
  out.at_end = lambda != free;
  return true;
}

// What regular_tension_change needs of feasible tensions r (only the Jacobian's evaluations pay
// for it); false where there is no closed form: the three cables besides the one at its bound do
// not span space.
bool derivative_data(const RobotParams& robot, Regular4& r) {
  if (!r.at_end) {
    r.active = -1;
    Eigen::Vector4d mid;
    for (int c = 0; c < 4; ++c) mid[c] = robot.tension_mid(c);
    const Eigen::Matrix3d S = r.W * r.d.asDiagonal() * r.W.transpose();
    r.K = S.inverse();
    r.nu = r.K * (Vec3(0.0, 0.0, robot.weight()) - r.W * mid);
    return true;
  }
  double nearest = std::numeric_limits<double>::infinity();
  for (int c = 0; c < 4; ++c) {
    if (std::abs(r.n[c]) < 1e-12) continue;
    const double gap = std::min(std::abs(r.t[c] - robot.tension_min),
                                std::abs(r.t[c] - robot.planning_tension_max(c)));
    if (gap < nearest) {
      nearest = gap;
      r.active = c;
    }
  }
  Eigen::Matrix3d M;
  for (int c = 0, col = 0; c < 4; ++c)
    if (c != r.active) M.col(col++) = r.W.col(c);
  if (!(std::abs(M.determinant()) > 1e-9)) return false;
  r.K = M.inverse();
  return true;
}

// The change of feasible regular tensions for a change dW of the cable directions, from the
// optimality conditions. Interior: t = mid + D W^T nu with W t = f, so
// dt = D dW^T nu - D W^T (W D W^T)^-1 (dW t + W D dW^T nu). At an end of the segment the active
// cable keeps its bound and the other three the equilibrium: W_-a dt_-a = -dW t.
Eigen::Vector4d regular_tension_change(const Regular4& r, const Eigen::Matrix<double, 3, 4>& dW) {
  Eigen::Vector4d dt;
  if (r.active < 0) {
    const Eigen::Vector4d dWnu = r.d.cwiseProduct(dW.transpose() * r.nu);  // D dW^T nu
    dt = dWnu - r.d.asDiagonal() * r.W.transpose() * (r.K * (dW * r.t + r.W * dWnu));
  } else {
    const Vec3 rest = -r.K * (dW * r.t);
    for (int c = 0, j = 0; c < 4; ++c) dt[c] = c == r.active ? 0.0 : rest[j++];
  }
  return dt;
}

bool regular_tensions4(const RobotParams& robot, const Vec3& platform, const Vec3* aerial,
                       Eigen::Vector4d& t, bool* feasible) {
  Regular4 r;
  if (!regular_tensions4(robot, platform, aerial, r)) return false;
  t = r.t;
  *feasible = r.feasible;
  return true;
}

// Three cables: the equilibrium's only tensions, t = W^-1 f, with W the unit cable directions;
// false where W is (nearly) singular.
bool tensions3(const RobotParams& robot, const Vec3& platform, const Vec3* aerial,
               Eigen::Matrix3d& W, Vec3& t) {
  const int na = robot.n_aerial();
  for (int c = 0; c < 3; ++c) {
    const Vec3 anchor = c < na ? aerial[c] : robot.ground_anchors[c - na];
    W.col(c) = (anchor - platform).normalized();
  }
  if (!(std::abs(W.determinant()) > 1e-9)) return false;
  t = W.inverse() * Vec3(0.0, 0.0, robot.weight());
  return true;
}

// The tensions of m cables (W their unit directions) nearest mid-range in the weighted sense:
// t = mid + D W^T nu, nu = K (f - W mid), K = (W D W^T)^-1, D = diag(half-range^2), and whether
// they lie within the planning bounds (and balance the weight: interior).
struct WeightedMinimiser {
  WeightedMinimiser(const RobotParams& robot, const Matrix3X& W) {
    const int m = static_cast<int>(W.cols());
    d.resize(m);
    mid.resize(m);
    lo.resize(m);
    hi.resize(m);
    for (int c = 0; c < m; ++c) {
      mid[c] = robot.tension_mid(c);
      d[c] = robot.tension_half_range(c) * robot.tension_half_range(c);
      lo[c] = robot.tension_min;
      hi[c] = robot.planning_tension_max(c);
    }
    const Vec3 f(0.0, 0.0, robot.weight());
    const Eigen::Matrix3d S = W * d.asDiagonal() * W.transpose();
    regular = std::abs(S.determinant()) > 1e-12;
    K.compute(S);
    nu = K.solve(f - W * mid);
    t = mid + d.asDiagonal() * W.transpose() * nu;
    within = (t.array() >= lo.array()).all() && (t.array() <= hi.array()).all();
    interior = within && (W * t - f).norm() <= 1e-9 * (1.0 + f.norm());
  }
  Eigen::VectorXd d, mid, lo, hi, t;
  Eigen::LDLT<Eigen::Matrix3d> K;
  Vec3 nu;
  bool regular = false, within = false, interior = false;
};

}  // namespace

Eigen::VectorXd regular_tensions(const RobotParams& robot, const Vec3& platform,
                                 const std::vector<Vec3>& aerial, bool* feasible) {
  const int m = robot.n_cables();
  if (m == 4) {
    Eigen::Vector4d t;
    if (regular_tensions4(robot, platform, aerial.data(), t, feasible)) return t;
  }
  const Matrix3X W = cable_directions(robot, platform, aerial);
  const WeightedMinimiser w(robot, W);
  // within its bounds the minimiser shows the tensions feasible; only outside them is the
  // (costlier) general statics asked
  if (w.interior) {
    *feasible = true;
    return w.t;
  }
  const TensionSolution ts = solve_tensions(W, robot.weight(), w.lo, w.hi);
  *feasible = ts.feasible;
  if (!ts.feasible || w.within) return w.t;
  return ts.tensions;
}

namespace {
template <class T>
void grow(std::vector<T>& v, int size) {
  if (static_cast<int>(v.size()) < size) v.resize(std::max<size_t>(size, 2 * v.size()));
}
}  // namespace

double* RedundancyProblem::Residuals::begin(int n) {
  blocks.push_back({rows, n, ncols, 0, values});
  rows += n;
  grow(r, rows);
  return &r[rows - n];
}

double* RedundancyProblem::Residuals::column(int col) {
  Block& b = blocks.back();
  grow(cols, ncols + 1);
  cols[ncols++] = col;
  ++b.ncols;
  values += b.rows;
  grow(J, values);
  return &J[values - b.rows];
}

RedundancyProblem::RedundancyProblem(const Transcription& tr, const Eigen::VectorXd& x,
                                     const RedundancyOptions& options)
    : tr_(tr), options_(options), robot_(tr.scenario().robot) {
  const Layout& L = tr.layout();
  const TranscriptionOptions& opt = tr.options();
  N_ = L.intervals;
  n_aerial_ = L.n_aerial;
  m_ = robot_.n_cables();
  offset_.assign(N_ + 1, -1);
  for (int k = 1; k <= N_; ++k) {
    offset_[k] = dimension_;
    dimension_ += (platform_moves(k) ? 3 : 0) + 2 * n_aerial_;
  }
  ++dimension_;  // T
  // the separating planes of x's certificates, n . e >= offset for each body's points
  for (const SweptBody& body : tr.swept_bodies()) {
    const CertificatePlane plane = certificate_plane(tr, body, x);
    plane_normal_.push_back(plane.normal.transpose());
    plane_offset_.push_back(plane.offset + body.margin);
  }
  path_scale_ = std::sqrt(opt.weights.path * N_);
  motion_scale_ = std::sqrt(opt.weights.aerial * N_);
  tension_scale_.resize(m_);
  mid_.resize(m_);
  for (int c = 0; c < m_; ++c) {
    mid_[c] = robot_.tension_mid(c);
    tension_scale_[c] =
        std::sqrt(opt.weights.tension / (m_ * L.knots())) / robot_.tension_half_range(c);
  }
  time_weight_ = opt.weights.time;
  uav_step_per_second_ = opt.speed_margin * robot_.max_speed_aerial / N_;
  winch_step_per_second_ = opt.speed_margin * robot_.max_rate_winch / N_;
  start_.p.resize(N_ + 1);
  start_.u.assign(N_ + 1, std::vector<Vec3>(n_aerial_));
  for (int k = 0; k <= N_; ++k) {
    start_.p[k] = x.segment<3>(L.p(k));
    for (int i = 0; i < n_aerial_; ++i) {
      const Vec3 d = Vec3(x.segment<3>(L.a(i, k))) - start_.p[k];
      start_.u[k][i] = d.norm() > 1e-9 ? Vec3(d.normalized()) : Vec3::UnitZ();
    }
  }
  T_min_ = tr.nlp().x_lo[L.time()];
  T_max_ = tr.nlp().x_hi[L.time()];
  // a held platform path fixes the winch steps, whose rate limit then bounds T from below
  if (!options_.move_platform)
    for (int k = 0; k < N_; ++k)
      for (const Vec3& g : robot_.ground_anchors)
        T_min_ =
            std::max(T_min_, std::abs((g - start_.p[k + 1]).norm() - (g - start_.p[k]).norm()) /
                                 winch_step_per_second_);
  T_max_ = std::max(T_min_, T_max_);
  start_.T = std::clamp(x[L.time()], T_min_, T_max_);
}

Vec3 RedundancyProblem::aerial(const State& s, int k, int i) const {
  return s.p[k] + robot_.aerial_cable_lengths[i] * s.u[k][i];
}

void RedundancyProblem::tangent_basis(const Vec3& u, Vec3& b1, Vec3& b2) const {
  b1 = u.unitOrthogonal();
  b2 = u.cross(b1);
}

void RedundancyProblem::tension_residuals(const Vec3& p, const Vec3* u, double* r) const {
  std::vector<Vec3>& a = aerial_scratch_;
  a.resize(n_aerial_);
  for (int i = 0; i < n_aerial_; ++i) a[i] = p + robot_.aerial_cable_lengths[i] * u[i];
  bool feasible = false;
  // four or three cables without a heap allocation: the common cases, evaluated most
  Eigen::Vector4d t4;
  Eigen::Matrix3d W3;
  Vec3 t3;
  const bool four = m_ == 4 && regular_tensions4(robot_, p, a.data(), t4, &feasible);
  const bool three = m_ == 3 && tensions3(robot_, p, a.data(), W3, t3);
  const Eigen::VectorXd t_general =
      four || three ? Eigen::VectorXd() : regular_tensions(robot_, p, a, &feasible);
  const double* t = four ? t4.data() : three ? t3.data() : t_general.data();
  for (int c = 0; c < m_; ++c) {
    r[c] = tension_scale_[c] * (t[c] - mid_[c]);
    r[m_ + c] = tension_penalty_ * (std::max(0.0, robot_.tension_min - t[c]) +
                                    std::max(0.0, t[c] - robot_.planning_tension_max(c)));
  }
}

template <class Directions, class Column>
void RedundancyProblem::direction_columns(const State& s, int k,
                                          const std::vector<std::array<Vec3, 2>>& basis,
                                          const Directions& W, Column&& column) const {
  Directions dW(3, W.cols());
  if (platform_moves(k))  // the ground cables turn about their anchors; a UAV's is its u
    for (int j = 0; j < 3; ++j) {
      dW.setZero();
      for (int c = n_aerial_; c < m_; ++c) {
        const Vec3 w = W.col(c);
        const double len = (robot_.ground_anchors[c - n_aerial_] - s.p[k]).norm();
        dW.col(c) = -(Vec3::Unit(j) - w * w[j]) / len;
      }
      column(p_column(k) + j, dW);
    }
  for (int i = 0; i < n_aerial_; ++i)
    for (int j = 0; j < 2; ++j) {
      dW.setZero();
      dW.col(i) = basis[k * n_aerial_ + i][j];  // d normalize(u + h b) / dh, b orthogonal to u
      column(u_column(k, i) + j, dW);
    }
}

bool RedundancyProblem::analytic_tensions(const State& s, int k,
                                          const std::vector<std::array<Vec3, 2>>& basis,
                                          Residuals& out) const {
  if (m_ == 3) return analytic_tensions3(s, k, basis, out);
  if (m_ >= 5) return analytic_tensions_many(s, k, basis, out);
  if (m_ != 4) return false;
  std::vector<Vec3>& a = aerial_scratch_;
  a.resize(n_aerial_);
  for (int i = 0; i < n_aerial_; ++i) a[i] = aerial(s, k, i);
  Regular4 reg;
  if (!regular_tensions4(robot_, s.p[k], a.data(), reg) || !reg.feasible ||
      !derivative_data(robot_, reg))
    return false;
  // the regularity residuals; those of the bounds are zero within them and left out
  double* r = out.begin(m_);
  for (int c = 0; c < m_; ++c) r[c] = tension_scale_[c] * (reg.t[c] - mid_[c]);
  auto column = [&](int col, const Eigen::Matrix<double, 3, 4>& dW) {
    const Eigen::Vector4d dt = regular_tension_change(reg, dW);
    double* J = out.column(col);
    for (int c = 0; c < m_; ++c) J[c] = tension_scale_[c] * dt[c];
  };
  direction_columns(s, k, basis, reg.W, column);
  return true;
}

bool RedundancyProblem::analytic_tensions_many(const State& s, int k,
                                               const std::vector<std::array<Vec3, 2>>& basis,
                                               Residuals& out) const {
  // regular_tensions' tensions: the weighted minimiser where it lies within the bounds, else
  // the centroid of the vertices
  std::vector<Vec3>& a = aerial_scratch_;
  a.resize(n_aerial_);
  for (int i = 0; i < n_aerial_; ++i) a[i] = aerial(s, k, i);
  const Matrix3X W = cable_directions(robot_, s.p[k], a);
  const WeightedMinimiser w(robot_, W);
  if (!w.regular) return false;
  const bool interior = w.interior;
  const Eigen::VectorXd& d = w.d;
  const Vec3& nu = w.nu;
  Eigen::VectorXd t = w.t;
  TensionVertices& v = vertices_scratch_;
  if (!interior) {
    if (!tension_vertices(W, Vec3(0.0, 0.0, robot_.weight()), w.lo, w.hi, v) || v.count() == 0)
      return false;
    t.setZero();
    for (int j = 0; j < v.count(); ++j) t += Eigen::Map<const Eigen::VectorXd>(&v.t[j * m_], m_);
    t /= static_cast<double>(v.count());
  }
  double* r = out.begin(m_);
  for (int c = 0; c < m_; ++c) r[c] = tension_scale_[c] * (t[c] - mid_[c]);
  Eigen::VectorXd dt(m_);
  auto column = [&](int col, const Matrix3X& dW) {
    if (interior) {
      // dt = D dW^T nu - D W^T K (dW t + W D dW^T nu), from W t = f and t = mid + D W^T nu
      const Eigen::VectorXd dWnu = d.cwiseProduct(dW.transpose() * nu);
      dt = dWnu - d.asDiagonal() * (W.transpose() * w.K.solve(dW * t + W * dWnu));
    } else {
      // each vertex keeps its cables at their bounds and the three free ones in equilibrium:
      // W_free dt_free = -dW t_vertex; the centroid moves by the vertices' mean
      dt.setZero();
      for (int j = 0; j < v.count(); ++j) {
        const Vec3 change =
            -v.inverse[j] * (dW * Eigen::Map<const Eigen::VectorXd>(&v.t[j * m_], m_));
        for (int c = 0; c < 3; ++c) dt[v.free[j][c]] += change[c];
      }
      dt /= static_cast<double>(v.count());
    }
    double* J = out.column(col);
    for (int c = 0; c < m_; ++c) J[c] = tension_scale_[c] * dt[c];
  };
  direction_columns(s, k, basis, W, column);
  return true;
}

bool RedundancyProblem::analytic_tensions3(const State& s, int k,
                                           const std::vector<std::array<Vec3, 2>>& basis,
                                           Residuals& out) const {
  std::vector<Vec3>& a = aerial_scratch_;
  a.resize(n_aerial_);
  for (int i = 0; i < n_aerial_; ++i) a[i] = aerial(s, k, i);
  Eigen::Matrix3d W;
  Vec3 t;
  if (!tensions3(robot_, s.p[k], a.data(), W, t)) return false;
  for (int c = 0; c < 3; ++c)
    if (t[c] < robot_.tension_min || t[c] > robot_.planning_tension_max(c)) return false;
  // the regularity residuals (those of the bounds are zero within them); W t = f gives
  // dt = -W^-1 dW t
  const Eigen::Matrix3d Winv = W.inverse();
  double* r = out.begin(3);
  for (int c = 0; c < 3; ++c) r[c] = tension_scale_[c] * (t[c] - mid_[c]);
  auto column = [&](int col, const Eigen::Matrix3d& dW) {
    const Vec3 dt = -Winv * (dW * t);
    double* J = out.column(col);
    for (int c = 0; c < 3; ++c) J[c] = tension_scale_[c] * dt[c];
  };
  direction_columns(s, k, basis, W, column);
  return true;
}

RedundancyProblem::State RedundancyProblem::retract(const State& s,
                                                    const Eigen::VectorXd& d) const {
  State out = s;
  for (int k = 1; k <= N_; ++k) {
    if (platform_moves(k)) out.p[k] += d.segment<3>(p_column(k));
    for (int i = 0; i < n_aerial_; ++i) {
      Vec3 b1, b2;
      tangent_basis(s.u[k][i], b1, b2);
      const int c = u_column(k, i);
      out.u[k][i] = (s.u[k][i] + d[c] * b1 + d[c + 1] * b2).normalized();
    }
  }
  out.T = std::clamp(s.T + d[dimension_ - 1], T_min_, T_max_);
  return out;
}

void RedundancyProblem::evaluate(const State& s, Residuals& out, bool jacobians) const {
  const Layout& L = tr_.layout();
  const int tcol = dimension_ - 1;
  out.clear();
  out.linear = time_weight_ * s.T;
  std::vector<std::array<Vec3, 2>>& basis = basis_scratch_;  // only the Jacobians use it
  basis.resize((N_ + 1) * n_aerial_);
  if (jacobians)
    for (int k = 1; k <= N_; ++k)
      for (int i = 0; i < n_aerial_; ++i)
        tangent_basis(s.u[k][i], basis[k * n_aerial_ + i][0], basis[k * n_aerial_ + i][1]);
  // Columns of the newest block from its derivative D (rows x 3) with respect to one point: the
  // platform (i < 0) or UAV i at knot k, chained to the tangent coordinates.
  using D3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::ColMajor, 3, 3>;  // 1 or 3 rows
  auto chain = [&](const D3& D, int k, int i) {
    const int rows = static_cast<int>(D.rows());
    if (platform_moves(k))
      for (int j = 0; j < 3; ++j)
        Eigen::Map<Eigen::VectorXd>(out.column(p_column(k) + j), rows) = D.col(j);
    if (i >= 0 && k >= 1)
      for (int j = 0; j < 2; ++j)
        Eigen::Map<Eigen::VectorXd>(out.column(u_column(k, i) + j), rows) =
            robot_.aerial_cable_lengths[i] * D * basis[k * n_aerial_ + i][j];
  };
  auto scalar = [&](double value) { *out.begin(1) = value; };
  auto vec3 = [&](const Vec3& value) { Eigen::Map<Vec3>(out.begin(3)) = value; };
  const D3 I = Eigen::Matrix3d::Identity();
  for (int k = 0; k < N_; ++k) {
    if (options_.move_platform) {
      vec3(path_scale_ * (s.p[k + 1] - s.p[k]));
      if (jacobians) {
        chain(-path_scale_ * I, k, -1);
        chain(path_scale_ * I, k + 1, -1);
      }
      for (const Vec3& g : robot_.ground_anchors) {
        const double dl = (g - s.p[k + 1]).norm() - (g - s.p[k]).norm();
        const double over = std::abs(dl) - winch_step_per_second_ * s.T;
        if (over <= 0.0) continue;
        scalar(speed_penalty_ * over);
        if (jacobians) {
          const double sg = dl > 0 ? 1.0 : -1.0;
          chain(speed_penalty_ * sg * (s.p[k + 1] - g).normalized().transpose(), k + 1, -1);
          chain(-speed_penalty_ * sg * (s.p[k] - g).normalized().transpose(), k, -1);
          *out.column(tcol) = -speed_penalty_ * winch_step_per_second_;
        }
      }
    }
    for (int i = 0; i < n_aerial_; ++i) {
      const Vec3 step = aerial(s, k + 1, i) - aerial(s, k, i);
      vec3(motion_scale_ * step);
      if (jacobians) {
        chain(-motion_scale_ * I, k, i);
        chain(motion_scale_ * I, k + 1, i);
      }
      const double len = step.norm(), over = len - uav_step_per_second_ * s.T;
      if (over <= 0.0 || len < 1e-12) continue;
      scalar(speed_penalty_ * over);
      if (jacobians) {
        const Eigen::RowVector3d e = speed_penalty_ * (step / len).transpose();
        chain(-e, k, i);
        chain(e, k + 1, i);
        *out.column(tcol) = -speed_penalty_ * uav_step_per_second_;
      }
    }
  }
  // UAV separation: each pair of a knot's UAVs at least the transcription's distance apart (their
  // points move with the platform alike, so only their directions count)
  if (options_.separation)
    for (int k = 1; k <= N_; ++k)
      for (int i = 0; i < n_aerial_; ++i)
        for (int l = i + 1; l < n_aerial_; ++l) {
          const Vec3 d = aerial(s, k, i) - aerial(s, k, l);
          const double len = d.norm(), short_by = robot_.min_uav_distance - len;
          if (short_by <= 0.0 || len < 1e-12) continue;
          scalar(separation_penalty_ * short_by);
          if (!jacobians) continue;
          const Eigen::RowVector3d e = -separation_penalty_ * (d / len).transpose();
          for (const auto& [uav, sign] : {std::pair{i, 1.0}, std::pair{l, -1.0}})
            for (int j = 0; j < 2; ++j)
              *out.column(u_column(k, uav) + j) =
                  sign * robot_.aerial_cable_lengths[uav] * e.dot(basis[k * n_aerial_ + uav][j]);
        }
  // tension regularity and bounds per knot: in closed form where four cables' tensions are
  // feasible, otherwise central differences in the knot's coordinates (the least-violation
  // tensions and the general statics have no closed-form derivative)
  const double h = 1e-6;
  const int rows = 2 * m_;
  std::array<double, 64> minus_buf;  // the residuals at the minus side of a difference
  std::vector<double> minus_heap(rows > 64 ? rows : 0);
  double* minus = rows > 64 ? minus_heap.data() : minus_buf.data();
  // column = (r(plus) - r(minus)) / 2h, r(plus) first written into the column itself
  auto difference = [&](double* column) {
    for (int q = 0; q < rows; ++q) column[q] = (column[q] - minus[q]) / (2 * h);
  };
  for (int k = 1; k <= N_; ++k) {
    if (jacobians && analytic_tensions(s, k, basis, out)) continue;
    tension_residuals(s.p[k], s.u[k].data(), out.begin(rows));
    if (!jacobians) continue;
    if (platform_moves(k))
      for (int j = 0; j < 3; ++j) {
        const Vec3 e = h * Vec3::Unit(j);
        double* column = out.column(p_column(k) + j);
        tension_residuals(s.p[k] + e, s.u[k].data(), column);
        tension_residuals(s.p[k] - e, s.u[k].data(), minus);
        difference(column);
      }
    std::vector<Vec3>& u = u_scratch_;
    u = s.u[k];
    for (int i = 0; i < n_aerial_; ++i) {
      for (int j = 0; j < 2; ++j) {
        const Vec3& b = basis[k * n_aerial_ + i][j];
        double* column = out.column(u_column(k, i) + j);
        u[i] = (s.u[k][i] + h * b).normalized();
        tension_residuals(s.p[k], u.data(), column);
        u[i] = (s.u[k][i] - h * b).normalized();
        tension_residuals(s.p[k], u.data(), minus);
        difference(column);
      }
      u[i] = s.u[k][i];
    }
  }
  // separating planes: every listed point of a body on the far side of its certificate's plane
  // by the body's margin, (A e - b)^T lambda >= margin
  for (size_t j = 0; j < tr_.swept_bodies().size(); ++j) {
    const SweptBody& body = tr_.swept_bodies()[j];
    const Eigen::RowVector3d& n = plane_normal_[j];
    for (const PointRef& e : body.points) {
      if (e.var < 0) continue;
      const int k = e.var / L.stride(), local = e.var % L.stride();
      const int i = local == 0 ? -1 : (local - 3) / 3;
      const Vec3 point = i < 0 ? s.p[k] : aerial(s, k, i);
      const double short_by = plane_offset_[j] - n.dot(point);
      if (short_by <= 0.0) continue;
      scalar(plane_penalty_ * short_by);
      if (jacobians) chain(-plane_penalty_ * n, k, i);
    }
  }
}

double RedundancyProblem::cost(const State& s) const {
  evaluate(s, scratch_, false);
  double f = scratch_.linear;
  for (int q = 0; q < scratch_.rows; ++q) f += scratch_.r[q] * scratch_.r[q];
  return f;
}

KnotBandedMatrix RedundancyProblem::hessian_shape() const {
  return KnotBandedMatrix(std::vector<int>(offset_.begin() + 1, offset_.end()), dimension_);
}

void RedundancyProblem::linearize(const State& s, Eigen::VectorXd& gradient,
                                  KnotBandedMatrix& hessian) const {
  evaluate(s, scratch_, true);
  gradient = Eigen::VectorXd::Zero(dimension_);
  gradient[dimension_ - 1] += time_weight_;
  hessian.set_zero();
  // 2 J^T r and 2 J^T J of each block
  for (const Residuals::Block& b : scratch_.blocks) {
    const double* r = &scratch_.r[b.row0];
    for (int a = 0; a < b.ncols; ++a) {
      const int ca = scratch_.cols[b.col0 + a];
      const double* ja = &scratch_.J[b.j0 + a * b.rows];
      double g = 0.0;
      for (int q = 0; q < b.rows; ++q) g += ja[q] * r[q];
      gradient[ca] += 2.0 * g;
      for (int c = 0; c <= a; ++c) {
        const double* jc = &scratch_.J[b.j0 + c * b.rows];
        double v = 0.0;
        for (int q = 0; q < b.rows; ++q) v += ja[q] * jc[q];
        hessian.add_symmetric(ca, scratch_.cols[b.col0 + c], 2.0 * v);
      }
    }
  }
}

void RedundancyProblem::write(const State& s, Eigen::VectorXd& x) const {
  const Layout& L = tr_.layout();
  double need = tr_.nlp().x_lo[L.time()];
  for (int k = 0; k <= N_; ++k) {
    x.segment<3>(L.p(k)) = s.p[k];
    std::vector<Vec3> a(n_aerial_);
    for (int i = 0; i < n_aerial_; ++i) {
      a[i] = aerial(s, k, i);
      x.segment<3>(L.a(i, k)) = a[i];
      if (k > 0) need = std::max(need, (a[i] - aerial(s, k - 1, i)).norm() / uav_step_per_second_);
    }
    if (k > 0)
      for (const Vec3& g : robot_.ground_anchors)
        need = std::max(
            need, std::abs((g - s.p[k]).norm() - (g - s.p[k - 1]).norm()) / winch_step_per_second_);
    bool feasible = false;
    Eigen::VectorXd t = regular_tensions(robot_, s.p[k], a, &feasible);
    for (int c = 0; c < m_; ++c)
      x[L.t(c, k)] = std::clamp(t[c], robot_.tension_min, robot_.planning_tension_max(c));
  }
  x[L.time()] = std::min(need, T_max_);
}

namespace {

// One round: Levenberg-Marquardt steps on `problem` from its start; returns the state reached. A
// Gauss-Newton step that does not lower the cost is first shortened (the hinge penalties'
// curvature switches on and off across a step, so the model is often right in direction and
// wrong in length), then damped harder.
RedundancyProblem::State levenberg_marquardt(const RedundancyProblem& problem, int max_iterations,
                                             RedundancyResult& result) {
  constexpr int kDampingAttempts = 20, kHalvings = 4;
  RedundancyProblem::State s = problem.start();
  double f = problem.cost(s), damping = 1e-3;
  Eigen::VectorXd g, diag(problem.dimension());
  KnotBandedMatrix H = problem.hessian_shape();
  const int n = problem.dimension();
  for (int it = 0; it < max_iterations; ++it) {
    problem.linearize(s, g, H);
    for (int j = 0; j < n; ++j) diag[j] = H.diagonal(j);
    bool accepted = false, converged = false;
    for (int attempt = 0; attempt < kDampingAttempts && !accepted; ++attempt) {
      if (H.factorize(damping * (1.0 + diag.array()).matrix())) {
        const Eigen::VectorXd step = -H.solve(g);
        double length = 1.0;
        for (int h = 0; h <= kHalvings && !accepted; ++h, length *= 0.5) {
          const RedundancyProblem::State trial = problem.retract(s, length * step);
          const double ft = problem.cost(trial);
          if (!(ft < f)) continue;
          accepted = true;
          converged = (f - ft) / f < 1e-6;
          s = trial;
          f = ft;
          damping = std::max(damping / 3.0, 1e-9);
          ++result.iterations;
        }
      }
      if (!accepted) damping *= 4.0;
    }
    if (!accepted || converged) break;
  }
  result.cost_after = f;
  return s;
}

// Certificates from the geometry for the next round, except for a body that its new plane does
// not separate from the obstacle (the penalties let it in): that body keeps its plane, so that it
// is pushed back out the way it came rather than through the obstacle.
void refresh_planes(const Transcription& tr, Eigen::VectorXd& x) {
  const Eigen::VectorXd before = x;
  tr.set_duals_from_geometry(x);
  for (const SweptBody& body : tr.swept_bodies()) {
    const CertificatePlane plane = certificate_plane(tr, body, x);  // margin aside
    for (const PointRef& e : body.points)
      if (plane.normal.dot(e.eval(x.data())) < plane.offset) {
        const int F = static_cast<int>(tr.geometries()[body.geometry].halfspaces().A.rows());
        x.segment(body.dual, F) = before.segment(body.dual, F);
        break;
      }
  }
}

}  // namespace

namespace {

// Rounds of Levenberg-Marquardt with planes re-derived between them (resolve_redundancy).
void resolve_in_rounds(const Transcription& tr, Eigen::VectorXd& x,
                       const RedundancyOptions& options, RedundancyResult& result) {
  const int rounds = std::max(1, options.plane_rounds);
  for (int round = 0; round < rounds; ++round) {
    const RedundancyProblem problem(tr, x, options);  // planes from x's certificates
    if (round == 0) result.cost_before = problem.cost(problem.start());
    problem.write(levenberg_marquardt(problem, options.max_iterations, result), x);
    x = x.cwiseMax(tr.nlp().x_lo).cwiseMin(tr.nlp().x_hi);
    if (round + 1 < rounds) refresh_planes(tr, x);
  }
}

}  // namespace

double nearest_uavs(const Transcription& tr, const Eigen::VectorXd& x) {
  const Layout& L = tr.layout();
  double nearest = std::numeric_limits<double>::infinity();
  for (int k = 1; k <= L.intervals; ++k)
    for (int i = 0; i < L.n_aerial; ++i)
      for (int l = i + 1; l < L.n_aerial; ++l)
        nearest = std::min(nearest, (x.segment<3>(L.a(i, k)) - x.segment<3>(L.a(l, k))).norm());
  return nearest;
}

RedundancyResult resolve_redundancy(const Transcription& tr, Eigen::VectorXd& x,
                                    const RedundancyOptions& options) {
  RedundancyResult result;
  const Eigen::VectorXd guess = x;
  resolve_in_rounds(tr, x, options, result);
  if (!options.separation && nearest_uavs(tr, x) < 0.5 * tr.scenario().robot.min_uav_distance) {
    // two UAVs run together (their directions then stay alike): again from the guess, kept apart
    RedundancyOptions apart = options;
    apart.separation = true;
    x = guess;
    const double cost_before = result.cost_before;
    resolve_in_rounds(tr, x, apart, result);
    result.cost_before = cost_before;  // the first pass's, at the guess (this one's is larger)
  }
  tr.set_duals_from_geometry(x);  // the solve's start: every certificate from the geometry
  return result;
}

}  // namespace ctap::optim
