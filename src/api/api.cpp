#include "api/api.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "model/stopwatch.hpp"
#include "planners/auto.hpp"
#include "planners/by_team.hpp"
#include "planners/detail/hybrid_start.hpp"
#include "planners/hybrid.hpp"
#include "planners/marl.hpp"
#include "planners/ompl.hpp"
#include "planners/opt.hpp"
#include "planners/opt_ompl.hpp"
#include "planners/opt_route.hpp"
#include "planners/replan.hpp"
#include "rl/rollout.hpp"
#include "sampling/route.hpp"

namespace ctap {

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
  if (options.planner == "replan") {
    // the learned rollout is its second warm start, when a policy is at hand
    ReplanOptions ro;
    ro.obstacle_inflation = options.marl_inflation;
    ro.obstacle_inflation_top = options.marl_inflation_top;
    ro.time_limit_s = limit;
    return std::make_unique<ReplanningPlanner>(options.optimizer, std::move(policy), ro);
  }
  if (options.planner == "marl") {
    MarlOptions mo;
    mo.obstacle_inflation = options.marl_inflation;
    mo.obstacle_inflation_top = options.marl_inflation_top;
    mo.wall_time_limit_s = limit;
    const std::vector<std::string> routes = marl_route_names();
    if (std::find(routes.begin(), routes.end(), options.marl_route) == routes.end())
      throw InputError("--marl-route: expected ompl or none, got '" + options.marl_route + "'");
    if (options.marl_route == "ompl")
      mo.route = [sampler](const Scenario& s, const Deadline& deadline, double& seconds) {
        sampling::SamplerOptions o = sampler;
        o.deadline = deadline;
        return sampling::platform_route(s, o, &seconds);
      };
    return std::make_unique<MarlPlanner>(std::move(*policy), mo);
  }
  const std::vector<std::string> starts = hybrid_start_names();
  if (std::find(starts.begin(), starts.end(), options.hybrid_start) == starts.end())
    throw InputError("--hybrid-start: expected primal, estimated or resolved, got '" +
                     options.hybrid_start + "'");
  optim::OptimizerOptions warm = options.optimizer;
  if (options.hybrid_start == "resolved") {
    warm = hybrid_resolved_options(options.optimizer);
  } else if (options.hybrid_start == "estimated") {
    warm.estimate_multipliers = true;
    warm.estimated_mu = kHybridEstimatedMu;
  }
  return std::make_unique<HybridPlanner>(std::move(*policy), options.marl_inflation,
                                         options.marl_inflation_top, options.hybrid_handover, warm,
                                         options.optimizer, sampler, limit);
}

}  // namespace

std::string default_policy_path() {
  if (const char* env = std::getenv("CTAP_POLICY")) return env;
  return (data_dir() / "policy" / "policy.ctp").string();
}

std::vector<std::string> shipped_policy_paths() {
  if (const char* env = std::getenv("CTAP_POLICY")) return {env};
  std::vector<std::string> paths;
  for (const char* team : {"policy", "policy-3uav"}) {
    const std::filesystem::path p = data_dir() / team / "policy.ctp";
    std::error_code ec;
    if (std::filesystem::exists(p, ec)) paths.push_back(p.string());
  }
  return paths;
}

std::vector<std::string> planner_names() {
  return {"auto", "opt", "opt-route", "opt-ompl", "ompl", "marl", "hybrid", "replan"};
}

std::unique_ptr<Planner> make_planner(const PlanOptions& options) {
  if (!(options.optimizer.certificate_screening >= 0.0))  // NaN too
    throw InputError("--certificate-screening: expected a distance >= 0 m (0: every body), got " +
                     std::to_string(options.optimizer.certificate_screening));
  sampling::SamplerOptions sampler = options.sampler;
  sampler.seed = options.seed;
  const double limit = options.time_limit_s;
  if (!(limit >= 0.0))  // NaN too
    throw InputError("--time-limit: expected seconds >= 0 (0: none), got " + std::to_string(limit));
  if (!(options.sampler.time_limit > 0.0 && std::isfinite(options.sampler.time_limit)))
    throw InputError("ompl_time: expected seconds > 0 for the sampling planner's budget");
  if (options.planner == "auto")
    return std::make_unique<AutoPlanner>(options.optimizer, sampling::CorridorOptions{}, sampler,
                                         limit);
  if (options.planner == "opt")
    return std::make_unique<OptimizationPlanner>(options.optimizer, nullptr, "opt", limit);
  if (options.planner == "opt-route")
    return std::make_unique<RoutePlanner>(options.optimizer, sampling::CorridorOptions{}, limit);
  if (options.planner == "opt-ompl")
    return std::make_unique<OptOmplPlanner>(options.optimizer, sampler, limit);
  if (options.planner == "ompl") return std::make_unique<SamplingPlanner>(sampler, limit);
  if (options.planner == "marl" || options.planner == "hybrid" || options.planner == "replan") {
    for (const auto& [flag, m] : {std::pair{"--marl-inflation", options.marl_inflation},
                                  std::pair{"--marl-inflation-top", options.marl_inflation_top}})
      if (!(m >= 0.0 && m < 1.0))
        throw InputError(std::string(flag) + ": expected a margin in [0, 1) m, got " +
                         std::to_string(m));
    const std::vector<std::string> shipped = shipped_policy_paths();
    if (!options.policy.empty() || shipped.size() < 2) {
      const std::string path = !options.policy.empty() ? options.policy
                               : shipped.empty()       ? default_policy_path()
                                                       : shipped.front();
      const bool have_policy = !options.policy.empty() || std::ifstream(path).good();
      if (options.planner != "replan" && !have_policy)
        throw InputError(path +
                         ": no trained policy here; train one with `ctap train` or give "
                         "--policy FILE");
      return learned_planner(options,
                             have_policy ? std::optional(rl::load_policy(path)) : std::nullopt);
    }
    auto by_team = std::make_unique<ByTeamPlanner>();
    for (const std::string& path : shipped) {
      rl::Policy policy = rl::load_policy(path);
      std::unique_ptr<Planner> planner = learned_planner(options, policy);
      by_team->add(std::move(policy), std::move(planner));
    }
    return by_team;
  }
  std::string names;
  for (const auto& n : planner_names()) names += (names.empty() ? "" : ", ") + n;
  throw InputError("--planner: expected one of " + names + ", got '" + options.planner + "'");
}

PlanResult solve(const Scenario& scenario, const PlanOptions& options) {
  SimOptions sim = options.sim;
  sim.seed = options.seed;
  return make_planner(options)->solve(scenario, sim);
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
