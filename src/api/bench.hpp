// Suite runs: one result per (scenario, planner), summaries, CSV, and OMPL's benchmark log.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ctap/api/api.hpp"

namespace ctap {

// [s] bench's default time limit per run (PlanOptions::time_limit_s): far above any run of the
// generated suites, so that one bad case cannot stall a suite.
inline constexpr double kBenchTimeLimit = 60.0;

// The options of a bench run by default: PlanOptions' own, with kBenchTimeLimit.
inline PlanOptions bench_options() {
  PlanOptions o;
  o.time_limit_s = kBenchTimeLimit;
  return o;
}

struct BenchSpec {
  // "paper", "realworld", "dynamic" (moving obstacles), "failure" (an actuator stops at 5 s),
  // "noise" (1 cm noise on what learned agents observe), "uncertainty" (the payload's mass
  // within +-25 % and each UAV cable's length within +-10 % of the model), "clutterN" (N small
  // boxes, generate_clutter_suite), "forest" / "forest-paper" (pole forests,
  // sampling::generate_forest_suite), or a suite file
  std::string suite = "paper";
  int count = 100;  // paper suite size
  std::vector<std::string> planners{"auto", "opt"};
  int shard = 1, shards = 1;  // run the cases i with i % shards == shard - 1
  // Every run's options, `planner` aside; `options.seed` is the generated suite's seed too
  PlanOptions options = bench_options();
  int jobs = 1;  // runs at once, in threads; the results do not depend on it
  // Each thread first plans the first case once with every planner, untimed (warm_up), so that
  // no planner's first run carries the process's start-up
  bool warmup = true;
  // scenarios given directly (the library's callers), run instead of `suite`, which names them
  std::optional<Suite> scenarios;
  // called with every finished run (case index, its scenario, the result with trajectories),
  // on the thread that ran it (e.g. to write its viewer page)
  std::function<void(int, const Scenario&, const PlanResult&)> on_result;
};

// Throws InputError naming the field (count, jobs, planners, or as PlanOptions::validate does,
// options.*) and what was expected when a value is out of its range; run_bench calls it first,
// so the command line and Python alike get the same answer.
void validate(const BenchSpec& spec);

// N of a "clutterN" suite name (at most 4 digits), else nullopt.
std::optional<int> clutter_boxes(const std::string& suite);
// The suite's scenarios (every one, before sharding).
Suite bench_suite(const BenchSpec& spec);
// The simulation settings of case `index` of the suite: the options' own, with the failure,
// sensor noise or model mismatch of the "failure", "noise" and "uncertainty" suites.
SimOptions bench_sim_options(const BenchSpec& spec, int index, const RobotParams& robot);

// One run as a JSON record: the result without trajectories, plus "index" (case number in the
// suite) and "scenario" (its name).
nlohmann::json run_record(int index, const Scenario& s, const PlanResult& r);

// The summary (docs/cli.md, "Outputs") from run records (any order; sorted by case, then planner
// order).
nlohmann::json summarize(const BenchSpec& spec, nlohmann::json runs, double wall_time_s);

// Where finished runs are kept while a bench runs, so that a killed run can be resumed: each
// run's record as DIR/case-INDEX-PLANNER.json, written atomically, and the settings as
// DIR/spec.json.
struct BenchJournal {
  std::string dir;      // empty: no journal
  bool resume = false;  // keep the runs DIR already holds (same settings) and run the rest
};

// Run the spec's shard of the suite: every case with every planner, `jobs` runs at a time.
// `progress` is called after each run with (runs done, runs in all, a one-line description),
// from one thread at a time. With a journal, every finished run is written there; resuming
// skips those found, and the summary is the one an uninterrupted run gives (timings aside).
nlohmann::json run_bench(const BenchSpec& spec,
                         const std::function<void(int, int, const std::string&)>& progress = {},
                         const BenchJournal& journal = {});

// Write DIR/summary.json, DIR/runs.csv and DIR/benchmark.log (OMPL's format).
void write_bench_outputs(const std::string& dir, const nlohmann::json& summary);

// Join shard outputs (their summary.json files) into one summary.
nlohmann::json merge_summaries(const std::vector<nlohmann::json>& shards);

}  // namespace ctap
