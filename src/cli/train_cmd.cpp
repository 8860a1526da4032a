// ctap train: training the decentralized planner (MATD3 or MAPPO) for a team, installing and
// validating the policy.
#include <dlfcn.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "cli/commands.hpp"
#include "cli/progress.hpp"
#include "ctap/api/api.hpp"
#include "ctap/api/bench.hpp"
#include "ctap/model/scenario.hpp"
#include "ctap/rl/policy.hpp"
#include "ctap/rl/train_module.hpp"
#include "ctap/rl/trainer.hpp"

namespace ctap::cli {

namespace {

// The trainer (libtorch) is loaded only now: CTAP_TRAIN_MODULE, or libctap_train.so beside the
// executable (the build folder), or in the library folder of an installed tree.
CtapTrainEntry load_trainer() {
  std::vector<std::string> tried;
  if (const char* env = std::getenv("CTAP_TRAIN_MODULE")) {
    tried.push_back(env);
  } else {
    std::error_code ec;
    const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec).parent_path();
    tried.push_back((exe / "libctap_train.so").string());
    tried.push_back((exe.parent_path() / "lib" / "ctap" / "libctap_train.so").string());
  }
  std::string errors;
  for (const std::string& path : tried) {
    if (!std::filesystem::exists(path)) {
      errors += "\n  " + path + ": no such file";
      continue;
    }
    if (void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL)) {
      if (void* entry = dlsym(handle, kTrainModuleEntry))
        return reinterpret_cast<CtapTrainEntry>(entry);
      errors += "\n  " + path + ": no " + kTrainModuleEntry;
    } else {
      errors += "\n  " + path + ": " + dlerror();
    }
  }
  throw std::runtime_error("cannot load the trainer module (libtorch):" + errors);
}

// The team of --robot: a robot object, or a scenario (its "robot" key; none: the paper's team).
RobotParams read_team(const std::string& path) {
  const nlohmann::json j = parse_json_text(read_text_file(path), path);
  if (j.is_object() && j.contains("start"))
    return j.contains("robot") ? robot_from_json(j.at("robot"), path) : RobotParams{};
  return robot_from_json(j, path, "");
}

// "4uav-0.5m", "3uav-1m-3winch": a policy file's name for its team (plus the robot's hash, so
// that teams differing in other values do not overwrite each other)
std::string team_file_name(const RobotParams& robot) {
  double lo = 1e9, hi = 0;
  for (double l : robot.aerial_cable_lengths) lo = std::min(lo, l), hi = std::max(hi, l);
  char name[96];
  std::snprintf(name, sizeof(name), "%duav-%gm%s", robot.n_aerial(), robot.n_aerial() ? lo : 0.0,
                hi - lo > 1e-9 ? "-mixed" : "");
  std::string s = name;
  if (robot.n_ground() > 0) s += "-" + std::to_string(robot.n_ground()) + "winch";
  const std::uint64_t h = rl::policy_checksum(to_json(robot).dump());  // (FNV-1a of any bytes)
  char hash[20];
  std::snprintf(hash, sizeof(hash), "-%08llx", static_cast<unsigned long long>(h & 0xffffffffu));
  return s + hash + ".ctp";
}

// The trained policy judged in MuJoCo on `count` of the team's validation scenes (seed 1: not
// the trainer's, seed 2, on which it kept its best actors), beside the guide alone; a table on
// stdout and in DIR/validation.md, the runs in DIR/validation/.
void judge_on_validation_scenes(const std::string& dir, const RobotParams& robot, int count) {
  BenchSpec spec;
  spec.scenarios = generate_validation_suite(count, 1, robot);
  spec.suite = "validation (this team, seed 1)";
  spec.planners = {"marl"};
  spec.warmup = false;  // (timings are not what is judged here)
  struct Row {
    std::string what, policy, route;
  };
  const std::vector<Row> rows = {
      {"marl, this policy, following its platform route", dir + "/policy.ctp", "ompl"},
      {"marl, this policy, heading for the target", dir + "/policy.ctp", "none"},
      {"marl, the guide alone, following its platform route", "guide", "ompl"},
      {"marl, the guide alone, heading for the target", "guide", "none"}};
  std::string table = "| planner | success | overloads | failures |\n|---|---|---|---|\n";
  Progress progress("validation", static_cast<int>(rows.size()) * count);
  int base = 0;
  for (const Row& row : rows) {
    spec.options.learned.policy = row.policy;
    spec.options.marl.route = row.route;
    const nlohmann::json summary = run_bench(
        spec, [&](int d, int, const std::string& what) { progress.update(base + d, what); });
    base += count;
    write_bench_outputs(
        dir + "/validation/" + (row.policy == "guide" ? "guide-" : "policy-") + row.route, summary);
    const nlohmann::json& m = summary["planners"]["marl"];
    std::string failures;
    for (const auto& [kind, n] : m["failures"].items())
      if (n.get<int>() > 0) failures += kind + " " + std::to_string(n.get<int>()) + ", ";
    if (!failures.empty()) failures.resize(failures.size() - 2);
    table += "| " + row.what + " | " + std::to_string(m["successes"].get<int>()) + "/" +
             std::to_string(m["runs"].get<int>()) + " | " +
             std::to_string(m["overloads"].get<int>()) + " | " +
             (failures.empty() ? "-" : failures) + " |\n";
  }
  const std::string text = "# " + dir + "/policy.ctp on " + std::to_string(count) +
                           " validation scenes of its team (seed 1), judged in MuJoCo\n\n" + table;
  write_text_file_atomic(dir + "/validation.md", text);
  std::cout << text;
}

}  // namespace

