#include "ctap/optim/blocks.hpp"

#include <Eigen/Dense>

namespace ctap::optim {

namespace {

using Mat3 = Eigen::Matrix3d;
constexpr double kInf = 1e20;

Vec3 vec(const double* x, int i) {
  return {x[i], x[i + 1], x[i + 2]};
}
const Mat3 kI = Mat3::Identity();

// r = |g - p|, u = (g - p) / r, and the derivatives of y . u(p) (model of a ground cable)
struct GroundUnit {
  Vec3 w, u;
  double r;
  GroundUnit(const Vec3& g, const Vec3& p) : w(g - p), r(w.norm()) { u = w / r; }
  Mat3 du_dp() const { return -(kI - u * u.transpose()) / r; }
  // gradient wrt p of y . u
  Vec3 grad_dot(const Vec3& y) const { return -(y / r - y.dot(w) * w / (r * r * r)); }
  // Hessian wrt p of y . u (equal to the Hessian wrt w)
  Mat3 hess_dot(const Vec3& y) const {
    const double r3 = r * r * r, yw = y.dot(w);
    return -(y * w.transpose() + w * y.transpose()) / r3 - yw / r3 * kI +
           3.0 * yw * w * w.transpose() / (r3 * r * r);
  }
};

class Closure : public ConstraintBlock {
 public:
  Closure(const Layout& lay, const RobotParams& robot)
      : ConstraintBlock("cable closure"), lay_(lay), L_(robot.aerial_cable_lengths) {}
  int rows() const override { return lay_.intervals * lay_.n_aerial; }
  void bounds(double* lo, double* hi) const override {
    int r = 0;
    for (int k = 1; k <= lay_.intervals; ++k)
      for (int i = 0; i < lay_.n_aerial; ++i, ++r) lo[r] = hi[r] = L_[i] * L_[i];
  }
  void values(const double* x, double* g) const override {
    int r = 0;
    for (int k = 1; k <= lay_.intervals; ++k)
      for (int i = 0; i < lay_.n_aerial; ++i)
        g[r++] = (vec(x, lay_.a(i, k)) - vec(x, lay_.p(k))).squaredNorm();
  }
  void jacobian(const double* x, int row0, Triplets& J) const override {
    int r = row0;
    for (int k = 1; k <= lay_.intervals; ++k)
      for (int i = 0; i < lay_.n_aerial; ++i, ++r) {
        const Vec3 d = vec(x, lay_.a(i, k)) - vec(x, lay_.p(k));
        for (int c = 0; c < 3; ++c) J.add(r, lay_.a(i, k) + c, 2 * d[c]);
        for (int c = 0; c < 3; ++c) J.add(r, lay_.p(k) + c, -2 * d[c]);
      }
  }
  void hessian(const double*, const double* y, Triplets& H) const override {
    int r = 0;
    for (int k = 1; k <= lay_.intervals; ++k)
      for (int i = 0; i < lay_.n_aerial; ++i, ++r) {
        const double s = 2 * y[r];
        H.add3_sym(lay_.a(i, k), s * kI);
        H.add3_sym(lay_.p(k), s * kI);
        H.add3(lay_.a(i, k), lay_.p(k), -s * kI);
      }
  }

