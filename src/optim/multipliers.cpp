#include "ctap/optim/multipliers.hpp"

#include <algorithm>
#include <vector>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

namespace ctap::optim {

namespace {
constexpr double kInfBound = 1e19;  // Ipopt's default: bounds beyond this are absent
}

MultiplierEstimate estimate_multipliers(const Nlp& nlp, const Eigen::VectorXd& x, double mu,
                                        double active_tol) {
  const int n = nlp.n, m = nlp.rows();
  Eigen::VectorXd grad(n), g(m), g_lo, g_hi;
  nlp.cost_gradient(x.data(), grad.data());
  nlp.constraints(x.data(), g.data());
  nlp.bounds(g_lo, g_hi);
  Triplets jt;
  nlp.jacobian(x.data(), jt);  // the recording pass has the values too
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(jt.size());
  for (size_t e = 0; e < jt.size(); ++e)
    entries.emplace_back(jt.rows()[e], jt.cols()[e], jt.values()[e]);
  Eigen::SparseMatrix<double, Eigen::RowMajor> J(m, n);
  J.setFromTriplets(entries.begin(), entries.end());

  MultiplierEstimate out;
  Multipliers& mult = out.multipliers;
  mult.constraints = Eigen::VectorXd::Zero(m);
  mult.z_lower = Eigen::VectorXd::Zero(n);
  mult.z_upper = Eigen::VectorXd::Zero(n);
  // row roles: 2 equality (free), -1 active at its lower bound (y <= 0), +1 at its upper (y >= 0),
  // 0 inactive (central path)
  std::vector<int> role(m, 0);
  Eigen::VectorXd y_inactive = Eigen::VectorXd::Zero(m);
  for (int i = 0; i < m; ++i) {
    const double lo = g_lo[i], hi = g_hi[i];
    if (hi - lo <= 0.0) {
      role[i] = 2;
      continue;
    }
    const double s_lo = g[i] - lo, s_hi = hi - g[i];
    if (lo > -kInfBound && s_lo <= active_tol) {
      role[i] = -1;
    } else if (hi < kInfBound && s_hi <= active_tol) {
      role[i] = 1;
    } else {
      if (lo > -kInfBound) y_inactive[i] -= mu / std::max(s_lo, 1e-12);
      if (hi < kInfBound) y_inactive[i] += mu / std::max(s_hi, 1e-12);
    }
  }
  // variables at a bound: their component of the Lagrangian gradient goes to a bound multiplier
  std::vector<int> column(n, -1);
  int free_vars = 0;
  for (int j = 0; j < n; ++j)
    if (x[j] - nlp.x_lo[j] > active_tol && nlp.x_hi[j] - x[j] > active_tol) column[j] = free_vars++;

  const Eigen::VectorXd r_inactive = grad + J.transpose() * y_inactive;
  Eigen::VectorXd r_free(free_vars);
  for (int j = 0; j < n; ++j)
    if (column[j] >= 0) r_free[column[j]] = r_inactive[j];
  mult.constraints = y_inactive;
  for (int pass = 0; pass < 8; ++pass) {
    std::vector<int> rows;
    for (int i = 0; i < m; ++i)
      if (role[i] != 0) rows.push_back(i);
    const int k = static_cast<int>(rows.size());
    if (k == 0) break;  // nothing active: every multiplier is on the central path
    std::vector<Eigen::Triplet<double>> b;
    for (int a = 0; a < k; ++a)
      for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(J, rows[a]); it; ++it)
        if (column[it.col()] >= 0) b.emplace_back(a, column[it.col()], it.value());
    Eigen::SparseMatrix<double> B(k, free_vars);
    B.setFromTriplets(b.begin(), b.end());
    // min |r_free + B^T y|^2, regularised: (B B^T + eps I) y = -B r_free
    Eigen::SparseMatrix<double> M = B * B.transpose();
    for (int a = 0; a < k; ++a) M.coeffRef(a, a) += 1e-10;
    // natural order: the active rows are in knot order, so M = B B^T is nearly banded and an
    // ordering (AMD) cost more than the fill it saves
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::NaturalOrdering<int>>
        ldlt(M);
    if (ldlt.info() != Eigen::Success) break;
    const Eigen::VectorXd y = ldlt.solve(-(B * r_free));
    int dropped = 0;
    for (int a = 0; a < k; ++a) {
      const int i = rows[a];
      if ((role[i] == -1 && y[a] > 0.0) || (role[i] == 1 && y[a] < 0.0)) {
        role[i] = 0;  // wrong sign: not active after all
        mult.constraints[i] = y_inactive[i];
        ++dropped;
      } else {
        mult.constraints[i] = y[a];
      }
    }
    if (!dropped) break;
  }
  const Eigen::VectorXd r = grad + J.transpose() * mult.constraints;
  for (int j = 0; j < n; ++j) {
    const double s_lo = x[j] - nlp.x_lo[j], s_hi = nlp.x_hi[j] - x[j];
    if (column[j] < 0) {  // at a bound: z_lower - z_upper = r
      if (s_lo <= active_tol) mult.z_lower[j] = std::max(r[j], 0.0);
      if (s_hi <= active_tol) mult.z_upper[j] = std::max(-r[j], 0.0);
    }
    if (s_lo > active_tol && nlp.x_lo[j] > -kInfBound) mult.z_lower[j] = mu / s_lo;
    if (s_hi > active_tol && nlp.x_hi[j] < kInfBound) mult.z_upper[j] = mu / s_hi;
  }
  for (int i = 0; i < m; ++i) out.active += role[i] != 0;
  for (int j = 0; j < n; ++j) out.active += column[j] < 0;
  out.residual = (r - mult.z_lower + mult.z_upper).cwiseAbs().maxCoeff();
  return out;
}

}  // namespace ctap::optim
