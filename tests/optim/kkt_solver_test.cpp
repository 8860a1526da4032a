// The KKT solver's MA27 contract, called as Ipopt 3.11 calls it (Ma27TSolverInterface), checked
// against dense linear algebra.
#include "ctap/optim/kkt_solver.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <thread>
#include <vector>

namespace ctap::optim::kkt {
namespace {

// A symmetric matrix as MA27 takes it: 1-based triplets, any triangle, duplicates summed.
struct Triplets {
  int n = 0;
  std::vector<int> irn, icn;
  std::vector<double> a;
  void add(int i, int j, double v) {
    irn.push_back(i + 1);
    icn.push_back(j + 1);
    a.push_back(v);
  }
  Eigen::MatrixXd dense() const {
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n, n);
    for (size_t k = 0; k < a.size(); ++k) {
      const int i = irn[k] - 1, j = icn[k] - 1;
      m(i, j) += a[k];
      if (i != j) m(j, i) += a[k];
    }
    return m;
  }
};

// Stores what Ipopt's interface stores between calls.
struct Ma27 {
  int n = 0, nz = 0, nsteps = 0, maxfrt = 0, liw = 0, la = 0;
  int icntl[30] = {}, info[20] = {};
  double cntl[5] = {};
  std::vector<int> iw, ikeep;
  std::vector<double> a;

  int analyse(const Triplets& t, int iflag = 0, const std::vector<int>* order = nullptr) {
    ma27id(icntl, cntl);
    n = t.n;
    nz = static_cast<int>(t.a.size());
    liw = 2 * (2 * nz + 3 * n + 1);
    iw.assign(liw, 0);
    ikeep.assign(3 * n, 0);
    if (order) std::copy(order->begin(), order->end(), ikeep.begin());
    std::vector<int> iw1(2 * n);
    double ops = 0;
    ma27ad(&n, &nz, t.irn.data(), t.icn.data(), iw.data(), &liw, ikeep.data(), iw1.data(), &nsteps,
           &iflag, icntl, cntl, info, &ops);
    liw = info[5];
    la = std::max(nz, info[4]);
    iw.assign(liw, -7);  // Ipopt's arrays are new, uninitialized memory
    a.assign(la, -7.0);
    return info[0];
  }
  // returns INFO(1); the number of negative pivots is info[14]
  int factor(const Triplets& t) {
    std::copy(t.a.begin(), t.a.end(), a.begin());
    std::vector<int> iw1(2 * n);
    ma27bd(&n, &nz, t.irn.data(), t.icn.data(), a.data(), &la, iw.data(), &liw, ikeep.data(),
           &nsteps, &maxfrt, iw1.data(), icntl, cntl, info);
    return info[0];
  }
  Eigen::VectorXd solve(const Eigen::VectorXd& b) {
    Eigen::VectorXd x = b;
    std::vector<double> w(maxfrt);
    std::vector<int> iw1(std::max(nsteps, 1));
    ma27cd(&n, a.data(), &la, iw.data(), &liw, w.data(), &maxfrt, x.data(), iw1.data(), &nsteps,
           icntl, cntl);
    return x;
  }
};

double relative_residual(const Eigen::MatrixXd& m, const Eigen::VectorXd& x,
                         const Eigen::VectorXd& b) {
  return (m * x - b).norm() / (m.norm() * x.norm() + b.norm());
}

int negative_eigenvalues(const Eigen::MatrixXd& m) {
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m).eigenvalues();
  return static_cast<int>((ev.array() < 0.0).count());
}

// [H Jᵀ; J -D] with H positive definite and sparse, J sparse, D > 0 diagonal; entries split into
// duplicates and scattered over both triangles, as assemblers produce them.
Triplets quasi_definite(int nx, int m, std::mt19937& rng, double d = 1e-8) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Triplets t;
  t.n = nx + m;
  for (int i = 0; i < nx; ++i) {
    t.add(i, i, 4.0 + u(rng));
    if (i + 1 < nx) t.add(i + 1, i, 0.5 * u(rng));
    if (i + 3 < nx) t.add(i, i + 3, 0.5 * u(rng));
  }
  for (int r = 0; r < m; ++r) {
    for (int c : {r % nx, (3 * r + 1) % nx, (7 * r + 5) % nx}) {
      const double v = u(rng);
      if (r % 2) {
        t.add(nx + r, c, 0.5 * v);
        t.add(c, nx + r, 0.5 * v);  // the same entry once more, from the other triangle
      } else {
        t.add(nx + r, c, v);
      }
    }
    t.add(nx + r, nx + r, -d);
  }
  return t;
}

