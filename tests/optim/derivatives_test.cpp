// Every constraint block and cost against central finite differences (first and second order).
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "ctap/model/random.hpp"
#include "ctap/model/scenario.hpp"
#include "ctap/optim/transcription.hpp"

namespace ctap::optim {
namespace {

Eigen::MatrixXd dense(const Triplets& t, int rows, int cols, bool symmetric) {
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(rows, cols);
  for (size_t e = 0; e < t.size(); ++e) {
    M(t.rows()[e], t.cols()[e]) += t.values()[e];
    if (symmetric && t.rows()[e] != t.cols()[e]) M(t.cols()[e], t.rows()[e]) += t.values()[e];
  }
  return M;
}

// a generic point: the straight-line start perturbed, positive duals
struct Fixture {
  Scenario scenario;
  std::unique_ptr<Transcription> tr;
  Eigen::VectorXd x;
  explicit Fixture(Scenario s) : scenario(std::move(s)) {
    TranscriptionOptions opt;
    opt.intervals = 5;
    tr = std::make_unique<Transcription>(scenario, opt);
    x = tr->initial_point(tr->straight_line_guess());
    Rng rng(3);
    for (int i = 0; i < x.size(); ++i) x[i] += rng.uniform(-0.05, 0.05);
    for (int i = tr->layout().duals_begin(); i < x.size(); ++i) x[i] = rng.uniform(0.1, 1.0);
    x[tr->layout().time()] = 9.0;
  }
};

Scenario three_by_three() {
  Scenario s = realworld_scenario();
  s.robot.aerial_cable_lengths = {1.0, 1.0, 1.0};
  s.robot.ground_anchors = {{1.5, 0, 0}, {-0.75, 1.3, 0}, {-0.75, -1.3, 0}};
  s.start_aerial = default_aerial_placement(s.robot, s.start);
  return s;
}

void check_blocks(const Fixture& f) {
  const Nlp& nlp = f.tr->nlp();
  const int n = nlp.n;
  const double h = 1e-6;
  Rng rng(9);
  for (const auto& block : nlp.blocks) {
    SCOPED_TRACE(block->name());
    const int m = block->rows();
    Triplets jt;
    block->jacobian(f.x.data(), 0, jt);
    jt.begin_values();
    block->jacobian(f.x.data(), 0, jt);
    ASSERT_EQ(jt.cursor(), jt.size());
    const Eigen::MatrixXd J = dense(jt, m, n, false);
    Eigen::MatrixXd Jfd(m, n);
    Eigen::VectorXd gp(m), gm(m);
    for (int i = 0; i < n; ++i) {
      Eigen::VectorXd xp = f.x, xm = f.x;
      xp[i] += h;
      xm[i] -= h;
      block->values(xp.data(), gp.data());
      block->values(xm.data(), gm.data());
      Jfd.col(i) = (gp - gm) / (2 * h);
    }
    EXPECT_LT((J - Jfd).cwiseAbs().maxCoeff(), 1e-6 * (1 + J.cwiseAbs().maxCoeff()));

    // Hessian of y . g against differences of J^T y
    Eigen::VectorXd y(m);
    for (int r = 0; r < m; ++r) y[r] = rng.uniform(-1, 1);
    Triplets ht;
    ht.set_lower(true);
    block->hessian(f.x.data(), y.data(), ht);
    const Eigen::MatrixXd H = dense(ht, n, n, true);
    for (size_t e = 0; e < ht.size(); ++e) ASSERT_GE(ht.rows()[e], ht.cols()[e]);
    Eigen::MatrixXd Hfd(n, n);
    for (int i = 0; i < n; ++i) {
      Eigen::VectorXd xp = f.x, xm = f.x;
      xp[i] += h;
      xm[i] -= h;
      Triplets a, b;
      block->jacobian(xp.data(), 0, a);
      block->jacobian(xm.data(), 0, b);
      Hfd.col(i) =
          (dense(a, m, n, false).transpose() * y - dense(b, m, n, false).transpose() * y) / (2 * h);
    }
    EXPECT_LT((H - Hfd).cwiseAbs().maxCoeff(), 1e-5 * (1 + H.cwiseAbs().maxCoeff()));
  }
  for (const auto& cost : nlp.costs) {
    SCOPED_TRACE(cost->name());
    Eigen::VectorXd g = Eigen::VectorXd::Zero(n), gfd(n);
    cost->gradient(f.x.data(), g.data());
    for (int i = 0; i < n; ++i) {
      Eigen::VectorXd xp = f.x, xm = f.x;
      xp[i] += h;
      xm[i] -= h;
      gfd[i] = (cost->value(xp.data()) - cost->value(xm.data())) / (2 * h);
    }
    EXPECT_LT((g - gfd).cwiseAbs().maxCoeff(), 1e-6 * (1 + g.cwiseAbs().maxCoeff()));
    Triplets ht;
    ht.set_lower(true);
    cost->hessian(f.x.data(), 1.0, ht);
    const Eigen::MatrixXd H = dense(ht, n, n, true);
    Eigen::MatrixXd Hfd(n, n);
    for (int i = 0; i < n; ++i) {
      Eigen::VectorXd xp = f.x, xm = f.x, a = Eigen::VectorXd::Zero(n),
                      b = Eigen::VectorXd::Zero(n);
      xp[i] += h;
      xm[i] -= h;
      cost->gradient(xp.data(), a.data());
      cost->gradient(xm.data(), b.data());
      Hfd.col(i) = (a - b) / (2 * h);
    }
    EXPECT_LT((H - Hfd).cwiseAbs().maxCoeff(), 1e-5 * (1 + H.cwiseAbs().maxCoeff()));
  }
}

TEST(Derivatives, EveryBlockAndCostTwoPlusTwo) {
  check_blocks(Fixture(realworld_scenario()));
}

TEST(Derivatives, EveryBlockAndCostThreePlusThreeWithAMesh) {
  Scenario s = three_by_three();
  std::vector<Vec3> v{{0.8, 0.3, 0}, {1.1, 0.3, 0}, {0.8, 0.6, 0}, {0.9, 0.4, 0.7}};
  s.obstacles.push_back(Obstacle::convex_mesh(v, {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}}));
  check_blocks(Fixture(s));
}

TEST(Derivatives, StructureIsIndependentOfThePoint) {
  const Fixture f(realworld_scenario());
  const Nlp& nlp = f.tr->nlp();
  Triplets a;
  nlp.jacobian(f.x.data(), a);
  const Eigen::VectorXd x2 = f.x * 1.3;
  a.begin_values();
  nlp.jacobian(x2.data(), a);
  EXPECT_EQ(a.cursor(), a.size());
  Triplets h;
  const Eigen::VectorXd y = Eigen::VectorXd::Ones(nlp.rows());
  nlp.hessian(f.x.data(), 1.0, y.data(), h);
  h.begin_values();
  nlp.hessian(x2.data(), 0.5, y.data(), h);
  EXPECT_EQ(h.cursor(), h.size());
}

}  // namespace
}  // namespace ctap::optim
