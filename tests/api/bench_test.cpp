#include "ctap/api/bench.hpp"

#include <gtest/gtest.h>

#include <set>

namespace ctap {
namespace {

// what does not depend on the clock
nlohmann::json deterministic(const nlohmann::json& run) {
  nlohmann::json j;
  for (const char* k : {"index", "scenario", "planner", "success", "status", "path_length_m",
                        "planned_path_length_m", "final_error_m", "min_clearance_m"})
    j[k] = run[k];
  if (run.contains("solver")) j["iterations"] = run["solver"]["iterations"];
  return j;
}

TEST(Bench, TwoShardsMergedEqualTheUnshardedRunCaseByCase) {
  BenchSpec spec;
  spec.count = 5;
  spec.planners = {"opt", "ompl"};
  const nlohmann::json whole = run_bench(spec);
  std::vector<nlohmann::json> parts;
  for (int i = 1; i <= 2; ++i) {
    BenchSpec shard = spec;
    shard.shard = i;
    shard.shards = 2;
    parts.push_back(run_bench(shard));
  }
  EXPECT_EQ(parts[0]["count"], 3);
  EXPECT_EQ(parts[1]["count"], 2);
  const nlohmann::json merged = merge_summaries(parts);
  ASSERT_EQ(merged["runs"].size(), whole["runs"].size());
  for (size_t k = 0; k < whole["runs"].size(); ++k)
    EXPECT_EQ(deterministic(merged["runs"][k]), deterministic(whole["runs"][k])) << "run " << k;
  for (const char* p : {"opt", "ompl"}) {
    EXPECT_EQ(merged["planners"][p]["success_rate"], whole["planners"][p]["success_rate"]);
    EXPECT_EQ(merged["planners"][p]["path_length_m"], whole["planners"][p]["path_length_m"]);
    EXPECT_EQ(merged["planners"][p]["failures"], whole["planners"][p]["failures"]);
  }
  EXPECT_EQ(merged["count"], 5);
}

TEST(Bench, TwoJobsGiveTheResultsOfOne) {
  BenchSpec spec;
  spec.count = 6;
  spec.planners = {"opt", "ompl", "hybrid", "marl"};
  spec.options.optimizer.linear_solver = "ldl";
  const nlohmann::json one = run_bench(spec);
  spec.jobs = 2;
  const nlohmann::json two = run_bench(spec);
  ASSERT_EQ(two["runs"].size(), one["runs"].size());
  for (size_t k = 0; k < one["runs"].size(); ++k)
    EXPECT_EQ(deterministic(two["runs"][k]), deterministic(one["runs"][k])) << "run " << k;
  EXPECT_EQ(two["linear_solver"], "ldl");
}

TEST(Bench, TheWarmUpChangesNoResult) {
  BenchSpec spec;
  spec.count = 3;
  spec.planners = {"opt", "hybrid", "marl"};
  const nlohmann::json warm = run_bench(spec);
  spec.warmup = false;
  const nlohmann::json cold = run_bench(spec);
  EXPECT_EQ(warm["warmup"], true);
  EXPECT_EQ(cold["warmup"], false);
  ASSERT_EQ(warm["runs"].size(), cold["runs"].size());
  for (size_t k = 0; k < cold["runs"].size(); ++k)
    EXPECT_EQ(deterministic(warm["runs"][k]), deterministic(cold["runs"][k])) << "run " << k;
}

TEST(Bench, SummaryHasTheInterfaceFields) {
  BenchSpec spec;
  spec.suite = "realworld";
  spec.planners = {"opt"};
  const nlohmann::json s = run_bench(spec);
  EXPECT_EQ(s["suite"], "realworld");
  EXPECT_EQ(s["count"], 1);
  const auto& e = s["planners"]["opt"];
  for (const char* k : {"success_rate", "planning_time_s", "path_length_m", "path_length_ratio",
                        "failures", "iterations"})
    EXPECT_TRUE(e.contains(k)) << k;
  EXPECT_EQ(e["success_rate"], 1.0);
  EXPECT_GE(s["runs"][0]["path_length_ratio"].get<double>(), 1.0);
  // the time inside Ipopt: part of the planning time, per run and per planner
  const double in_ipopt = s["runs"][0]["solver"]["time_s"];
  EXPECT_GT(in_ipopt, 0.0);
  EXPECT_LE(in_ipopt, s["runs"][0]["planning_time_s"].get<double>());
  EXPECT_EQ(e["solver_time_s"]["median"], in_ipopt);
  EXPECT_EQ(s["hybrid_start"], "resolved");  // the run's settings are recorded
  EXPECT_EQ(s["marl_route"], "ompl");
  EXPECT_EQ(s["certificate_screening"], optim::OptimizerOptions().certificate_screening);
  EXPECT_TRUE(s.contains("marl_inflation"));
}

// A run under simulated conditions records them: here the robot's mismatch to its model, as
// the suite drew it for the case; a run without any records none.
TEST(Bench, ARunRecordsTheConditionsItWasSimulatedUnder) {
  BenchSpec spec;
  spec.suite = "uncertainty";
  spec.count = 1;
  spec.planners = {"guide"};
  const nlohmann::json s = run_bench(spec);
  const nlohmann::json& c = s["runs"][0]["conditions"];
  const SimOptions drawn = bench_sim_options(spec, 0, RobotParams{});
  EXPECT_EQ(c["payload_mass_scale"].get<double>(), drawn.payload_mass_scale);
  EXPECT_EQ(c["aerial_length_scale"].get<std::vector<double>>(), drawn.aerial_length_scale);
  spec.suite = "paper";
  EXPECT_FALSE(run_bench(spec)["runs"][0].contains("conditions"));
}

TEST(Bench, MergeRejectsShardsOfDifferentSuites) {
  BenchSpec a, b;
  a.planners = b.planners = {"ompl"};
  a.count = b.count = 1;
  b.options.seed = 2;
  EXPECT_THROW(merge_summaries({run_bench(a), run_bench(b)}), InputError);
  // same cases, different settings
  const nlohmann::json sa = run_bench(a);
  nlohmann::json sb = sa;
  sb["hybrid_start"] = "estimated";
  EXPECT_THROW(merge_summaries({sa, sb}), InputError);
  sb = sa;
  sb["marl_route"] = "none";
  EXPECT_THROW(merge_summaries({sa, sb}), InputError);
  sb = sa;
  sb["certificate_screening"] = 0.3;
  EXPECT_THROW(merge_summaries({sa, sb}), InputError);
  sb = sa;
  sb["ipopt"]["mu_init"] = "0.01";
  EXPECT_THROW(merge_summaries({sa, sb}), InputError);
  sb = sa;
  sb["options"]["replan_period"] = 0.25;
  EXPECT_THROW(merge_summaries({sa, sb}), InputError);
  EXPECT_NO_THROW(merge_summaries({sa, sa}));
  // a shard from before the setting was recorded ran the primal start
  nlohmann::json old = sa;
  old.erase("options");  // (shards before every option was recorded under "options")
  old.erase("hybrid_start");
  EXPECT_EQ(merge_summaries({old})["hybrid_start"], "primal");
  // ... and marl without a route
  old.erase("marl_route");
  EXPECT_EQ(merge_summaries({old})["marl_route"], "none");
  // ... and certified every body
  old.erase("certificate_screening");
  EXPECT_EQ(merge_summaries({old})["certificate_screening"], 0.0);
}

}  // namespace
}  // namespace ctap