TEST(KktSolver, SolvesQuasiDefiniteSystemsWithTheirInertia) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 20; ++trial) {
    const int nx = 20 + trial * 7, m = 5 + trial * 3;
    const Triplets t = quasi_definite(nx, m, rng, trial % 2 ? 1e-8 : 1e-3);
    Ma27 s;
    ASSERT_EQ(s.analyse(t), 0);
    ASSERT_EQ(s.factor(t), 0) << "trial " << trial;
    const Eigen::MatrixXd dense = t.dense();
    EXPECT_EQ(s.info[14], negative_eigenvalues(dense));
    EXPECT_EQ(s.info[14], m);
    const Eigen::VectorXd b = Eigen::VectorXd::Random(t.n);
    const Eigen::VectorXd x = s.solve(b);
    EXPECT_LT(relative_residual(dense, x, b), 1e-10) << "trial " << trial;
    EXPECT_LT((x - dense.partialPivLu().solve(b)).norm(), 1e-6 * x.norm()) << "trial " << trial;
  }
}

TEST(KktSolver, RefusesToStartAfterTheThreadsDeadline) {
  std::mt19937 rng(3);
  const Triplets t = quasi_definite(30, 10, rng);
  Ma27 s;
  const Deadline passed = Deadline::after(1e-9), later = Deadline::after(3600.0);
  std::this_thread::sleep_for(std::chrono::milliseconds(1));
  {
    const ScopedDeadline scope(passed);
    EXPECT_EQ(s.analyse(t), kDeadlinePassed);
  }
  ASSERT_EQ(s.analyse(t), 0);  // out of the scope: no deadline
  {
    const ScopedDeadline outer(later);
    EXPECT_EQ(s.factor(t), 0);
    {
      const ScopedDeadline inner(passed);
      EXPECT_EQ(s.factor(t), kDeadlinePassed);  // the innermost scope holds
    }
    EXPECT_EQ(s.factor(t), 0);
  }
  // another thread's deadline is not this one's
  {
    const ScopedDeadline scope(passed);
    int other = -1;
    std::thread([&] { other = s.factor(t); }).join();
    EXPECT_EQ(other, 0);
  }
}

TEST(KktSolver, SolvesIndefiniteSystemsWithTheirInertia) {
  // symmetric, diagonally dominant, diagonal signs mixed: LDLᵀ needs no pivoting on these
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    Triplets t;
    t.n = 30 + 11 * trial;
    std::vector<double> row_sum(t.n, 0.0);
    for (int i = 0; i < t.n; ++i)
      for (int j : {(i * 5 + 3) % t.n, (i * 13 + 7) % t.n}) {
        if (j == i) continue;
        const double v = u(rng);
        t.add(std::max(i, j), std::min(i, j), v);
        row_sum[i] += std::abs(v);
        row_sum[j] += std::abs(v);
      }
    for (int i = 0; i < t.n; ++i) t.add(i, i, (u(rng) < 0 ? -1.0 : 1.0) * (row_sum[i] + 0.5));
    Ma27 s;
    ASSERT_EQ(s.analyse(t), 0);
    ASSERT_EQ(s.factor(t), 0);
    const Eigen::MatrixXd dense = t.dense();
    EXPECT_EQ(s.info[14], negative_eigenvalues(dense)) << "trial " << trial;
    const Eigen::VectorXd b = Eigen::VectorXd::Random(t.n);
    EXPECT_LT(relative_residual(dense, s.solve(b), b), 1e-10) << "trial " << trial;
  }
}

