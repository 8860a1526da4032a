// The fast dynamic suite: the paper's scenes with one to three boxes moving across the team's way
// at walking speeds, kept only where an oracle that knows their motion solves them.
#pragma once

#include <cstdint>
#include <optional>

#include "ctap/model/scenario.hpp"
#include "ctap/model/trajectory.hpp"

namespace ctap {

// The optimizer knowing how every obstacle will move (time-indexed obstacles at fixed
// durations, optim::TranscriptionOptions::fixed_duration, tried from the shortest), its plan as
// the judge executes it; nullopt when none of the durations gives a run that succeeds.
std::optional<Trajectory> oracle_plan(const Scenario& scenario);

struct DynamicSuite {
  Suite suite;
  int candidates = 0;  // scenes drawn; those no oracle solves were dropped
};

// `count` scenes (named dynamic-fast-NNN) from the paper suite's generator with seed `seed`, each
// with 1-3 boxes (0.3-0.5 m wide, 0.6-1.8 m tall) crossing the platform's straight way or a
// winch cable at 0.1-0.5 m/s, half at a constant velocity and half turning once (then stopping),
// each kept only where oracle_plan() finds a run; deterministic in (count, seed).
DynamicSuite generate_dynamic_fast_suite(int count, std::uint64_t seed);

}  // namespace ctap
