// What the learned planners (marl, hybrid, and replan's second warm start) share.
#pragma once

#include <string>

namespace ctap {

struct LearnedOptions {
  std::string policy;  // a policy file; empty: the shipped policy trained for the scenario's team
  double inflation = 0.0;      // [m] the agents see every obstacle this much larger on its sides
  double inflation_top = 0.0;  // [m] ... and this much higher
};

}  // namespace ctap
