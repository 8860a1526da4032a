#include "cli/api.hpp"

#include "optim/planner.hpp"
#include "sampling/planner.hpp"

namespace ctap {

std::vector<std::string> planner_names() {
  return {"opt", "opt-ompl", "ompl"};
}

std::unique_ptr<Planner> make_planner(const PlanOptions& options) {
  sampling::SamplerOptions sampler = options.sampler;
  sampler.seed = options.seed;
  if (options.planner == "opt")
    return std::make_unique<optim::OptimizationPlanner>(options.optimizer);
  if (options.planner == "opt-ompl") {
    // the optimizer warm-started from the sampling planner's path
    auto guess = [sampler](const Scenario& s, std::string& name, double& seconds) {
      name = "ompl";
      const sampling::SamplerResult r = sampling::sample_path(s, sampler);
      seconds = r.time_s;
      return r.solved ? std::optional<Trajectory>(r.trajectory) : std::nullopt;
    };
    return std::make_unique<optim::OptimizationPlanner>(options.optimizer, guess, "opt-ompl");
  }
  if (options.planner == "ompl") return std::make_unique<sampling::SamplingPlanner>(sampler);
  std::string names;
  for (const auto& n : planner_names()) names += (names.empty() ? "" : ", ") + n;
  throw InputError("--planner: expected one of " + names + ", got '" + options.planner + "'");
}

PlanResult solve(const Scenario& scenario, const PlanOptions& options) {
  SimOptions sim = options.sim;
  sim.seed = options.seed;
  return make_planner(options)->solve(scenario, sim);
}

}  // namespace ctap
