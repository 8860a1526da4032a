// Problem files of IMRCLab's coltrans-planning (a team of multirotors carrying a point-mass
// payload on cables, no ground winches; docs/scenario.md, "coltrans-planning problems") as ctap
// scenarios. The payload is the platform, its box the platform's workspace; the UAVs start where
// the start's cable azimuths and elevations put them; the target is the goal's payload position
// (the goal's angles are the configuration their planner ends in, not part of the problem).
//
// The files carry no masses, ratings or radii; the values chosen (ColtransTeam) are stated in
// benchmarks/README.md ("The coltrans-planning benchmark").
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "ctap/model/scenario.hpp"

namespace ctap {

// What the importer fills in: a Crazyflie 2.1 team (their robots) and their benchmark's margins.
struct ColtransTeam {
  double payload_mass = 0.01;  // [kg] a 10 g point mass
  // [N] per cable: a Crazyflie 2.1's recommended payload of 15 g, as a force
  double tension_max = 0.015 * 9.81;
  double tension_min = 0.005;     // [N] taut
  double uav_radius = 0.1;        // [m] their robot radius
  double cable_radius = 0.005;    // [m]
  double margin = 0.05;           // [m] their obstacle inflation, as ctap's planning margin
  double min_uav_distance = 0.2;  // [m] two robot radii
};

// Throws InputError naming `source` and the key (numofcables, payload.start, ...).
Scenario coltrans_scenario(const nlohmann::json& problem, const std::string& source,
                           const ColtransTeam& team = {});
// Reads FILE (YAML) and imports it; the scenario is named after the file's stem.
Scenario load_coltrans(const std::string& path, const ColtransTeam& team = {});
// A file ctap reads as a coltrans problem: its name ends in .yaml or .yml.
bool is_coltrans_file(const std::string& path);

}  // namespace ctap
