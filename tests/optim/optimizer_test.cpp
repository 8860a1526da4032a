#include "optim/optimizer.hpp"

#include <gtest/gtest.h>

#include "model/scenario.hpp"
#include "optim/transcription.hpp"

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
// swept body at least as well as the best face plane, better where it passes an edge.
TEST(Optimizer, GeometricCertificatesAreValidAndBeatTheBestFace) {
  const Scenario s = realworld_scenario();
  const Transcription tr(s, {});
  const Eigen::VectorXd x = tr.initial_point(tr.straight_line_guess());
  int better = 0;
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
  }
  EXPECT_GT(better, 0);
}

// A re-solve of a slightly changed problem from the previous solution's whole point and
// multipliers (what replanning does) takes far fewer iterations than a cold start.
TEST(Optimizer, ResolveFromAPreviousSolutionAndItsMultipliersIsQuick) {
  Scenario s = realworld_scenario();
  const OptimizerResult before = optimize(s, OptimizerOptions{});
  ASSERT_TRUE(before.ok());
  s.target += Vec3(0.0, 0.02, 0.01);
  OptimizerOptions same_knots;  // the previous transcription's size
  same_knots.transcription.intervals = before.intervals;
  const OptimizerResult cold = optimize(s, same_knots);
  ASSERT_TRUE(cold.ok());
  OptimizerOptions warm = same_knots;
  warm.warm_start_multipliers = true;
  warm.mu_init = 1e-6;
  const OptimizerResult r =
      optimize(s, warm, std::nullopt, "previous", &before.multipliers, &before.x);
  ASSERT_TRUE(r.ok()) << r.ipopt_status << " after " << r.iterations;
  std::cerr << "re-solve " << r.iterations << " iterations, cold " << cold.iterations << "\n";
  EXPECT_LE(2 * r.iterations, cold.iterations);
  EXPECT_NEAR(r.objective, cold.objective, 1e-3 * std::abs(cold.objective));
}

TEST(Optimizer, BadIpoptOptionIsBadInput) {
  OptimizerOptions o;
  o.ipopt = {{"no_such_option", "1"}};
  EXPECT_THROW(optimize(realworld_scenario(), o), InputError);
  o.ipopt = {{"mu_init", "fast"}};
  EXPECT_THROW(optimize(realworld_scenario(), o), InputError);
}

}  // namespace
}  // namespace ctap::optim
