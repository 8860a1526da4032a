// Obstacle screening (optim/screening.hpp): the NLP holds the obstacles near the path, the plan
// clears them all.
#include "ctap/optim/screening.hpp"
#include "ctap/optim/warm_start.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "ctap/api/api.hpp"

namespace ctap::optim {
namespace {

// Every obstacle of `s`, screened out or not, cleared by `plan` with the planning radii at its
// knots.
void expect_clear_at_knots(const Scenario& s, const Trajectory& plan) {
  for (int k = 0; k < plan.size(); ++k)
    EXPECT_GE(clearance(s.robot, s.obstacles, plan.configuration(k), s.robot.planning).value, -1e-3)
        << "knot " << k;
}

TEST(Screening, ObstaclesNearAPathAreTheOnesItPasses) {
  Scenario s = realworld_scenario();
  s.obstacles.clear();
  // the platform moves along x at 0.5 m: a box on its way, one 2 m to the side
  s.start = {-1.0, 0.0, 0.5};
  s.target = {1.0, 0.0, 0.5};
  s.obstacles.push_back(Obstacle::cuboid({0.0, 0.0, 0.0}, {0.2, 0.2, 0.3}));
  s.obstacles.push_back(Obstacle::cuboid({0.0, 2.0, 0.0}, {0.2, 0.2, 0.3}));
  Trajectory path = Trajectory::for_robot(s.robot);
  for (int k = 0; k <= 10; ++k) {
    Configuration q{s.start + (s.target - s.start) * (k / 10.0), {}};
    for (const Vec3& a : default_aerial_placement(s.robot, q.platform)) q.aerial.push_back(a);
    path.push_back(k * 1.0, q, winch_lengths(s.robot, q.platform));
  }
  EXPECT_EQ(obstacles_near(s, path, 0.25, {0, 1}), std::vector<int>{0});
  EXPECT_EQ(obstacles_near(s, path, 0.25, {1}), std::vector<int>{});
  // far enough, everything is near
  EXPECT_EQ(obstacles_near(s, path, 5.0, {0, 1}), (std::vector<int>{0, 1}));
}

TEST(Screening, ClutterIsSolvedWithFewerObstaclesAndThePlanClearsThemAll) {
  const Scenario s = generate_clutter_suite(1, 64, 1).scenarios.front();
  OptimizerOptions o;
  const OptimizerResult r = optimize_screened(s, o, std::nullopt, "straight line");
  ASSERT_TRUE(r.ok()) << r.ipopt_status;
  EXPECT_NE(r.initial_guess.find("of 64 obstacles"), std::string::npos) << r.initial_guess;
  expect_clear_at_knots(s, r.plan);
  // and judged in simulation through the planner
  PlanOptions po;
  po.planner = "opt";
  const PlanResult judged = solve(s, po);
  EXPECT_TRUE(judged.success) << to_string(judged.status) << " " << judged.note;
  EXPECT_GE(judged.min_clearance_m, 0.0);
}

// The platform moving along x at 0.5 m over a box in its way, and a box 2 m to the side.
Scenario box_in_the_way() {
  Scenario s = realworld_scenario();
  s.obstacles.clear();
  s.start = {-1.0, 0.0, 0.5};
  s.target = {1.0, 0.0, 0.5};
  s.start_aerial = default_aerial_placement(s.robot, s.start);
  s.obstacles.push_back(Obstacle::cuboid({0.0, 0.0, 0.0}, {0.2, 0.2, 0.3}));
  s.obstacles.push_back(Obstacle::cuboid({0.0, 2.0, 0.0}, {0.2, 0.2, 0.3}));
  return s;
}

// A path through `via` (the platform's knots, the UAVs in their default placement), 1 s apart.
Trajectory path_through(const Scenario& s, const std::vector<Vec3>& via) {
  Trajectory path = Trajectory::for_robot(s.robot);
  for (size_t k = 0; k < via.size(); ++k) {
    Configuration q{via[k], {}};
    for (const Vec3& a : default_aerial_placement(s.robot, q.platform)) q.aerial.push_back(a);
    path.push_back(static_cast<double>(k), q, winch_lengths(s.robot, q.platform));
  }
  return path;
}

TEST(CertificateScreening, BodiesNearAreThoseThatPassTheBoxAndTheNlpCertifiesOnlyThem) {
  const Scenario s = box_in_the_way();
  std::vector<Vec3> line;
  for (int k = 0; k <= 10; ++k) line.push_back(s.start + (s.target - s.start) * (k / 10.0));
  const Transcription whole(s, TranscriptionOptions{});
  const Eigen::VectorXd x = whole.initial_point(path_through(s, line));
  const std::vector<char> near = bodies_near(whole, x, 0.15);
  ASSERT_EQ(near.size(), whole.swept_bodies().size());
  int kept = 0, platform_on_box = 0;
  for (size_t b = 0; b < near.size(); ++b) {
    const SweptBody& body = whole.swept_bodies()[b];
    kept += near[b];
    if (body.obstacle == 1) {
      EXPECT_FALSE(near[b]) << "body " << b << " is 2 m from the box";
    }
    // the platform crosses the box: those intervals' platform bodies are near
    const double x0 = x[whole.layout().p(body.interval)],
                 x1 = x[whole.layout().p(body.interval + 1)];
    if (body.obstacle == 0 && body.kind == 0 && x0 <= 0.0 && x1 >= 0.0) {
      EXPECT_TRUE(near[b]) << "interval " << body.interval;
      ++platform_on_box;
    }
  }
  EXPECT_GE(platform_on_box, 1);
  EXPECT_GT(kept, 0);
  EXPECT_LT(kept, static_cast<int>(near.size()) / 2);
  // the NLP of those bodies: their certificates alone, six per body against a box
  const Transcription screened(s, TranscriptionOptions{}, near);
  EXPECT_EQ(static_cast<int>(screened.swept_bodies().size()), kept);
  EXPECT_EQ(whole.nlp().n - screened.nlp().n, 6 * (static_cast<int>(near.size()) - kept));
  // far enough, every body
  const std::vector<char> all = bodies_near(whole, x, 100.0);
  EXPECT_EQ(std::count(all.begin(), all.end(), 1), static_cast<long>(all.size()));
}

// The mask is the hull distance's rule for every body (bodies_near skips that distance where the
// points' bounding box is already far enough): validation scenes of 1-4 boxes, their straight
// lines, at distances from touching to well beyond the boxes.
TEST(CertificateScreening, BodiesNearIsTheHullDistanceRuleForEveryBody) {
  int near_count = 0, far_count = 0;
  for (const Scenario& s : generate_validation_suite(6, 4).scenarios) {
    const Transcription whole(s, TranscriptionOptions{});
    const Eigen::VectorXd x = whole.initial_point(whole.straight_line_guess());
    for (double distance : {0.0, 0.05, 0.15, 0.4, 1.0}) {
      const std::vector<char> near = bodies_near(whole, x, distance);
      for (size_t b = 0; b < near.size(); ++b) {
        const SweptBody& body = whole.swept_bodies()[b];
        std::vector<Vec3> pts;
        for (const PointRef& e : body.points) pts.push_back(e.eval(x.data()));
        const double d = hull_box_distance(pts.data(), static_cast<int>(pts.size()),
                                           s.obstacles[body.obstacle].bounds());
        ASSERT_EQ(near[b] != 0, d - body.margin < distance)
            << s.name << " body " << b << " at " << distance << " m: hull distance " << d;
        (near[b] ? near_count : far_count) += 1;
      }
    }
  }
  EXPECT_GT(near_count, 0);
  EXPECT_GT(far_count, near_count);
}

// A guess that detours 0.8 m to the side of a paper case's box certifies few of its bodies: the
// first solve's optimum cuts through the box, so the bodies near that solution are certified and
// solved again from it, with fewer variables than the unscreened solve and a plan that clears
// the box and costs no more than the unscreened solve's (from the last solution it may well find
// a better local optimum than the unscreened solve from the detour); solved again from the
// detour instead, it reaches the unscreened solve's optimum.
TEST(CertificateScreening, ALeftOutBodyThatComesTooNearIsCertifiedAndSolvedAgain) {
  const Scenario s = generate_paper_suite(1, 1).scenarios.front();
  const Vec3 d = s.target - s.start, side = Vec3(-d.y(), d.x(), 0.0).normalized();
  Trajectory detour = Trajectory::for_robot(s.robot);
  const std::vector<Vec3> via{s.start, s.start + 0.2 * d + 0.8 * side,
                              s.start + 0.8 * d + 0.8 * side, s.target};
  for (size_t k = 0; k < via.size(); ++k) {
    Configuration q{via[k], k == 0 ? s.start_aerial : default_aerial_placement(s.robot, via[k])};
    detour.push_back(3.0 * k, q, winch_lengths(s.robot, q.platform));
  }
  OptimizerOptions o;
  o.certificate_screening = 0.15;
  const OptimizerResult r = optimize(s, o, detour, "detour");
  ASSERT_TRUE(r.ok()) << r.ipopt_status;
  EXPECT_NE(r.initial_guess.find("2 solves, the last from the one before)"), std::string::npos)
      << r.initial_guess;
  expect_clear_at_knots(s, r.plan);
  // told to start the repeat from the guess again (as from a sampled path): the unscreened
  // solve's optimum, from the same guess
  const OptimizerResult again = optimize(s, repeating_from_guess(o), detour, "detour");
  ASSERT_TRUE(again.ok()) << again.ipopt_status;
  EXPECT_NE(again.initial_guess.find("2 solves)"), std::string::npos) << again.initial_guess;
  expect_clear_at_knots(s, again.plan);
  o.certificate_screening = 0.0;
  const OptimizerResult whole = optimize(s, o, detour, "detour");
  ASSERT_TRUE(whole.ok());
  EXPECT_LT(r.variables, whole.variables);
  EXPECT_LE(r.objective, whole.objective + 1e-4 * std::abs(whole.objective));
  EXPECT_NEAR(again.objective, whole.objective, 1e-4 * std::abs(whole.objective));
}

// A screened solve that fails (here: out of iterations) is followed by the solve that certifies
// every body, whose status stands; the iterations of both are counted.
TEST(CertificateScreening, AFailedScreenedSolveIsFollowedByTheWholeOne) {
  const Scenario s = generate_paper_suite(1, 1).scenarios.front();
  OptimizerOptions o;
  o.max_iterations = 2;
  const OptimizerResult r = optimize(s, o);
  EXPECT_EQ(r.status, SolveStatus::kIterationLimit);
  const Transcription whole(s, TranscriptionOptions{});
  const std::string all = std::to_string(whole.swept_bodies().size());
  EXPECT_NE(r.initial_guess.find("certified " + all + " of " + all + " swept bodies, 2 solves"),
            std::string::npos)
      << r.initial_guess;
  EXPECT_EQ(r.iterations, 2 * o.max_iterations);
  EXPECT_EQ(r.variables, whole.nlp().n);
}

// Screening that certifies every body is the unscreened solve, to the bit.
TEST(CertificateScreening, AllBodiesNearIsTheWholeSolve) {
  const Scenario s = realworld_scenario();
  OptimizerOptions o;
  o.certificate_screening = 0.0;
  const OptimizerResult a = optimize(s, o);
  EXPECT_EQ(a.initial_guess, "straight line");
  o.certificate_screening = 100.0;
  const OptimizerResult b = optimize(s, o);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.x, b.x);
  EXPECT_NE(b.initial_guess.find("certified"), std::string::npos) << b.initial_guess;
}

TEST(Screening, SmallScenesAreSolvedWhole) {
  const Scenario s = realworld_scenario();
  OptimizerOptions o;
  const OptimizerResult a = optimize_screened(s, o, std::nullopt, "straight line");
  const OptimizerResult b = optimize(s, o);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.initial_guess, b.initial_guess);
  EXPECT_EQ(a.x, b.x);
}

}  // namespace
}  // namespace ctap::optim
