// The warm-start study (issue 6): on a generated suite (paper or validation), every initial guess
// (straight line, OMPL, learned rollout) under every Ipopt warm-start setting; success (solved and
// re-checked between knots), iterations, solve time and path length. Prints a Markdown table and
// writes runs.csv and table.md to --out.
//
//   build/benchmarks/ctap_warmstart --count 100 --seed 1 --out out/warmstart
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <type_traits>

#include "cli/commands.hpp"
#include "cli/progress.hpp"
#include "ctap/api/api.hpp"
#include "ctap/model/trajectory.hpp"
#include "ctap/optim/outcome.hpp"
#include "ctap/optim/warm_start.hpp"
#include "ctap/planners/detail/hybrid_start.hpp"
#include "ctap/rl/rollout.hpp"
#include "ctap/sampling/sampler.hpp"
#include "study.hpp"

namespace ctap {
namespace {

struct Setting {
  std::string name;
  optim::OptimizerOptions options;
  bool multipliers = false;  // warm-start the multipliers of a previous solve (re-solve study)
};

std::string short_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::vector<Setting> settings() {
  std::vector<Setting> out;
  auto add = [&](std::string name, auto edit) {
    Setting s{std::move(name), {}, false};
    if constexpr (std::is_invocable_v<decltype(edit), optim::WarmStart&>)
      edit(optim::edit_warm_start(s.options));
    else
      edit(s.options);
    out.push_back(std::move(s));
  };
  auto zmu = [](double mu) {
    return [mu](optim::WarmStart& o) {
      o.mu_init = mu;
      o.mu_based_bound_multipliers = true;
    };
  };
  add("Ipopt default: constant z, mu0 0.1", [](optim::WarmStart& o) {
    o.mu_init = 0.1;
    o.mu_based_bound_multipliers = false;
  });
  add("monotone, constant z, mu0 1e-3", [](optim::WarmStart& o) {
    o.mu_strategy = "monotone";
    o.mu_init = 1e-3;
    o.mu_based_bound_multipliers = false;
  });
  add("mu-based z, mu0 0.1", zmu(0.1));
  add("mu-based z, mu0 1e-2", zmu(1e-2));
  add("mu-based z, mu0 1e-3", zmu(1e-3));
  add("mu-based z, mu0 1e-4", zmu(1e-4));
  add("monotone, mu-based z, mu0 1e-3", [](optim::WarmStart& o) {
    o.mu_strategy = "monotone";
    o.mu_init = 1e-3;
    o.mu_based_bound_multipliers = true;
  });
  // warm start of the guess itself: certificates centred, multipliers estimated at the guess
  for (double mu : {1e-4, 1e-5, 1e-6})
    add("estimated multipliers, centred certificates, mu0 " + short_number(mu),
        [mu](optim::WarmStart& o) {
          o.estimate_multipliers = true;
          o.estimated_mu = mu;
        });
  // ... after the guess's positions, tensions and T are re-chosen for the transcription's cost
  // (optim/redundancy.hpp; not applied to a whole point): with the platform held or moving, and
  // the hybrid's `resolved` start (moving, mu0 1e-6, Ipopt's defaults from the guess's own point
  // where the estimate's KKT residual exceeds 0.05)
  add("resolved redundancy (platform held), estimated multipliers, mu0 1e-4",
      [](optim::WarmStart& o) {
        o.resolve_redundancy = true;
        o.redundancy.move_platform = false;
        o.estimate_multipliers = true;
        o.estimated_mu = 1e-4;
      });
  add("resolved redundancy, estimated multipliers, mu0 1e-6", [](optim::WarmStart& o) {
    o.resolve_redundancy = true;
    o.estimate_multipliers = true;
    o.estimated_mu = 1e-6;
  });
  add("resolved redundancy, estimated multipliers, mu0 " + short_number(kHybridResolvedMu) +
          ", residual switch " + short_number(kHybridResolvedMaxResidual) + " to the primal start",
      [](optim::WarmStart& o) {
        o.resolve_redundancy = true;
        o.estimate_multipliers = true;
        o.estimated_mu = kHybridResolvedMu;
        o.estimate_max_residual = kHybridResolvedMaxResidual;
      });
  add("resolved redundancy, estimated multipliers, mu0 " + short_number(kHybridResolvedMu) +
          ", residual switch " + short_number(kHybridResolvedMaxResidual) + " to mu0 " +
          short_number(kHybridResolvedFallbackMu),
      [](optim::WarmStart& o) {
        o.resolve_redundancy = true;
        o.estimate_multipliers = true;
        o.estimated_mu = kHybridResolvedMu;
        o.estimate_max_residual = kHybridResolvedMaxResidual;
        o.estimate_fallback_mu = kHybridResolvedFallbackMu;
      });
  add("resolved redundancy (" + std::to_string(kHybridResolvedPlaneRounds) +
          (kHybridResolvedPlaneRounds == 1 ? " round" : " rounds") +
          " of planes), the same switch, " + std::string(kHybridResolvedMuStrategy) +
          " update, fast steps (the hybrid's)",
      [](optim::OptimizerOptions& o) { o = hybrid_resolved_options(o); });
  for (double mu : {1e-4, 1e-5})
    add("estimated multipliers, centred certificates, monotone, mu0 " + short_number(mu),
        [mu](optim::WarmStart& o) {
          o.estimate_multipliers = true;
          o.estimated_mu = mu;
          o.mu_strategy = "monotone";
        });
  return out;
}

using study::median;

struct Row {
  std::string scenario, guess, setting;
  bool guess_available = false, success = false;
  int iterations = 0;
  double guess_s = 0, solve_s = 0, length = NAN;
};

// A solve's figures; success is the re-checked outcome (between knots too).
void record(Row& r, const Scenario& sc, const optim::OptimizerResult& res) {
  const PlanOutcome o = optim::to_outcome(sc, res);
  r.success = o.ok;
  r.iterations = res.iterations;
  r.solve_s = res.solve_time_s;
  if (o.ok) r.length = path_length(o.plan.platform);
}

int run(int argc, char** argv) {
  CLI::App app{"Warm-start study: initial guesses x Ipopt settings on a generated suite"};
  int count = 100;
  std::string suite_name = "paper";
  std::uint64_t seed = 1;
  std::string out = "out/warmstart", policy_path = default_policy_path();
  app.add_option("--suite", suite_name, "The generator: paper or validation (default paper)")
      ->check(CLI::IsMember({"paper", "validation"}));
  app.add_option("--count", count, "Cases (default 100)")->check(CLI::PositiveNumber);
  app.add_option("--seed", seed, "Suite seed (default 1)");
  app.add_option("--policy", policy_path, "Policy for the learned rollouts");
  app.add_option("--out", out, "Output folder (runs.csv, table.md)");
  std::string only;
  app.add_option("--only", only,
                 "Only the settings whose name contains one of these texts (separated by '|')");
  std::vector<std::string> ipopt;
  app.add_option("--ipopt", ipopt, "An Ipopt option NAME=VALUE for every setting (repeatable)");
  CLI11_PARSE(app, argc, argv);
  PlanOptions parsed;
  for (const Option& o : options_of(parsed))
    if (std::string(o.key) == "ipopt")
      for (const std::string& a : ipopt) set_option(o, a);
  const IpoptSettings extra = parsed.optimizer.ipopt;

  const Suite suite = suite_name == "validation" ? generate_validation_suite(count, seed)
                                                 : generate_paper_suite(count, seed);
  const rl::Policy policy = rl::load_policy(policy_path);
  std::vector<std::string> wanted;
  for (size_t a = 0, b = 0; b != std::string::npos; a = b + 1) {
    b = only.find('|', a);
    wanted.push_back(only.substr(a, b == std::string::npos ? b : b - a));
  }
  std::vector<Setting> sets;
  for (Setting& s : settings())
    if (std::any_of(wanted.begin(), wanted.end(),
                    [&](const std::string& w) { return s.name.find(w) != std::string::npos; }))
      sets.push_back(std::move(s));
  if (sets.empty()) throw InputError("--only: no setting name contains any of '" + only + "'");
  for (Setting& s : sets) s.options.ipopt = extra;
  std::vector<Row> rows;
  cli::Progress bar("warm-start study", static_cast<int>(suite.scenarios.size()));
  int done = 0;
  for (const Scenario& sc : suite.scenarios) {
    // the guesses, computed once per case
    std::vector<std::pair<std::string, std::optional<Trajectory>>> guesses;
    std::vector<double> guess_time;
    guesses.emplace_back("straight", std::nullopt);
    guess_time.push_back(0.0);
    sampling::SamplerOptions so;
    so.seed = seed;
    const sampling::SamplerResult sr = sampling::sample_path(sc, so);
    guesses.emplace_back("ompl",
                         sr.solved ? std::optional<Trajectory>(sr.trajectory) : std::nullopt);
    guess_time.push_back(sr.time_s);
    const auto t0 = std::chrono::steady_clock::now();
    // as the hybrid rolls out: handed over where the rest of the way is a clear straight line
    const rl::Rollout ro =
        rl::planning_rollout(policy, sc, seed, kDefaultObstacleInflation,
                             kDefaultObstacleInflationTop, {}, HybridOptions().handover);
    guess_time.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    guesses.emplace_back(
        "marl", ro.reached() ? std::optional<Trajectory>(hybrid_resolved_guess(sc, ro.trajectory))
                             : std::nullopt);
    // the hybrid's guess for its primal and estimated starts: the rollout shortcut
    std::optional<Trajectory> shortcut;
    double shortcut_s = guess_time.back();
    if (ro.reached()) {
      const sampling::SamplerResult sh = sampling::shortcut_path(sc, ro.trajectory, so);
      shortcut_s += sh.time_s;
      if (sh.solved) shortcut = sh.trajectory;
    }
    guesses.emplace_back("marl shortcut", shortcut);
    guess_time.push_back(shortcut_s);
    // the best a primal guess can be: the cold start's own solution (a diagnostic bound), of the
    // transcription that certifies every body (its point starts the diagnostics below)
    optim::OptimizerOptions whole;
    whole.certificate_screening = 0.0;
    const optim::OptimizerResult cold = optim::optimize(sc, whole);
    guesses.emplace_back("optimum",
                         cold.ok() ? std::optional<Trajectory>(cold.plan) : std::nullopt);
    guess_time.push_back(cold.solve_time_s);
    for (size_t g = 0; g < guesses.size(); ++g) {
      const bool available = g == 0 || guesses[g].second.has_value();
      for (const Setting& s : sets) {
        Row r{sc.name, guesses[g].first, s.name, available};
        r.guess_s = guess_time[g];
        if (available) {
          record(r, sc, optim::optimize(sc, s.options, guesses[g].second, guesses[g].first));
        }
        rows.push_back(r);
      }
    }
    // diagnostics: the cold solution's whole point, then with its multipliers too
    const optim::Transcription tr(sc, {});
    Eigen::VectorXd geo = cold.x, stat = cold.x;
    if (cold.ok()) {
      tr.set_duals_from_geometry(geo);
      stat = tr.initial_point(cold.plan);
      stat.tail(stat.size() - tr.layout().duals_begin()) =
          cold.x.tail(stat.size() - tr.layout().duals_begin());
    }
    for (int d = 0; d < 4 && cold.ok(); ++d)
      for (const Setting& s : sets) {
        const char* names[] = {"optimum x, geometric duals", "optimum x, statics tensions",
                               "optimum x", "optimum x+mult"};
        const Eigen::VectorXd* xs[] = {&geo, &stat, &cold.x, &cold.x};
        Row r{sc.name, names[d], s.name, true};
        optim::OptimizerOptions o = s.options;
        o.warm_start_multipliers = d == 3;
        record(r, sc, optim::optimize(sc, o, std::nullopt, r.guess, &cold.multipliers, xs[d]));
        rows.push_back(r);
      }
    bar.update(++done, sc.name);
  }

  // reference path length per case: the cold start under the first setting
  std::map<std::string, double> ref;
  for (const Row& r : rows)
    if (r.guess == "straight" && r.setting == sets.front().name && r.success)
      ref[r.scenario] = r.length;

  std::filesystem::create_directories(out);
  std::ofstream csv(out + "/runs.csv");
  csv << "scenario,guess,setting,guess_available,success,iterations,guess_s,solve_s,path_length\n";
  for (const Row& r : rows)
    csv << r.scenario << "," << r.guess << ",\"" << r.setting << "\"," << r.guess_available << ","
        << r.success << "," << r.iterations << "," << r.guess_s << "," << r.solve_s << ","
        << r.length << "\n";

  std::ostringstream md;
  md << "| guess | Ipopt setting | guesses | solved | median iterations | median solve [s] | "
        "median guess [s] | path / cold path (mean) |\n|---|---|---|---|---|---|---|---|\n";
  for (const std::string g :
       {"straight", "ompl", "marl", "marl shortcut", "optimum", "optimum x, geometric duals",
        "optimum x, statics tensions", "optimum x", "optimum x+mult"})
    for (const Setting& s : sets) {
      int avail = 0, ok = 0;
      std::vector<double> it, t, gt, ratio;
      for (const Row& r : rows) {
        if (r.guess != g || r.setting != s.name) continue;
        gt.push_back(r.guess_s);
        if (!r.guess_available) continue;
        ++avail;
        it.push_back(r.iterations);
        t.push_back(r.solve_s);
        if (!r.success) continue;
        ++ok;
        if (ref.count(r.scenario)) ratio.push_back(r.length / ref[r.scenario]);
      }
      double mean_ratio = 0;
      for (double x : ratio) mean_ratio += x / static_cast<double>(ratio.size());
      char line[512];
      std::snprintf(line, sizeof line, "| %s | %s | %d | %d | %.0f | %.3f | %.3f | %.3f |\n",
                    g.c_str(), s.name.c_str(), avail, ok, median(it), median(t), median(gt),
                    mean_ratio);
      md << line;
    }
  std::cout << md.str();
  std::ofstream(out + "/table.md") << md.str();
  return 0;
}

}  // namespace
}  // namespace ctap

int main(int argc, char** argv) {
  return ctap::study::main("ctap_warmstart", ctap::run, argc, argv);
}
