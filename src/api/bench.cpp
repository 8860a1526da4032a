#include "ctap/api/bench.hpp"

#include "ctap/api/dynamic_suite.hpp"

#include "ctap/model/quantile.hpp"
#include "ctap/model/random.hpp"
#include "ctap/model/stopwatch.hpp"
#include "ctap/sampling/forest.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <thread>

namespace ctap {

using nlohmann::json;

std::optional<int> clutter_boxes(const std::string& suite) {
  const std::string kind = "clutter";
  if (suite.size() <= kind.size() || suite.size() > kind.size() + 4 || suite.rfind(kind, 0) != 0)
    return std::nullopt;
  for (size_t i = kind.size(); i < suite.size(); ++i)
    if (!std::isdigit(static_cast<unsigned char>(suite[i]))) return std::nullopt;
  return std::stoi(suite.substr(kind.size()));
}

Suite bench_suite(const BenchSpec& spec) {
  if (spec.scenarios) return *spec.scenarios;
  if (spec.suite == "paper" || spec.suite == "failure" || spec.suite == "noise" ||
      spec.suite == "uncertainty") {
    Suite s = generate_paper_suite(spec.count, spec.options.seed);
    s.name = spec.suite;
    return s;
  }
  if (spec.suite == "dynamic") {
    // the paper suite with each obstacle moving at a seeded constant horizontal velocity
    Suite s = generate_paper_suite(spec.count, spec.options.seed);
    s.name = "dynamic";
    for (size_t i = 0; i < s.scenarios.size(); ++i) {
      Rng rng(Rng::derive(spec.options.seed, 5000 + i));
      const double speed = rng.uniform(0.01, 0.05), angle = rng.uniform(0, 2 * M_PI);
      s.scenarios[i].obstacle_velocity = Vec3(speed * std::cos(angle), speed * std::sin(angle), 0);
    }
    return s;
  }
  if (spec.suite == "dynamic-fast")
    return generate_dynamic_fast_suite(spec.count, spec.options.seed).suite;
  if (spec.suite == "realworld") return Suite{"realworld", {realworld_scenario()}, ""};
  if (spec.suite == "validation") return generate_validation_suite(spec.count, spec.options.seed);
  if (spec.suite == "forest")
    return sampling::generate_forest_suite(spec.count, spec.options.seed, "uavs");
  if (spec.suite == "forest-paper")
    return sampling::generate_forest_suite(spec.count, spec.options.seed, "paper");
  if (const std::optional<int> boxes = clutter_boxes(spec.suite))
    return generate_clutter_suite(spec.count, *boxes, spec.options.seed);
  std::error_code ec;
  if (!std::filesystem::exists(spec.suite, ec))
    throw InputError(
        "suite: expected paper, realworld, dynamic, dynamic-fast, failure, noise, uncertainty, "
        "clutterN (N boxes), validation, forest, forest-paper or a suite file, got '" +
        spec.suite + "' (no such file)");
  return load_scenarios(spec.suite);
}

SimOptions bench_sim_options(const BenchSpec& spec, int index, const RobotParams& robot) {
  SimOptions sim = spec.options.sim;
  if (spec.suite == "failure") {
    // one actuator (taking turns over the cases) stops responding 5 s into the run
    sim.failed_actuator = index % robot.n_cables();
    sim.failure_time = 5.0;
  }
  if (spec.suite == "noise") sim.sensor_noise = 0.01;  // [m], on what the agents observe
  if (spec.suite == "uncertainty") {
    // the robot off its model, seeded per case: the payload's mass within +-25 %, each UAV
    // cable's length within +-10 % (the planners and agents are told the nominal values)
    Rng rng(Rng::derive(spec.options.seed, 7000 + index));
    sim.payload_mass_scale = rng.uniform(0.75, 1.25);
    sim.aerial_length_scale.clear();
    for (int i = 0; i < robot.n_aerial(); ++i)
      sim.aerial_length_scale.push_back(rng.uniform(0.9, 1.1));
  }
  return sim;
}

json run_record(int index, const Scenario& s, const PlanResult& r) {
  json j = to_json(r, s, false);
  j.erase("scenario");
  j["scenario"] = s.name;
  j["index"] = index;
  j["path_length_ratio"] =
      r.path_length_lower_bound_m > 0 ? r.path_length_m / r.path_length_lower_bound_m : 1.0;
  // the run's most loaded cable, relative to its rating (what the overload rule looks at)
  double worst = 0.0;
  for (const CableReport& c : r.cables)
    if (c.max_n / c.rating_n > worst) {
      worst = c.max_n / c.rating_n;
      j["max_tension_n"] = c.max_n;
      j["max_tension_cable"] = c.name;
    }
  if (!r.cables.empty()) j["max_tension_ratio"] = worst;
  return j;
}

namespace {

// The settings a journal's runs were made with: every key of the summary but the results.
json journal_spec(const BenchSpec& spec) {
  json s = summarize(spec, json::array(), 0.0);
  for (const char* key : {"runs", "planners", "count", "wall_time_s"}) s.erase(key);
  s["count_generated"] = spec.count;
  s["shard"] = spec.shard;
  s["shards"] = spec.shards;
  return s;
}

std::string journal_file(const BenchJournal& journal, int index, const std::string& planner) {
  return journal.dir + "/case-" + std::to_string(index) + "-" + planner + ".json";
}

// Opens the journal: on resume, the records it holds for `wanted` (index, planner) runs, by
// position; otherwise it is emptied. Settings that differ from the journal's are bad input.
std::vector<json> open_journal(const BenchJournal& journal, const BenchSpec& spec,
                               const std::vector<std::pair<int, std::string>>& wanted) {
  namespace fs = std::filesystem;
  std::vector<json> found(wanted.size());
  if (journal.dir.empty()) return found;
  std::error_code ec;
  fs::create_directories(journal.dir, ec);
  if (ec) throw InputError(journal.dir + ": cannot create the journal folder: " + ec.message());
  const std::string spec_path = journal.dir + "/spec.json";
  const json settings = journal_spec(spec);
  if (journal.resume && fs::exists(spec_path)) {
    const json before = parse_json_text(read_text_file(spec_path), spec_path);
    for (const auto& [key, value] : settings.items())
      if (before.value(key, json()) != value)
        throw InputError(spec_path + ": key '" + key + "': the run to resume had " +
                         before.value(key, json()).dump() + ", this one " + value.dump() +
                         " (same settings expected, or start without --resume)");
    for (size_t k = 0; k < wanted.size(); ++k) {
      const std::string path = journal_file(journal, wanted[k].first, wanted[k].second);
      if (!fs::exists(path)) continue;
      json r = parse_json_text(read_text_file(path), path);
      if (r.value("index", -1) == wanted[k].first && r.value("planner", "") == wanted[k].second)
        found[k] = std::move(r);
    }
    return found;
  }
  for (const auto& entry : fs::directory_iterator(journal.dir, ec))
    if (entry.path().filename().string().rfind("case-", 0) == 0) fs::remove(entry.path(), ec);
  write_text_file_atomic(spec_path, settings.dump(1) + "\n");
  return found;
}

// What a suite of simulated conditions set for a run (null for the others): the failed actuator
// and when, the sensor noise, or the robot's mismatch to its model.
json run_conditions(const BenchSpec& spec, const SimOptions& sim) {
  if (spec.suite == "failure")
    return {{"failed_actuator", sim.failed_actuator}, {"failure_time_s", sim.failure_time}};
  if (spec.suite == "noise") return {{"sensor_noise_m", sim.sensor_noise}};
  if (spec.suite == "uncertainty")
    return {{"payload_mass_scale", sim.payload_mass_scale},
            {"aerial_length_scale", sim.aerial_length_scale}};
  return nullptr;
}

// The settings of one run: planner p on case i (scenario s) of the spec's suite.
PlanOptions run_options(const BenchSpec& spec, const std::string& p, int i, const Scenario& s) {
  PlanOptions opt = spec.options;
  opt.planner = p;
  opt.sim = bench_sim_options(spec, i, s.robot);
  return opt;
}

}  // namespace

void validate(const BenchSpec& spec) {
  if (spec.count < 1 || spec.count > static_cast<int>(kMaxScenarios))
    throw InputError("count: expected 1 to " + std::to_string(kMaxScenarios) + " cases, got " +
                     std::to_string(spec.count));
  if (spec.jobs < 1 || spec.jobs > 256)
    throw InputError("jobs: expected 1 to 256 threads, got " + std::to_string(spec.jobs));
  if (spec.planners.empty()) throw InputError("planners: expected at least one planner");
  for (size_t i = 0; i < spec.planners.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (spec.planners[i] == spec.planners[j])
        throw InputError("planners: '" + spec.planners[i] + "' named twice");
  for (const std::string& p : spec.planners) {
    PlanOptions probe = spec.options;
    probe.planner = p;
    try {
      make_planner(probe);  // rejects unknown names, bad options, missing policies before any work
    } catch (const OptionError& e) {
      if (e.field() == "planner") throw OptionError("planners", e.message());
      throw OptionError("options." + e.field(), e.message());
    }
  }
}

nlohmann::json run_bench(const BenchSpec& spec,
                         const std::function<void(int, int, const std::string&)>& progress,
                         const BenchJournal& journal) {
  validate(spec);
  const auto t0 = std::chrono::steady_clock::now();
  const Suite suite = bench_suite(spec);
  std::vector<int> mine;
  for (int i = 0; i < static_cast<int>(suite.scenarios.size()); ++i)
    if (i % spec.shards == spec.shard - 1) mine.push_back(i);
  const int planners = static_cast<int>(spec.planners.size());
  const int total = static_cast<int>(mine.size()) * planners;
  std::vector<std::pair<int, std::string>> wanted;
  for (int t = 0; t < total; ++t)
    wanted.emplace_back(mine[t / planners], spec.planners[t % planners]);
  std::vector<json> records = open_journal(journal, spec, wanted);
  std::vector<int> todo;
  for (int t = 0; t < total; ++t)
    if (records[t].is_null()) todo.push_back(t);
  std::atomic<int> next{0};
  std::mutex report;
  int done = total - static_cast<int>(todo.size());
  if (progress && done > 0)
    progress(done, total, "resumed: " + std::to_string(done) + " done before");
  std::exception_ptr failure;
  const int to_run = static_cast<int>(todo.size());
  if (progress && spec.warmup && to_run > 0)
    progress(done, total, "warming up: the first case once per planner, untimed");
  auto work = [&] {
    if (spec.warmup && to_run > 0) {
      const int i = mine[todo[0] / planners];
      warm_up(suite.scenarios[i], run_options(spec, spec.planners.front(), i, suite.scenarios[i]),
              spec.planners);
    }
    for (int n = next++; n < to_run && !stop_requested(); n = next++) {
      const int t = todo[n];
      const int i = mine[t / planners];
      const std::string& p = spec.planners[t % planners];
      const Scenario& s = suite.scenarios[i];
      try {
        const PlanOptions options = run_options(spec, p, i, s);
        const PlanResult r = solve(s, options);
        records[t] = run_record(i, s, r);
        if (const json c = run_conditions(spec, options.sim); !c.is_null())
          records[t]["conditions"] = c;
        if (spec.on_result) spec.on_result(i, s, r);
        if (!journal.dir.empty())
          write_text_file_atomic(journal_file(journal, i, p), records[t].dump() + "\n");
        const std::lock_guard<std::mutex> lock(report);
        if (progress) progress(++done, total, s.name + " " + p + (r.success ? " ok" : " FAILED"));
      } catch (...) {
        const std::lock_guard<std::mutex> lock(report);
        if (!failure) failure = std::current_exception();
        next = to_run;  // the others stop after their current run
      }
    }
  };
  std::vector<std::thread> pool;
  for (int k = 1; k < std::min(spec.jobs, to_run); ++k) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  if (stop_requested()) throw Interrupted("bench: stopped before its runs were done");
  json runs = json::array();
  for (json& r : records) runs.push_back(std::move(r));
  const double wall = seconds_since(t0);
  json summary = summarize(spec, std::move(runs), wall);
  if (!suite.note.empty()) summary["suite_note"] = suite.note;
  return summary;
}

namespace {

double mean(const std::vector<double>& v) {
  if (v.empty()) return std::nan("");
  double s = 0;
  for (double x : v) s += x;
  return s / v.size();
}

json number_or_null(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

// (new statuses go last: benchmark.log's enum values are their positions)
const char* kStatuses[] = {"reached",    "collision",        "timeout",
                           "infeasible", "solver_failed",    "overload",
                           "time_limit", "infeasible_start", "infeasible_target"};
constexpr int kStatusCount = sizeof(kStatuses) / sizeof(kStatuses[0]);

}  // namespace

json summarize(const BenchSpec& spec, json runs, double wall_time_s) {
  std::map<std::string, int> planner_order;
  for (size_t p = 0; p < spec.planners.size(); ++p) planner_order[spec.planners[p]] = p;
  std::sort(runs.begin(), runs.end(), [&](const json& a, const json& b) {
    const int ia = a["index"], ib = b["index"];
    if (ia != ib) return ia < ib;
    return planner_order[a["planner"]] < planner_order[b["planner"]];
  });
  json s;
  s["suite"] = spec.suite;
  s["seed"] = spec.options.seed;
  // every option by key; the earlier flat keys too (time limits in seconds)
  const json options = options_json(spec.options);
  s["options"] = options;
  for (const char* key :
       {"ipopt", "marl_inflation", "marl_inflation_top", "hybrid_start", "hybrid_handover",
        "marl_route", "certificate_screening", "linear_solver"})
    s[key] = options.at(key);
  s["time_limit_s"] = spec.options.time_limit_s;
  s["ompl_time_s"] = spec.options.sampler.time_limit;
  s["warmup"] = spec.warmup;
  std::set<int> cases;
  for (const json& r : runs) cases.insert(r["index"].get<int>());
  s["count"] = cases.size();
  s["planner_order"] = spec.planners;
  s["wall_time_s"] = wall_time_s;
  s["planners"] = json::object();
  for (const std::string& p : spec.planners) {
    std::vector<double> time, solver_time, length, ratio, iters, full_iters, dec_mean, dec_max,
        track_rms, track_max, resolve_time, stale;
    int resolves = 0, late = 0, kept = 0;
    int n = 0, ok = 0, overloads = 0;
    json worst_tension;
    json failures = json::object();
    for (const char* st : kStatuses)
      if (std::string(st) != "reached") failures[st] = 0;
    for (const json& r : runs) {
      if (r["planner"] != p) continue;
      ++n;
      time.push_back(r["planning_time_s"]);
      if (r.contains("solver") && r["solver"]["iterations"].get<int>() >= 0) {
        const int all = r["solver"]["iterations"];
        iters.push_back(all);
        full_iters.push_back(all - r["solver"].value("coarse_iterations", 0));
      }
      if (r.contains("solver") && r["solver"].contains("time_s"))
        solver_time.push_back(r["solver"]["time_s"]);
      if (r.contains("decision_time_s")) {
        dec_mean.push_back(r["decision_time_s"]["mean"]);
        dec_max.push_back(r["decision_time_s"]["max"]);
      }
      if (r.contains("replanning")) {
        const json& rp = r["replanning"];
        for (const json& c : rp["each_compute_s"]) resolve_time.push_back(c);
        stale.push_back(rp["stale_time_s"]);
        resolves += rp["resolves"].get<int>();
        late += rp["late"].get<int>();
        kept += rp["kept_previous"].get<int>();
      }
      if (r.contains("tracking") && r.contains("solver")) {
        track_rms.push_back(r["tracking"]["platform_rms_m"]);
        track_max.push_back(r["tracking"]["platform_max_m"]);
      }
      overloads += r["status"] == "overload";
      if (r.contains("max_tension_ratio") &&
          (worst_tension.is_null() || r["max_tension_ratio"] > worst_tension["ratio"]))
        worst_tension = {{"ratio", r["max_tension_ratio"]},
                         {"tension_n", r["max_tension_n"]},
                         {"cable", r["max_tension_cable"]},
                         {"scenario", r["scenario"]}};
      if (r["success"].get<bool>()) {
        ++ok;
        length.push_back(r["path_length_m"]);
        ratio.push_back(r["path_length_ratio"]);
      } else {
        failures[r["status"].get<std::string>()] =
            failures[r["status"].get<std::string>()].get<int>() + 1;
      }
    }
    json e;
    e["runs"] = n;
    e["successes"] = ok;
    e["success_rate"] = n ? static_cast<double>(ok) / n : 0.0;
    e["planning_time_s"] = {{"median", number_or_null(quantile(time, 0.5))},
                            {"mean", number_or_null(mean(time))},
                            {"p95", number_or_null(quantile(time, 0.95))},
                            {"max", number_or_null(quantile(time, 1.0))}};
    if (!solver_time.empty())  // of the planning time, inside the NLP solver
      e["solver_time_s"] = {{"median", quantile(solver_time, 0.5)}, {"mean", mean(solver_time)}};
    if (!dec_mean.empty())
      e["decision_time_s"] = {{"median", number_or_null(quantile(dec_mean, 0.5))},
                              {"max", number_or_null(quantile(dec_max, 1.0))}};
    e["path_length_m"] = {{"median", number_or_null(quantile(length, 0.5))},
                          {"mean", number_or_null(mean(length))}};
    e["path_length_ratio"] = {{"median", number_or_null(quantile(ratio, 0.5))},
                              {"mean", number_or_null(mean(ratio))}};
    if (!iters.empty())
      e["iterations"] = {{"median", quantile(iters, 0.5)},
                         {"mean", mean(iters)},
                         {"full_knots_median", quantile(full_iters, 0.5)}};
    if (!track_rms.empty())  // offline planners: executed against commanded platform position
      e["tracking_platform_m"] = {{"rms_median", quantile(track_rms, 0.5)},
                                  {"max", quantile(track_max, 1.0)}};
    if (!stale.empty())  // online re-solves, pooled over the runs
      e["replanning"] = {{"resolves", resolves},
                         {"late", late},
                         {"kept_previous", kept},
                         {"compute_s",
                          {{"median", number_or_null(quantile(resolve_time, 0.5))},
                           {"p95", number_or_null(quantile(resolve_time, 0.95))},
                           {"max", number_or_null(quantile(resolve_time, 1.0))}}},
                         {"stale_time_s", {{"median", quantile(stale, 0.5)}}}};
    e["failures"] = failures;
    e["overloads"] = overloads;
    if (!worst_tension.is_null()) e["worst_tension"] = worst_tension;
    s["planners"][p] = e;
  }
  s["runs"] = std::move(runs);
  return s;
}

namespace {

std::string csv_field(const json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) {
    std::string s = v.get<std::string>();
    if (s.find_first_of(",\"\n") != std::string::npos) {
      std::string q = "\"";
      for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
      return q + "\"";
    }
    return s;
  }
  return v.dump();
}

std::string hostname() {
  char buf[256] = "";
  gethostname(buf, sizeof(buf) - 1);
  return buf;
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}

void write_ompl_log(const std::string& path, const json& s) {
  std::ofstream f(path);
  const std::time_t now = std::time(nullptr);
  char date[64];
  std::strftime(date, sizeof(date), "%Y-%m-%d %H:%M:%S", std::localtime(&now));
  f << "ctap version 0.1.0\n";
  f << "Experiment ctap-" << s["suite"].get<std::string>() << "\n";
  f << "0 experiment properties\n";
  f << "Running on " << hostname() << "\n";
  f << "Starting at " << date << "\n";
  f << "<<<|\nsuite " << s["suite"].get<std::string>() << ", " << s["count"] << " cases, seed "
    << s["seed"] << "; every run executed and judged in the MuJoCo simulation\n|>>>\n";
  f << "<<<|\n" << cpu_model() << "\n|>>>\n";
  f << s["seed"] << " is the random seed\n";
  f << s.value("time_limit_s", 0.0) << " seconds per run\n";
  f << 0 << " MB per run\n";
  f << s["count"] << " runs per planner\n";
  f << s["wall_time_s"].get<double>() << " seconds spent to collect the data\n";
  f << "1 enum types\nstatus";
  for (const char* st : kStatuses) f << "|" << st;
  f << "\n";
  f << s["planner_order"].size() << " planners\n";
  const std::vector<std::pair<std::string, std::string>> props{{"scenario", "VARCHAR(64)"},
                                                               {"solved", "BOOLEAN"},
                                                               {"status", "ENUM"},
                                                               {"time", "REAL"},
                                                               {"path length", "REAL"},
                                                               {"path length ratio", "REAL"},
                                                               {"planned path length", "REAL"},
                                                               {"final error", "REAL"},
                                                               {"min clearance", "REAL"},
                                                               {"iterations", "INTEGER"},
                                                               {"decision time mean", "REAL"},
                                                               {"decision time max", "REAL"},
                                                               {"overload", "BOOLEAN"},
                                                               {"max tension ratio", "REAL"}};
  for (const auto& p : s["planner_order"]) {
    const std::string name = p.get<std::string>();
    f << "ctap_" << name << "\n0 common properties\n"
      << props.size() << " properties for each run\n";
    for (const auto& [n, t] : props) f << n << " " << t << "\n";
    std::vector<const json*> runs;
    for (const json& r : s["runs"])
      if (r["planner"] == name) runs.push_back(&r);
    f << runs.size() << " runs\n";
    for (const json* r : runs) {
      int status = 0;
      for (int k = 0; k < kStatusCount; ++k)
        if ((*r)["status"] == kStatuses[k]) status = k;
      const bool dec = r->contains("decision_time_s");
      f << (*r)["scenario"].get<std::string>() << "; " << ((*r)["success"].get<bool>() ? 1 : 0)
        << "; " << status << "; " << (*r)["planning_time_s"] << "; " << (*r)["path_length_m"]
        << "; " << (*r)["path_length_ratio"] << "; " << (*r)["planned_path_length_m"] << "; "
        << (*r)["final_error_m"] << "; "
        << ((*r)["min_clearance_m"].is_null() ? "inf" : (*r)["min_clearance_m"].dump()) << "; "
        << (r->contains("solver") ? (*r)["solver"]["iterations"].get<int>() : -1) << "; "
        << (dec ? (*r)["decision_time_s"]["mean"].dump() : "nan") << "; "
        << (dec ? (*r)["decision_time_s"]["max"].dump() : "nan") << "; "
        << ((*r)["status"] == "overload" ? 1 : 0) << "; "
        << (r->contains("max_tension_ratio") ? (*r)["max_tension_ratio"].dump() : "nan") << "; \n";
    }
    f << ".\n";
  }
}

}  // namespace

void write_bench_outputs(const std::string& dir, const json& s) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(dir + ": cannot create the output folder: " + ec.message());
  write_text_file_atomic(dir + "/summary.json", s.dump(1) + "\n");
  {
    std::ofstream f(dir + "/runs.csv");
    const std::vector<std::string> cols{"index",
                                        "scenario",
                                        "planner",
                                        "success",
                                        "status",
                                        "planning_time_s",
                                        "path_length_m",
                                        "planned_path_length_m",
                                        "path_length_lower_bound_m",
                                        "path_length_ratio",
                                        "final_error_m",
                                        "min_clearance_m",
                                        "min_clearance_body",
                                        "reach_time_s",
                                        "max_tension_ratio",
                                        "max_tension_n",
                                        "max_tension_cable",
                                        "initial_guess"};
    for (size_t c = 0; c < cols.size(); ++c) f << (c ? "," : "") << cols[c];
    // columns are only ever added at the end
    f << ",iterations,solver_status,decision_time_mean_s,decision_time_max_s,note,solver_time_s"
      << ",resolves,resolve_median_s,resolve_p95_s,resolve_max_s,stale_time_s,coarse_iterations\n";
    for (const json& r : s["runs"]) {
      for (size_t c = 0; c < cols.size(); ++c)
        f << (c ? "," : "") << (r.contains(cols[c]) ? csv_field(r[cols[c]]) : "");
      const bool solver = r.contains("solver"), dec = r.contains("decision_time_s");
      f << "," << (solver ? csv_field(r["solver"]["iterations"]) : "") << ","
        << (solver ? csv_field(r["solver"]["status"]) : "") << ","
        << (dec ? csv_field(r["decision_time_s"]["mean"]) : "") << ","
        << (dec ? csv_field(r["decision_time_s"]["max"]) : "") << ","
        << (r.contains("note") ? csv_field(r["note"]) : "") << ","
        << (solver && r["solver"].contains("time_s") ? csv_field(r["solver"]["time_s"]) : "");
      if (r.contains("replanning")) {
        const json& rp = r["replanning"];
        f << "," << csv_field(rp["resolves"]) << "," << csv_field(rp["compute_s"]["median"]) << ","
          << csv_field(rp["compute_s"]["p95"]) << "," << csv_field(rp["compute_s"]["max"]) << ","
          << csv_field(rp["stale_time_s"]);
      } else {
        f << ",,,,,";
      }
      f << ","
        << (solver && r["solver"].contains("coarse_iterations")
                ? csv_field(r["solver"]["coarse_iterations"])
                : "");
      f << "\n";
    }
  }
  write_ompl_log(dir + "/benchmark.log", s);
}

json merge_summaries(const std::vector<json>& shards) {
  if (shards.empty()) throw InputError("bench merge: no shard summaries given");
  BenchSpec spec;
  const json& first = shards.front();  // (at(): a key missing from a file is an exception)
  spec.suite = first.at("suite");
  spec.options.seed = first.at("seed");
  spec.planners = first.at("planner_order").get<std::vector<std::string>>();
  PlanOptions& o = spec.options;
  if (first.contains("options")) {
    apply_options_json(o, first.at("options"));
  } else {  // shards written before "options" existed
    const json ipopt = first.value("ipopt", json::object());  // kept alive for the loop
    for (const auto& [k, v] : ipopt.items())
      o.optimizer.ipopt.emplace_back(k, v.get<std::string>());
    o.learned.inflation = first.value("marl_inflation", 0.0);
    o.learned.inflation_top = first.value("marl_inflation_top", o.learned.inflation);
    // (each default below: how shards ran before their key existed)
    o.hybrid.start = first.value("hybrid_start", std::string("primal"));
    o.hybrid.handover = first.value("hybrid_handover", -1.0);
    o.marl.route = first.value("marl_route", std::string("none"));
    o.optimizer.certificate_screening = first.value("certificate_screening", 0.0);
    o.optimizer.linear_solver = first.value("linear_solver", std::string("mumps"));
    o.time_limit_s = first.value("time_limit_s", 0.0);
    o.sampler.time_limit = first.value("ompl_time_s", sampling::SamplerOptions().time_limit);
  }
  // shards written before the key existed timed their first runs cold
  spec.warmup = first.value("warmup", false);
  json runs = json::array();
  double wall = 0;
  for (const json& s : shards) {
    if (s.at("suite") != first.at("suite") || s.at("seed") != first.at("seed") ||
        s.at("planner_order") != first.at("planner_order"))
      throw InputError("bench merge: shards come from different suites, seeds or planner lists");
    for (const char* key : {"ipopt", "marl_inflation", "marl_inflation_top", "hybrid_start",
                            "hybrid_handover", "marl_route", "certificate_screening",
                            "linear_solver", "time_limit_s", "ompl_time_s", "warmup", "options"})
      if (s.value(key, json()) != shards.front().value(key, json()))
        throw InputError(std::string("bench merge: shards were run with different '") + key +
                         "' settings");
    for (const json& r : s.at("runs")) runs.push_back(r);
    wall = std::max(wall, s.at("wall_time_s").get<double>());
  }
  return summarize(spec, std::move(runs), wall);
}

}  // namespace ctap
