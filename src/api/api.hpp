// ctap's entry point: a scenario and options in; a plan, or a run judged in simulation, out.
//
//   #include <ctap/api/api.hpp>
//
//   ctap::PlanOptions options;  // planner "auto", the default
//   options.time_limit_s = 2.0;
//   const ctap::PlanResult r = ctap::solve(ctap::realworld_scenario(), options);
//   if (r.success) std::cout << r.path_length_m << " m in " << r.planning_time_s << " s\n";
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "ctap/api/options.hpp"
#include "ctap/model/scenario.hpp"
#include "ctap/planners/planner.hpp"
#include "ctap/sim/result.hpp"

namespace ctap {

// The planners this build offers: auto, opt, opt-route, opt-ompl, ompl, marl, hybrid, replan.
std::vector<std::string> planner_names();

// The planner `options.planner` names, set up with `options` (validated first); InputError for
// an unknown name, a bad option or a missing policy.
std::unique_ptr<Planner> make_planner(const PlanOptions& options);

// Plan without executing anything: the plan and how it was made. Online planners give what they
// would do open loop: marl its agents rolled out in the quasi-static model, replan its first
// solve. The start and target are checked first (status infeasible_start, infeasible_target).
PlanOutcome plan(const Scenario& scenario, const PlanOptions& options = {});

// Execute a plan in the simulation and judge it; an outcome without a plan keeps its status.
PlanResult judge(const Scenario& scenario, const PlanOutcome& outcome,
                 const PlanOptions& options = {});

// Plan and judge in one: for offline planners judge(plan()); online planners (marl, replan)
// plan while the simulation runs.
PlanResult solve(const Scenario& scenario, const PlanOptions& options = {});

// The shipped policy of the paper's team (data/policy/policy.ctp of the source tree or an
// install; the environment variable CTAP_POLICY overrides).
std::string default_policy_path();
// Every shipped policy (data/policy*/policy.ctp), one per team.
std::vector<std::string> shipped_policy_paths();
// Where `ctap train` installs the policies it trains: $CTAP_POLICY_DIR, else
// $XDG_DATA_HOME/ctap/policies, else ~/.local/share/ctap/policies.
std::string user_policy_dir();
// The policies the learned planners choose from, the user's (*.ctp in user_policy_dir()) before
// the shipped ones; CTAP_POLICY=FILE: that file alone. Without PlanOptions::learned.policy a
// learned planner takes the one that fits a scenario's team best (trained for exactly its robot,
// else for its cables and anchors, else for its agents and observations); learned.policy =
// "guide": each team's guide alone, no network.
std::vector<std::string> policy_paths();

// Plans the scenario once with each planner, untimed, results discarded (at most 1 s each): a
// process's first plan pays for faulting in code and heap pages, which would otherwise fall on
// whichever planner of a comparison runs first. Per thread.
void warm_up(const Scenario& scenario, PlanOptions options,
             const std::vector<std::string>& planners);

}  // namespace ctap
