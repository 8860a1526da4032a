#include "ctap/api/api.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "ctap/model/stopwatch.hpp"
#include "ctap/planners/auto.hpp"
#include "ctap/planners/by_team.hpp"
#include "ctap/planners/hybrid.hpp"
#include "ctap/planners/marl.hpp"
#include "ctap/planners/ompl.hpp"
#include "ctap/planners/opt.hpp"
#include "ctap/planners/opt_ompl.hpp"
#include "ctap/planners/opt_route.hpp"
#include "ctap/planners/replan.hpp"
#include "ctap/rl/guide.hpp"
#include "ctap/rl/rollout.hpp"
#include "ctap/sampling/route.hpp"

namespace ctap {

constexpr double kWarmUpTimeLimit = 1.0;  // [s] per planner (warm_up)

namespace {

// data/: of an install (this library in PREFIX/lib, the data in PREFIX/share/ctap/data) when it
// holds the paper team's policy, else of the source tree
std::filesystem::path data_dir() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&data_dir), &info) && info.dli_fname) {
    const std::filesystem::path installed =
        std::filesystem::path(info.dli_fname).parent_path() / ".." / "share" / "ctap" / "data";
    std::error_code ec;
    if (std::filesystem::exists(installed / "policy" / "policy.ctp", ec))
      return installed.lexically_normal();
  }
  return CTAP_DATA_DIR;
}

// A learned planner (marl, hybrid or replan) over `policy` (replan: none, the optimizer alone).
std::unique_ptr<Planner> learned_planner(const PlanOptions& options,
                                         std::optional<rl::Policy> policy) {
  sampling::SamplerOptions sampler = options.sampler;
  sampler.seed = options.seed;
  const double limit = options.time_limit_s;
  if (options.planner == "replan")  // the learned rollout is its second warm start, if any
    return std::make_unique<ReplanningPlanner>(
        options.optimizer, std::move(policy), options.replan, options.learned, limit, options.seed,
        std::make_unique<AutoPlanner>(options.optimizer, options.route, sampler, limit));
  if (options.planner == "marl" || options.planner == "guide") {
    MarlPlanner::RouteMaker route;
    if (options.marl.route == "ompl")
      route = [sampler](const Scenario& s, const Deadline& deadline, double& seconds) {
        sampling::SamplerOptions o = sampler;
        o.deadline = deadline;
        return sampling::platform_route(s, o, &seconds);
      };
    return std::make_unique<MarlPlanner>(std::move(*policy), options.marl, options.learned, limit,
                                         route, options.seed, options.planner);
  }
  return std::make_unique<HybridPlanner>(std::move(*policy), options.learned, options.hybrid,
                                         options.optimizer, sampler, limit);
}

}  // namespace

std::string default_policy_path() {
  if (const char* env = std::getenv("CTAP_POLICY")) return env;
  return (data_dir() / "policy" / "policy.ctp").string();
}

std::vector<std::string> shipped_policy_paths() {
  std::vector<std::string> paths;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(data_dir(), ec)) {
    const std::string name = entry.path().filename().string();
    const std::filesystem::path p = entry.path() / "policy.ctp";
    if (name.rfind("policy", 0) == 0 && std::filesystem::exists(p, ec)) paths.push_back(p.string());
  }
  // by folder name: data/policy (the paper's team) first
  std::sort(paths.begin(), paths.end(), [](const std::string& a, const std::string& b) {
    return std::filesystem::path(a).parent_path().filename() <
           std::filesystem::path(b).parent_path().filename();
  });
  return paths;
}

std::string user_policy_dir() {
  if (const char* dir = std::getenv("CTAP_POLICY_DIR"); dir && *dir) return dir;
  if (const char* xdg = std::getenv("XDG_DATA_HOME"); xdg && *xdg)
    return (std::filesystem::path(xdg) / "ctap" / "policies").string();
  const char* home = std::getenv("HOME");
  return (std::filesystem::path(home && *home ? home : ".") / ".local" / "share" / "ctap" /
          "policies")
      .string();
}

std::vector<std::string> policy_paths() {
  if (const char* env = std::getenv("CTAP_POLICY")) return {env};
  std::vector<std::string> paths;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(user_policy_dir(), ec))
    if (entry.path().extension() == ".ctp") paths.push_back(entry.path().string());
  std::sort(paths.begin(), paths.end());
  for (std::string& p : shipped_policy_paths()) paths.push_back(std::move(p));
  return paths;
}

