// Every planner end to end on real scenarios, judged in the MuJoCo simulation.
#include <cmath>

#include <gtest/gtest.h>

#include "ctap/api/api.hpp"
#include "ctap/model/coltrans.hpp"
#include "ctap/model/lower_bound.hpp"
#include "ctap/optim/outcome.hpp"
#include "ctap/planners/detail/hybrid_start.hpp"
#include "ctap/planners/opt_route.hpp"
#include "ctap/rl/policy.hpp"
#include "ctap/rl/rollout.hpp"
#include "ctap/sampling/corridor.hpp"

namespace ctap {
namespace {

const std::string kData = std::string(CTAP_SOURCE_DIR) + "/tests/data/";

void expect_judged_success(const PlanResult& r, const Scenario& s) {
  EXPECT_TRUE(r.success) << r.planner << ": " << to_string(r.status) << " " << r.note;
  EXPECT_EQ(r.status, PlanStatus::kReached);
  EXPECT_GE(r.min_clearance_m, 0.0);
  EXPECT_LE((r.trajectory.platform.back() - s.target).norm(), s.robot.reach_tolerance);
  // a real path: no shorter than the bound (a little slack for tracking and settling), less what
  // it stopped short of the target (a learned run ends within the reach tolerance)
  EXPECT_GE(r.path_length_m, r.path_length_lower_bound_m - 0.01 - r.final_error_m);
  EXPECT_GT(r.planning_time_s, 0.0);
  // the cables as the judge saw them: within 1.1 x their ratings, the ground ones never slack
  ASSERT_EQ(static_cast<int>(r.cables.size()), s.robot.n_cables()) << r.planner;
  for (const CableReport& c : r.cables) EXPECT_LE(c.max_n, 1.1 * c.rating_n) << c.name;
  for (int j = 0; j < s.robot.n_ground(); ++j)
    EXPECT_LE(r.cables[s.robot.n_aerial() + j].slack_fraction, 0.05) << r.planner;
}

// The optimizer planners on the real-world case execute the tensions they planned: the RMS of
// executed minus planned tension within 15 % of each cable's range.
TEST(Planners, OptimizerPlansCarryTheirTensionsOnTheRealWorldCase) {
  const Scenario s = realworld_scenario();
  for (const std::string name : {"opt", "opt-ompl", "hybrid"}) {
    PlanOptions opt;
    opt.planner = name;
    const PlanResult r = solve(s, opt);
    expect_judged_success(r, s);
    for (const CableReport& c : r.cables) {
      EXPECT_GE(c.rms_vs_plan_n, 0.0) << name << " " << c.name;
      EXPECT_LE(c.rms_vs_plan_n, 0.15 * (c.rating_n - s.robot.tension_min))
          << name << " " << c.name;
    }
  }
}

TEST(Planners, OptimizerSolvesTheRealWorldCaseInSimulation) {
  const Scenario s = realworld_scenario();
  const PlanResult r = solve(s, PlanOptions{});
  expect_judged_success(r, s);
  EXPECT_EQ(r.solver_status, "Solve_Succeeded");
  EXPECT_GT(r.iterations, 0);
  EXPECT_LT(r.tracking.platform_rms, 0.02);
}

TEST(Planners, OptimizerWithTheLdlKktSolverSolvesTheRealWorldCaseInSimulation) {
  const Scenario s = realworld_scenario();
  PlanOptions o;
  o.optimizer.linear_solver = "ldl";
  for (const char* p : {"opt", "hybrid"}) {
    o.planner = p;
    const PlanResult r = solve(s, o);
    expect_judged_success(r, s);
    EXPECT_EQ(r.solver_status, "Solve_Succeeded") << p;
  }
}

TEST(Planners, OptimizerSolvesFrontAndBackCases) {
  const Suite suite = generate_paper_suite(12, 1);
  int front = 0, back = 0;
  for (const Scenario& s : suite.scenarios) {
    const bool blocked = path_length_lower_bound(s.start, s.target, s.obstacles, 0.08).length >
                         (s.target - s.start).norm() + 1e-6;
    if ((blocked && back >= 2) || (!blocked && front >= 2)) continue;
    (blocked ? back : front)++;
    SCOPED_TRACE(s.name);
    expect_judged_success(solve(s, PlanOptions{}), s);
  }
  EXPECT_EQ(front, 2);
  EXPECT_EQ(back, 2);
}

// On the real-world case the sampling path turns back on itself at full speed near its end and
// overloads an aerial cable there (benchmarks/README.md); paper case 1 it flies within ratings.
TEST(Planners, SamplingPlannerSolvesAPaperCase) {
  const Scenario s = generate_paper_suite(2, 1).scenarios[1];
  PlanOptions opt;
  opt.planner = "ompl";
  const PlanResult r = solve(s, opt);
  expect_judged_success(r, s);
  EXPECT_EQ(r.solver_status, "Exact solution");
}

TEST(Planners, OptimizerSeededBySamplingSolvesTheRealWorldCase) {
  const Scenario s = realworld_scenario();
  PlanOptions opt;
  opt.planner = "opt-ompl";
  const PlanResult r = solve(s, opt);
  expect_judged_success(r, s);
  EXPECT_EQ(r.guess, Guess::kSampling);
  EXPECT_TRUE(r.fell_back_from.empty());
  EXPECT_EQ(r.initial_guess.rfind("ompl (certified ", 0), 0u) << r.initial_guess;
}

// The building drifts 3 cm/s across the real-world path: the one-shot plan, made around where it
// was, collides; the receding-horizon planner sees it move and gets round it.
TEST(Planners, ReplanningAvoidsAMovingObstacleThatTheOneShotPlanHits) {
  Scenario s = realworld_scenario();
  s.obstacle_velocity = Vec3(0.0, 0.03, 0.0);
  PlanOptions one_shot;
  const PlanResult once = solve(s, one_shot);
  EXPECT_EQ(once.status, PlanStatus::kCollision) << to_string(once.status);
  PlanOptions online;
  online.planner = "replan";
  const PlanResult r = solve(s, online);
  std::cerr << r.note << "\n";
  expect_judged_success(r, s);
  EXPECT_GT(r.min_clearance_m, 0.0);
}

// A target no configuration can use (a low slab over it: every UAV place too low for the cables
// to lift the platform) ends every planner at once with infeasible_target, before any solve.
TEST(Planners, ATargetNoConfigurationCanUseEndsAtOnce) {
  const Scenario s = load_scenario(kData + "no_placement_at_target.json");
  for (const std::string planner :
       {"auto", "opt", "opt-ompl", "ompl", "hybrid", "marl", "replan"}) {
    PlanOptions opt;
    opt.planner = planner;
    const PlanResult r = solve(s, opt);
    EXPECT_EQ(r.status, PlanStatus::kInfeasibleTarget) << planner << ": " << to_string(r.status);
    EXPECT_LE(r.iterations, 0) << planner;
    EXPECT_NE(r.note.find("no configuration at the target"), std::string::npos) << r.note;
  }
}

TEST(Planners, NoSolutionEndsWithAStatusNotASuccess) {
  // the +x winch cable to this target must pass through the wall: shown before any search
  const Scenario s = load_scenario(kData + "no_solution.json");
  for (const std::string planner : {"opt", "ompl"}) {
    PlanOptions opt;
    opt.planner = planner;
    const PlanResult r = solve(s, opt);
    EXPECT_FALSE(r.success) << planner;
    EXPECT_EQ(r.status, PlanStatus::kInfeasibleTarget) << planner << ": " << to_string(r.status);
    EXPECT_NE(r.note.find("ground cable 0 would pass within its planning radius"),
              std::string::npos)
        << r.note;
  }
}

TEST(Planners, LearnedPlannersRunWithAnyPolicyAndHybridFallsBack) {
  // an untrained policy: marl fails with a status and its decision times; hybrid notices the failed
  // rollout, takes the sampling seed and still solves
  const std::string path = ::testing::TempDir() + "/ctap_random_policy.ctp";
  rl::save_policy(rl::random_policy(RobotParams{}, {32, 32}, 7), path);
  const Scenario s = realworld_scenario();
  PlanOptions opt;
  opt.learned.policy = path;
  opt.planner = "marl";
  const PlanResult m = solve(s, opt);
  EXPECT_FALSE(m.success);
  ASSERT_TRUE(m.decision_time_s.has_value());
  EXPECT_GT(m.decision_time_s->first, 0.0);
  EXPECT_GT(m.trajectory.size(), 1);
  opt.planner = "hybrid";
  const PlanResult h = solve(s, opt);
  expect_judged_success(h, s);
  EXPECT_EQ(h.guess, Guess::kSampling);
  EXPECT_EQ(h.fell_back_from, std::vector<Guess>{Guess::kRollout});
}

TEST(Planners, MissingPolicyIsBadInputNamingTheFile) {
  PlanOptions opt;
  opt.planner = "marl";
  opt.learned.policy = "/nonexistent/policy.ctp";
  try {
    make_planner(opt);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/policy.ctp"), std::string::npos);
  }
}

TEST(Planners, UnknownPlannerIsBadInput) {
  PlanOptions opt;
  opt.planner = "astar";
  EXPECT_THROW(make_planner(opt), InputError);
}

// The hybrid with every warm start (the default's guess point alone, with estimated multipliers,
// with the redundancy resolved first) on a paper case with the shipped policy, judged in
// simulation; an unknown start is bad input.
TEST(Planners, HybridSolvesAPaperCaseWithEveryWarmStart) {
  const Scenario s = generate_paper_suite(3, 1).scenarios[2];
  PlanOptions opt;
  opt.planner = "hybrid";
  EXPECT_EQ(opt.hybrid.start, "resolved");
  EXPECT_EQ(hybrid_start_names().size(), 3u);
  int previous = 0, first = 0;
  for (const std::string& start : hybrid_start_names()) {
    opt.hybrid.start = start;
    const PlanResult r = solve(s, opt);
    expect_judged_success(r, s);
    // the resolve straightens the rollout itself (here handed over at the start); the other
    // starts take it shortcut (each solve certifies the bodies near the box alone)
    const std::string guess =
        start == "resolved" ? "marl rollout, straight on from 0.0 s" : "marl rollout, shortcut";
    EXPECT_EQ(r.initial_guess.rfind(guess + " (certified ", 0), 0u) << r.initial_guess;
    EXPECT_EQ(r.solver_status, "Solve_Succeeded") << start;
    std::cerr << start << ": " << r.iterations << " iterations\n";
    // no start is further from the optimum than the one before it, and the resolved one is
    // nearer than the guess's own point (10, 9, 3 iterations on this case)
    if (previous > 0) {
      EXPECT_LE(r.iterations, previous) << start;
    }
    if (start == "resolved") {
      EXPECT_LT(r.iterations, first) << start;
    }
    if (first == 0) first = r.iterations;
    previous = r.iterations;
  }
  opt.hybrid.start = "dual";
  EXPECT_THROW(make_planner(opt), InputError);
}

// The hybrid's resolved start certifies only the swept bodies near its guess, on validation
// scenes whose learned rollout reaches (one of them solved twice: a body left out came near),
// judged in simulation.
TEST(Planners, HybridCertifiesTheBodiesNearItsGuessOnValidationScenes) {
  const Suite suite = generate_validation_suite(18, 1);
  PlanOptions opt;
  opt.planner = "hybrid";
  int twice = 0;
  for (int i : {0, 2, 5, 17}) {
    const Scenario& s = suite.scenarios[i];
    const PlanResult r = solve(s, opt);
    expect_judged_success(r, s);
    EXPECT_NE(r.initial_guess.find("swept bodies"), std::string::npos) << r.initial_guess;
    twice += r.initial_guess.find("2 solves") != std::string::npos;
  }
  EXPECT_GE(twice, 1);
}

// The hybrid's rollout hands over to the optimizer once the rest of the way is a clear straight
// line (on this validation case after 6 s of the agents' driving); both plans are judged in
// simulation, and without the handover the agents drive all the way.
TEST(Planners, HybridHandsTheStraightRestOfTheWayToTheOptimizer) {
  const Scenario s = generate_validation_suite(8, 1).scenarios[5];
  PlanOptions opt;
  opt.planner = "hybrid";
  EXPECT_EQ(opt.hybrid.handover, HybridOptions().handover);
  const PlanResult handed = solve(s, opt);
  expect_judged_success(handed, s);
  EXPECT_EQ(handed.initial_guess.rfind("marl rollout, straight on from 6.0 s (", 0), 0u)
      << handed.initial_guess;
  opt.hybrid.handover = -1.0;
  const PlanResult driven = solve(s, opt);
  expect_judged_success(driven, s);
  EXPECT_EQ(driven.initial_guess.rfind("marl rollout (", 0), 0u) << driven.initial_guess;
}

// On the real-world case the agents go round the box well clear of it (their rollout's platform
// path 1.15 x its string-pulled one): the hybrid lays the rollout along the pulled path
// (kHybridPullDetour) and solves from there, judged in simulation.
TEST(Planners, HybridPullsARolloutsLongDetourStraight) {
  const Scenario s = realworld_scenario();
  const rl::Rollout ro =
      rl::planning_rollout(rl::load_policy(default_policy_path()), s, 1, kDefaultObstacleInflation,
                           kDefaultObstacleInflationTop, {}, HybridOptions().handover);
  ASSERT_TRUE(ro.reached());
  bool pulled = false;
  const Trajectory guess = hybrid_resolved_guess(s, ro.trajectory, &pulled);
  EXPECT_TRUE(pulled);
  EXPECT_LT(path_length(guess.platform), path_length(ro.trajectory.platform) / kHybridPullDetour);
  EXPECT_EQ(guess.platform.front(), ro.trajectory.platform.front());
  EXPECT_EQ(guess.platform.back(), ro.trajectory.platform.back());
  PlanOptions opt;
  opt.planner = "hybrid";
  const PlanResult r = solve(s, opt);
  expect_judged_success(r, s);
  EXPECT_EQ(r.initial_guess.rfind("marl rollout, straight on from 16.4 s, string-pulled (", 0), 0u)
      << r.initial_guess;
  // a short detour is the resolve's to straighten: the validation case above keeps its rollout
  const PlanResult kept = solve(generate_validation_suite(8, 1).scenarios[5], opt);
  EXPECT_EQ(kept.initial_guess.find("string-pulled"), std::string::npos) << kept.initial_guess;
}

// Where the solve from a handed-over rollout fails (here Ipopt is allowed one iteration), the
// unrefined plan is the agents' own, rolled out again all the way to the target: not the straight
// tail that was the optimizer's to make feasible.
TEST(Planners, HybridRollsOutAgainWithoutTheHandoverWhereTheSolveFails) {
  const Scenario s = generate_validation_suite(8, 1).scenarios[5];
  PlanOptions opt;
  opt.planner = "hybrid";
  opt.optimizer.max_iterations = 1;
  const PlanResult r = solve(s, opt);
  EXPECT_TRUE(r.unrefined) << r.note;
  EXPECT_EQ(r.guess, Guess::kRollout);
  EXPECT_EQ(r.initial_guess.rfind("marl rollout, straight on from 6.0 s", 0), 0u)
      << r.initial_guess;
  const rl::Rollout driven =
      rl::planning_rollout(rl::load_policy(default_policy_path()), s, opt.seed,
                           opt.learned.inflation, opt.learned.inflation_top);
  ASSERT_TRUE(driven.last.reached);
  ASSERT_FALSE(driven.handed_over);
  // the plan is the driven rollout (its start and stop brought to rest): it ends where the
  // agents reached, after the 16 s they drove, not at the target 11 s in along the straight tail
  ASSERT_GE(r.plan.size(), 2);
  EXPECT_GE(r.plan.duration(), driven.trajectory.duration());
  EXPECT_NEAR((r.plan.platform.back() - driven.trajectory.platform.back()).norm(), 0.0, 1e-9);
  EXPECT_LE((r.plan.platform.back() - s.target).norm(), s.robot.reach_tolerance);
}

// marl follows a platform route by default (sampling/route.hpp): on a validation case where its
// agents, heading straight for the target, let a winch cable hit the box in the way, the routed
// run reaches the target, judged in simulation; a bad route name is bad input.
TEST(Planners, MarlFollowsAPlatformRoute) {
  const Scenario s = generate_validation_suite(29, 1).scenarios.at(28);
  PlanOptions o;
  o.planner = "marl";
  const PlanResult routed = solve(s, o);
  expect_judged_success(routed, s);
  EXPECT_EQ(routed.note.find("no platform route"), std::string::npos) << routed.note;
  o.marl.route = "none";
  const PlanResult direct = solve(s, o);
  EXPECT_EQ(direct.status, PlanStatus::kCollision) << to_string(direct.status);
  // the route's planning counts: more than the agents' decisions alone
  EXPECT_GT(routed.planning_time_s, direct.planning_time_s);
  o.marl.route = "rrt";
  EXPECT_THROW(make_planner(o), InputError);
}

TEST(Planners, BadObstacleInflationIsBadInput) {
  for (const char* planner : {"marl", "hybrid", "replan"}) {
    PlanOptions opt;
    opt.planner = planner;
    for (double m : {-0.01, 1.0, std::nan("")}) {
      opt.learned.inflation = m;
      EXPECT_THROW(make_planner(opt), InputError) << planner << " " << m;
      opt.learned.inflation = 0.0;
      opt.learned.inflation_top = m;
      EXPECT_THROW(make_planner(opt), InputError) << planner << " " << m;
      opt.learned.inflation_top = 0.0;
    }
    EXPECT_NO_THROW(make_planner(opt)) << planner;
  }
}

// Every planner checks the start and the target before it plans, and ends at once with the reason.
TEST(Planners, InfeasibleStartOrTargetEndsAtOnceWithTheReason) {
  const Scenario bad_start = load_scenario(kData + "infeasible_start.json");
  Scenario bad_target = realworld_scenario();
  bad_target.target = bad_target.obstacles.front().bottom_center() + Vec3(0, 0, 0.1);
  for (const std::string& planner : planner_names()) {
    PlanOptions o;
    o.planner = planner;
    const PlanResult a = solve(bad_start, o);
    EXPECT_EQ(a.status, PlanStatus::kInfeasibleStart) << planner << ": " << to_string(a.status);
    EXPECT_NE(a.note.find("ground cable 0 within its radius of obstacle 0"), std::string::npos)
        << planner << ": " << a.note;
    EXPECT_FALSE(a.success);
    EXPECT_TRUE(a.trajectory.empty()) << planner;
    const PlanResult b = solve(bad_target, o);
    EXPECT_EQ(b.status, PlanStatus::kInfeasibleTarget) << planner << ": " << to_string(b.status);
    EXPECT_NE(b.note.find("obstacle 0"), std::string::npos) << planner << ": " << b.note;
  }
}

// A team the shipped policy was not trained for (3 UAVs + 3 winches): the hybrid falls back to the
// sampling seed and says why; the learned planner alone is bad input naming both teams.
TEST(Planners, HybridOnAnotherTeamFallsBackToTheSamplingSeed) {
  const Scenario s = load_scenario(kData + "team_3_2.json");  // no policy for 3 UAVs + 2 winches
  PlanOptions o;
  o.planner = "hybrid";
  const PlanResult r = solve(s, o);
  expect_judged_success(r, s);
  EXPECT_NE(r.note.find("the policy is for another team"), std::string::npos) << r.note;
  EXPECT_EQ(r.guess, Guess::kSampling);
  EXPECT_EQ(r.fell_back_from, std::vector<Guess>{Guess::kRollout});
  o.planner = "marl";
  try {
    solve(s, o);
    ADD_FAILURE() << "marl planned for a team its policy was not trained for";
  } catch (const InputError& e) {
    EXPECT_NE(
        std::string(e.what()).find("this scenario's team is 3 UAVs on 1 m cables + 2 winches"),
        std::string::npos)
        << e.what();
  }
}

// Three UAVs without winches, and three UAVs with three winches: the learned planners take the
// policy shipped for each team (data/policy-3uav/, data/policy-3uav-3winch/) and reach the
// target, judged in simulation; the hybrid starts from its rollout, not from the sampling seed.
TEST(Planners, LearnedPlannersTakeThePolicyOfTheScenariosTeam) {
  ASSERT_EQ(shipped_policy_paths().size(), 4u);
  PlanOptions o;
  for (const char* file : {"team_3_0.json", "team_3_3.json"}) {
    SCOPED_TRACE(file);
    const Scenario s = load_scenario(kData + file);
    o.planner = "marl";
    expect_judged_success(solve(s, o), s);
    o.planner = "hybrid";
    const PlanResult r = solve(s, o);
    expect_judged_success(r, s);
    EXPECT_EQ(r.guess, Guess::kRollout);
    EXPECT_TRUE(r.fell_back_from.empty());
  }
  // the paper's team still gets the paper's policy
  const Scenario paper = generate_paper_suite(3, 1).scenarios[1];
  o.planner = "marl";
  expect_judged_success(solve(paper, o), paper);
}

void expect_planned_and_judged(const std::string& file, const char* planner) {
  const Scenario s = load_scenario(file);
  PlanOptions o;
  o.planner = planner;
  SCOPED_TRACE(file + " " + planner);
  expect_judged_success(solve(s, o), s);
}

// Other teams end to end: 3 UAVs + 3 winches, and a payload carried by 3 UAVs alone.
TEST(Planners, OtherTeamsArePlannedByEveryModelPlanner) {
  for (const char* file : {"team_3_3.json", "team_3_0.json"})
    for (const char* planner : {"opt", "opt-ompl", "ompl", "hybrid"})
      expect_planned_and_judged(kData + file, planner);
}

// The peer's problems, imported (benchmarks/coltrans): a payload carried by two UAVs alone
// through a window (the formation must turn to pass) and through a forest, and by three.
TEST(Planners, ColtransProblemsArePlannedAndJudged) {
  const std::string dir = std::string(CTAP_SOURCE_DIR) + "/benchmarks/coltrans/";
  expect_planned_and_judged(dir + "window_2robots.yaml", "opt");
  expect_planned_and_judged(dir + "window_2robots.yaml", "ompl");
  expect_planned_and_judged(dir + "forest_2robots.yaml", "opt-ompl");
  expect_planned_and_judged(dir + "empty_3robots.yaml", "hybrid");
}

// The sampling seed gives nothing within its budget: opt-ompl says it fell back, in types.
TEST(Planners, OptOmplFallsBackToTheStraightLineWhenSamplingFindsNothing) {
  PlanOptions o;
  o.planner = "opt-ompl";
  o.sampler.time_limit = 1e-6;
  const PlanOutcome p = plan(realworld_scenario(), o);
  EXPECT_EQ(p.guess, Guess::kStraightLine);
  EXPECT_EQ(p.fell_back_from, std::vector<Guess>{Guess::kSampling});
  EXPECT_STREQ(to_string(p.fell_back_from.front()), "ompl");
}

}  // namespace
}  // namespace ctap