namespace ctap {
namespace {

TEST(Bench, ClutterSuitesByName) {
  EXPECT_EQ(clutter_boxes("clutter64"), 64);
  EXPECT_EQ(clutter_boxes("clutter0"), 0);
  for (const char* other : {"clutter", "clutter6x", "clutter123456", "paper", "x/clutter8.json"})
    EXPECT_FALSE(clutter_boxes(other).has_value()) << other;
  BenchSpec spec;
  spec.suite = "clutter16";
  spec.count = 3;
  const Suite s = bench_suite(spec);
  ASSERT_EQ(s.scenarios.size(), 3u);
  EXPECT_EQ(s.scenarios[2].obstacles.size(), 16u);
  EXPECT_EQ(s.name, "clutter16");
}

TEST(Bench, RobustnessSuitesVaryWhatTheyShould) {
  BenchSpec spec;
  spec.count = 6;
  spec.suite = "dynamic";
  const Suite dyn = bench_suite(spec), again = bench_suite(spec);
  spec.suite = "paper";
  const Suite paper = bench_suite(spec);
  for (size_t i = 0; i < dyn.scenarios.size(); ++i) {
    const double v = dyn.scenarios[i].obstacle_velocity.norm();
    EXPECT_GE(v, 0.01);
    EXPECT_LE(v, 0.05);
    EXPECT_EQ(dyn.scenarios[i].obstacle_velocity, again.scenarios[i].obstacle_velocity);
    EXPECT_EQ(dyn.scenarios[i].target, paper.scenarios[i].target);  // same cases, moving
  }
  spec.suite = "failure";
  const RobotParams robot;
  std::set<int> failed;
  for (int i = 0; i < 4; ++i) {
    const SimOptions sim = bench_sim_options(spec, i, robot);
    EXPECT_EQ(sim.failure_time, 5.0);
    failed.insert(sim.failed_actuator);
  }
  EXPECT_EQ(failed.size(), 4u);  // every actuator takes a turn
  spec.suite = "noise";
  EXPECT_GT(bench_sim_options(spec, 0, robot).sensor_noise, 0.0);
  // the robot off its model, seeded per case: the same case draws the same, another case not
  spec.suite = "uncertainty";
  EXPECT_EQ(bench_suite(spec).scenarios[3].target, paper.scenarios[3].target);
  const SimOptions u0 = bench_sim_options(spec, 0, robot), u1 = bench_sim_options(spec, 1, robot);
  EXPECT_EQ(u0.aerial_length_scale, bench_sim_options(spec, 0, robot).aerial_length_scale);
  EXPECT_NE(u0.payload_mass_scale, u1.payload_mass_scale);
  for (const SimOptions& u : {u0, u1}) {
    EXPECT_GE(u.payload_mass_scale, 0.75);
    EXPECT_LE(u.payload_mass_scale, 1.25);
    ASSERT_EQ(static_cast<int>(u.aerial_length_scale.size()), robot.n_aerial());
    for (double k : u.aerial_length_scale) {
      EXPECT_GE(k, 0.9);
      EXPECT_LE(k, 1.1);
    }
  }
  spec.suite = "paper";
  EXPECT_EQ(bench_sim_options(spec, 0, robot).failed_actuator, -1);
}

}  // namespace
}  // namespace ctap
