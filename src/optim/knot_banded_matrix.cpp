#include "optim/knot_banded_matrix.hpp"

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

bool KnotBandedMatrix::factorize(const Eigen::VectorXd& shift) {
  for (size_t k = 0; k < blocks_.size(); ++k) {
    Block& b = blocks_[k];
    Eigen::MatrixXd S = b.D;
    S.diagonal() += shift.segment(b.start, b.size);
    if (k > 0) {
      // F = E L_prev^-T, and the Schur complement D - F F^T
      b.F = blocks_[k - 1].L.matrixL().solve(b.E.transpose()).transpose();
      S.noalias() -= b.F * b.F.transpose();
    }
    b.L.compute(S);
    if (b.L.info() != Eigen::Success) return false;
  }
  // the global coordinate by bordering: z = H^-1 h, its Schur complement c - h^T z
  Eigen::VectorXd z(dimension_ - 1);
  for (const Block& b : blocks_) z.segment(b.start, b.size) = b.h;
  solve_banded(z);
  double hz = 0.0;
  for (Block& b : blocks_) {
    b.z = z.segment(b.start, b.size);
    hz += b.h.dot(b.z);
  }
  schur_ = c_ + shift[dimension_ - 1] - hz;
  return schur_ > 0.0 && std::isfinite(schur_);
}

void KnotBandedMatrix::solve_banded(Eigen::VectorXd& x) const {
  for (size_t k = 0; k < blocks_.size(); ++k) {  // L y = b
    const Block& b = blocks_[k];
    auto y = x.segment(b.start, b.size);
    if (k > 0) y.noalias() -= b.F * x.segment(blocks_[k - 1].start, blocks_[k - 1].size);
    b.L.matrixL().solveInPlace(y);
  }
  for (size_t k = blocks_.size(); k-- > 0;) {  // L^T x = y
    const Block& b = blocks_[k];
    auto y = x.segment(b.start, b.size);
    if (k + 1 < blocks_.size()) {
      const Block& n = blocks_[k + 1];
      y.noalias() -= n.F.transpose() * x.segment(n.start, n.size);
    }
    b.L.matrixU().solveInPlace(y);
  }
}

Eigen::VectorXd KnotBandedMatrix::solve(const Eigen::VectorXd& rhs) const {
  const int g = dimension_ - 1;
  Eigen::VectorXd w = rhs.head(g);
  solve_banded(w);
  double hw = 0.0;
  for (const Block& b : blocks_) hw += b.h.dot(w.segment(b.start, b.size));
  const double xg = (rhs[g] - hw) / schur_;
  Eigen::VectorXd x(dimension_);
  for (const Block& b : blocks_) x.segment(b.start, b.size) = w.segment(b.start, b.size) - xg * b.z;
  x[g] = xg;
  return x;
}

}  // namespace ctap::optim
