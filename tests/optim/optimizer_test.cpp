#include "ctap/optim/optimizer.hpp"

#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "ctap/model/geometry.hpp"
#include "ctap/model/scenario.hpp"
#include "ctap/optim/multipliers.hpp"
#include "ctap/optim/transcription.hpp"
#include "ctap/optim/warm_start.hpp"

namespace ctap::optim {
namespace {

TEST(Optimizer, SolvesTheRealWorldCase) {
  const Scenario s = realworld_scenario();
  const OptimizerResult r = optimize(s, OptimizerOptions{});
  std::cerr << "status " << r.ipopt_status << " iterations " << r.iterations << " time "
            << r.solve_time_s << " s, N " << r.intervals << " vars " << r.variables << " cons "
            << r.constraints << " violation " << r.constraint_violation << "\n";
  ASSERT_TRUE(r.ok()) << r.ipopt_status;
  EXPECT_LT(r.constraint_violation, 1e-5);
  const TrajectoryMetrics m =
      measure(s.robot, s.obstacles, Vec3::Zero(), s.target, r.plan, s.robot.physical);
  std::cerr << "path " << m.path_length << " m, T " << r.plan.duration() << " s, clearance "
            << m.min_clearance.value << " (" << m.min_clearance.body << ")\n";
  EXPECT_LT(m.final_error, 1e-6);
  EXPECT_GT(m.min_clearance.value, 0.0);
}

// Certificates from the geometry are valid (lambda >= 0, |A^T lambda| <= 1) and separate each
// swept body at least as well as the best face plane, better where it passes an edge; a body clear
// of its box gets the largest margin there is (0.98 x its hull's distance to the box).
TEST(Optimizer, GeometricCertificatesAreValidAndBeatTheBestFace) {
  const Scenario s = realworld_scenario();
  const Transcription tr(s, {});
  const Eigen::VectorXd x = tr.initial_point(tr.straight_line_guess());
  int better = 0, apart = 0;
  for (const SweptBody& b : tr.swept_bodies()) {
    const Halfspaces& h = s.obstacles[b.obstacle].halfspaces();
    const Eigen::VectorXd lambda = x.segment(b.dual, h.A.rows());
    EXPECT_GE(lambda.minCoeff(), 0.0);
    EXPECT_LE((h.A.transpose() * lambda).squaredNorm(), 1.0);
    double margin = 1e9, face = -1e9;
    for (int f = 0; f < h.A.rows(); ++f) {
      double m = 1e9;
      for (const PointRef& e : b.points) m = std::min(m, h.A.row(f).dot(e.eval(x.data())) - h.b[f]);
      face = std::max(face, m);
    }
    for (const PointRef& e : b.points)
      margin = std::min(margin, (h.A * e.eval(x.data()) - h.b).dot(lambda));
    EXPECT_GE(margin, 0.98 * face - 1e-12);
    better += margin > face + 1e-3;
    std::vector<Vec3> pts;
    for (const PointRef& e : b.points) pts.push_back(e.eval(x.data()));
    const double d = hull_box_distance(pts.data(), static_cast<int>(pts.size()),
                                       s.obstacles[b.obstacle].bounds());
    if (d > 0.0) {
      EXPECT_NEAR(margin, 0.98 * d, 1e-9);
      ++apart;
    }
  }
  EXPECT_GT(better, 0);
  EXPECT_GT(apart, static_cast<int>(tr.swept_bodies().size()) / 2);
}

// A re-solve of a slightly changed problem from the previous solution's whole point and
// multipliers (what replanning does) takes far fewer iterations than a cold start.
TEST(Optimizer, ResolveFromAPreviousSolutionAndItsMultipliersIsQuick) {
  Scenario s = realworld_scenario();
  OptimizerOptions whole;  // a point of the transcription that certifies every body
  whole.certificate_screening = 0.0;
  const OptimizerResult before = optimize(s, whole);
  ASSERT_TRUE(before.ok());
  s.target += Vec3(0.0, 0.02, 0.01);
  OptimizerOptions same_knots = whole;  // the previous transcription's size
  same_knots.transcription.intervals = before.intervals;
  const OptimizerResult cold = optimize(s, same_knots);
  ASSERT_TRUE(cold.ok());
  OptimizerOptions warm = same_knots;
  warm.warm_start_multipliers = true;
  edit_warm_start(warm).mu_init = 1e-6;
  const OptimizerResult r =
      optimize(s, warm, std::nullopt, "previous", &before.multipliers, &before.x);
  ASSERT_TRUE(r.ok()) << r.ipopt_status << " after " << r.iterations;
  std::cerr << "re-solve " << r.iterations << " iterations, cold " << cold.iterations << "\n";
  EXPECT_LE(2 * r.iterations, cold.iterations);
  // as good as the cold solve (the problem is not convex: the re-solve may end on a neighbouring
  // optimum, here 0.1 % lower since the tensions keep the planning margin)
  EXPECT_LE(r.objective, cold.objective + 1e-3 * std::abs(cold.objective));
  EXPECT_GE(r.objective, cold.objective - 1e-2 * std::abs(cold.objective));
}

// A start point and multipliers of another transcription (here a screened solve's, fewer
// certificates) are ignored, and the result says so: the solve starts from the straight line, as
// it does given nothing, and ends where that solve ends.
TEST(Optimizer, AStartPointOfAnotherSizeIsIgnoredAndSaidSo) {
  const Scenario s = realworld_scenario();
  const OptimizerResult screened = optimize(s, OptimizerOptions{});
  ASSERT_TRUE(screened.ok());
  OptimizerOptions whole;
  whole.certificate_screening = 0.0;
  whole.warm_start_multipliers = true;
  const OptimizerResult plain = optimize(s, whole);
  ASSERT_TRUE(plain.ok());
  ASSERT_NE(screened.x.size(), plain.x.size());
  const OptimizerResult r =
      optimize(s, whole, std::nullopt, "previous", &screened.multipliers, &screened.x);
  ASSERT_TRUE(r.ok()) << r.ipopt_status;
  EXPECT_NE(
      r.initial_guess.find("start point of " + std::to_string(screened.x.size()) +
                           " variables ignored: this NLP has " + std::to_string(plain.x.size())),
      std::string::npos)
      << r.initial_guess;
  EXPECT_NE(r.initial_guess.find("multipliers ignored"), std::string::npos) << r.initial_guess;
  EXPECT_EQ(r.iterations, plain.iterations);
  EXPECT_EQ(r.objective, plain.objective);
  // a point of this size is taken, and nothing is said
  const OptimizerResult same =
      optimize(s, whole, std::nullopt, "previous", &plain.multipliers, &plain.x);
  EXPECT_EQ(same.initial_guess.find("ignored"), std::string::npos) << same.initial_guess;
  EXPECT_LT(same.iterations, plain.iterations);
}

// At a solve's own point the estimated multipliers satisfy the KKT conditions with the right
// signs, and a warm start from the point and the estimate (no multipliers from the solve) needs
// a fraction of the cold start's iterations.
TEST(Optimizer, EstimatedMultipliersAtAnOptimumAreKktMultipliers) {
  const Scenario s = realworld_scenario();
  OptimizerOptions whole;  // the point of the transcription that certifies every body
  whole.certificate_screening = 0.0;
  const OptimizerResult cold = optimize(s, whole);
  ASSERT_TRUE(cold.ok());
  const Transcription tr(s, {});
  const MultiplierEstimate e = estimate_multipliers(tr.nlp(), cold.x, 1e-9);
  EXPECT_GT(e.active, 0);
  EXPECT_LT(e.residual, 1e-4);
  Eigen::VectorXd g(tr.nlp().rows()), lo, hi;
  tr.nlp().constraints(cold.x.data(), g.data());
  tr.nlp().bounds(lo, hi);
  for (int i = 0; i < g.size(); ++i) {
    if (hi[i] == lo[i]) continue;
    if (g[i] - lo[i] < 1e-3) {
      EXPECT_LE(e.multipliers.constraints[i], 0.0);
    }
    if (hi[i] - g[i] < 1e-3) {
      EXPECT_GE(e.multipliers.constraints[i], 0.0);
    }
  }
  EXPECT_GE(e.multipliers.z_lower.minCoeff(), 0.0);
  EXPECT_GE(e.multipliers.z_upper.minCoeff(), 0.0);
  OptimizerOptions warm;
  WarmStart& start = edit_warm_start(warm);
  start.estimate_multipliers = true;
  start.estimated_mu = 1e-6;
  const OptimizerResult r = optimize(s, warm, std::nullopt, "optimum", nullptr, &cold.x);
  ASSERT_TRUE(r.ok()) << r.ipopt_status;
  std::cerr << "warm from the optimum and estimated multipliers: " << r.iterations
            << " iterations, cold " << cold.iterations << "\n";
  EXPECT_LE(4 * r.iterations, cold.iterations);
  EXPECT_NEAR(r.objective, cold.objective, 1e-4 * std::abs(cold.objective));
}

// Centred certificates are strictly inside their sets (every avoidance row strictly satisfied
// where the body is clear) and centring is idempotent (the centre of the centre).
TEST(Optimizer, CentredCertificatesAreStrictlyFeasibleAndCentral) {
  const Scenario s = realworld_scenario();
  const Transcription tr(s, {});
  const OptimizerResult cold = optimize(s, OptimizerOptions{});
  ASSERT_TRUE(cold.ok());
  Eigen::VectorXd x = tr.initial_point(cold.plan);
  const int centred = tr.center_certificates(x);
  EXPECT_GT(centred, static_cast<int>(tr.swept_bodies().size()) / 2);
  for (const SweptBody& b : tr.swept_bodies()) {
    const Halfspaces& h = s.obstacles[b.obstacle].halfspaces();
    const Eigen::VectorXd lambda = x.segment(b.dual, h.A.rows());
    double margin = 1e9;
    for (const PointRef& p : b.points)
      margin = std::min(margin, (h.A * p.eval(x.data()) - h.b).dot(lambda));
    if (margin <= b.margin + 1e-3) continue;  // may be left: no strictly feasible start near it
    EXPECT_GT(lambda.minCoeff(), 0.0);
    EXPECT_LT(lambda.maxCoeff(), 1.0);
    EXPECT_LT((h.A.transpose() * lambda).squaredNorm(), 1.0);
  }
  Eigen::VectorXd again = x;
  tr.center_certificates(again);
  EXPECT_LT((again - x).cwiseAbs().maxCoeff(), 1e-4);
}

TEST(Optimizer, BadIpoptOptionIsBadInput) {
  OptimizerOptions o;
  o.ipopt = {{"no_such_option", "1"}};
  EXPECT_THROW(optimize(realworld_scenario(), o), InputError);
  o.ipopt = {{"mu_init", "fast"}};
  EXPECT_THROW(optimize(realworld_scenario(), o), InputError);
  OptimizerOptions e;
  edit_warm_start(e).estimate_multipliers = true;
  edit_warm_start(e).estimated_mu = 0.0;
  EXPECT_THROW(optimize(realworld_scenario(), e), InputError);
}

TEST(Optimizer, UnknownLinearSolverIsBadInput) {
  OptimizerOptions o;
  o.linear_solver = "ma97";
  EXPECT_THROW(optimize(realworld_scenario(), o), InputError);
  OptimizerOptions direct;  // not around the choice, through Ipopt's own option
  direct.ipopt = {{"linear_solver", "mumps"}};
  EXPECT_THROW(optimize(realworld_scenario(), direct), InputError);
}

// Both KKT solvers reach the same optimum on the real-world case, in the same iterations.
TEST(Optimizer, LdlAndMumpsReachTheSameOptimum) {
  const Scenario s = realworld_scenario();
  OptimizerOptions o;
  o.linear_solver = "mumps";
  const OptimizerResult m = optimize(s, o);
  o.linear_solver = "ldl";
  const OptimizerResult l = optimize(s, o);
  ASSERT_TRUE(m.ok() && l.ok()) << m.ipopt_status << " " << l.ipopt_status;
  EXPECT_EQ(l.iterations, m.iterations);
  EXPECT_NEAR(l.objective, m.objective, 1e-6 * std::abs(m.objective));
  // (certificate multipliers need not be unique; the motion is)
  EXPECT_NEAR(l.plan.duration(), m.plan.duration(), 1e-4 * m.plan.duration());
}

// Fast steps (no residual check or iterative refinement of the KKT solves) reach Ipopt: the
// iterates differ in their last bits, the optimum does not.
TEST(Optimizer, FastStepsReachTheSameOptimum) {
  const Scenario s = realworld_scenario();
  OptimizerOptions o;
  const OptimizerResult careful = optimize(s, o);
  edit_warm_start(o).fast_step_computation = true;
  const OptimizerResult fast = optimize(s, o);
  ASSERT_TRUE(careful.ok() && fast.ok()) << careful.ipopt_status << " " << fast.ipopt_status;
  EXPECT_GT((fast.x - careful.x).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_NEAR(fast.objective, careful.objective, 1e-6 * std::abs(careful.objective));
  EXPECT_NEAR(fast.plan.duration(), careful.plan.duration(), 1e-4 * careful.plan.duration());
}

// Ipopt reads its profiling clocks through ctap's replacements (a monotonic clock, not
// getrusage: ipopt_solver.cpp), several times per iteration; ctap itself never calls them.
TEST(Optimizer, IpoptReadsCtapsClocks) {
  const OptimizerResult r = optimize(realworld_scenario(), OptimizerOptions{});
  ASSERT_TRUE(r.ok()) << r.ipopt_status;
  EXPECT_GT(r.ipopt_clock_reads, 10L * r.iterations);
}

// Solves in two threads at once give exactly the sequential results, with either KKT solver
// (MUMPS's take turns).
TEST(Optimizer, ConcurrentSolvesEqualSequentialOnes) {
  const Suite suite = generate_paper_suite(10, 1);  // two threads × 10 solves
  for (const char* solver : {"ldl", "mumps"}) {
    OptimizerOptions o;
    o.linear_solver = solver;
    std::vector<OptimizerResult> sequential, concurrent(2 * suite.scenarios.size());
    for (int round = 0; round < 2; ++round)
      for (const Scenario& s : suite.scenarios) sequential.push_back(optimize(s, o));
    std::vector<std::thread> threads;
    for (int t = 0; t < 2; ++t)
      threads.emplace_back([&, t] {
        for (size_t k = 0; k < suite.scenarios.size(); ++k)
          concurrent[t * suite.scenarios.size() + k] = optimize(suite.scenarios[k], o);
      });
    for (std::thread& t : threads) t.join();
    for (size_t k = 0; k < sequential.size(); ++k) {
      EXPECT_EQ(concurrent[k].status, sequential[k].status) << solver << " run " << k;
      EXPECT_EQ(concurrent[k].iterations, sequential[k].iterations) << solver << " run " << k;
      EXPECT_TRUE(concurrent[k].x == sequential[k].x) << solver << " run " << k;
    }
  }
}

}  // namespace
}  // namespace ctap::optim
