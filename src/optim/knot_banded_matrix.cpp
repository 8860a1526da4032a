#include "ctap/optim/knot_banded_matrix.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace ctap::optim {

KnotBandedMatrix::KnotBandedMatrix(const std::vector<int>& starts, int dimension)
    : dimension_(dimension), block_of_(std::max(dimension - 1, 0), -1) {
  std::vector<std::pair<int, int>> ranges;  // [start, end) of the non-empty blocks
  for (size_t b = 0; b < starts.size(); ++b) {
    const int end = b + 1 < starts.size() ? starts[b + 1] : dimension - 1;
    if (starts[b] < 0 || end < starts[b] || end > dimension - 1)
      throw std::logic_error("KnotBandedMatrix: block starts out of order");
    if (end > starts[b]) ranges.emplace_back(starts[b], end);  // an empty block couples nothing
  }
  blocks_.resize(ranges.size());
  for (size_t b = 0; b < blocks_.size(); ++b) {
    Block& blk = blocks_[b];
    blk.start = ranges[b].first;
    blk.size = ranges[b].second - ranges[b].first;
    for (int j = ranges[b].first; j < ranges[b].second; ++j) block_of_[j] = static_cast<int>(b);
    blk.D.resize(blk.size, blk.size);
    blk.E.resize(blk.size, b > 0 ? blocks_[b - 1].size : 0);
    blk.h.resize(blk.size);
  }
  for (int j : block_of_)
    if (j < 0) throw std::logic_error("KnotBandedMatrix: blocks do not cover the coordinates");
  set_zero();
}

void KnotBandedMatrix::set_zero() {
  for (Block& b : blocks_) {
    b.D.setZero();
    b.E.setZero();
    b.h.setZero();
  }
  c_ = 0.0;
}

void KnotBandedMatrix::out_of_shape(int row, int col) {
  throw std::logic_error("KnotBandedMatrix::add: entry (" + std::to_string(row) + ", " +
                         std::to_string(col) + ") is outside the shape");
}

double KnotBandedMatrix::diagonal(int j) const {
  if (j == dimension_ - 1) return c_;
  const Block& b = blocks_[block_of_[j]];
  return b.D(j - b.start, j - b.start);
}

Eigen::MatrixXd KnotBandedMatrix::dense() const {
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(dimension_, dimension_);
  const int g = dimension_ - 1;
  for (size_t k = 0; k < blocks_.size(); ++k) {
    const Block& b = blocks_[k];
    M.block(b.start, b.start, b.size, b.size) = b.D;
    if (k > 0) {
      const Block& p = blocks_[k - 1];
      M.block(b.start, p.start, b.size, p.size) = b.E;
      M.block(p.start, b.start, p.size, b.size) = b.E.transpose();
    }
    M.col(g).segment(b.start, b.size) = b.h;
    M.row(g).segment(b.start, b.size) = b.h.transpose();
  }
  M(g, g) = c_;
  return M;
}

namespace {

// In place: the lower Cholesky factor of the symmetric n x n column-major S (its lower triangle
// read), its diagonal's reciprocals in inv (the solves multiply: a division's latency, chained
// through a substitution, costs more than all its other arithmetic); false when S is not positive
// definite.
bool cholesky(double* S, int n, double* inv) {
  for (int j = 0; j < n; ++j) {
    double* cj = S + j * n;
    for (int p = 0; p < j; ++p) {  // column j -= L(j, p) * column p, rows j..n-1
      const double* cp = S + p * n;
      const double ljp = cp[j];
      for (int i = j; i < n; ++i) cj[i] -= ljp * cp[i];
    }
    if (!(cj[j] > 0.0) || !std::isfinite(cj[j])) return false;
    const double root = std::sqrt(cj[j]);
    cj[j] = root;
    inv[j] = 1.0 / root;
    for (int i = j + 1; i < n; ++i) cj[i] *= inv[j];
  }
  return true;
}

// y := L^-1 y and y := L^-T y for the lower factor L (n x n, column-major), inv its diagonal's
// reciprocals
void forward(const double* L, const double* inv, int n, double* y) {
  for (int j = 0; j < n; ++j) {
    const double* c = L + j * n;
    const double v = y[j] *= inv[j];
    for (int i = j + 1; i < n; ++i) y[i] -= c[i] * v;
  }
}
void backward(const double* L, const double* inv, int n, double* y) {
  for (int j = n; j-- > 0;) {
    const double* c = L + j * n;
    double v = y[j];
    for (int i = j + 1; i < n; ++i) v -= c[i] * y[i];
    y[j] = v * inv[j];
  }
}

}  // namespace

