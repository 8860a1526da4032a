// Other ways through: on a pole-forest suite, each case's ways as opt-route finds them
// (route_candidates: the shortest, then up to two more searched with the earlier routes made
// costly, kept where they leave them), each solved alone as opt-route solves one (solve_route).
// Prints per candidate how many were found and solved, their median Ipopt iterations and planning
// time, and what the best of them (fewest iterations) would give; writes cases.csv to --out.
//
//   build/benchmarks/ctap_route_candidates --suite forest --count 100 --seed 2
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "cli/progress.hpp"
#include "ctap/api/bench.hpp"
#include "ctap/model/stopwatch.hpp"
#include "ctap/planners/opt_route.hpp"
#include "ctap/sampling/corridor.hpp"
#include "study.hpp"

namespace ctap {
namespace {

using study::median;

constexpr int kCandidates = 3;

int run(int argc, char** argv) {
  CLI::App app{"Other ways through a forest, each solved"};
  std::string suite_name = "forest", out = "out/route-candidates";
  int count = 100;
  std::uint64_t seed = 2;
  double avoid_radius = 0.15, avoid_factor = 4.0;
  app.add_option("--suite", suite_name, "forest | forest-paper | FILE.json");
  app.add_option("--count", count, "Cases");
  app.add_option("--seed", seed, "Suite seed (2: a selection seed)");
  app.add_option("--avoid-radius", avoid_radius, "[m] around an earlier route");
  app.add_option("--avoid-factor", avoid_factor, "cost factor there");
  app.add_option("--out", out, "Output folder");
  CLI11_PARSE(app, argc, argv);
  BenchSpec spec;
  spec.suite = suite_name;
  spec.count = count;
  spec.options.seed = seed;
  const Suite suite = bench_suite(spec);
  std::filesystem::create_directories(out);
  std::ofstream csv(out + "/cases.csv");
  csv << "case,candidate,found,solved,iterations,seconds\n";
  std::vector<double> iters[kCandidates + 1], secs[kCandidates + 1];
  int found[kCandidates] = {}, solved[kCandidates + 1] = {};
  cli::Progress bar("candidates", static_cast<int>(suite.scenarios.size()));
  for (size_t c = 0; c < suite.scenarios.size(); ++c) {
    const Scenario& s = suite.scenarios[c];
    sampling::CorridorOptions corridor;
    corridor.ways = kCandidates;
    corridor.avoid_radius = avoid_radius;
    corridor.avoid_factor = avoid_factor;
    // the ways as opt-route finds them, each solved alone as it solves one (its time: the way's
    // own search and the solve)
    const std::vector<sampling::CorridorResult> ways = route_candidates(s, corridor);
    int best = -1;
    double best_iters = 1e9, best_secs = 0;
    for (int k = 0; k < kCandidates; ++k) {
      if (k >= static_cast<int>(ways.size()) || !ways[k].found) {
        csv << c << "," << k << ",0,0,,\n";
        break;
      }
      ++found[k];
      const auto t0 = std::chrono::steady_clock::now();
      const PlanOutcome o = solve_route(s, optim::OptimizerOptions{}, ways[k]);
      const double t = ways[k].time_s + seconds_since(t0);
      csv << c << "," << k << ",1," << o.ok << "," << o.iterations << "," << t << "\n";
      if (!o.ok) continue;
      ++solved[k];
      iters[k].push_back(o.iterations);
      secs[k].push_back(t);
      if (o.iterations < best_iters) {
        best = k;
        best_iters = o.iterations;
        best_secs = t;
      }
    }
    if (best >= 0) {
      ++solved[kCandidates];
      iters[kCandidates].push_back(best_iters);
      secs[kCandidates].push_back(best_secs);
    }
    bar.update(static_cast<int>(c) + 1, s.name);
  }
  std::printf(
      "| candidate | found | solved | median iterations | median time [s] "
      "|\n|---|---|---|---|---|\n");
  for (int k = 0; k <= kCandidates; ++k)
    std::printf("| %s | %s | %d/%zu | %.0f | %.3f |\n",
                k < kCandidates ? std::to_string(k + 1).c_str() : "best of them",
                k < kCandidates ? std::to_string(found[k]).c_str() : "", solved[k],
                suite.scenarios.size(), median(iters[k]), median(secs[k]));
  return 0;
}

}  // namespace
}  // namespace ctap

int main(int argc, char** argv) {
  return ctap::study::main("ctap_route_candidates", ctap::run, argc, argv);
}
