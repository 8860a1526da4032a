#include "optim/optimizer.hpp"

#include <gtest/gtest.h>

#include "model/scenario.hpp"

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

}  // namespace
}  // namespace ctap::optim
