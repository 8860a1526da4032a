#include "ctap/optim/nlp.hpp"

#include <algorithm>

namespace ctap::optim {

int Nlp::rows() const {
  int m = 0;
  for (const auto& b : blocks) m += b->rows();
  return m;
}

void Nlp::bounds(Eigen::VectorXd& g_lo, Eigen::VectorXd& g_hi) const {
  g_lo.resize(rows());
  g_hi.resize(rows());
  int r = 0;
  for (const auto& b : blocks) {
    b->bounds(g_lo.data() + r, g_hi.data() + r);
    r += b->rows();
  }
}

double Nlp::cost(const double* x) const {
  double f = 0.0;
  for (const auto& c : costs) f += c->value(x);
  return f;
}

void Nlp::cost_gradient(const double* x, double* grad) const {
  std::fill(grad, grad + n, 0.0);
  for (const auto& c : costs) c->gradient(x, grad);
}

void Nlp::constraints(const double* x, double* g) const {
  int r = 0;
  for (const auto& b : blocks) {
    b->values(x, g + r);
    r += b->rows();
  }
}

void Nlp::jacobian(const double* x, Triplets& jac) const {
  int r = 0;
  for (const auto& b : blocks) {
    b->jacobian(x, r, jac);
    r += b->rows();
  }
}

void Nlp::hessian(const double* x, double obj_factor, const double* y, Triplets& hess) const {
  hess.set_lower(true);
  for (const auto& c : costs) c->hessian(x, obj_factor, hess);
  int r = 0;
  for (const auto& b : blocks) {
    b->hessian(x, y + r, hess);
    r += b->rows();
  }
}

double Nlp::violation(const double* x) const {
  Eigen::VectorXd g(rows()), lo, hi;
  constraints(x, g.data());
  bounds(lo, hi);
  double v = 0.0;
  for (int i = 0; i < g.size(); ++i) v = std::max({v, lo[i] - g[i], g[i] - hi[i]});
  for (int i = 0; i < n; ++i) v = std::max({v, x_lo[i] - x[i], x[i] - x_hi[i]});
  return v;
}

}  // namespace ctap::optim
