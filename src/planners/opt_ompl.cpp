#include "ctap/planners/opt_ompl.hpp"

#include "ctap/optim/warm_start.hpp"

namespace ctap {

namespace {

GuessProvider sampling_guess(sampling::SamplerOptions sampler) {
  return [sampler](const Scenario& s, const Deadline& deadline) {
    sampling::SamplerOptions o = sampler;
    o.deadline = deadline;
    const sampling::SamplerResult r = sampling::sample_path(s, o);
    return r.solved ? std::optional<Trajectory>(r.trajectory) : std::nullopt;
  };
}

}  // namespace

OptOmplPlanner::OptOmplPlanner(optim::OptimizerOptions options, sampling::SamplerOptions sampler,
                               double time_limit_s)
    : OptimizationPlanner(optim::repeating_from_guess(std::move(options)),
                          sampling_guess(std::move(sampler)), Guess::kSampling, "opt-ompl",
                          time_limit_s) {}

}  // namespace ctap