TEST(KktSolver, ReportsSingularMatrices) {
  // rank one: [1 1; 1 1]
  Triplets t;
  t.n = 2;
  t.add(0, 0, 1.0);
  t.add(1, 0, 1.0);
  t.add(1, 1, 1.0);
  Ma27 s;
  ASSERT_EQ(s.analyse(t), 0);
  EXPECT_EQ(s.factor(t), -5);
  // a variable that appears nowhere (an empty row)
  Triplets empty;
  empty.n = 3;
  empty.add(0, 0, 2.0);
  empty.add(2, 2, 1.0);
  ASSERT_EQ(s.analyse(empty), 0);
  EXPECT_EQ(s.factor(empty), -5);
  // a saddle point with two equal constraint rows and (numerically) no regularization
  Triplets dup;
  dup.n = 12;
  for (int i = 0; i < 10; ++i) dup.add(i, i, 4.0);
  for (int r : {10, 11}) {
    dup.add(r, 0, 1.0);
    dup.add(r, 3, 2.0);
    dup.add(r, r, -1e-300);
  }
  ASSERT_EQ(s.analyse(dup), 0);
  EXPECT_EQ(s.factor(dup), -5);
}

TEST(KktSolver, SolvesSaddlePointSystemsWithAZeroBlock) {
  // Ipopt's least-squares multipliers: [I Jᵀ; J 0], the zero block regularized by 1e-9
  std::mt19937 rng(4);
  Triplets t = quasi_definite(40, 15, rng, 0.0);
  Ma27 s;
  ASSERT_EQ(s.analyse(t), 0);
  ASSERT_EQ(s.factor(t), 0);
  const Eigen::MatrixXd dense = t.dense();
  EXPECT_EQ(s.info[14], 15);
  const Eigen::VectorXd b = Eigen::VectorXd::Random(t.n);
  EXPECT_LT(relative_residual(dense, s.solve(b), b), 1e-7);
}

TEST(KktSolver, RefactorsNewValuesAndNewPatternsInTheSameWorkspace) {
  std::mt19937 rng(5);
  Triplets t = quasi_definite(30, 10, rng);
  Ma27 s;
  ASSERT_EQ(s.analyse(t), 0);
  for (int round = 0; round < 3; ++round) {
    for (size_t k = 0; k < t.a.size(); ++k)
      if (t.irn[k] == t.icn[k] && t.irn[k] <= 30) t.a[k] += 1.0;
    ASSERT_EQ(s.factor(t), 0);
    const Eigen::VectorXd b = Eigen::VectorXd::Random(t.n);
    EXPECT_LT(relative_residual(t.dense(), s.solve(b), b), 1e-10) << "round " << round;
  }
  // same size and entry count, entries in another order: the cached assembly must not be used
  Triplets u = t;
  std::reverse(u.irn.begin(), u.irn.end());
  std::reverse(u.icn.begin(), u.icn.end());
  std::reverse(u.a.begin(), u.a.end());
  ASSERT_EQ(s.analyse(u), 0);
  ASSERT_EQ(s.factor(u), 0);
  const Eigen::VectorXd b = Eigen::VectorXd::Random(u.n);
  EXPECT_LT(relative_residual(u.dense(), s.solve(b), b), 1e-10);
}

// A factorization whose analysis the thread no longer keeps (more patterns analysed since) works
// out C's pattern and its schedule from the workspace alone, to the same factors.
TEST(KktSolver, FactorsAfterItsAnalysisIsNoLongerKept) {
  std::mt19937 rng(9);
  const Triplets t = quasi_definite(30, 10, rng, 1e-4);
  Ma27 kept, evicted;
  ASSERT_EQ(kept.analyse(t), 0);
  ASSERT_EQ(kept.factor(t), 0);
  ASSERT_EQ(evicted.analyse(t), 0);
  for (int p = 0; p < 6; ++p) {
    Ma27 other;
    ASSERT_EQ(other.analyse(quasi_definite(20 + p, 5, rng)), 0);
  }
  ASSERT_EQ(evicted.factor(t), 0);
  EXPECT_EQ(evicted.info[14], 10);
  const Eigen::VectorXd b = Eigen::VectorXd::Random(t.n);
  const Eigen::VectorXd x = evicted.solve(b);
  EXPECT_LT(relative_residual(t.dense(), x, b), 1e-10);
  EXPECT_EQ(x, kept.solve(b));  // the same arithmetic either way
}

