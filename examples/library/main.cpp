// Plan the paper's real-world case with the optimizer, judged in the simulation.
#include <iostream>

#include "api/api.hpp"

int main() {
  ctap::PlanOptions options;
  options.planner = "opt";
  const ctap::PlanResult r = ctap::solve(ctap::realworld_scenario(), options);
  std::cout << "success " << r.success << ", status " << ctap::to_string(r.status)
            << ", planning time " << r.planning_time_s << " s, path " << r.path_length_m << " m\n";
  return r.success ? 0 : 1;
}
