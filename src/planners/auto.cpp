#include "ctap/planners/auto.hpp"

#include "ctap/optim/warm_start.hpp"

#include "ctap/optim/outcome.hpp"
#include "ctap/planners/opt_route.hpp"

namespace ctap {

namespace {

// why an attempt failed, for the note of the next
std::string why(const PlanOutcome& o) {
  return o.initial_guess + " failed (" + (o.note.empty() ? o.solver_status : o.note) + ")";
}

// `o`, after the attempts `before` (what failed, for people, and their guesses)
PlanOutcome after(PlanOutcome o, const std::string& before, const std::vector<Guess>& tried) {
  if (!before.empty()) o.note = o.note.empty() ? before : before + "; " + o.note;
  o.fell_back_from.insert(o.fell_back_from.begin(), tried.begin(), tried.end());
  return o;
}

}  // namespace

PlanOutcome AutoPlanner::plan(const Scenario& scenario) {
  const Deadline deadline = Deadline::after(time_limit_s_);
  optim::OptimizerOptions options = options_;
  options.deadline = deadline;
  std::string note;
  std::vector<Guess> tried;
  auto failed = [&](const PlanOutcome& o) {
    note = note.empty() ? why(o) : note + "; " + why(o);
    tried.push_back(o.guess);
  };
  if (sampling::straight_line_clear(scenario)) {
    PlanOutcome o = optim::plan_from(scenario, options, std::nullopt, Guess::kStraightLine);
    if (o.ok || o.failure == PlanStatus::kTimeLimit) return o;
    failed(o);
  }
  bool no_way = false;
  PlanOutcome o = plan_from_route(scenario, options, corridor_, deadline, &no_way);
  // (no way: the route search showed there is none)
  if (o.ok || o.failure == PlanStatus::kTimeLimit || no_way) return after(o, note, tried);
  failed(o);
  if (tried.front() != Guess::kStraightLine) {
    o = optim::plan_from(scenario, options, std::nullopt, Guess::kStraightLine);
    if (o.ok || o.failure == PlanStatus::kTimeLimit) return after(o, note, tried);
    failed(o);
  }
  sampling::SamplerOptions sampler = sampler_;
  sampler.deadline = deadline;
  const sampling::SamplerResult sr = sampling::sample_path(scenario, sampler);
  if (!sr.solved) {
    if (sr.out_of_time) o.failure = PlanStatus::kTimeLimit;
    tried.pop_back();  // (o's own guess: it stays o.guess)
    return after(o, note + "; the sampling planner found no path", tried);
  }
  return after(optim::plan_from(scenario, optim::repeating_from_guess(options), sr.trajectory,
                                Guess::kSampling),
               note, tried);
}

}  // namespace ctap