// The thread keeps its last analyses: a pattern analysed again (in a new workspace, as the next
// solve's) gets the same ordering and sizes, and a pattern of the same size and entry count but
// other entries, or more patterns than are kept, never takes another's.
TEST(KktSolver, AnalysesOfAPatternSeenBeforeAreTheSame) {
  std::mt19937 rng(8);
  std::vector<Triplets> patterns;
  for (int p = 0; p < 6; ++p) patterns.push_back(quasi_definite(40, 12, rng, 1e-4));
  Triplets mirrored = patterns[0];  // same n and nz, the entries' rows and columns swapped
  std::swap(mirrored.irn, mirrored.icn);
  Triplets shifted = patterns[0];  // same n and nz, other entries
  for (size_t k = 0; k < shifted.a.size(); ++k)
    if (shifted.irn[k] != shifted.icn[k] && shifted.irn[k] > 40)
      shifted.icn[k] = shifted.icn[k] % 40 + 1;
  patterns.push_back(mirrored);
  patterns.push_back(shifted);
  std::vector<std::vector<int>> first_ikeep(patterns.size());
  std::vector<std::vector<int>> first_info(patterns.size());
  for (int round = 0; round < 3; ++round)
    for (size_t p = 0; p < patterns.size(); ++p) {
      const size_t q = round == 1 ? patterns.size() - 1 - p : p;  // also in the other order
      const Triplets& t = patterns[q];
      Ma27 s;
      ASSERT_EQ(s.analyse(t), 0);
      const std::vector<int> info(s.info, s.info + 8);
      if (round == 0) {
        first_ikeep[q] = s.ikeep;
        first_info[q] = info;
      } else {
        EXPECT_EQ(s.ikeep, first_ikeep[q]) << "pattern " << q << ", round " << round;
        EXPECT_EQ(info, first_info[q]) << "pattern " << q << ", round " << round;
      }
      ASSERT_EQ(s.factor(t), 0) << "pattern " << q << ", round " << round;
      EXPECT_EQ(s.info[14], 12) << "pattern " << q << ", round " << round;
      const Eigen::VectorXd b = Eigen::VectorXd::Random(t.n);
      EXPECT_LT(relative_residual(t.dense(), s.solve(b), b), 1e-10)
          << "pattern " << q << ", round " << round;
    }
}

TEST(KktSolver, AsksForMoreWorkspaceAndTakesAGivenOrder) {
  std::mt19937 rng(6);
  const Triplets t = quasi_definite(25, 8, rng);
  Ma27 s;
  ASSERT_EQ(s.analyse(t), 0);
  const int need_iw = s.liw, need_a = s.la;
  s.liw = need_iw - 1;
  EXPECT_EQ(s.factor(t), -3);
  EXPECT_EQ(s.info[1], need_iw);
  s.liw = need_iw;
  s.la = need_a - 1;
  EXPECT_EQ(s.factor(t), -4);
  EXPECT_EQ(s.info[1], need_a);
  s.la = need_a;
  EXPECT_EQ(s.factor(t), 0);

  // IFLAG = 1: the caller's pivot order (reversed), 1-based
  std::vector<int> order(t.n);
  for (int k = 0; k < t.n; ++k) order[k] = t.n - k;
  Ma27 given;
  ASSERT_EQ(given.analyse(t, 1, &order), 0);
  ASSERT_EQ(given.factor(t), 0);
  const Eigen::VectorXd b = Eigen::VectorXd::Random(t.n);
  EXPECT_LT(relative_residual(t.dense(), given.solve(b), b), 1e-10);
  order[0] = order[1];  // not a permutation
  Ma27 bad;
  EXPECT_LT(bad.analyse(t, 1, &order), 0);

  // an entry out of range is ignored with MA27's warning
  Triplets out = t;
  out.add(t.n + 4, 0, 1.0);
  Ma27 warned;
  EXPECT_EQ(warned.analyse(out), 1);
}

}  // namespace
}  // namespace ctap::optim::kkt
