// ctap bench: run a suite with several planners; ctap bench merge: join shard outputs.
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli/commands.hpp"
#include "cli/progress.hpp"
#include "ctap/api/bench.hpp"
#include "ctap/render/html.hpp"
#include "ctap/render/report.hpp"

namespace ctap::cli {

namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, sep))
    if (!item.empty()) out.push_back(item);
  return out;
}

// "I/N" with 1 <= I <= N, or "mpi": the rank and size OpenMPI's mpirun gives each process
void parse_shard(const std::string& text, BenchSpec& spec) {
  if (text == "mpi") {
    const char* rank = std::getenv("OMPI_COMM_WORLD_RANK");
    const char* size = std::getenv("OMPI_COMM_WORLD_SIZE");
    if (!rank || !size)
      throw InputError("--shard mpi: expected to run under mpirun (OMPI_COMM_WORLD_RANK unset)");
    spec.shard = std::atoi(rank) + 1;
    spec.shards = std::atoi(size);
    return;
  }
  const auto parts = split(text, '/');
  int i = 0, n = 0;
  if (parts.size() == 2) {
    i = std::atoi(parts[0].c_str());
    n = std::atoi(parts[1].c_str());
  }
  if (n < 1 || i < 1 || i > n)
    throw InputError("--shard: expected I/N with 1 <= I <= N (or 'mpi'), got '" + text + "'");
  spec.shard = i;
  spec.shards = n;
}

void print_table(const nlohmann::json& s, std::ostream& os) {
  os << std::left << std::setw(10) << "planner" << std::right << std::setw(9) << "success"
     << std::setw(12) << "time med" << std::setw(12) << "time p95" << std::setw(11) << "iter med"
     << std::setw(11) << "path med" << std::setw(12) << "ratio med" << std::setw(10) << "overload"
     << std::setw(12) << "worst T/r"
     << "  failures\n";
  for (const auto& p : s["planner_order"]) {
    const auto& e = s["planners"][p.get<std::string>()];
    auto num = [](const nlohmann::json& v, int prec) {
      std::ostringstream o;
      if (v.is_null()) return std::string("-");
      o << std::fixed << std::setprecision(prec) << v.get<double>();
      return o.str();
    };
    std::string fails;
    for (const auto& [k, v] : e["failures"].items())
      if (v.get<int>() > 0) fails += k + "=" + std::to_string(v.get<int>()) + " ";
    os << std::left << std::setw(10) << p.get<std::string>() << std::right << std::setw(4)
       << e["successes"].get<int>() << "/" << std::left << std::setw(4) << e["runs"].get<int>()
       << std::right << std::setw(12) << num(e["planning_time_s"]["median"], 3) << std::setw(12)
       << num(e["planning_time_s"]["p95"], 3) << std::setw(11)
       << (e.contains("iterations") ? num(e["iterations"]["median"], 0) : "-") << std::setw(11)
       << num(e["path_length_m"]["median"], 3) << std::setw(12)
       << num(e["path_length_ratio"]["median"], 3) << std::setw(10) << e.value("overloads", 0)
       << std::setw(12) << (e.contains("worst_tension") ? num(e["worst_tension"]["ratio"], 2) : "-")
       << "  " << (fails.empty() ? "-" : fails) << "\n";
  }
}

}  // namespace