 private:
  Layout lay_;
  std::vector<double> L_;
};

class Equilibrium : public ConstraintBlock {
 public:
  Equilibrium(const Layout& lay, const RobotParams& robot)
      : ConstraintBlock("equilibrium"),
        lay_(lay),
        L_(robot.aerial_cable_lengths),
        g_(robot.ground_anchors),
        weight_(robot.weight()) {}
  int rows() const override { return 3 * lay_.knots(); }
  void bounds(double* lo, double* hi) const override {
    for (int r = 0; r < rows(); ++r) lo[r] = hi[r] = (r % 3 == 2) ? weight_ : 0.0;
  }
  void values(const double* x, double* g) const override {
    for (int k = 0; k < lay_.knots(); ++k) {
      const Vec3 p = vec(x, lay_.p(k));
      Vec3 f = Vec3::Zero();
      for (int i = 0; i < lay_.n_aerial; ++i)
        f += x[lay_.t(i, k)] * (vec(x, lay_.a(i, k)) - p) / L_[i];
      for (int j = 0; j < lay_.n_ground; ++j)
        f += x[lay_.t(lay_.n_aerial + j, k)] * GroundUnit(g_[j], p).u;
      for (int c = 0; c < 3; ++c) g[3 * k + c] = f[c];
    }
  }
  void jacobian(const double* x, int row0, Triplets& J) const override {
    const int na = lay_.n_aerial;
    for (int k = 0; k < lay_.knots(); ++k) {
      const int r = row0 + 3 * k;
      const Vec3 p = vec(x, lay_.p(k));
      Mat3 dp = Mat3::Zero();
      for (int i = 0; i < na; ++i) dp -= x[lay_.t(i, k)] / L_[i] * kI;
      std::vector<GroundUnit> gu;
      for (int j = 0; j < lay_.n_ground; ++j) {
        gu.emplace_back(g_[j], p);
        dp += x[lay_.t(na + j, k)] * gu.back().du_dp();
      }
      for (int c = 0; c < 3; ++c)
        for (int v = 0; v < 3; ++v) J.add(r + c, lay_.p(k) + v, dp(c, v));
      for (int i = 0; i < na; ++i) {
        const double s = x[lay_.t(i, k)] / L_[i];
        for (int c = 0; c < 3; ++c) J.add(r + c, lay_.a(i, k) + c, s);
        const Vec3 u = (vec(x, lay_.a(i, k)) - p) / L_[i];
        for (int c = 0; c < 3; ++c) J.add(r + c, lay_.t(i, k), u[c]);
      }
      for (int j = 0; j < lay_.n_ground; ++j)
        for (int c = 0; c < 3; ++c) J.add(r + c, lay_.t(na + j, k), gu[j].u[c]);
    }
  }
  void hessian(const double* x, const double* y, Triplets& H) const override {
    const int na = lay_.n_aerial;
    for (int k = 0; k < lay_.knots(); ++k) {
      const Vec3 yk(y[3 * k], y[3 * k + 1], y[3 * k + 2]);
      const Vec3 p = vec(x, lay_.p(k));
      for (int i = 0; i < na; ++i) {
        // y . t_i (a_i - p) / L_i: bilinear in t_i and (a_i, p)
        for (int c = 0; c < 3; ++c) H.add(lay_.t(i, k), lay_.a(i, k) + c, yk[c] / L_[i]);
        for (int c = 0; c < 3; ++c) H.add(lay_.t(i, k), lay_.p(k) + c, -yk[c] / L_[i]);
      }
      Mat3 pp = Mat3::Zero();
      for (int j = 0; j < lay_.n_ground; ++j) {
        const GroundUnit gu(g_[j], p);
        const Vec3 gd = gu.grad_dot(yk);
        for (int c = 0; c < 3; ++c) H.add(lay_.t(na + j, k), lay_.p(k) + c, gd[c]);
        pp += x[lay_.t(na + j, k)] * gu.hess_dot(yk);
      }
      H.add3_sym(lay_.p(k), pp);
    }
  }

