// The hybrid planner's tuning: how its resolved start is made and solved. Internal (not
// installed): the hybrid planner, its tests and the warm-start study use these; docs/tuning.md
// says how each was chosen.
#pragma once

#include "ctap/model/trajectory.hpp"
#include "ctap/optim/optimizer.hpp"

namespace ctap {

inline constexpr double kHybridEstimatedMu = 1e-4;
inline constexpr double kHybridResolvedMu = 1e-6;
inline constexpr double kHybridResolvedMaxResidual = 0.05;
inline constexpr double kHybridResolvedFallbackMu = 1e-3;
// The resolved start's solve: Ipopt's monotone barrier update (from the estimate's barrier) and
// fast steps (no residual check or iterative refinement), cheaper per iteration than the adaptive
// update's quality-function search near an optimum
inline constexpr const char* kHybridResolvedMuStrategy = "monotone";
// The resolve's rounds of separating planes: one. Further rounds bring the start nearer the
// optimum, but with certificate screening the Ipopt iterations they save cost less than they do
inline constexpr int kHybridResolvedPlaneRounds = 1;
// The resolved start lays a rollout along its platform path string-pulled
// (sampling::shorten_route, sampling::along_route) where that path is more than this many times
// the pulled one's length: the resolve does not undo a long detour, and Ipopt then takes many
// iterations; pulling a short one costs more than it saves, as the pulled path runs nearer the
// boxes and certifies more bodies
inline constexpr double kHybridPullDetour = 1.1;
// The hybrid's guess for its resolved start from a rollout that reached: the rollout itself, or
// laid along its platform path string-pulled where kHybridPullDetour says so (*pulled then true).
Trajectory hybrid_resolved_guess(const Scenario& scenario, const Trajectory& rollout,
                                 bool* pulled = nullptr);

// The optimizer options of the hybrid's resolved start from `base` (the constants above: the
// guess resolved in one round of planes, multipliers estimated, the monotone update and fast
// steps).
optim::OptimizerOptions hybrid_resolved_options(optim::OptimizerOptions base);

}  // namespace ctap
