#include "api/api.hpp"

#include "api/replan.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "model/stopwatch.hpp"
#include "optim/planner.hpp"
#include "planners/auto.hpp"
#include "planners/route.hpp"
#include "rl/marl_planner.hpp"
#include "sampling/planner.hpp"
#include "sampling/route.hpp"

namespace ctap {

namespace {

// The hybrid planner: the learned agents rolled out in the quasi-static model, warm-start the
// optimizer (the rollout resolved, string-pulled first where it detours; or shortcut for the
// other starts). A rollout that does not reach the target is replaced by the sampling planner's
// path; a solve that fails returns the learned rollout, marked unrefined.
class HybridPlanner : public OfflinePlanner {
 public:
  // `warm` starts from the learned guess, `cold` from the sampling seed (the warm-start study:
  // estimated multipliers do not pay from OMPL's paths)
  HybridPlanner(rl::Policy policy, double inflation, double inflation_top, double handover,
                optim::OptimizerOptions warm, optim::OptimizerOptions cold,
                sampling::SamplerOptions sampler, double time_limit_s)
      : policy_(std::move(policy)),
        inflation_(inflation),
        inflation_top_(inflation_top),
        handover_(handover),
        warm_(std::move(warm)),
        cold_(std::move(cold)),
        sampler_(std::move(sampler)),
        time_limit_s_(time_limit_s) {}
  std::string name() const override { return "hybrid"; }
  PlanOutcome plan(const Scenario& scenario) override {
    const Deadline deadline = Deadline::after(time_limit_s_);
    // a policy trained for another team: no rollout, the sampling seed instead
    const std::string other_team = rl::team_mismatch(policy_, scenario.robot);
    const rl::Rollout ro = other_team.empty()
                               ? rl::planning_rollout(policy_, scenario, sampler_.seed, inflation_,
                                                      inflation_top_, deadline, handover_)
                               : rl::Rollout{};
    if (ro.out_of_time) {
      PlanOutcome o;
      o.failure = PlanStatus::kTimeLimit;
      o.plan = ro.trajectory;  // as far as it got
      o.initial_guess = "marl rollout";
      o.note = "the learned rollout stopped at the time limit";
      return o;
    }
    sampling::SamplerOptions sampler = sampler_;
    sampler.deadline = deadline;
    optim::OptimizerOptions warm = warm_, cold = cold_;
    warm.deadline = cold.deadline = deadline;
    std::optional<Trajectory> guess;
    std::string guess_name = "marl rollout", note;
    if (ro.handed_over) {
      std::ostringstream name;
      name << "marl rollout, straight on from " << std::fixed << std::setprecision(1)
           << ro.handover_time_s << " s";
      guess_name = name.str();
    }
    if (ro.reached() && warm.resolve_redundancy) {
      bool pulled = false;
      guess = hybrid_resolved_guess(scenario, ro.trajectory, &pulled);
      if (pulled) guess_name += ", string-pulled";
    } else if (ro.reached()) {
      // the rollout's detours shortcut away (OMPL, planning radii): a start nearer the optimum
      // at Ipopt's defaults (the warm-start study in benchmarks/README.md)
      const sampling::SamplerResult sc = sampling::shortcut_path(scenario, ro.trajectory, sampler);
      if (sc.solved) {
        guess = sc.trajectory;
        guess_name = "marl rollout, shortcut";
      } else {
        guess = ro.trajectory;
      }
    } else {
      note = other_team.empty()
                 ? "learned rollout did not reach the target; fell back to the sampling seed"
                 : "the policy is for another team (" + other_team +
                       "); fell back to the sampling seed";
      const sampling::SamplerResult sr = sampling::sample_path(scenario, sampler);
      guess_name = "ompl";
      if (sr.solved) guess = sr.trajectory;
    }
    const optim::OptimizerResult r =
        optim::optimize_with_restart(scenario, ro.reached() ? warm : cold, guess, guess_name);
    PlanOutcome o = optim::to_outcome(scenario, r);
    if (r.deadline_passed) {
      // the best it has: the learned plan when the rollout reached, else Ipopt's iterate
      if (ro.reached()) o.plan = ro.trajectory;
      note = note.empty() ? "stopped at the time limit" : note + "; stopped at the time limit";
    } else if (!o.ok && ro.reached()) {
      // the agents' own plan, driven to the target: a handed-over rollout's straight tail is
      // the optimizer's to make feasible, so the episode is rolled out again without it
      const rl::Rollout driven = ro.handed_over
                                     ? rl::planning_rollout(policy_, scenario, sampler_.seed,
                                                            inflation_, inflation_top_, deadline)
                                     : ro;
      if (!driven.last.reached) {
        if (!note.empty()) o.note = o.note.empty() ? note : note + "; " + o.note;
        return o;  // the optimizer's failure: the agents alone do not reach
      }
      const std::string why = o.note.empty() ? o.solver_status : o.note;
      o = PlanOutcome{};
      o.ok = true;
      o.plan = driven.trajectory;
      o.iterations = r.iterations;
      o.solver_time_s = r.ipopt_time_s;
      o.solver_status = r.ipopt_status;
      o.initial_guess = guess_name;
      note = "unrefined: the optimizer failed (" + why + "); the learned rollout is the plan";
    }
    if (!note.empty()) o.note = o.note.empty() ? note : note + "; " + o.note;
    if (o.ok) o.plan = limit_acceleration(scenario.robot, o.plan);  // start and stop at rest
    return o;
  }

