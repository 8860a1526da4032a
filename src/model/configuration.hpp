// A configuration of the CTAP (platform and UAV positions) and its checks against the world.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ctap/model/obstacle.hpp"
#include "ctap/model/robot.hpp"
#include "ctap/model/statics.hpp"

namespace ctap {

struct Configuration {
  Vec3 platform = Vec3::Zero();
  std::vector<Vec3> aerial;  // one per UAV
};

// l_j = |g_j - p| for every winch (cables taut).
std::vector<double> winch_lengths(const RobotParams& robot, const Vec3& platform);

// The least (distance - radius) over the platform, every UAV and every cable against every
// obstacle; negative is a collision. `body` names the offender ("platform", "uav 1",
// "aerial cable 0", "ground cable 1"). kNoClearance where there are no obstacles.
inline constexpr double kNoClearance = 1e9;
struct Clearance {
  double value = kNoClearance;
  std::string body;
  int obstacle = -1;
};
Clearance clearance(const RobotParams& robot, const std::vector<Obstacle>& obstacles,
                    const Configuration& q, const BodyRadii& radii);

// Everything that makes a configuration acceptable for planning.
struct ConfigurationCheck {
  Clearance clearance;         // with the radii asked for
  double closure_error = 0.0;  // max | |a_i - p| - L_i | [m]
  double min_uav_distance = 1e9;
  bool heights_ok = true;     // platform and UAVs above their minimum heights
  bool separation_ok = true;  // UAVs at least min_uav_distance apart
  bool in_workspace = true;
  TensionSolution statics;
  bool valid(double closure_tol = 1e-6) const {
    return clearance.value >= 0.0 && closure_error <= closure_tol && heights_ok && separation_ok &&
           in_workspace && statics.feasible;
  }
  std::string reason(const RobotParams& robot, double closure_tol = 1e-6) const;
};
// `tension_fraction` < 1 asks for tensions within that fraction of each cable's rating (a planning
// margin, as the planning radii are for clearance).
ConfigurationCheck check_configuration(const RobotParams& robot,
                                       const std::vector<Obstacle>& obstacles,
                                       const Configuration& q, const BodyRadii& radii,
                                       double tension_fraction = 1.0);

// The default UAV placement (docs/scenario.md, start_aerial): UAV i at p + L_i (sin30 cos phi_i,
// sin30 sin phi_i, cos30), phi_i = 90 deg + i 360 deg / n_a.
std::vector<Vec3> default_aerial_placement(const RobotParams& robot, const Vec3& platform);

// A valid UAV placement for a given platform position (planning radii), the one with the most
// tension slack among `tries` seeded random candidates and the default placement; nullopt if none.
std::optional<Configuration> find_placement(const RobotParams& robot,
                                            const std::vector<Obstacle>& obstacles,
                                            const Vec3& platform, std::uint64_t seed,
                                            int tries = 4000);

// Why no configuration with the platform at `platform` can pass the planning check, where that
// can be shown without finding UAV places together (empty: it cannot be shown). A winch cable
// through an obstacle; a UAV with no place on its cable sphere clear of the obstacles, above its
// minimum height and in its workspace; or UAV places too low for their cables, each at its
// rating, to lift the platform's weight and the winch cables' least pull. Sound: the sphere is
// searched on a 1-degree grid with each body shrunk by as far as its grid cell lets it move.
std::string why_no_placement(const RobotParams& robot, const std::vector<Obstacle>& obstacles,
                             const Vec3& platform);

}  // namespace ctap
