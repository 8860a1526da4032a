#include "ctap/model/statics.hpp"

#include <cmath>

#include <gtest/gtest.h>
#include <Eigen/LU>

#include "ctap/model/configuration.hpp"
#include "ctap/model/random.hpp"

namespace ctap {
namespace {

Vec3 random_unit_upper(Rng& rng) {
  const double z = rng.uniform(0.2, 1.0), phi = rng.uniform(0, 2 * M_PI);
  const double s = std::sqrt(1 - z * z);
  return {s * std::cos(phi), s * std::sin(phi), z};
}

struct Bounds {
  Eigen::VectorXd lo, hi;
};
Bounds robot_bounds(const RobotParams& r) {
  Bounds b{Eigen::VectorXd::Constant(r.n_cables(), r.tension_min), Eigen::VectorXd(r.n_cables())};
  for (int k = 0; k < r.n_cables(); ++k) b.hi[k] = r.tension_max(k);
  return b;
}

TEST(Statics, ClosedFormIntervalMatchesVertexEnumeration) {
  const RobotParams robot;
  const Bounds b = robot_bounds(robot);
  Rng rng(11);
  int feasible = 0, infeasible = 0;
  for (int n = 0; n < 3000; ++n) {
    const Vec3 p(rng.uniform(-1.2, 1.2), rng.uniform(-1.2, 1.2), rng.uniform(0.1, 1.5));
    std::vector<Vec3> a{p + random_unit_upper(rng), p + random_unit_upper(rng)};
    const Matrix3X W = cable_directions(robot, p, a);
    const TensionSolution s = solve_tensions(W, robot.weight(), b.lo, b.hi);
    const auto vertices = tension_polytope_vertices(W, Vec3(0, 0, robot.weight()), b.lo, b.hi);
    ASSERT_TRUE(s.closed_form);
    ASSERT_EQ(s.feasible, !vertices.empty()) << "case " << n;
    if (!s.feasible) {
      ++infeasible;
      continue;
    }
    ++feasible;
    // the feasible set is the segment between the two extreme vertices
    const Eigen::VectorXd t_lo = s.t0 + s.lambda_lo * s.null_vector;
    const Eigen::VectorXd t_hi = s.t0 + s.lambda_hi * s.null_vector;
    for (const auto& v : vertices) {
      const double lam = s.null_vector.dot(v - s.t0);
      EXPECT_GE(lam, s.lambda_lo - 1e-9);
      EXPECT_LE(lam, s.lambda_hi + 1e-9);
    }
    double d_lo = 1e9, d_hi = 1e9;
    for (const auto& v : vertices) {
      d_lo = std::min(d_lo, (v - t_lo).norm());
      d_hi = std::min(d_hi, (v - t_hi).norm());
    }
    EXPECT_LT(d_lo, 1e-8);
    EXPECT_LT(d_hi, 1e-8);
    // chosen tensions balance the weight within bounds
    EXPECT_LT((W * s.tensions - Vec3(0, 0, robot.weight())).norm(), 1e-10);
    EXPECT_GE((s.tensions - b.lo).minCoeff(), -1e-12);
    EXPECT_GE((b.hi - s.tensions).minCoeff(), -1e-12);
  }
  EXPECT_GT(feasible, 300);
  EXPECT_GT(infeasible, 300);
}

TEST(Statics, GeneralPathForThreePlusThree) {
  RobotParams robot;
  robot.aerial_cable_lengths = {1.0, 1.0, 1.0};
  robot.ground_anchors = {{1.5, 0, 0}, {-0.75, 1.3, 0}, {-0.75, -1.3, 0}};
  const Vec3 p(0, 0, 0.6);
  const Configuration q{p, default_aerial_placement(robot, p)};
  const TensionSolution s = solve_tensions(robot, q.platform, q.aerial);
  ASSERT_TRUE(s.feasible);
  EXPECT_FALSE(s.closed_form);
  const Matrix3X W = cable_directions(robot, q.platform, q.aerial);
  EXPECT_LT((W * s.tensions - Vec3(0, 0, robot.weight())).norm(), 1e-9);
  EXPECT_GT(s.slack, 0.0);
}

// The tension polytope's vertices by brute force: every choice of three free cables, the others
// at either bound, solved by a general dense solver and kept when inside the bounds.
std::vector<Eigen::VectorXd> brute_force_vertices(const Matrix3X& W, const Vec3& f,
                                                  const Eigen::VectorXd& lo,
                                                  const Eigen::VectorXd& hi) {
  const int m = static_cast<int>(W.cols());
  std::vector<Eigen::VectorXd> out;
  for (long code = 0; code < std::pow(3, m); ++code) {  // per cable: 0 lo, 1 hi, 2 free
    std::vector<int> state(m), free;
    for (long c = code, k = 0; k < m; ++k, c /= 3) state[k] = static_cast<int>(c % 3);
    Eigen::VectorXd t(m);
    Vec3 rhs = f;
    for (int k = 0; k < m; ++k) {
      if (state[k] == 2) {
        free.push_back(k);
        continue;
      }
      t[k] = state[k] ? hi[k] : lo[k];
      rhs -= W.col(k) * t[k];
    }
    if (free.size() != 3) continue;
    Eigen::Matrix3d A;
    for (int c = 0; c < 3; ++c) A.col(c) = W.col(free[c]);
    const Eigen::FullPivLU<Eigen::MatrixXd> lu{Eigen::MatrixXd(A)};
    if (!lu.isInvertible()) continue;
    const Eigen::VectorXd x = lu.solve(Eigen::VectorXd(rhs));
    bool inside = true;
    for (int c = 0; c < 3; ++c) {
      t[free[c]] = x[c];
      inside = inside && x[c] >= lo[free[c]] - 1e-9 && x[c] <= hi[free[c]] + 1e-9;
    }
    bool seen = false;
    for (const auto& v : out) seen = seen || (v - t).norm() < 1e-9;
    if (inside && !seen) out.push_back(t);
  }
  return out;
}

TEST(Statics, SixCableVerticesMatchABruteForceEnumeration) {
  RobotParams robot;
  robot.aerial_cable_lengths = {1.0, 1.0, 1.0};
  robot.ground_anchors = {{1.5, 0, 0}, {-0.75, 1.3, 0}, {-0.75, -1.3, 0}};
  const Bounds b = robot_bounds(robot);
  const Vec3 f(0, 0, robot.weight());
  Rng rng(5);
  int with_vertices = 0;
  for (int n = 0; n < 300; ++n) {
    const Vec3 p(rng.uniform(-0.8, 0.8), rng.uniform(-0.8, 0.8), rng.uniform(0.2, 1.2));
    const std::vector<Vec3> a{p + random_unit_upper(rng), p + random_unit_upper(rng),
                              p + random_unit_upper(rng)};
    const Matrix3X W = cable_directions(robot, p, a);
    const auto got = tension_polytope_vertices(W, f, b.lo, b.hi);
    const auto want = brute_force_vertices(W, f, b.lo, b.hi);
    ASSERT_EQ(got.size(), want.size()) << "case " << n;
    for (const auto& v : got) {
      double nearest = 1e9;
      for (const auto& w : want) nearest = std::min(nearest, (v - w).norm());
      EXPECT_LT(nearest, 1e-9) << "case " << n;
      EXPECT_LT((W * v - f).norm(), 1e-9);
    }
    with_vertices += !got.empty();
  }
  EXPECT_GT(with_vertices, 50);
  EXPECT_LT(with_vertices, 300);
}

TEST(Statics, NoTensionsWhenAllCablesPullDown) {
  const RobotParams robot;
  const Vec3 p(0, 0, 2.0);
  // UAVs below the platform: nothing can hold it up
  const std::vector<Vec3> a{p + Vec3(0, 0.6, -0.8), p + Vec3(0, -0.6, -0.8)};
  EXPECT_FALSE(solve_tensions(robot, p, a).feasible);
}

TEST(ForwardStatics, EquilibriumAndTautCablesAtLength) {
  const RobotParams robot;
  Rng rng(5);
  int tested = 0;
  for (int n = 0; n < 2000; ++n) {
    const Vec3 p(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(0.2, 1.2));
    std::vector<Vec3> a{p + random_unit_upper(rng), p + random_unit_upper(rng)};
    std::vector<double> l = winch_lengths(robot, p);
    for (double& x : l) x += rng.uniform() < 0.3 ? rng.uniform(0.0, 0.3) : 0.0;  // some slack
    const ForwardStatics fs = forward_statics(robot, a, l);
    if (!fs.feasible) continue;
    ++tested;
    const Matrix3X W = cable_directions(robot, fs.platform, a);
    EXPECT_LT((W * fs.tensions - Vec3(0, 0, robot.weight())).norm(), 1e-9) << "case " << n;
    EXPECT_GE(fs.tensions.minCoeff(), 0.0);
    for (int k = 0; k < robot.n_cables(); ++k) {
      const Vec3 anchor = k < 2 ? a[k] : robot.ground_anchors[k - 2];
      const double len = k < 2 ? robot.aerial_cable_lengths[k] : l[k - 2];
      const double d = (fs.platform - anchor).norm();
      EXPECT_LE(d, len + 1e-9);
      if (fs.taut[k]) {
        EXPECT_NEAR(d, len, 1e-7);
      } else {
        EXPECT_EQ(fs.tensions[k], 0.0);
      }
    }
  }
  EXPECT_GT(tested, 1500);
}

TEST(ForwardStatics, RecoversATautConfiguration) {
  // winch lengths set to the distances of a feasible configuration: the platform stays there
  const RobotParams robot;
  const Vec3 p(0, 0, 0.5);
  const auto a = default_aerial_placement(robot, p);
  const ForwardStatics fs = forward_statics(robot, a, winch_lengths(robot, p));
  ASSERT_TRUE(fs.feasible);
  EXPECT_LT((fs.platform - p).norm(), 1e-9);
  for (int k = 0; k < 4; ++k) EXPECT_TRUE(fs.taut[k]);
  EXPECT_GT(fs.tensions.minCoeff(), 0.0);
}

TEST(ForwardStatics, SlackWinchCarriesNoTension) {
  const RobotParams robot;
  const Vec3 p(0, 0, 0.5);
  const auto a = default_aerial_placement(robot, p);
  std::vector<double> l = winch_lengths(robot, p);
  l[0] += 0.3;
  const ForwardStatics fs = forward_statics(robot, a, l);
  ASSERT_TRUE(fs.feasible);
  EXPECT_FALSE(fs.taut[2]);
  EXPECT_EQ(fs.tensions[2], 0.0);
  EXPECT_LT(fs.platform.x(), 0.0);  // pulled towards the other winch at -x
}

TEST(ForwardStatics, UnreachableCablesAreInfeasible) {
  const RobotParams robot;
  const std::vector<Vec3> a{{0, 0.5, 2.5}, {0, -0.5, 2.5}};
  // winches too short to reach anywhere the aerial cables allow
  EXPECT_FALSE(forward_statics(robot, a, {0.5, 0.5}).feasible);
}

TEST(WinchLaw, TracksInsideItsRangeAndGivesWayAtTheBounds) {
  const RobotParams r;  // k_p 500 N/m, k_d 20 N s/m, range [0.2, 10] N
  EXPECT_DOUBLE_EQ(winch_tension(r, 1.002, 0.0, 1.0, 3.0), 3.0 + 500 * 0.002);
  EXPECT_DOUBLE_EQ(winch_tension(r, 1.0, 0.01, 1.0, 3.0), 3.0 + 20 * 0.01);
  EXPECT_DOUBLE_EQ(winch_tension(r, 1.1, 0.0, 1.0, 3.0), r.tension_max_ground);
  EXPECT_DOUBLE_EQ(winch_tension(r, 0.9, 0.0, 1.0, 3.0), r.tension_min);
  EXPECT_DOUBLE_EQ(winch_give_way(r, 1.002, 1.0, 3.0), 1.0);  // in range: the command stands
  // at a bound the command moves to where the law's position part meets it
  const double out = winch_give_way(r, 1.1, 1.0, 3.0), in = winch_give_way(r, 0.9, 1.0, 3.0);
  EXPECT_NEAR(winch_tension(r, 1.1, 0.0, out, 3.0), r.tension_max_ground, 1e-9);
  EXPECT_NEAR(3.0 + 500 * (1.1 - out), r.tension_max_ground, 1e-9);
  EXPECT_NEAR(3.0 + 500 * (0.9 - in), r.tension_min, 1e-9);
  EXPECT_GT(out, 1.0);  // paid out
  EXPECT_LT(in, 1.0);   // reeled in
}

// The energy winch statics minimises: gradient and Hessian against central differences, at
// points where winches are in range, at a bound, and aerial cables taut or slack.
TEST(WinchStatics, EnergyDerivativesMatchFiniteDifferences) {
  const RobotParams r;
  Rng rng(5);
  const double h = 1e-6;
  int hessian_columns = 0;
  for (int n = 0; n < 30; ++n) {
    const Vec3 p(rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), rng.uniform(0.3, 1.0));
    std::vector<Vec3> a;
    for (int i = 0; i < 2; ++i) a.push_back(p + rng.uniform(0.97, 1.02) * random_unit_upper(rng));
    std::vector<double> l = winch_lengths(r, p), ff{rng.uniform(0.5, 6), rng.uniform(0.5, 6)};
    for (double& x : l) x += rng.uniform(-0.03, 0.03);
    const PlatformEnergy e = platform_energy(r, a, l, ff, p);
    for (int c = 0; c < 3; ++c) {
      const Vec3 d = h * Vec3::Unit(c);
      const PlatformEnergy ep = platform_energy(r, a, l, ff, p + d);
      const PlatformEnergy em = platform_energy(r, a, l, ff, p - d);
      const double scale = 1.0 + e.gradient.norm();
      EXPECT_NEAR((ep.value - em.value) / (2 * h), e.gradient[c], 1e-4 * scale) << n << " " << c;
      const Vec3 col = (ep.gradient - em.gradient) / (2 * h);
      // a kink (a cable going taut: a jump of 1e6 N/m; a winch reaching a bound: 500 N/m) within
      // h: the pieces differ there, so compare only where the Hessian is smooth across the probe
      // (elsewhere it moves by about 1 N/m over 2h)
      if ((ep.hessian - em.hessian).norm() > 50.0) continue;
      EXPECT_LT((col - e.hessian.col(c)).norm(), 1e-5 * (1.0 + e.hessian.norm())) << n << " " << c;
      ++hessian_columns;
    }
  }
  EXPECT_GE(hessian_columns, 60);
}

// The rest state is an equilibrium: the cable forces balance the weight, tensions follow the
// winch law at the cables' lengths, aerial cables pull only when taut.
TEST(WinchStatics, RestsInEquilibrium) {
  const RobotParams r;
  Rng rng(9);
  for (int n = 0; n < 40; ++n) {
    const Vec3 p(rng.uniform(-0.6, 0.6), rng.uniform(-0.6, 0.6), rng.uniform(0.3, 1.2));
    std::vector<Vec3> a;
    for (int i = 0; i < 2; ++i) a.push_back(p + random_unit_upper(rng));
    std::vector<double> l = winch_lengths(r, p), ff{rng.uniform(0.5, 6), rng.uniform(0.5, 6)};
    for (double& x : l) x += rng.uniform(-0.01, 0.01);
    const WinchStatics ws = winch_statics(r, a, l, ff, p);
    Vec3 force(0, 0, -r.weight());
    for (int k = 0; k < 4; ++k) {
      const Vec3 anchor = k < 2 ? a[k] : r.ground_anchors[k - 2];
      force += ws.tensions[k] * (anchor - ws.platform).normalized();
    }
    EXPECT_LT(force.norm(), 1e-6) << n;
    EXPECT_LT(ws.residual, 1e-6) << n;
    for (int j = 0; j < 2; ++j) {
      EXPECT_NEAR(ws.winch_lengths[j], (ws.platform - r.ground_anchors[j]).norm(), 1e-12);
      EXPECT_DOUBLE_EQ(ws.tensions[2 + j], winch_tension(r, ws.winch_lengths[j], 0.0, l[j], ff[j]));
    }
    for (int i = 0; i < 2; ++i)
      if (!ws.taut[i]) {
        EXPECT_EQ(ws.tensions[i], 0.0);
      }
  }
}

// A plan's configuration with its own tensions as feed-forward and its taut lengths as
// commands is where the platform rests (to the aerial cables' micrometre stretch).
TEST(WinchStatics, APlannedConfigurationIsItsOwnRest) {
  const RobotParams r;
  const Vec3 p(0.2, -0.3, 0.7);
  const auto a = default_aerial_placement(r, p);
  const TensionSolution ts = solve_tensions(r, p, a);
  ASSERT_TRUE(ts.feasible);
  const WinchStatics ws =
      winch_statics(r, a, winch_lengths(r, p), {ts.tensions[2], ts.tensions[3]}, p);
  EXPECT_LT((ws.platform - p).norm(), 1e-5);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(ws.tensions[k], ts.tensions[k], 0.02) << k;
}

// UAVs alone, the platform started where every cable is exactly at its length (slack: the energy
// is gravity's alone there, and Newton's step unbounded, as in a UAV-only plan's exact check): the
// platform settles in equilibrium, micrometres lower, in a few steps.
TEST(WinchStatics, UavsAloneSettleFromWhereEveryCableIsAtItsLength) {
  RobotParams r;
  r.aerial_cable_lengths = {1.0, 1.0, 1.0};
  r.ground_anchors.clear();
  Rng rng(11);
  for (int n = 0; n < 20; ++n) {
    const Vec3 p(rng.uniform(-0.6, 0.6), rng.uniform(-0.6, 0.6), rng.uniform(0.3, 1.2));
    const std::vector<Vec3> a = default_aerial_placement(r, p);
    const WinchStatics ws = winch_statics(r, a, {}, {}, p);
    EXPECT_LT(ws.residual, 1e-6) << n;
    EXPECT_LT(ws.iterations, 30) << n;
    EXPECT_LT((ws.platform - p).norm(), 1e-4) << n;
    Vec3 force(0, 0, -r.weight());
    for (int k = 0; k < 3; ++k) force += ws.tensions[k] * (a[k] - ws.platform).normalized();
    EXPECT_LT(force.norm(), 1e-6) << n;
  }
}

}  // namespace
}  // namespace ctap