namespace ctap {
namespace {

const std::string kColtransDir = std::string(CTAP_SOURCE_DIR) + "/benchmarks/coltrans/";

// The default planner through a forest whose straight line runs into poles: the route seed, then
// the optimizer, judged in simulation (opt from the straight line reports it infeasible).
TEST(Planners, TheDefaultPlannerSolvesAForestTheStraightLineCannotCross) {
  const Scenario s = load_coltrans(kColtransDir + "forest_3robots.yaml");
  ASSERT_FALSE(sampling::straight_line_clear(s));
  const PlanResult r = solve(s);
  EXPECT_EQ(r.planner, "auto");
  expect_judged_success(r, s);
  EXPECT_EQ(r.guess, Guess::kRoute);
  EXPECT_EQ(r.fell_back_from, std::vector<Guess>{}) << "the straight line is not tried";
  PlanOptions named;
  named.planner = "opt-route";
  expect_judged_success(solve(s, named), s);
}

// A wall of poles whose every gap is narrower than a UAV with its margin: no way through, said at
// once (no optimizer solve) with the passage named.
TEST(Planners, AForestWithEveryGapTooNarrowEndsInfeasibleWithTheGap) {
  Scenario s = load_coltrans(kColtransDir + "forest_3robots.yaml");
  s.obstacles.clear();
  for (int k = -8; k <= 8; ++k)
    s.obstacles.push_back(Obstacle::cuboid({k * 0.35, 0.5, 0.0}, {0.1, 0.1, 3.0}));
  for (const std::string name : {"auto", "opt-route"}) {
    PlanOptions o;
    o.planner = name;
    const PlanResult r = solve(s, o);
    EXPECT_FALSE(r.success);
    EXPECT_EQ(r.status, PlanStatus::kInfeasible) << name << " " << to_string(r.status);
    EXPECT_EQ(r.iterations, -1) << name;
    EXPECT_EQ(r.guess, Guess::kRoute) << name;
    EXPECT_TRUE(r.fell_back_from.empty()) << name;
    EXPECT_NE(r.note.find("too narrow"), std::string::npos) << r.note;
  }
}

// Where the straight line is clear, the default planner is the optimizer from it.
TEST(Planners, TheDefaultPlannerTakesTheStraightLineWhereItIsClear) {
  const Scenario s = load_coltrans(kColtransDir + "empty_4robots.yaml");
  ASSERT_TRUE(sampling::straight_line_clear(s));
  const PlanResult r = solve(s);
  expect_judged_success(r, s);
  EXPECT_EQ(r.guess, Guess::kStraightLine);
  EXPECT_EQ(r.initial_guess, "straight line");
  PlanOptions opt;
  opt.planner = "opt";
  const PlanResult o = solve(s, opt);
  EXPECT_EQ(r.iterations, o.iterations);
  EXPECT_EQ(r.trajectory.platform.back(), o.trajectory.platform.back());
}

// A route seed is solved on coarse knots first, and the full solve starts from that plan: in a
// forest of six UAVs, the full solve then takes fewer iterations than from the seed itself, and
// the plan is judged a success in simulation.
TEST(Planners, ARouteSeedIsSolvedOnCoarseKnotsFirst) {
  const Scenario s = load_coltrans(kColtransDir + "forest_6robots.yaml");
  const std::vector<sampling::CorridorResult> seeds =
      route_candidates(s, sampling::CorridorOptions{});
  ASSERT_EQ(seeds.size(), 1u);
  const PlanOutcome o = solve_route(s, optim::OptimizerOptions{}, seeds[0]);
  ASSERT_TRUE(o.ok) << o.note;
  ASSERT_GT(o.coarse_iterations, 0) << o.note;
  EXPECT_NE(o.note.find("coarse knots first"), std::string::npos) << o.note;
  optim::OptimizerOptions alone;
  alone.certificate_screening = 0.3;  // as solve_route widens it among poles
  const PlanOutcome direct = optim::plan_from(s, alone, seeds[0].guess, Guess::kRoute);
  ASSERT_TRUE(direct.ok);
  EXPECT_LT(o.iterations - o.coarse_iterations, direct.iterations);
  const PlanResult r = solve(s);
  EXPECT_EQ(r.coarse_iterations, o.coarse_iterations);
  EXPECT_EQ(r.iterations, o.iterations);
  expect_judged_success(r, s);
}

// Ways through raced on threads give the plan of the way with the fewest raced iterations,
// exactly as when each way is solved alone: the stopped ones could not have won. (The 6-robot
// forest: its first way takes over 40 iterations, so the second joins.)
TEST(Planners, WaysRacedGiveTheBestWayAsSolvedAlone) {
  const Scenario s = load_coltrans(kColtransDir + "forest_6robots.yaml");
  sampling::CorridorOptions corridor;
  corridor.ways = 2;
  const std::vector<sampling::CorridorResult> seeds = route_candidates(s, corridor);
  ASSERT_EQ(seeds.size(), 2u);
  const optim::OptimizerOptions options;
  std::vector<PlanOutcome> alone;
  int best = -1;
  for (const sampling::CorridorResult& seed : seeds) {
    alone.push_back(solve_route(s, options, seed));
    const int k = static_cast<int>(alone.size()) - 1;
    if (alone[k].ok && (best < 0 || raced_iterations(k, alone[k].iterations) <
                                        raced_iterations(best, alone[best].iterations)))
      best = k;
  }
  ASSERT_GE(best, 0);
  EXPECT_NE(alone[0].iterations, alone[1].iterations) << "two ways, two solves";
  for (int run = 0; run < 2; ++run) {
    const PlanOutcome together = plan_from_route(s, options, corridor, Deadline{});
    ASSERT_TRUE(together.ok) << together.note;
    EXPECT_EQ(together.iterations, alone[best].iterations);
    EXPECT_EQ(together.plan.t, alone[best].plan.t);
    EXPECT_EQ(together.plan.platform, alone[best].plan.platform);
    EXPECT_EQ(together.plan.aerial, alone[best].plan.aerial);
  }
}

}  // namespace
}  // namespace ctap