void add_train(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "train",
      "Train the decentralized planner (MATD3 or MAPPO) for a team; progress on stderr, "
      "checkpoints, logs, reward plots and policy.ctp in the output folder, the policy installed "
      "where the learned planners find it, its validation scores");
  struct Args {
    std::string config, robot, algorithm, out = "train-out", resume;
    long steps = -1;
    int validate = 100;
    bool no_install = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("--robot", a->robot,
                  "The team to train for: a robot object or a scenario file (its \"robot\"); "
                  "default: the configuration's, else the paper's two UAVs and two winches");
  cmd->add_option("--config", a->config,
                  "Training configuration (JSON; default: the recipe of the shipped policies)");
  cmd->add_option("--algorithm", a->algorithm, "matd3 or mappo (default: the configuration's)")
      ->check(CLI::IsMember({"matd3", "mappo"}));
  cmd->add_option("--out", a->out, "Output folder (default train-out)");
  cmd->add_option("--resume", a->resume,
                  "Continue the run in this folder from its checkpoint (its config.json unless "
                  "--config is given)");
  cmd->add_option("--steps", a->steps, "Override total_steps");
  cmd->add_option("--validate", a->validate,
                  "Judge the policy on this many of the team's validation scenes (seed 1) "
                  "afterwards, beside its guide alone (default 100; 0: not)")
      ->check(CLI::Range(0, 10000));
  cmd->add_flag("--no-install", a->no_install,
                "Do not install the policy where the learned planners look for policies");
  cmd->callback([a] {
    std::string dir = a->resume.empty() ? a->out : a->resume;
    std::string cfg_path = a->config;
    if (cfg_path.empty() && !a->resume.empty()) cfg_path = a->resume + "/config.json";
    rl::TrainConfig config =
        cfg_path.empty() ? rl::TrainConfig::recipe(RobotParams{})
                         : rl::TrainConfig::from_json(
                               parse_json_text(read_text_file(cfg_path), cfg_path), cfg_path);
    if (!a->robot.empty()) config.robot = read_team(a->robot);
    if (!a->algorithm.empty()) config.algorithm = a->algorithm;
    if (a->steps > 0) config.total_steps = a->steps;
    std::cerr << "ctap train: " << config.algorithm << ", " << config.total_steps << " steps into "
              << dir << (a->resume.empty() ? "" : " (resuming)") << "\n";
    const bool tty = isatty(2);
    const CtapTrainEntry train = load_trainer();
    const rl::TrainProgressFn progress = [tty](const rl::TrainProgress& p) {
      const int width = 24;
      const int filled = static_cast<int>(width * p.step / std::max(1L, p.total));
      std::fprintf(stderr,
                   "%s[%s%s] %ld/%ld  phase %d scale %.2f  ep %ld  success %.2f collide %.2f  "
                   "eval %.2f  return",
                   tty ? "\r" : "", std::string(filled, '#').c_str(),
                   std::string(width - filled, '.').c_str(), p.step, p.total, p.phase,
                   p.obstacle_scale, p.episodes, p.success_rate, p.collision_rate, p.eval_success);
      for (double r : p.mean_return) std::fprintf(stderr, " %.1f", r);
      const double eta = p.steps_per_s > 0 ? (p.total - p.step) / p.steps_per_s : 0;
      std::fprintf(stderr, "  %.0f steps/s  %.0fs, eta %.0fs%s", p.steps_per_s, p.wall_s, eta,
                   tty ? "   " : "\n");
      std::fflush(stderr);
    };
    train(&config, dir.c_str(), !a->resume.empty(), &progress);
    if (tty) std::fputc('\n', stderr);
    std::cout << "trained: " << dir << "/policy.ctp (log " << dir << "/train_log.csv, plot " << dir
              << "/rewards.svg)\n";
    if (!a->no_install) {
      const std::filesystem::path target =
          std::filesystem::path(user_policy_dir()) / team_file_name(config.robot);
      std::filesystem::create_directories(target.parent_path());
      const bool replaced = std::filesystem::exists(target);
      std::filesystem::copy_file(dir + "/policy.ctp", target,
                                 std::filesystem::copy_options::overwrite_existing);
      std::cout << "installed: " << target.string() << (replaced ? " (replaced)" : "")
                << "; marl, hybrid and replan take it for this team\n";
    }
    if (a->validate > 0) judge_on_validation_scenes(dir, config.robot, a->validate);
  });
}

}  // namespace ctap::cli