bool KnotBandedMatrix::factorize(const Eigen::VectorXd& shift) {
  for (size_t k = 0; k < blocks_.size(); ++k) {
    Block& b = blocks_[k];
    const int n = b.size;
    b.L = b.D;
    for (int j = 0; j < n; ++j) b.L(j, j) += shift[b.start + j];
    if (k > 0) {
      // F = E L_prev^-T: F L_prev^T = E, column by column (all of F's rows at once), then the
      // Schur complement D - F F^T
      const Block& prev = blocks_[k - 1];
      const int m = prev.size;
      b.F = b.E;
      double* F = b.F.data();
      const double* Lp = prev.L.data();
      for (int j = 0; j < m; ++j) {
        double* fj = F + j * n;
        for (int q = 0; q < j; ++q) {
          const double l = Lp[j + q * m];  // L_prev(j, q)
          const double* fq = F + q * n;
          for (int i = 0; i < n; ++i) fj[i] -= l * fq[i];
        }
        for (int i = 0; i < n; ++i) fj[i] *= prev.inv[j];
      }
      double* S = b.L.data();
      for (int j = 0; j < m; ++j) {
        const double* fj = F + j * n;
        for (int c = 0; c < n; ++c)
          for (int i = c; i < n; ++i) S[i + c * n] -= fj[i] * fj[c];
      }
    }
    b.inv.resize(n);
    if (!cholesky(b.L.data(), n, b.inv.data())) return false;
  }
  // the global coordinate by bordering: z = H^-1 h, its Schur complement c - h^T z
  Eigen::VectorXd z(dimension_ - 1);
  for (const Block& b : blocks_) z.segment(b.start, b.size) = b.h;
  solve_banded(z.data());
  double hz = 0.0;
  for (Block& b : blocks_) {
    b.z = z.segment(b.start, b.size);
    hz += b.h.dot(b.z);
  }
  schur_ = c_ + shift[dimension_ - 1] - hz;
  return schur_ > 0.0 && std::isfinite(schur_);
}

void KnotBandedMatrix::solve_banded(double* x) const {
  for (size_t k = 0; k < blocks_.size(); ++k) {  // L y = b
    const Block& b = blocks_[k];
    double* y = x + b.start;
    if (k > 0) {
      const Block& p = blocks_[k - 1];
      const double* xp = x + p.start;
      for (int j = 0; j < p.size; ++j)
        for (int i = 0; i < b.size; ++i) y[i] -= b.F(i, j) * xp[j];
    }
    forward(b.L.data(), b.inv.data(), b.size, y);
  }
  for (size_t k = blocks_.size(); k-- > 0;) {  // L^T x = y
    const Block& b = blocks_[k];
    double* y = x + b.start;
    if (k + 1 < blocks_.size()) {
      const Block& n = blocks_[k + 1];
      const double* xn = x + n.start;
      for (int j = 0; j < b.size; ++j) {
        double v = 0.0;
        for (int i = 0; i < n.size; ++i) v += n.F(i, j) * xn[i];
        y[j] -= v;
      }
    }
    backward(b.L.data(), b.inv.data(), b.size, y);
  }
}

Eigen::VectorXd KnotBandedMatrix::solve(const Eigen::VectorXd& rhs) const {
  const int g = dimension_ - 1;
  Eigen::VectorXd w = rhs.head(g);
  solve_banded(w.data());
  double hw = 0.0;
  for (const Block& b : blocks_) hw += b.h.dot(w.segment(b.start, b.size));
  const double xg = (rhs[g] - hw) / schur_;
  Eigen::VectorXd x(dimension_);
  for (const Block& b : blocks_) x.segment(b.start, b.size) = w.segment(b.start, b.size) - xg * b.z;
  x[g] = xg;
  return x;
}

}  // namespace ctap::optim
