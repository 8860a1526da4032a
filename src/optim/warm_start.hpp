// How Ipopt starts from a guess: its barrier and bound multipliers, and the guess's own warm start
// (certificates centred, multipliers estimated, actuation redundancy resolved). Internal (not
// installed): ctap's hybrid and replanning planners choose these (docs/tuning.md); a user sets
// Ipopt's own options through OptimizerOptions::ipopt.
#pragma once

#include <memory>
#include <string>

#include "ctap/optim/optimizer.hpp"
#include "ctap/optim/redundancy.hpp"

namespace ctap::optim {

struct WarmStart {
  double mu_init = 0.1;                        // the first barrier
  bool mu_based_bound_multipliers = false;     // bound multipliers mu / slack instead of 1
  std::string mu_strategy = "adaptive";        // Ipopt's barrier update: adaptive | monotone
  std::string mu_oracle = "quality-function";  // adaptive barrier oracle (or loqo, probing)
  bool fast_step_computation = false;          // no residual check or refinement per KKT solve
  // A guess started warm: its certificates centred, multipliers estimated (optim/multipliers.hpp)
  // and Ipopt started at barrier `estimated_mu` from them ...
  bool estimate_multipliers = false;
  double estimated_mu = 1e-5;
  // ... unless that leaves a KKT residual (max |grad L|) over this (> 0), where it starts from
  // multipliers estimated at barrier `estimate_fallback_mu` (> 0), or at Ipopt's defaults (0).
  double estimate_max_residual = 0.0;
  double estimate_fallback_mu = 0.0;
  // A guess's UAV placements, tensions, T and platform path re-chosen for the transcription's
  // cost first (optim/redundancy.hpp); not applied to a whole initial point x0.
  bool resolve_redundancy = false;
  RedundancyOptions redundancy;
  // A screened solve repeated (a body left out came too near) starts from the last solution,
  // multipliers estimated at barrier 1e-3 (true), or from the guess again (false: better from a
  // sampled path or a learned rollout, docs/tuning.md)
  bool repeat_from_solution = true;
};

// The start `options` give (the defaults above when unset).
inline const WarmStart& warm_start_of(const OptimizerOptions& options) {
  static const WarmStart defaults;
  return options.warm_start ? *options.warm_start : defaults;
}

// A start of `options`' own to edit: a copy of the one they had, which options copied from them
// before do not share.
inline WarmStart& edit_warm_start(OptimizerOptions& options) {
  auto own = std::make_shared<WarmStart>(warm_start_of(options));
  WarmStart& edited = *own;
  options.warm_start = std::move(own);
  return edited;
}

// `options` with a screened solve repeated from the guess again (a sampled path, a rollout).
inline OptimizerOptions repeating_from_guess(OptimizerOptions options) {
  edit_warm_start(options).repeat_from_solution = false;
  return options;
}

}  // namespace ctap::optim