std::vector<std::string> planner_names() {
  return {"auto", "opt", "opt-route", "opt-ompl", "ompl", "marl", "guide", "hybrid", "replan"};
}

std::unique_ptr<Planner> make_planner(const PlanOptions& options) {
  options.validate();
  sampling::SamplerOptions sampler = options.sampler;
  sampler.seed = options.seed;
  const double limit = options.time_limit_s;
  if (options.planner == "auto")
    return std::make_unique<AutoPlanner>(options.optimizer, options.route, sampler, limit);
  if (options.planner == "opt")
    return std::make_unique<OptimizationPlanner>(options.optimizer, nullptr, Guess::kStraightLine,
                                                 "opt", limit);
  if (options.planner == "opt-route")
    return std::make_unique<RoutePlanner>(options.optimizer, options.route, limit);
  if (options.planner == "opt-ompl")
    return std::make_unique<OptOmplPlanner>(options.optimizer, sampler, limit);
  if (options.planner == "ompl") return std::make_unique<SamplingPlanner>(sampler, limit);
  if (options.planner == "marl" || options.planner == "guide" || options.planner == "hybrid" ||
      options.planner == "replan") {
    const auto make = [options](rl::Policy policy) {
      return learned_planner(options, std::move(policy));
    };
    if (options.learned.policy == "guide" || options.planner == "guide")
      return std::make_unique<ByTeamPlanner>(
          options.planner, make, [](const RobotParams& robot) { return guide_policy(robot); });
    if (!options.learned.policy.empty()) return make(rl::load_policy(options.learned.policy));
    const std::vector<std::string> paths = policy_paths();
    if (paths.empty()) {
      if (options.planner == "replan") return learned_planner(options, std::nullopt);
      throw InputError(default_policy_path() +
                       ": no trained policy here; train one with `ctap train` or give "
                       "--policy FILE");
    }
    auto by_team = std::make_unique<ByTeamPlanner>(options.planner, make);
    for (const std::string& path : paths) by_team->add(rl::load_policy(path));
    return by_team;
  }
  throw std::logic_error("make_planner: no planner '" + options.planner + "'");  // (validated)
}

namespace {

// The options' simulation, seeded; OptionError for an actuator the team does not have.
SimOptions sim_options(const Scenario& scenario, const PlanOptions& options) {
  SimOptions sim = options.sim;
  sim.seed = options.seed;
  if (sim.failed_actuator >= scenario.robot.n_cables())
    throw OptionError("sim.failed_actuator", "expected -1 (none) or an actuator 0.." +
                                                 std::to_string(scenario.robot.n_cables() - 1) +
                                                 " of this team, got " +
                                                 std::to_string(sim.failed_actuator));
  const size_t uavs = static_cast<size_t>(scenario.robot.n_aerial());
  if (!sim.aerial_length_scale.empty() && sim.aerial_length_scale.size() != uavs)
    throw OptionError("sim.aerial_length_scale",
                      "expected one factor per UAV of this team (" + std::to_string(uavs) +
                          "), got " + std::to_string(sim.aerial_length_scale.size()));
  return sim;
}

}  // namespace

PlanOutcome plan(const Scenario& scenario, const PlanOptions& options) {
  return checked_plan(*make_planner(options), scenario);
}

PlanResult judge(const Scenario& scenario, const PlanOutcome& outcome, const PlanOptions& options) {
  options.validate();
  PlanResult r = judge(scenario, outcome, options.planner, sim_options(scenario, options));
  r.seed = options.seed;
  return r;
}

PlanResult solve(const Scenario& scenario, const PlanOptions& options) {
  std::unique_ptr<Planner> planner = make_planner(options);
  PlanResult r = planner->solve(scenario, sim_options(scenario, options));
  r.seed = options.seed;
  return r;
}

void warm_up(const Scenario& scenario, PlanOptions options,
             const std::vector<std::string>& planners) {
  options.time_limit_s = options.time_limit_s > 0.0
                             ? std::min(options.time_limit_s, kWarmUpTimeLimit)
                             : kWarmUpTimeLimit;
  for (const std::string& p : planners) {
    options.planner = p;
    try {
      solve(scenario, options);
    } catch (const std::exception&) {
      // the real run with this planner fails the same way and reports it
    }
  }
}

}  // namespace ctap
