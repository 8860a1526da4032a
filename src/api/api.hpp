// The library entry point: a scenario and options in, a result judged in simulation out.
//
//   #include "api/api.hpp"
//   ctap::PlanResult r = ctap::solve(ctap::realworld_scenario(), {.planner = "opt"});
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "optim/optimizer.hpp"
#include "planners/hybrid.hpp"
#include "planners/marl.hpp"
#include "planners/planner.hpp"
#include "rl/env.hpp"
#include "sampling/sampler.hpp"

namespace ctap {

struct PlanOptions {
  std::string planner = "auto";  // one of planner_names()
  std::string policy;            // learned planners: policy file (default: the shipped one)
  std::uint64_t seed = 1;
  // learned planners: [m] the agents see obstacles this much larger on the sides, on top
  // (EnvConfig)
  double marl_inflation = kDefaultObstacleInflation;
  double marl_inflation_top = kDefaultObstacleInflationTop;
  // marl: the platform route its agents follow (rl::EnvConfig::route): "ompl", the straight line
  // where the platform and the winch cables pass clear, else the sampling planner's platform path
  // string-pulled (sampling/route.hpp; its time counts as planning time); "none": the agents head
  // for the target
  std::string marl_route = kDefaultMarlRoute;
  // hybrid: how Ipopt starts from the learned guess (one of hybrid_start_names()): "primal" (its
  // point at Ipopt's defaults), "estimated" (with centred certificates and multipliers estimated
  // at barrier kHybridEstimatedMu) or "resolved", the default (string-pulled where it detours,
  // hybrid_resolved_guess; its positions, tensions and T then re-chosen for the optimizer's
  // cost, optim/redundancy.hpp, then estimated at
  // kHybridResolvedMu, re-estimated at kHybridResolvedFallbackMu where that estimate's KKT
  // residual exceeds kHybridResolvedMaxResidual, and solved with kHybridResolvedMuStrategy and
  // fast steps); the sampling fallback always takes the primal start at Ipopt's defaults;
  // benchmarks/README.md
  std::string hybrid_start = kDefaultHybridStart;
  // hybrid: [m] the rollout's handover clearance (kHybridHandoverClearance; negative: none, the
  // agents drive all the way)
  double hybrid_handover = kHybridHandoverClearance;
  // [s] of wall time (<= 0 or infinite: none, the default). Offline planners (opt, opt-ompl,
  // ompl, hybrid) stop planning by then with status time_limit and the best they have as the
  // plan, not executed; online ones (marl, replan) end their episode, simulation included.
  double time_limit_s = 0.0;
  optim::OptimizerOptions optimizer;
  sampling::SamplerOptions sampler;
  SimOptions sim;
};

// The shipped policy of the paper's team: data/policy/policy.ctp of the source tree or of an
// install (CTAP_POLICY overrides).
std::string default_policy_path();
// Every shipped policy, one per team: the paper's (data/policy/), then three UAVs without winches
// (data/policy-3uav/). Without PlanOptions::policy the learned planners take the one trained for
// a scenario's team (the first when none is). CTAP_POLICY: that file alone.
std::vector<std::string> shipped_policy_paths();

// Planner names this build offers.
std::vector<std::string> planner_names();
// A planner by name; throws InputError naming the allowed ones for an unknown name.
std::unique_ptr<Planner> make_planner(const PlanOptions& options);
// Plan, execute in the simulation, judge.
PlanResult solve(const Scenario& scenario, const PlanOptions& options = {});

inline constexpr double kWarmUpTimeLimit = 1.0;  // [s] per planner (warm_up)
// Plans the scenario once with each of `planners` (the rest of `options` as given, the time limit
// at most kWarmUpTimeLimit), untimed, results discarded, errors left to the real runs: a
// process's first plan pays for faulting in code and heap pages (about 10 ms on the real-world
// case), which would otherwise fall on whichever planner of a comparison runs first. Per
// thread: each thread has its own heap arena and Ipopt registry.
void warm_up(const Scenario& scenario, PlanOptions options,
             const std::vector<std::string>& planners);

}  // namespace ctap