 private:
  Layout lay_;
  std::vector<double> L_;
  std::vector<Vec3> g_;
  double weight_;
};

class UavSpeed : public ConstraintBlock {
 public:
  UavSpeed(const Layout& lay, double v) : ConstraintBlock("uav speed"), lay_(lay), v_(v) {}
  int rows() const override { return lay_.intervals * lay_.n_aerial; }
  void bounds(double* lo, double* hi) const override {
    for (int r = 0; r < rows(); ++r) {
      lo[r] = -kInf;
      hi[r] = 0.0;
    }
  }
  double scale(const double* x) const { return v_ * x[lay_.time()] / lay_.intervals; }
  void values(const double* x, double* g) const override {
    int r = 0;
    const double s = scale(x);
    for (int k = 0; k < lay_.intervals; ++k)
      for (int i = 0; i < lay_.n_aerial; ++i)
        g[r++] = (vec(x, lay_.a(i, k + 1)) - vec(x, lay_.a(i, k))).squaredNorm() - s * s;
  }
  void jacobian(const double* x, int row0, Triplets& J) const override {
    int r = row0;
    const double dsdT = v_ / lay_.intervals, s = scale(x);
    for (int k = 0; k < lay_.intervals; ++k)
      for (int i = 0; i < lay_.n_aerial; ++i, ++r) {
        const Vec3 d = vec(x, lay_.a(i, k + 1)) - vec(x, lay_.a(i, k));
        for (int c = 0; c < 3; ++c) J.add(r, lay_.a(i, k + 1) + c, 2 * d[c]);
        for (int c = 0; c < 3; ++c) J.add(r, lay_.a(i, k) + c, -2 * d[c]);
        J.add(r, lay_.time(), -2 * s * dsdT);
      }
  }
  void hessian(const double*, const double* y, Triplets& H) const override {
    int r = 0;
    const double dsdT = v_ / lay_.intervals;
    for (int k = 0; k < lay_.intervals; ++k)
      for (int i = 0; i < lay_.n_aerial; ++i, ++r) {
        const double s = 2 * y[r];
        H.add3_sym(lay_.a(i, k + 1), s * kI);
        H.add3_sym(lay_.a(i, k), s * kI);
        H.add3(lay_.a(i, k + 1), lay_.a(i, k), -s * kI);
        H.add(lay_.time(), lay_.time(), -2 * y[r] * dsdT * dsdT);
      }
  }

 private:
  Layout lay_;
  double v_;
};

class WinchRate : public ConstraintBlock {
 public:
  WinchRate(const Layout& lay, const RobotParams& robot, double v)
      : ConstraintBlock("winch rate"), lay_(lay), g_(robot.ground_anchors), v_(v) {}
  int rows() const override { return 2 * lay_.intervals * lay_.n_ground; }
  // row 2q: dl - vT/N <= 0; row 2q+1: dl + vT/N >= 0
  void bounds(double* lo, double* hi) const override {
    for (int r = 0; r < rows(); r += 2) {
      lo[r] = -kInf;
      hi[r] = 0.0;
      lo[r + 1] = 0.0;
      hi[r + 1] = kInf;
    }
  }
  void values(const double* x, double* g) const override {
    int r = 0;
    const double s = v_ * x[lay_.time()] / lay_.intervals;
    for (int k = 0; k < lay_.intervals; ++k)
      for (int j = 0; j < lay_.n_ground; ++j) {
        const double dl =
            (g_[j] - vec(x, lay_.p(k + 1))).norm() - (g_[j] - vec(x, lay_.p(k))).norm();
        g[r++] = dl - s;
        g[r++] = dl + s;
      }
  }
  void jacobian(const double* x, int row0, Triplets& J) const override {
    int r = row0;
    const double dsdT = v_ / lay_.intervals;
    for (int k = 0; k < lay_.intervals; ++k)
      for (int j = 0; j < lay_.n_ground; ++j) {
        const Vec3 d1 = -GroundUnit(g_[j], vec(x, lay_.p(k + 1))).u;  // d|g - p|/dp
        const Vec3 d0 = -GroundUnit(g_[j], vec(x, lay_.p(k))).u;
        for (int sign : {-1, 1}) {
          for (int c = 0; c < 3; ++c) J.add(r, lay_.p(k + 1) + c, d1[c]);
          for (int c = 0; c < 3; ++c) J.add(r, lay_.p(k) + c, -d0[c]);
          J.add(r, lay_.time(), sign * dsdT);
          ++r;
        }
      }
  }
  void hessian(const double* x, const double* y, Triplets& H) const override {
    int r = 0;
    for (int k = 0; k < lay_.intervals; ++k)
      for (int j = 0; j < lay_.n_ground; ++j, r += 2) {
        const double s = y[r] + y[r + 1];
        const GroundUnit u1(g_[j], vec(x, lay_.p(k + 1))), u0(g_[j], vec(x, lay_.p(k)));
        H.add3_sym(lay_.p(k + 1), s * (kI - u1.u * u1.u.transpose()) / u1.r);
        H.add3_sym(lay_.p(k), -s * (kI - u0.u * u0.u.transpose()) / u0.r);
      }
  }