void add_bench(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("bench", "Run a suite with several planners, judged in simulation");
  struct Args {
    BenchSpec spec;
    std::string planners = "auto,opt,ompl", out = "bench-out", shard;
    std::vector<std::string> merge_in;
    std::unique_ptr<OptionFlags> flags;
    std::string merge_out = "bench-out";
    bool resume = false, html = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option(
      "--suite", a->spec.suite,
      "paper | realworld | dynamic | dynamic-fast | failure | noise | uncertainty (the robot "
      "simulated off its model) | clutterN (N small boxes) | "
      "validation (1-4 boxes, one in the way) | forest (pole forests, 2-6 UAVs alone) | "
      "forest-paper (the paper's team in pole forests) | FILE.json (default paper)");
  cmd->add_option("--count", a->spec.count, "Cases of a generated suite (default 100)")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--planners", a->planners, "Comma-separated planners (default auto,opt,ompl)");
  cmd->add_option("--out", a->out, "Output folder (default bench-out)");
  cmd->add_flag("--html", a->html,
                "Also write each run's 3D viewer page to OUT/viewer/ (report.html links them)");
  cmd->add_option("--jobs", a->spec.jobs,
                  "Runs at once, in threads (default 1); results do not depend on it")
      ->check(CLI::Range(1, 256));
  cmd->add_flag("!--no-warmup", a->spec.warmup,
                "Time every planner's first run cold: without this, each thread first plans the "
                "first case once with every planner, untimed (at most 1 s each), so that the "
                "process's start-up falls on no planner's figures");
  a->flags = std::make_unique<OptionFlags>(cmd, &a->spec.options);
  cmd->add_option("--shard", a->shard,
                  "Run shard I of N (I/N, 1-based; output in OUT/shard-I) or 'mpi' under mpirun");
  cmd->add_flag("--resume", a->resume,
                "Continue a run that stopped (killed, crashed) in the same --out: the runs it "
                "finished (OUT/cases/) are kept, the rest are run; the settings must match");
  auto* merge = cmd->add_subcommand("merge", "Join shard outputs into one summary");
  merge->add_option("dirs", a->merge_in, "Shard output folders")->required();
  merge->add_option("--out", a->merge_out, "Output folder (default bench-out)");
  merge->callback([a] {
    std::vector<nlohmann::json> shards;
    for (const std::string& d : a->merge_in) {
      const std::string path = d + "/summary.json";
      shards.push_back(parse_json_text(read_text_file(path), path));
    }
    nlohmann::json s;
    try {
      s = merge_summaries(shards);
    } catch (const nlohmann::json::exception& e) {
      throw InputError("bench merge: a shard's summary.json lacks what `ctap bench` writes: " +
                       std::string(e.what()));
    }
    write_bench_outputs(a->merge_out, s);
    write_text_file_atomic(a->merge_out + "/report.html", bench_report_html(s));
    print_table(s, std::cout);
    std::cout << "merged " << shards.size() << " shards into " << a->merge_out << "\n";
  });
  cmd->callback([a, merge] {
    if (merge->parsed()) return;
    BenchSpec& spec = a->spec;
    a->flags->apply();
    spec.planners = planner_list(a->planners, "--planners");
    if (!a->shard.empty()) parse_shard(a->shard, spec);
    // shards write beside each other, for `ctap bench merge OUT/shard-*`
    const std::string out =
        spec.shards > 1 ? a->out + "/shard-" + std::to_string(spec.shard) : a->out;
    make_output_folder(out, "--out");
    auto viewer_file = [](int index, const std::string& planner) {
      return "viewer/case-" + std::to_string(index) + "-" + planner + ".html";
    };
    if (a->html) {
      make_output_folder(out + "/viewer", "--out");
      spec.on_result = [out, viewer_file](int index, const Scenario& s, const PlanResult& r) {
        write_text_file_atomic(out + "/" + viewer_file(index, r.planner),
                               viewer_html(s, {{r.planner, &r}}, r.planner + " on " + s.name));
      };
    }
    std::unique_ptr<Progress> bar;
    nlohmann::json summary;
    try {
      summary = run_bench(
          spec,
          [&](int done, int total, const std::string& what) {
            if (!bar) bar = std::make_unique<Progress>("bench " + spec.suite, total);
            bar->update(done, what);
          },
          BenchJournal{out + "/cases", a->resume});
    } catch (const OptionError& e) {  // (an option that does not fit a scenario's team)
      throw a->flags->named(e);
    }
    write_bench_outputs(out, summary);
    // the report links the viewer pages that exist (a resumed run's earlier runs may have none)
    write_text_file_atomic(out + "/report.html",
                           bench_report_html(summary, [&](int index, const std::string& planner) {
                             const std::string f = viewer_file(index, planner);
                             return std::filesystem::exists(out + "/" + f) ? f : std::string();
                           }));
    print_table(summary, std::cout);
    std::cout << "wrote " << out << "/summary.json, runs.csv, benchmark.log, report.html\n";
  });
}

}  // namespace ctap::cli
