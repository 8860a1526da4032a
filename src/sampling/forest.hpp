// Pole forests: the narrow-passage scenes of coltrans-planning's benchmark (0.1 m poles 3 m tall,
// a payload carried by UAVs alone on 0.5 m cables), generated at random, and the same forests for
// a team with winches.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ctap/model/scenario.hpp"

namespace ctap::sampling {

// The teams a forest suite is drawn for: "uavs" (2-6 UAVs alone on 0.5 m cables, a Crazyflie
// team as `ctap import coltrans` models it; the team size cycles over the cases) or "paper"
// (the paper's two UAVs and two winches, in a wider forest of 3 m poles).
std::vector<std::string> forest_team_names();

// `count` forests ("forest-000", ... or "forest-paper-000", ...), deterministic per (count, seed,
// team). Each has 6-12 poles (the paper's team: 4-8), one of them near the straight line from
// start to target, and a way through at least `kForestPassageMargin` wider on each side than the
// team needs (the route search of sampling/corridor.hpp finds one); a forest without one is drawn
// again.
Suite generate_forest_suite(int count, std::uint64_t seed, const std::string& team = "uavs");

inline constexpr double kForestPassageMargin = 0.05;  // [m] on each side

}  // namespace ctap::sampling