 private:
  Layout lay_;
  std::vector<Vec3> g_;
  double v_;
};

class UavSeparation : public ConstraintBlock {
 public:
  UavSeparation(const Layout& lay, double d) : ConstraintBlock("uav separation"), lay_(lay), d_(d) {
    for (int i = 0; i < lay.n_aerial; ++i)
      for (int l = i + 1; l < lay.n_aerial; ++l) pairs_.push_back({i, l});
  }
  int rows() const override { return lay_.intervals * static_cast<int>(pairs_.size()); }
  void bounds(double* lo, double* hi) const override {
    for (int r = 0; r < rows(); ++r) {
      lo[r] = d_ * d_;
      hi[r] = kInf;
    }
  }
  void values(const double* x, double* g) const override {
    int r = 0;
    for (int k = 1; k <= lay_.intervals; ++k)
      for (auto [i, l] : pairs_)
        g[r++] = (vec(x, lay_.a(i, k)) - vec(x, lay_.a(l, k))).squaredNorm();
  }
  void jacobian(const double* x, int row0, Triplets& J) const override {
    int r = row0;
    for (int k = 1; k <= lay_.intervals; ++k)
      for (auto [i, l] : pairs_) {
        const Vec3 d = vec(x, lay_.a(i, k)) - vec(x, lay_.a(l, k));
        for (int c = 0; c < 3; ++c) J.add(r, lay_.a(i, k) + c, 2 * d[c]);
        for (int c = 0; c < 3; ++c) J.add(r, lay_.a(l, k) + c, -2 * d[c]);
        ++r;
      }
  }
  void hessian(const double*, const double* y, Triplets& H) const override {
    int r = 0;
    for (int k = 1; k <= lay_.intervals; ++k)
      for (auto [i, l] : pairs_) {
        const double s = 2 * y[r++];
        H.add3_sym(lay_.a(i, k), s * kI);
        H.add3_sym(lay_.a(l, k), s * kI);
        H.add3(lay_.a(i, k), lay_.a(l, k), -s * kI);
      }
  }

