// Plan the paper's real-world case with the hybrid planner (the shipped policy's guess, then the
// optimizer), judged in the simulation.
#include <iostream>

#include <ctap/api/api.hpp>

int main() {
  ctap::PlanOptions options;
  options.planner = "hybrid";
  const ctap::PlanResult r = ctap::solve(ctap::realworld_scenario(), options);
  std::cout << "policy " << ctap::default_policy_path() << "\n"
            << "success " << r.success << ", status " << ctap::to_string(r.status)
            << ", planning time " << r.planning_time_s << " s, path " << r.path_length_m << " m\n";
  return r.success ? 0 : 1;
}
