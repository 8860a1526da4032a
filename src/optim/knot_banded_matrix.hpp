// The shape of a Gauss-Newton Hessian over a trajectory's knots: each knot's coordinates couple
// only with its own and its neighbours', and all of them with one global coordinate (the
// duration T, the last). Block tridiagonal with a dense last row and column; a Cholesky
// factorization of that shape costs O(knots × block³), far below a general sparse one's
// ordering and symbolic analysis at this size (optim/redundancy.cpp's Levenberg-Marquardt).
#pragma once

#include <utility>
#include <vector>

#include <Eigen/Core>

namespace ctap::optim {

class KnotBandedMatrix {
 public:
  // Block b covers coordinates [starts[b], starts[b + 1]) (starts ascending, from 0); the last
  // coordinate, `dimension - 1`, is the global one. Blocks couple only with their neighbours.
  KnotBandedMatrix(const std::vector<int>& starts, int dimension);
  int dimension() const { return dimension_; }

  void set_zero();
  // Adds v to entries (row, col) and (col, row) of the symmetric matrix (once where they are the
  // same; only the lower triangle of the blocks is stored). Throws std::logic_error for an entry
  // outside the shape (coordinates of blocks that are not neighbours).
  void add_symmetric(int row, int col, double v) {
    const int g = dimension_ - 1;
    if (row < col) std::swap(row, col);
    if (col < 0 || row > g) out_of_shape(row, col);
    if (row == g) {
      if (col == g) {
        c_ += v;
      } else {
        Block& b = blocks_[block_of_[col]];
        b.h[col - b.start] += v;
      }
      return;
    }
    const int br = block_of_[row], bc = block_of_[col];
    Block& b = blocks_[br];
    if (br == bc) {
      b.D(row - b.start, col - b.start) += v;
      if (row != col) b.D(col - b.start, row - b.start) += v;
    } else if (br == bc + 1) {
      b.E(row - b.start, col - blocks_[bc].start) += v;
    } else {
      out_of_shape(row, col);
    }
  }
  double diagonal(int j) const;
  Eigen::MatrixXd dense() const;

  // Cholesky factorization of the matrix plus diag(shift) (the matrix itself is kept); false when
  // that is not positive definite. Then solve() gives (matrix + diag(shift))^-1 b.
  bool factorize(const Eigen::VectorXd& shift);
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const;

 private:
  // The factors in plain column-major arrays with loops: blocks are a few coordinates wide (3 +
  // 2 per UAV), where Eigen's dynamic-size kernels cost more in dispatch than in arithmetic.
  struct Block {
    int start = 0, size = 0;
    Eigen::MatrixXd D;    // the diagonal block, both triangles
    Eigen::MatrixXd E;    // coupling to the previous block: rows this one, columns that one
    Eigen::VectorXd h;    // coupling to the global coordinate
    Eigen::MatrixXd L;    // lower Cholesky factor of the Schur complement (upper part unused)
    Eigen::VectorXd inv;  // the reciprocals of L's diagonal
    Eigen::MatrixXd F;    // E L_prev^-T
    Eigen::VectorXd z;    // (banded part)^-1 h, this block's rows
  };
  [[noreturn]] static void out_of_shape(int row, int col);
  // the banded part's inverse applied to b (all coordinates but the last), in place
  void solve_banded(double* b) const;

  int dimension_;
  std::vector<Block> blocks_;
  std::vector<int> block_of_;  // per coordinate but the last
  double c_ = 0.0;             // the global coordinate's diagonal entry
  double schur_ = 0.0;         // its Schur complement in the factorization
};

}  // namespace ctap::optim
