#include "ctap/optim/redundancy.hpp"

#include <gtest/gtest.h>

#include <random>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "ctap/api/api.hpp"
#include "ctap/model/scenario.hpp"
#include "ctap/model/statics.hpp"
#include "ctap/optim/multipliers.hpp"
#include "ctap/optim/optimizer.hpp"
#include "ctap/optim/warm_start.hpp"
#include "ctap/planners/detail/hybrid_start.hpp"
#include "ctap/rl/env.hpp"
#include "ctap/rl/policy.hpp"
#include "ctap/rl/rollout.hpp"
#include "ctap/sampling/sampler.hpp"

namespace ctap::optim {
namespace {

double tension_cost(const RobotParams& robot, const Eigen::VectorXd& t) {
  double f = 0.0;
  for (int c = 0; c < robot.n_cables(); ++c) {
    const double mid = 0.5 * (robot.tension_min + robot.tension_max(c));
    const double half = 0.5 * (robot.tension_max(c) - robot.tension_min);
    f += (t[c] - mid) * (t[c] - mid) / (half * half);
  }
  return f;
}

// At configurations along a paper case's straight line: the regular tensions are in equilibrium,
// within the planning bounds (the transcription's: a fraction of each rating, down to one that
// binds at most knots), and no feasible tension distribution (the segment of four cables, sampled
// densely) has a lower regularity cost.
TEST(Redundancy, RegularTensionsMinimiseTheCostAmongFeasibleTensions) {
  const Scenario s = generate_paper_suite(3, 1).scenarios[2];
  ASSERT_EQ(s.robot.n_cables(), 4);
  for (double fraction : {1.0, 0.9, 0.6}) {
    RobotParams robot = s.robot;
    robot.planning_tension_fraction = fraction;
    int checked = 0, binding = 0;
    for (double u = 0.0; u <= 1.0; u += 0.125) {
      const Vec3 p = s.start + u * (s.target - s.start);
      std::vector<Vec3> a;
      for (const Vec3& a0 : s.start_aerial) a.push_back(p + (a0 - s.start));
      bool feasible = false;
      const Eigen::VectorXd t = regular_tensions(robot, p, a, &feasible);
      const TensionSolution ts = solve_tensions_within(robot, p, a, fraction);
      EXPECT_EQ(feasible, ts.feasible) << fraction;
      if (!feasible) continue;
      ++checked;
      const Matrix3X W = cable_directions(robot, p, a);
      EXPECT_LT((W * t - Vec3(0, 0, robot.weight())).norm(), 1e-9);
      for (int c = 0; c < 4; ++c) {
        EXPECT_GE(t[c], robot.tension_min - 1e-12);
        EXPECT_LE(t[c], robot.planning_tension_max(c) + 1e-12) << fraction;
        binding += t[c] > robot.planning_tension_max(c) - 1e-9;
      }
      const double f = tension_cost(robot, t);
      for (int j = 0; j <= 200; ++j) {
        const double lambda = ts.lambda_lo + (ts.lambda_hi - ts.lambda_lo) * j / 200.0;
        EXPECT_GE(tension_cost(robot, ts.t0 + lambda * ts.null_vector), f - 1e-12);
      }
    }
    EXPECT_GT(checked, 5) << fraction;
    if (fraction < 0.7) {
      EXPECT_GT(binding, 0);  // the planning bound, not the rating, holds them
    }
  }
}

// Where no tensions within the bounds exist (UAVs tilted far from the platform's vertical), the
// regular tensions are still in equilibrium and of least squared bound violation on the line of
// equilibrium tensions.
TEST(Redundancy, RegularTensionsOfInfeasiblePlacementsViolateTheBoundsLeast) {
  const Scenario s = generate_paper_suite(3, 1).scenarios[2];
  const RobotParams& robot = s.robot;
  Eigen::VectorXd lo = Eigen::VectorXd::Constant(4, robot.tension_min), hi(4);
  for (int c = 0; c < 4; ++c) hi[c] = robot.planning_tension_max(c);
  auto violation = [&](const Eigen::VectorXd& t) {
    return ((lo - t).cwiseMax(0.0) + (t - hi).cwiseMax(0.0)).squaredNorm();
  };
  int checked = 0;
  for (double tilt = 0.2; tilt < 1.5; tilt += 0.1) {
    const Vec3 p = s.start;
    std::vector<Vec3> a;
    for (size_t i = 0; i < s.start_aerial.size(); ++i) {
      const double side = i == 0 ? 1.0 : -1.0;
      a.push_back(p + robot.aerial_cable_lengths[i] *
                          Vec3(side * std::sin(tilt), 0.3 * std::sin(tilt), std::cos(tilt)));
    }
    bool feasible = true;
    const Eigen::VectorXd t = regular_tensions(robot, p, a, &feasible);
    const TensionSolution ts = solve_tensions_within(robot, p, a, robot.planning_tension_fraction);
    if (feasible || !ts.closed_form) continue;
    ++checked;
    EXPECT_LT((cable_directions(robot, p, a) * t - Vec3(0, 0, robot.weight())).norm(), 1e-9);
    const double v = violation(t);
    EXPECT_GT(v, 0.0);
    const double lambda = ts.null_vector.dot(t - ts.t0);
    for (int j = -200; j <= 200; ++j)
      EXPECT_GE(violation(ts.t0 + (lambda + 0.01 * j) * ts.null_vector), v - 1e-12) << tilt;
  }
  EXPECT_GT(checked, 2);
}

// The reduced problem's gradient against central differences of its cost, in random tangent
// directions, with the platform held and moving, and with the speed penalties active (short T)
// and inactive (long T). The shaken states put bodies across their separating planes and
// tensions out of bounds, so every penalty is exercised.
TEST(Redundancy, GradientMatchesFiniteDifferences) {
  const Scenario s = generate_paper_suite(3, 1).scenarios[2];
  const Transcription tr(s, {});
  const Eigen::VectorXd x = tr.initial_point(tr.straight_line_guess());
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  for (bool moving : {false, true}) {
    RedundancyOptions options;
    options.move_platform = moving;
    const RedundancyProblem problem(tr, x, options);
    // the speed limit binds below the start's T (what the straight line needs)
    const double T_short = 0.5 * (problem.min_duration() + problem.start().T);
    ASSERT_GT(problem.start().T, 1.05 * problem.min_duration());
    int infeasible = 0;  // knots without feasible tensions among the shaken states
    for (double T : {T_short, 30.0 * problem.start().T}) {
      for (double size : {0.03, 0.3}) {
        // a state off the straight line, so that no term is at its minimum
        Eigen::VectorXd shake(problem.dimension());
        for (int j = 0; j < shake.size(); ++j) shake[j] = size * normal(rng);
        shake[shake.size() - 1] = 0.0;
        RedundancyProblem::State st = problem.retract(problem.start(), shake);
        st.T = T;
        for (size_t k = 0; k < st.p.size(); ++k) {
          std::vector<Vec3> a;
          for (size_t i = 0; i < st.u[k].size(); ++i)
            a.push_back(st.p[k] + s.robot.aerial_cable_lengths[i] * st.u[k][i]);
          infeasible += !solve_tensions(s.robot, st.p[k], a).feasible;
        }
        Eigen::VectorXd g;
        KnotBandedMatrix h = problem.hessian_shape();
        problem.linearize(st, g, h);
        // d cost / dT: the time weight alone where no step exceeds its limit (the small shake at
        // the long T), less where some do
        const double w_time = tr.options().weights.time;
        if (T == T_short) {
          EXPECT_LT(g[g.size() - 1], w_time);
        } else if (size < 0.1) {
          EXPECT_DOUBLE_EQ(g[g.size() - 1], w_time) << (moving ? "moving" : "held");
        }
        for (int trial = 0; trial < 5; ++trial) {
          Eigen::VectorXd d(problem.dimension());
          for (int j = 0; j < d.size(); ++j) d[j] = normal(rng);
          const double eps = 1e-6;
          const double fd = (problem.cost(problem.retract(st, eps * d)) -
                             problem.cost(problem.retract(st, -eps * d))) /
                            (2 * eps);
          EXPECT_NEAR(g.dot(d), fd, 1e-5 * std::max(1.0, std::abs(fd)))
              << (moving ? "moving" : "held") << " T " << T << " shake " << size << " trial "
              << trial;
        }
      }
    }
    EXPECT_GT(infeasible, 0);
  }
}

// The tension terms alone (the other weights zero, tensions weighted heavily), so that the closed
// form of the regular tensions' derivative (feasible knots: an interior optimum on the segment, or
// one end of it) and the differenced one (infeasible knots) are each checked tightly.
// The knots of shaken states of `s`, by case, after checking the reduced cost's gradient against
// central differences along random directions there (only the tension terms weigh).
struct KnotCases {
  int inside = 0, at_end = 0, infeasible = 0;
  int centroid = 0;  // five or more cables, feasible, their weighted minimiser out of its bounds
};

// Whether knot tensions t of five or more cables are the vertex centroid (not the weighted
// minimiser, which leaves its bounds).
bool centroid_tensions(const RobotParams& robot, const Vec3& p, const std::vector<Vec3>& a) {
  const int m = robot.n_cables();
  if (m < 5) return false;
  Eigen::VectorXd mid(m), d(m);
  for (int c = 0; c < m; ++c) {
    mid[c] = robot.tension_mid(c);
    d[c] = robot.tension_half_range(c) * robot.tension_half_range(c);
  }
  const Matrix3X W = cable_directions(robot, p, a);
  const Eigen::Matrix3d S = W * d.asDiagonal() * W.transpose();
  const Eigen::VectorXd t =
      mid + d.asDiagonal() * W.transpose() * S.ldlt().solve(Vec3(0, 0, robot.weight()) - W * mid);
  for (int c = 0; c < m; ++c)
    if (t[c] < robot.tension_min || t[c] > robot.planning_tension_max(c)) return true;
  return false;
}
KnotCases check_tension_gradient(const Scenario& s) {
  TranscriptionOptions topt;
  topt.weights.path = topt.weights.aerial = topt.weights.time = 0.0;
  topt.weights.tension = 100.0;
  const Transcription tr(s, topt);
  const Eigen::VectorXd x = tr.initial_point(tr.straight_line_guess());
  std::mt19937 rng(8);
  std::normal_distribution<double> normal;
  const RedundancyProblem problem(tr, x, {});
  KnotCases cases;
  for (double size : {0.02, 0.1, 0.4}) {
    for (int rep = 0; rep < 4; ++rep) {
      Eigen::VectorXd shake(problem.dimension());
      for (int j = 0; j < shake.size(); ++j) shake[j] = size * normal(rng);
      shake[shake.size() - 1] = 0.0;
      RedundancyProblem::State st = problem.retract(problem.start(), shake);
      st.T = 30.0 * problem.start().T;  // no speed penalty
      for (size_t k = 1; k < st.p.size(); ++k) {
        std::vector<Vec3> a;
        for (size_t i = 0; i < st.u[k].size(); ++i)
          a.push_back(st.p[k] + s.robot.aerial_cable_lengths[i] * st.u[k][i]);
        bool feasible = false;
        const Eigen::VectorXd t = regular_tensions(s.robot, st.p[k], a, &feasible);
        bool bound = false;
        for (int c = 0; c < t.size(); ++c)
          bound = bound || std::abs(t[c] - s.robot.tension_min) < 1e-9 ||
                  std::abs(t[c] - s.robot.planning_tension_max(c)) < 1e-9;
        (feasible ? (bound ? cases.at_end : cases.inside) : cases.infeasible) += 1;
        cases.centroid += feasible && centroid_tensions(s.robot, st.p[k], a);
      }
      Eigen::VectorXd g;
      KnotBandedMatrix h = problem.hessian_shape();
      problem.linearize(st, g, h);
      for (int trial = 0; trial < 5; ++trial) {
        Eigen::VectorXd d(problem.dimension());
        for (int j = 0; j < d.size(); ++j) d[j] = normal(rng);
        d[d.size() - 1] = 0.0;
        const double eps = 1e-6;
        const double fd = (problem.cost(problem.retract(st, eps * d)) -
                           problem.cost(problem.retract(st, -eps * d))) /
                          (2 * eps);
        EXPECT_NEAR(g.dot(d), fd, 1e-6 * std::max(1.0, std::abs(fd)))
            << s.robot.n_aerial() << " + " << s.robot.n_ground() << " cables, shake " << size
            << " trial " << trial;
      }
    }
  }
  return cases;
}

TEST(Redundancy, TensionGradientMatchesFiniteDifferences) {
  const KnotCases cases = check_tension_gradient(generate_paper_suite(3, 1).scenarios[2]);
  EXPECT_GT(cases.inside, 0);
  EXPECT_GT(cases.at_end, 0);
  EXPECT_GT(cases.infeasible, 0);
}

// Three cables (three UAVs; two UAVs and a winch): the only tensions in equilibrium, in closed
// form where they are within the bounds, central differences where not.
TEST(Redundancy, TensionGradientOfThreeCablesMatchesFiniteDifferences) {
  for (int winches : {0, 1}) {
    Scenario s = generate_paper_suite(3, 1).scenarios[2];
    s.robot.aerial_cable_lengths.assign(3 - winches, 1.0);
    s.robot.ground_anchors.resize(winches);
    s.start_aerial = default_aerial_placement(s.robot, s.start);
    const KnotCases cases = check_tension_gradient(s);
    EXPECT_GT(cases.inside, 0) << winches << " winches";
    EXPECT_GT(cases.infeasible, 0) << winches << " winches";
  }
}

// Six cables (three UAVs, three winches): in closed form both where the weighted minimiser is
// within its bounds and where the tension polytope's vertex centroid stands in.
TEST(Redundancy, TensionGradientOfSixCablesMatchesFiniteDifferences) {
  Scenario s = generate_paper_suite(3, 1).scenarios[2];
  s.robot.aerial_cable_lengths.assign(3, 1.0);
  s.robot.ground_anchors = {{1.5, 0, 0}, {-0.75, 1.3, 0}, {-0.75, -1.3, 0}};
  s.start_aerial = default_aerial_placement(s.robot, s.start);
  const KnotCases cases = check_tension_gradient(s);
  EXPECT_GT(cases.inside - cases.centroid, 0);  // the minimiser
  EXPECT_GT(cases.centroid, 0);
}

// A guess whose second UAV flies within a few centimetres of the first at every knot (a learned
// rollout's UAVs can come that near): the reduced cost's gradient where the separation's penalty
// acts matches central differences, and resolving puts every pair the transcription's separation
// apart (without the penalty's second pass, the resolve ran such UAVs together).
Eigen::VectorXd crowded_guess(const Transcription& tr) {
  const Layout& L = tr.layout();
  const RobotParams& robot = tr.scenario().robot;
  Eigen::VectorXd x = tr.initial_point(tr.straight_line_guess());
  for (int k = 1; k <= L.intervals; ++k) {
    const Vec3 p = x.segment<3>(L.p(k));
    const Vec3 u0 = (Vec3(x.segment<3>(L.a(0, k))) - p).normalized();
    x.segment<3>(L.a(1, k)) =
        p + robot.aerial_cable_lengths[1] * (u0 + 0.05 * u0.unitOrthogonal()).normalized();
  }
  return x;
}

TEST(Redundancy, SeparationGradientMatchesFiniteDifferences) {
  const Scenario s = generate_paper_suite(3, 1).scenarios[2];
  const Transcription tr(s, {});
  const Eigen::VectorXd x = crowded_guess(tr);
  ASSERT_LT(nearest_uavs(tr, x), 0.5 * s.robot.min_uav_distance);
  std::mt19937 rng(9);
  std::normal_distribution<double> normal;
  for (bool moving : {false, true}) {
    RedundancyOptions options;
    options.move_platform = moving;
    options.separation = true;
    const RedundancyProblem problem(tr, x, options);
    RedundancyOptions free = options;
    free.separation = false;
    EXPECT_GT(problem.cost(problem.start()),
              RedundancyProblem(tr, x, free).cost(problem.start()) + 1.0);  // the penalty acts
    Eigen::VectorXd g;
    KnotBandedMatrix h = problem.hessian_shape();
    problem.linearize(problem.start(), g, h);
    for (int trial = 0; trial < 5; ++trial) {
      Eigen::VectorXd d(problem.dimension());
      for (int j = 0; j < d.size(); ++j) d[j] = normal(rng);
      const double eps = 1e-6;
      const double fd = (problem.cost(problem.retract(problem.start(), eps * d)) -
                         problem.cost(problem.retract(problem.start(), -eps * d))) /
                        (2 * eps);
      EXPECT_NEAR(g.dot(d), fd, 1e-5 * std::max(1.0, std::abs(fd)))
          << (moving ? "moving" : "held") << " trial " << trial;
    }
  }
}

TEST(Redundancy, ResolvingPutsCrowdedUavsApart) {
  const Scenario s = generate_paper_suite(3, 1).scenarios[2];
  const Transcription tr(s, {});
  Eigen::VectorXd x = crowded_guess(tr);
  const double before = nearest_uavs(tr, x);
  resolve_redundancy(tr, x);
  std::cerr << "closest UAVs " << before << " -> " << nearest_uavs(tr, x) << " m (separation "
            << s.robot.min_uav_distance << " m)\n";
  EXPECT_GT(nearest_uavs(tr, x), s.robot.min_uav_distance - 0.01);
}

// Why the separation's penalty is only a second pass: on a paper case whose OMPL path has two
// UAVs 0.6 m apart and the optimum 1.04 m, the resolve's steps first bring them 0.3 m apart
// (two steps in); with the penalty as a wall throughout it stops at the separation, far from the
// optimum, and without it lands on the optimum (the estimate's KKT residual far below the
// hybrid's switch) with the UAVs apart.
TEST(Redundancy, TheSeparationIsNoWallWhereUavsPassOnTheirWay) {
  const Scenario s = generate_paper_suite(12, 1).scenarios[11];
  sampling::SamplerOptions so;
  so.seed = 1;
  const sampling::SamplerResult path = sampling::sample_path(s, so);
  ASSERT_TRUE(path.solved);
  const Transcription tr(s, {});
  const Eigen::VectorXd x0 = tr.initial_point(path.trajectory);
  auto residual = [&](Eigen::VectorXd x) {
    tr.center_certificates(x);
    return estimate_multipliers(tr.nlp(), x, kHybridResolvedMu).residual;
  };
  Eigen::VectorXd free = x0, wall = x0;
  resolve_redundancy(tr, free);
  RedundancyOptions walled;
  walled.separation = true;
  resolve_redundancy(tr, wall, walled);
  std::cerr << "closest UAVs: guess " << nearest_uavs(tr, x0) << ", resolved "
            << nearest_uavs(tr, free) << " (residual " << residual(free) << "), walled "
            << nearest_uavs(tr, wall) << " (residual " << residual(wall) << ") m\n";
  EXPECT_GT(nearest_uavs(tr, free), s.robot.min_uav_distance);
  EXPECT_LT(residual(free), 0.1 * kHybridResolvedMaxResidual);
  EXPECT_GT(residual(wall), kHybridResolvedMaxResidual);
}

// With the platform held on the cold optimum's path and the UAVs carried rigidly (as a learned
// guess might have them), resolving lowers the reduced cost and recovers the optimum's UAV
// placements; the UAVs stay on their cable spheres and the tensions in equilibrium.
TEST(Redundancy, ResolvingMovesTheUavsTowardsTheOptimum) {
  const Scenario s = generate_paper_suite(3, 1).scenarios[2];
  OptimizerOptions whole;  // the point of the transcription that certifies every body
  whole.certificate_screening = 0.0;
  const OptimizerResult cold = optimize(s, whole);
  ASSERT_TRUE(cold.ok());
  const Transcription tr(s, {});
  const Layout& L = tr.layout();
  // the optimum's platform path with the UAVs carried rigidly, as a guess would have them
  Eigen::VectorXd x = cold.x;
  for (int k = 0; k <= L.intervals; ++k)
    for (int i = 0; i < L.n_aerial; ++i)
      x.segment<3>(L.a(i, k)) = Vec3(cold.x.segment<3>(L.p(k))) + (s.start_aerial[i] - s.start);
  auto uav_gap = [&](const Eigen::VectorXd& y) {
    double gap = 0.0;
    for (int k = 0; k <= L.intervals; ++k)
      for (int i = 0; i < L.n_aerial; ++i)
        gap = std::max(gap, (y.segment<3>(L.a(i, k)) - cold.x.segment<3>(L.a(i, k))).norm());
    return gap;
  };
  const double before = uav_gap(x);
  RedundancyOptions held;
  held.move_platform = false;
  const RedundancyResult r = resolve_redundancy(tr, x, held);
  std::cerr << "LM steps " << r.iterations << ", cost " << r.cost_before << " -> " << r.cost_after
            << ", UAV gap to the optimum " << before << " -> " << uav_gap(x) << " m\n";
  EXPECT_GT(r.iterations, 0);
  EXPECT_LT(r.cost_after, r.cost_before);
  EXPECT_LT(uav_gap(x), 0.5 * before);
  // UAVs stay on their cable spheres, tensions in equilibrium at every knot
  for (int k = 0; k <= L.intervals; ++k) {
    const Vec3 p = x.segment<3>(L.p(k));
    std::vector<Vec3> a;
    for (int i = 0; i < L.n_aerial; ++i) {
      a.push_back(x.segment<3>(L.a(i, k)));
      EXPECT_NEAR((a.back() - p).norm(), s.robot.aerial_cable_lengths[i], 1e-9);
    }
    Eigen::VectorXd t(s.robot.n_cables());
    for (int c = 0; c < t.size(); ++c) t[c] = x[L.t(c, k)];
    EXPECT_LT((cable_directions(s.robot, p, a) * t - Vec3(0, 0, s.robot.weight())).norm(), 1e-6)
        << "knot " << k;
  }
}

// From the hybrid's own guess (the shipped policy's rollout) on a paper case where the
// learned path passes an obstacle away from the optimum's: one round against the guess's planes
// stops about 1 % above the optimum's cost (a plane lets a body slide along a face, not round an
// edge); rounds with re-derived planes come within 0.1 % of it and leave the estimate a KKT
// residual below the hybrid's switch.
TEST(Redundancy, PlaneRoundsBringALearnedGuessNearTheOptimum) {
  const Scenario s = generate_paper_suite(36, 1).scenarios[35];
  const OptimizerResult cold = optimize(s, OptimizerOptions{});
  ASSERT_TRUE(cold.ok());
  const rl::Policy policy = rl::load_policy(default_policy_path());
  const rl::Rollout rollout =
      rl::planning_rollout(policy, s, 1, kDefaultObstacleInflation, kDefaultObstacleInflationTop);
  ASSERT_TRUE(rollout.last.reached);
  const Transcription tr(s, {});
  const Eigen::VectorXd x0 = tr.initial_point(rollout.trajectory);
  auto gap = [&](const Eigen::VectorXd& x) { return tr.nlp().cost(x.data()) / cold.objective - 1; };
  RedundancyOptions single;  // as many steps, one set of planes
  single.plane_rounds = 1;
  single.max_iterations = RedundancyOptions{}.plane_rounds * RedundancyOptions{}.max_iterations;
  Eigen::VectorXd one = x0, rounds = x0;
  resolve_redundancy(tr, one, single);
  const RedundancyResult r = resolve_redundancy(tr, rounds);
  Eigen::VectorXd centred = rounds;
  tr.center_certificates(centred);
  const double residual = estimate_multipliers(tr.nlp(), centred, kHybridResolvedMu).residual;
  std::cerr << "cost above the optimum's: guess " << gap(x0) << ", one round " << gap(one) << ", "
            << RedundancyOptions{}.plane_rounds << " rounds " << gap(rounds) << " (" << r.iterations
            << " steps); the estimate's KKT residual " << residual << "\n";
  EXPECT_GT(gap(x0), 0.05);
  EXPECT_GT(gap(one), 0.005);
  EXPECT_LT(gap(rounds), 1e-3);
  EXPECT_LT(residual, kHybridResolvedMaxResidual);
}

// The option in the optimizer: the resolved and estimated start solves the same problem from a
// guess in fewer iterations than the estimated start alone, to the same optimum.
TEST(Redundancy, ResolvedStartTakesFewerIterations) {
  const Scenario s = generate_paper_suite(3, 1).scenarios[2];
  const OptimizerResult cold = optimize(s, OptimizerOptions{});
  ASSERT_TRUE(cold.ok());
  // the guess: the optimum's platform path, UAVs translated rigidly, a longer duration
  Trajectory guess = Trajectory::for_robot(s.robot);
  for (int k = 0; k < cold.plan.size(); ++k) {
    Configuration q = cold.plan.configuration(k);
    for (size_t i = 0; i < q.aerial.size(); ++i)
      q.aerial[i] = q.platform + (s.start_aerial[i] - s.start);
    guess.push_back(1.2 * cold.plan.t[k], q, winch_lengths(s.robot, q.platform));
  }
  OptimizerOptions estimated;
  edit_warm_start(estimated).estimate_multipliers = true;
  edit_warm_start(estimated).estimated_mu = 1e-4;
  OptimizerOptions resolved = estimated;
  edit_warm_start(resolved).resolve_redundancy = true;
  const OptimizerResult a = optimize(s, estimated, guess, "rigid UAVs");
  const OptimizerResult b = optimize(s, resolved, guess, "rigid UAVs");
  std::cerr << "cold " << cold.iterations << ", estimated " << a.iterations << ", resolved "
            << b.iterations << " iterations\n";
  ASSERT_TRUE(a.ok());
  ASSERT_TRUE(b.ok());
  EXPECT_LT(b.iterations, a.iterations);
  EXPECT_NEAR(b.objective, cold.objective, 1e-4 * std::abs(cold.objective));
}

// The residual switch: where the estimate at the resolved point leaves a KKT residual above the
// threshold, the solve starts at Ipopt's defaults from the guess's own point (the same solve as
// without the warm start, and the result says so), or with a fallback barrier from multipliers
// re-estimated there; below it, the warm start is used.
TEST(Redundancy, TheEstimateIsSkippedFarFromAnOptimum) {
  const Scenario s = generate_paper_suite(3, 1).scenarios[2];
  const Trajectory guess = Transcription(s, {}).straight_line_guess();
  const OptimizerResult plain = optimize(s, OptimizerOptions{}, guess, "line");
  OptimizerOptions resolved;
  edit_warm_start(resolved).resolve_redundancy = true;
  edit_warm_start(resolved).estimate_multipliers = true;
  edit_warm_start(resolved).estimated_mu = 1e-6;
  edit_warm_start(resolved).estimate_max_residual = 1e-12;
  const OptimizerResult skipped = optimize(s, resolved, guess, "line");
  ASSERT_TRUE(skipped.ok());
  EXPECT_NE(skipped.initial_guess.find("primal start"), std::string::npos) << skipped.initial_guess;
  EXPECT_EQ(skipped.iterations, plain.iterations);
  EXPECT_NEAR(skipped.objective, plain.objective, 1e-9);
  edit_warm_start(resolved).estimate_fallback_mu = 1e-3;
  const OptimizerResult again = optimize(s, resolved, guess, "line");
  ASSERT_TRUE(again.ok());
  EXPECT_NE(again.initial_guess.find("re-estimated at barrier 0.001"), std::string::npos)
      << again.initial_guess;
  EXPECT_NE(again.iterations, plain.iterations);
  EXPECT_NEAR(again.objective, plain.objective, 1e-4 * std::abs(plain.objective));
  edit_warm_start(resolved).estimate_fallback_mu = 1.5;
  EXPECT_THROW(optimize(s, resolved, guess, "line"), InputError);
  edit_warm_start(resolved).estimate_fallback_mu = 0.0;
  edit_warm_start(resolved).estimate_max_residual = 1e9;
  const OptimizerResult warm = optimize(s, resolved, guess, "line");
  ASSERT_TRUE(warm.ok());
  EXPECT_EQ(warm.initial_guess.rfind("line (certified ", 0), 0u) << warm.initial_guess;
  EXPECT_NE(warm.iterations, plain.iterations);
}

// The Levenberg-Marquardt matrix's factorization against a dense one: J^T J of random residual
// rows that each touch two neighbouring blocks and the last coordinate (as the reduced problem's
// do), blocks of uneven and zero size, a shift on the diagonal; then an indefinite matrix of the
// shape is refused, and an entry between blocks that are not neighbours is a logic error.
TEST(KnotBandedMatrix, SolvesLikeADenseFactorization) {
  std::mt19937 rng(3);
  std::normal_distribution<double> normal;
  const std::vector<int> starts{0, 5, 5, 12, 19, 24};  // sizes 5, 0, 7, 7, 5 and 3
  const int n = 28;                                    // the last coordinate: 27
  KnotBandedMatrix H(starts, n);
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(200, n);
  std::uniform_int_distribution<int> pick(0, static_cast<int>(starts.size()) - 2);
  for (int r = 0; r < J.rows(); ++r) {
    int b = pick(rng);
    if (starts[b + 1] == starts[b]) ++b;  // the empty block's neighbours couple directly
    const int end = b + 2 < static_cast<int>(starts.size()) ? starts[b + 2] : n - 1;
    for (int c = starts[b]; c < end; ++c) J(r, c) = normal(rng);
    J(r, n - 1) = normal(rng);
  }
  const Eigen::MatrixXd M = J.transpose() * J;
  for (int i = 0; i < n; ++i)  // one triangle, the upper's entries given as (row < col)
    for (int j = 0; j <= i; ++j)
      if (M(i, j) != 0.0) H.add_symmetric(j, i, M(i, j));
  EXPECT_LT((H.dense() - M).norm(), 1e-12 * M.norm());
  Eigen::VectorXd shift(n);
  for (int i = 0; i < n; ++i) shift[i] = 1e-3 * (1.0 + H.diagonal(i));
  ASSERT_TRUE(H.factorize(shift));
  const Eigen::MatrixXd A = M + Eigen::MatrixXd(shift.asDiagonal());
  for (int trial = 0; trial < 3; ++trial) {
    Eigen::VectorXd b(n);
    for (int i = 0; i < n; ++i) b[i] = normal(rng);
    const Eigen::VectorXd x = H.solve(b);
    EXPECT_LT((A * x - b).norm(), 1e-10 * b.norm());
    EXPECT_LT((x - A.ldlt().solve(b)).norm(), 1e-8 * x.norm());
  }
  // indefinite: a negative entry on the last coordinate's diagonal, then inside a block
  Eigen::VectorXd minus = Eigen::VectorXd::Zero(n);
  minus[n - 1] = -2.0 * M(n - 1, n - 1);
  EXPECT_FALSE(H.factorize(minus));
  minus.setZero();
  minus[14] = -2.0 * M(14, 14);
  EXPECT_FALSE(H.factorize(minus));
  EXPECT_THROW(H.add_symmetric(0, 20, 1.0), std::logic_error);  // blocks 0 and 3
  EXPECT_THROW(H.add_symmetric(20, 0, 1.0), std::logic_error);
  EXPECT_THROW(H.add_symmetric(0, n, 1.0), std::logic_error);
}

}  // namespace
}  // namespace ctap::optim
