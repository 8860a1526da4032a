#include "ctap/planners/hybrid.hpp"

#include <iomanip>
#include <sstream>

#include "ctap/optim/outcome.hpp"
#include "ctap/optim/warm_start.hpp"
#include "ctap/planners/detail/hybrid_start.hpp"
#include "ctap/rl/rollout.hpp"
#include "ctap/sampling/route.hpp"

namespace ctap {

HybridPlanner::HybridPlanner(rl::Policy policy, LearnedOptions learned, HybridOptions hybrid,
                             optim::OptimizerOptions optimizer, sampling::SamplerOptions sampler,
                             double time_limit_s)
    : policy_(std::move(policy)),
      learned_(std::move(learned)),
      hybrid_(std::move(hybrid)),
      warm_(optim::repeating_from_guess(optimizer)),
      cold_(optim::repeating_from_guess(std::move(optimizer))),
      sampler_(std::move(sampler)),
      time_limit_s_(time_limit_s) {
  // (estimated multipliers do not pay from the sampling planner's paths: the cold start stays)
  if (hybrid_.start == "resolved") {
    warm_ = hybrid_resolved_options(cold_);
  } else if (hybrid_.start == "estimated") {
    optim::WarmStart& start = optim::edit_warm_start(warm_);
    start.estimate_multipliers = true;
    start.estimated_mu = kHybridEstimatedMu;
  }
}

PlanOutcome HybridPlanner::plan(const Scenario& scenario) {
  const Deadline deadline = Deadline::after(time_limit_s_);
  // a policy trained for another team: no rollout, the sampling seed instead
  const std::string other_team = rl::team_mismatch(policy_, scenario.robot);
  const rl::Rollout ro =
      other_team.empty()
          ? rl::planning_rollout(policy_, scenario, sampler_.seed, learned_.inflation,
                                 learned_.inflation_top, deadline, hybrid_.handover)
          : rl::Rollout{};
  if (ro.out_of_time) {
    PlanOutcome o;
    o.failure = PlanStatus::kTimeLimit;
    o.guess = Guess::kRollout;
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
  if (ro.reached() && optim::warm_start_of(warm).resolve_redundancy) {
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
    note =
        other_team.empty()
            ? "learned rollout did not reach the target; fell back to the sampling seed"
            : "the policy is for another team (" + other_team + "); fell back to the sampling seed";
    const sampling::SamplerResult sr = sampling::sample_path(scenario, sampler);
    guess_name = "ompl";
    if (sr.solved) guess = sr.trajectory;
  }
  const optim::OptimizerResult r =
      optim::optimize_with_restart(scenario, ro.reached() ? warm : cold, guess, guess_name);
  PlanOutcome o = optim::to_outcome(scenario, r);
  // (without a rollout: the sampling planner's path, else the straight line the solve takes)
  o.guess = ro.reached() ? Guess::kRollout : guess ? Guess::kSampling : Guess::kStraightLine;
  if (!ro.reached()) o.fell_back_from.push_back(Guess::kRollout);
  if (!ro.reached() && !guess) o.fell_back_from.push_back(Guess::kSampling);
  if (r.deadline_passed) {
    // the best it has: the learned plan when the rollout reached, else Ipopt's iterate
    if (ro.reached()) o.plan = ro.trajectory;
    note = note.empty() ? "stopped at the time limit" : note + "; stopped at the time limit";
  } else if (!o.ok && ro.reached()) {
    // the agents' own plan, driven to the target: a handed-over rollout's straight tail is
    // the optimizer's to make feasible, so the episode is rolled out again without it
    const rl::Rollout driven =
        ro.handed_over ? rl::planning_rollout(policy_, scenario, sampler_.seed, learned_.inflation,
                                              learned_.inflation_top, deadline)
                       : ro;
    if (!driven.last.reached) {
      if (!note.empty()) o.note = o.note.empty() ? note : note + "; " + o.note;
      return o;  // the optimizer's failure: the agents alone do not reach
    }
    const std::string why = o.note.empty() ? o.solver_status : o.note;
    o = PlanOutcome{};
    o.ok = true;
    o.unrefined = true;
    o.guess = Guess::kRollout;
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

optim::OptimizerOptions hybrid_resolved_options(optim::OptimizerOptions base) {
  optim::WarmStart& start = optim::edit_warm_start(base);
  start.resolve_redundancy = true;
  start.estimate_multipliers = true;
  start.estimated_mu = kHybridResolvedMu;
  start.estimate_max_residual = kHybridResolvedMaxResidual;
  start.estimate_fallback_mu = kHybridResolvedFallbackMu;
  start.mu_strategy = kHybridResolvedMuStrategy;
  start.fast_step_computation = true;
  start.redundancy.plane_rounds = kHybridResolvedPlaneRounds;
  return base;
}

std::vector<std::string> hybrid_start_names() {
  return {"primal", "estimated", "resolved"};
}

Trajectory hybrid_resolved_guess(const Scenario& scenario, const Trajectory& rollout,
                                 bool* pulled) {
  // the resolve straightens a rollout for the optimizer's own cost, but not round a long detour
  const std::vector<Vec3> route = sampling::shorten_route(scenario, rollout.platform);
  const bool pull = path_length(rollout.platform) > kHybridPullDetour * path_length(route);
  if (pulled) *pulled = pull;
  return pull ? sampling::along_route(scenario.robot, rollout, route) : rollout;
}

}  // namespace ctap
