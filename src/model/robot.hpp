// Robot parameters of a CTAP: actuators, cables, limits, radii. Defaults: docs/scenario.md, "Robot
// keys".
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "ctap/model/geometry.hpp"

namespace ctap {

// Radii of the bodies treated as spheres (platform, UAVs) and capsules (cables) [m].
struct BodyRadii {
  double platform;
  double uav;
  double cable;
};

struct RobotParams {
  std::vector<Vec3> ground_anchors{{1.5, 0.0, 0.0}, {-1.5, 0.0, 0.0}};  // winch anchors [m]
  std::vector<double> aerial_cable_lengths{1.0, 1.0};                   // L_i [m]
  double platform_mass = 0.2;                                           // m_p [kg]
  double max_speed_aerial = 0.2;                                        // UAV speed norm [m/s]
  double max_rate_winch = 0.2;                                          // |dl_j/dt| [m/s]
  // [m/s^2] how fast a UAV's velocity or a winch's rate may change in a time-parameterised path
  // (a sampling path turning back on itself at full speed would jerk the cables)
  double max_acceleration = 0.5;
  double tension_min = 0.2;          // all cables [N]
  double tension_max_aerial = 5.0;   // [N]
  double tension_max_ground = 10.0;  // [N]
  // The winch law (docs/model.md section 6): tension = clamp(t_ff + k_p (l - l_cmd) +
  // k_d (dl/dt - dl_cmd/dt), tension_min, tension_max_ground), l the cable's length, l_cmd the
  // commanded length.
  // 500 N/m: 2 mm of length error per newton of tension error (tracking within a few mm);
  // 20 N s/m: critical damping of the 0.2 kg platform on that stiffness (2 sqrt(k m)).
  double winch_stiffness = 500.0;         // k_p [N/m]
  double winch_damping = 20.0;            // k_d [N s/m]
  BodyRadii physical{0.05, 0.15, 0.005};  // a body collides below this distance (judging)
  BodyRadii planning{0.08, 0.20, 0.03};   // what planners keep to: physical plus a margin
  // planners keep tensions within this fraction of each rating (the optimizer's bounds, the
  // sampling planner's states): executed tensions wander around the planned ones, and a plan
  // that rides at a rating overloads
  double planning_tension_fraction = 0.9;
  double min_uav_distance = 0.5;                           // between any two UAVs [m]
  double min_height_platform = 0.1;                        // [m]
  double min_height_uav = 0.3;                             // [m]
  Aabb workspace{{-2.5, -2.5, 0.0}, {2.5, 2.5, 3.0}};      // the platform's box [m]
  Aabb uav_workspace{{-2.5, -2.5, 0.0}, {2.5, 2.5, 3.0}};  // the UAVs' box [m]
  double control_period = 0.1;                             // agents decide every dt [s]
  double reach_tolerance = 0.05;                           // success radius around the target [m]
  double gravity = 9.81;                                   // [m/s^2]

  int n_aerial() const { return static_cast<int>(aerial_cable_lengths.size()); }
  int n_ground() const { return static_cast<int>(ground_anchors.size()); }
  // cables are indexed aerial first (0..n_a-1), then ground (n_a..n_a+n_g-1)
  int n_cables() const { return n_aerial() + n_ground(); }
  double weight() const { return platform_mass * gravity; }
  double tension_max(int cable) const {
    return cable < n_aerial() ? tension_max_aerial : tension_max_ground;
  }
  // the most a plan may ask of a cable: planning_tension_fraction of its rating (the optimizer's
  // tension bounds)
  double planning_tension_max(int cable) const {
    return std::max(tension_min, planning_tension_fraction * tension_max(cable));
  }
  // above this mean tension over a control period a cable is overloaded (the judge's rule)
  double overload_limit(int cable) const { return kOverloadFactor * tension_max(cable); }
  static constexpr double kOverloadFactor = 1.1;
  // "aerial0", "ground1": how results name cable k
  std::string cable_name(int cable) const {
    return cable < n_aerial() ? "aerial" + std::to_string(cable)
                              : "ground" + std::to_string(cable - n_aerial());
  }
  // the middle and half the width of a cable's tension range
  double tension_mid(int cable) const { return 0.5 * (tension_min + tension_max(cable)); }
  double tension_half_range(int cable) const { return 0.5 * (tension_max(cable) - tension_min); }

  // Throws std::invalid_argument naming the parameter when a value is out of its domain.
  void validate() const;
};

}  // namespace ctap
