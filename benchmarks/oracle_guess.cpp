// How fast the hybrid could be with a perfect learned guess (an oracle warm start): on a generated
// suite each case is planned by `opt` and by `hybrid` (planning time, which of the two goes first
// alternating per case), and the hybrid's pipeline after its rollout is timed again with the
// rollout's trajectory replaced by the cold optimizer's solution, once as that solve's knots and
// once as `opt`'s executed plan (resampled, started and stopped at rest). The rollout itself is
// still run and its time counted; where it does not reach, the hybrid falls back to the sampling
// planner, no learned guess, and the first two oracle rows keep the hybrid's own time; the last two
// have the oracle guess in every case (a policy that always reaches). Prints the medians,
// their ratios to `opt`'s and the median Ipopt iterations; writes cases.csv and table.md to --out.
//
//   build/benchmarks/ctap_oracle_guess --suite validation --count 100 --seed 1
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "cli/progress.hpp"
#include "ctap/api/api.hpp"
#include "ctap/model/stopwatch.hpp"
#include "ctap/model/trajectory.hpp"
#include "ctap/optim/outcome.hpp"
#include "ctap/planners/detail/hybrid_start.hpp"
#include "ctap/rl/rollout.hpp"
#include "study.hpp"

namespace ctap {
namespace {

using study::median;

struct Column {
  std::string name;
  std::vector<double> seconds, iterations;
  int solved = 0;
};

int run(int argc, char** argv) {
  CLI::App app{"Oracle warm start: the hybrid's pipeline with the optimum as its learned guess"};
  int count = 100;
  std::string suite_name = "validation";
  std::uint64_t seed = 1;
  std::string out = "out/oracle-guess", policy_path = default_policy_path();
  app.add_option("--suite", suite_name, "The generator: paper or validation (default validation)")
      ->check(CLI::IsMember({"paper", "validation"}));
  app.add_option("--count", count, "Cases (default 100)")->check(CLI::PositiveNumber);
  app.add_option("--seed", seed, "Suite and planner seed (default 1)");
  app.add_option("--policy", policy_path, "Policy for the hybrid's rollouts");
  app.add_option("--out", out, "Output folder (cases.csv, table.md)");
  CLI11_PARSE(app, argc, argv);

  const Suite suite = suite_name == "validation" ? generate_validation_suite(count, seed)
                                                 : generate_paper_suite(count, seed);
  PlanOptions po;
  po.seed = seed;
  po.learned.policy = policy_path;
  po.planner = "opt";
  const std::unique_ptr<Planner> opt_planner = make_planner(po);
  po.planner = "hybrid";
  const std::unique_ptr<Planner> hybrid_planner = make_planner(po);
  auto& opt = dynamic_cast<OfflinePlanner&>(*opt_planner);
  auto& hybrid = dynamic_cast<OfflinePlanner&>(*hybrid_planner);
  const rl::Policy policy = rl::load_policy(policy_path);
  const optim::OptimizerOptions warm = hybrid_resolved_options(po.optimizer);
  // as make_planner's hybrid plans a rollout that reached: the guess resolved, solved, re-checked
  // between knots, started and stopped at rest
  auto refine = [&](const Scenario& sc, const Trajectory& guess, int& iterations) {
    const optim::OptimizerResult r =
        optim::optimize_with_restart(sc, warm, hybrid_resolved_guess(sc, guess), "oracle");
    PlanOutcome o = optim::to_outcome(sc, r);
    if (o.ok) o.plan = limit_acceleration(sc.robot, o.plan);
    iterations = r.iterations;
    return o.ok;
  };

  Column cols[6];
  const char* names[6] = {"opt (cold)",
                          "hybrid (the learned rollout)",
                          "hybrid, the optimum executed as a plan as its guess",
                          "hybrid, the optimum's own knots as its guess",
                          "hybrid, the optimum executed as a plan as its guess, in every case",
                          "hybrid, the optimum's own knots as its guess, in every case"};
  for (int c = 0; c < 6; ++c) cols[c].name = names[c];
  std::ostringstream csv;
  csv << "scenario,rollout_reached,opt_s,hybrid_s,oracle_plan_s,oracle_knots_s,"
         "oracle_plan_every_s,oracle_knots_every_s,opt_iterations,hybrid_iterations,"
         "oracle_plan_iterations,oracle_knots_iterations,oracle_plan_every_iterations,"
         "oracle_knots_every_iterations\n";
  int reached = 0, done = 0;
  // a first plan in a process pays for faulting in code and heap pages: untimed
  if (!suite.scenarios.empty()) warm_up(suite.scenarios.front(), po, {"opt", "hybrid"});
  cli::Progress bar("oracle guess", static_cast<int>(suite.scenarios.size()));
  for (const Scenario& sc : suite.scenarios) {
    double s[6];
    int it[6];
    bool ok[6];
    Trajectory executed;  // opt's plan
    for (int turn = 0; turn < 2; ++turn) {
      const int c = (turn + done) % 2;  // opt first on even cases, hybrid first on odd
      const auto t0 = std::chrono::steady_clock::now();
      const PlanOutcome o = (c == 0 ? opt : hybrid).plan(sc);
      s[c] = seconds_since(t0);
      it[c] = o.iterations;
      ok[c] = o.ok;
      if (c == 0) executed = o.plan;
    }
    // the optimum's knots, untimed: opt's solve again (its planner returns the executed plan only)
    const optim::OptimizerResult cold =
        optim::optimize_with_restart(sc, po.optimizer, std::nullopt, "straight line");
    const auto r0 = std::chrono::steady_clock::now();
    const rl::Rollout ro = rl::planning_rollout(policy, sc, seed, po.learned.inflation,
                                                po.learned.inflation_top, {}, po.hybrid.handover);
    const double rollout_s = seconds_since(r0);
    const bool solved = cold.ok() && ok[0];
    reached += ro.reached();
    for (int c = 2; c < 6; ++c) {
      s[c] = s[1];
      it[c] = it[1];
      ok[c] = ok[1];
      const bool every_case = c >= 4;
      if (!solved || !(every_case || ro.reached())) continue;
      const Trajectory& guess = c % 2 ? cold.plan : executed;
      const auto t0 = std::chrono::steady_clock::now();
      ok[c] = refine(sc, guess, it[c]);
      s[c] = rollout_s + seconds_since(t0);
    }
    csv << sc.name << "," << ro.reached();
    for (double x : s) csv << "," << x;
    for (int x : it) csv << "," << x;
    csv << "\n";
    for (int c = 0; c < 6; ++c) {
      cols[c].seconds.push_back(s[c]);
      cols[c].iterations.push_back(it[c]);
      cols[c].solved += ok[c];
    }
    bar.update(++done, sc.name);
  }

  std::ostringstream md;
  md << "| planner and guess | solved | median planning [ms] | / opt | median Ipopt iterations "
        "|\n|---|---|---|---|---|\n";
  const double ref = median(cols[0].seconds);
  for (const Column& c : cols) {
    char line[256];
    std::snprintf(line, sizeof line, "| %s | %d/%d | %.2f | %.2f | %.0f |\n", c.name.c_str(),
                  c.solved, done, 1e3 * median(c.seconds), median(c.seconds) / ref,
                  median(c.iterations));
    md << line;
  }
  md << "\nThe rollout reached in " << reached << " of " << done
     << " cases; the others keep the hybrid's own time in the first two oracle rows.\n";
  std::filesystem::create_directories(out);
  std::ofstream(out + "/cases.csv") << csv.str();
  std::ofstream(out + "/table.md") << md.str();
  std::cout << md.str();
  return 0;
}

}  // namespace
}  // namespace ctap

int main(int argc, char** argv) {
  return ctap::study::main("ctap_oracle_guess", ctap::run, argc, argv);
}