 private:
  rl::Policy policy_;
  double inflation_, inflation_top_, handover_;
  optim::OptimizerOptions warm_, cold_;
  sampling::SamplerOptions sampler_;
  double time_limit_s_;
};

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

// One learned planner per policy: each scenario goes to the planner whose policy was trained
// for its team, else to the first.
class ByTeamPlanner : public Planner {
 public:
  void add(rl::Policy policy, std::unique_ptr<Planner> planner) {
    entries_.push_back({std::move(policy), std::move(planner)});
  }
  std::string name() const override { return entries_.front().planner->name(); }
  PlanResult solve(const Scenario& scenario, const SimOptions& sim) override {
    for (Entry& e : entries_)
      if (rl::team_mismatch(e.policy, scenario.robot).empty())
        return e.planner->solve(scenario, sim);
    return entries_.front().planner->solve(scenario, sim);
  }

 private:
  struct Entry {
    rl::Policy policy;
    std::unique_ptr<Planner> planner;
  };
  std::vector<Entry> entries_;
};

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
    rl::MarlOptions mo;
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
    return std::make_unique<rl::MarlPlanner>(std::move(*policy), mo);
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

std::vector<std::string> marl_route_names() {
  return {"ompl", "none"};
}

optim::OptimizerOptions hybrid_resolved_options(optim::OptimizerOptions base) {
  base.resolve_redundancy = true;
  base.estimate_multipliers = true;
  base.estimated_mu = kHybridResolvedMu;
  base.estimate_max_residual = kHybridResolvedMaxResidual;
  base.estimate_fallback_mu = kHybridResolvedFallbackMu;
  base.mu_strategy = kHybridResolvedMuStrategy;
  base.fast_step_computation = true;
  base.redundancy.plane_rounds = kHybridResolvedPlaneRounds;
  return base;
}

std::vector<std::string> hybrid_start_names() {
  return {"primal", "estimated", "resolved"};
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
    return std::make_unique<optim::OptimizationPlanner>(options.optimizer, nullptr, "opt", limit);
  if (options.planner == "opt-route")
    return std::make_unique<RoutePlanner>(options.optimizer, sampling::CorridorOptions{}, limit);
  if (options.planner == "opt-ompl") {
    // the optimizer warm-started from the sampling planner's path
    auto guess = [sampler](const Scenario& s, const Deadline& deadline, std::string& name) {
      name = "ompl";
      sampling::SamplerOptions o = sampler;
      o.deadline = deadline;
      const sampling::SamplerResult r = sampling::sample_path(s, o);
      return r.solved ? std::optional<Trajectory>(r.trajectory) : std::nullopt;
    };
    return std::make_unique<optim::OptimizationPlanner>(options.optimizer, guess, "opt-ompl",
                                                        limit);
  }
  if (options.planner == "ompl") return std::make_unique<sampling::SamplingPlanner>(sampler, limit);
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

Trajectory hybrid_resolved_guess(const Scenario& scenario, const Trajectory& rollout,
                                 bool* pulled) {
  // the resolve straightens a rollout for the optimizer's own cost, but not round a long detour
  const std::vector<Vec3> route = sampling::shorten_route(scenario, rollout.platform);
  const bool pull = path_length(rollout.platform) > kHybridPullDetour * path_length(route);
  if (pulled) *pulled = pull;
  return pull ? sampling::along_route(scenario.robot, rollout, route) : rollout;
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