 private:
  Layout lay_;
  double d_;
  std::vector<std::pair<int, int>> pairs_;
};

class ObstacleAvoidance : public ConstraintBlock {
 public:
  ObstacleAvoidance(std::vector<SweptBody> bodies, const std::vector<Obstacle>& obstacles)
      : ConstraintBlock("obstacle avoidance"), bodies_(std::move(bodies)) {
    for (const Obstacle& o : obstacles) {
      A_.push_back(o.halfspaces().A);
      b_.push_back(o.halfspaces().b);
    }
    for (const SweptBody& s : bodies_) rows_ += 1 + static_cast<int>(s.points.size());
  }
  int rows() const override { return rows_; }
  // per body: |A^T lambda|^2 <= 1, then (A e - b)^T lambda >= margin for each point
  void bounds(double* lo, double* hi) const override {
    int r = 0;
    for (const SweptBody& s : bodies_) {
      lo[r] = -kInf;
      hi[r++] = 1.0;
      for (size_t q = 0; q < s.points.size(); ++q) {
        lo[r] = s.margin;
        hi[r++] = kInf;
      }
    }
  }
  Eigen::Map<const Eigen::VectorXd> lambda(const double* x, const SweptBody& s) const {
    return {x + s.dual, A_[s.geometry].rows()};
  }
  void values(const double* x, double* g) const override {
    int r = 0;
    for (const SweptBody& s : bodies_) {
      const auto lam = lambda(x, s);
      const auto& A = A_[s.geometry];
      g[r++] = (A.transpose() * lam).squaredNorm();
      for (const PointRef& e : s.points) g[r++] = (A * e.eval(x) - b_[s.geometry]).dot(lam);
    }
  }
  void jacobian(const double* x, int row0, Triplets& J) const override {
    int r = row0;
    for (const SweptBody& s : bodies_) {
      const auto lam = lambda(x, s);
      const auto& A = A_[s.geometry];
      const int F = static_cast<int>(A.rows());
      const Eigen::VectorXd grad = 2.0 * A * (A.transpose() * lam);
      for (int f = 0; f < F; ++f) J.add(r, s.dual + f, grad[f]);
      ++r;
      for (const PointRef& e : s.points) {
        const Eigen::VectorXd gl = A * e.eval(x) - b_[s.geometry];
        for (int f = 0; f < F; ++f) J.add(r, s.dual + f, gl[f]);
        if (e.var >= 0) {
          const Vec3 ge = A.transpose() * lam;
          for (int c = 0; c < 3; ++c) J.add(r, e.var + c, ge[c]);
        }
        ++r;
      }
    }
  }
  void hessian(const double*, const double* y, Triplets& H) const override {
    int r = 0;
    for (const SweptBody& s : bodies_) {
      const auto& A = A_[s.geometry];
      const int F = static_cast<int>(A.rows());
      const Eigen::MatrixXd AAt = 2.0 * y[r++] * A * A.transpose();
      for (int f = 0; f < F; ++f)
        for (int h = 0; h <= f; ++h) H.add(s.dual + f, s.dual + h, AAt(f, h));
      for (const PointRef& e : s.points) {
        const double yr = y[r++];
        if (e.var < 0) continue;
        for (int f = 0; f < F; ++f)
          for (int c = 0; c < 3; ++c) H.add(s.dual + f, e.var + c, yr * A(f, c));
      }
    }
  }

 private:
  std::vector<SweptBody> bodies_;
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, 3>> A_;
  std::vector<Eigen::VectorXd> b_;
  int rows_ = 0;
};

// weight * N * sum_k |x_{k+1} - x_k|^2 over the triples at offsets(k)
class DifferenceCost : public CostTerm {
 public:
  DifferenceCost(std::string name, const Layout& lay, std::vector<std::vector<int>> chains,
                 double weight)
      : CostTerm(std::move(name)), chains_(std::move(chains)), w_(weight * lay.intervals) {}
  double value(const double* x) const override {
    double f = 0.0;
    for (const auto& c : chains_)
      for (size_t k = 0; k + 1 < c.size(); ++k)
        f += (vec(x, c[k + 1]) - vec(x, c[k])).squaredNorm();
    return w_ * f;
  }
  void gradient(const double* x, double* grad) const override {
    for (const auto& c : chains_)
      for (size_t k = 0; k + 1 < c.size(); ++k) {
        const Vec3 d = 2 * w_ * (vec(x, c[k + 1]) - vec(x, c[k]));
        for (int i = 0; i < 3; ++i) {
          grad[c[k + 1] + i] += d[i];
          grad[c[k] + i] -= d[i];
        }
      }
  }
  void hessian(const double*, double factor, Triplets& H) const override {
    const double s = 2 * w_ * factor;
    for (const auto& c : chains_)
      for (size_t k = 0; k + 1 < c.size(); ++k) {
        H.add3_sym(c[k + 1], s * kI);
        H.add3_sym(c[k], s * kI);
        H.add3(c[k + 1], c[k], -s * kI);
      }
  }

