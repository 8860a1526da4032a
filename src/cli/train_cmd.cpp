// ctap train: MATD3 training of the decentralized planner.
#include <dlfcn.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "cli/commands.hpp"
#include "ctap/model/scenario.hpp"
#include "ctap/rl/matd3.hpp"
#include "ctap/rl/train_module.hpp"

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

}  // namespace

void add_train(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "train",
      "Train the decentralized planner (MATD3); progress on stderr, checkpoints, logs, "
      "reward plots and policy.ctp in the output folder");
  struct Args {
    std::string config, out = "train-out", resume;
    long steps = -1;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("--config", a->config, "Training configuration (JSON; default: built-in)");
  cmd->add_option("--out", a->out, "Output folder (default train-out)");
  cmd->add_option("--resume", a->resume,
                  "Continue the run in this folder from its checkpoint (its config.json unless "
                  "--config is given)");
  cmd->add_option("--steps", a->steps, "Override total_steps");
  cmd->callback([a] {
    std::string dir = a->resume.empty() ? a->out : a->resume;
    rl::TrainConfig config;
    std::string cfg_path = a->config;
    if (cfg_path.empty() && !a->resume.empty()) cfg_path = a->resume + "/config.json";
    if (!cfg_path.empty()) {
      config =
          rl::TrainConfig::from_json(parse_json_text(read_text_file(cfg_path), cfg_path), cfg_path);
    }
    if (a->steps > 0) config.total_steps = a->steps;
    std::cerr << "ctap train: " << config.total_steps << " steps into " << dir
              << (a->resume.empty() ? "" : " (resuming)") << "\n";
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
  });
}

}  // namespace ctap::cli