 private:
  std::vector<std::vector<int>> chains_;
  double w_;
};

class TensionCost : public CostTerm {
 public:
  TensionCost(const Layout& lay, const RobotParams& robot, double weight)
      : CostTerm("tension regularity"), lay_(lay) {
    const int m = robot.n_cables();
    for (int c = 0; c < m; ++c) {
      mid_.push_back(robot.tension_mid(c));
      const double half = robot.tension_half_range(c);
      inv2_.push_back(weight / (half * half * m * lay.knots()));
    }
  }
  double value(const double* x) const override {
    double f = 0.0;
    for (int k = 0; k < lay_.knots(); ++k)
      for (size_t c = 0; c < mid_.size(); ++c) {
        const double d = x[lay_.t(static_cast<int>(c), k)] - mid_[c];
        f += inv2_[c] * d * d;
      }
    return f;
  }
  void gradient(const double* x, double* grad) const override {
    for (int k = 0; k < lay_.knots(); ++k)
      for (size_t c = 0; c < mid_.size(); ++c) {
        const int i = lay_.t(static_cast<int>(c), k);
        grad[i] += 2 * inv2_[c] * (x[i] - mid_[c]);
      }
  }
  void hessian(const double*, double factor, Triplets& H) const override {
    for (int k = 0; k < lay_.knots(); ++k)
      for (size_t c = 0; c < mid_.size(); ++c) {
        const int i = lay_.t(static_cast<int>(c), k);
        H.add(i, i, 2 * inv2_[c] * factor);
      }
  }

 private:
  Layout lay_;
  std::vector<double> mid_, inv2_;
};

class TimeCost : public CostTerm {
 public:
  TimeCost(const Layout& lay, double weight) : CostTerm("time"), i_(lay.time()), w_(weight) {}
  double value(const double* x) const override { return w_ * x[i_]; }
  void gradient(const double*, double* grad) const override { grad[i_] += w_; }
  void hessian(const double*, double, Triplets&) const override {}

 private:
  int i_;
  double w_;
};

}  // namespace

std::unique_ptr<ConstraintBlock> make_closure(const Layout& lay, const RobotParams& robot) {
  return std::make_unique<Closure>(lay, robot);
}
std::unique_ptr<ConstraintBlock> make_equilibrium(const Layout& lay, const RobotParams& robot) {
  return std::make_unique<Equilibrium>(lay, robot);
}
std::unique_ptr<ConstraintBlock> make_uav_speed(const Layout& lay, double v_max) {
  return std::make_unique<UavSpeed>(lay, v_max);
}
std::unique_ptr<ConstraintBlock> make_winch_rate(const Layout& lay, const RobotParams& robot,
                                                 double v_max) {
  return std::make_unique<WinchRate>(lay, robot, v_max);
}
std::unique_ptr<ConstraintBlock> make_uav_separation(const Layout& lay, double d_min) {
  return std::make_unique<UavSeparation>(lay, d_min);
}
std::unique_ptr<ConstraintBlock> make_obstacle_avoidance(const std::vector<SweptBody>& bodies,
                                                         const std::vector<Obstacle>& obstacles) {
  return std::make_unique<ObstacleAvoidance>(bodies, obstacles);
}

std::unique_ptr<CostTerm> make_path_cost(const Layout& lay, double weight) {
  std::vector<int> chain;
  for (int k = 0; k < lay.knots(); ++k) chain.push_back(lay.p(k));
  return std::make_unique<DifferenceCost>("path length", lay, std::vector<std::vector<int>>{chain},
                                          weight);
}
std::unique_ptr<CostTerm> make_aerial_cost(const Layout& lay, double weight) {
  std::vector<std::vector<int>> chains(lay.n_aerial);
  for (int i = 0; i < lay.n_aerial; ++i)
    for (int k = 0; k < lay.knots(); ++k) chains[i].push_back(lay.a(i, k));
  return std::make_unique<DifferenceCost>("uav motion", lay, chains, weight);
}
std::unique_ptr<CostTerm> make_tension_cost(const Layout& lay, const RobotParams& robot,
                                            double weight) {
  return std::make_unique<TensionCost>(lay, robot, weight);
}
std::unique_ptr<CostTerm> make_time_cost(const Layout& lay, double weight) {
  return std::make_unique<TimeCost>(lay, weight);
}

}  // namespace ctap::optim
