#include "ctap/model/robot.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace ctap {

namespace {

void require(bool ok, const std::string& key, const std::string& expected) {
  if (!ok) throw std::invalid_argument(key + ": expected " + expected);
}

}  // namespace

void RobotParams::validate() const {
  require(n_aerial() >= 1, "aerial_cable_lengths", "at least one aerial cable");
  // (no winches: a payload carried by the UAVs alone)
  require(n_cables() >= 2, "ground_anchors", "at least two cables in all (aerial and ground)");
  require(n_cables() <= 12, "robot", "at most 12 cables in all");
  for (double L : aerial_cable_lengths)
    require(std::isfinite(L) && L > 0, "aerial_cable_lengths", "positive lengths");
  for (const Vec3& g : ground_anchors) require(g.allFinite(), "ground_anchors", "finite positions");
  require(platform_mass > 0, "platform_mass", "a positive mass");
  require(max_speed_aerial > 0, "max_speed_aerial", "a positive speed");
  require(max_rate_winch > 0, "max_rate_winch", "a positive rate");
  require(tension_min >= 0, "tension_min", "a non-negative tension");
  require(tension_max_aerial > tension_min, "tension_max_aerial", "a value above tension_min");
  require(tension_max_ground > tension_min, "tension_max_ground", "a value above tension_min");
  require(std::isfinite(winch_stiffness) && winch_stiffness > 0, "winch_stiffness",
          "a positive stiffness [N/m]");
  require(std::isfinite(winch_damping) && winch_damping >= 0, "winch_damping",
          "a non-negative damping [N s/m]");
  require(std::isfinite(max_acceleration) && max_acceleration > 0, "max_acceleration",
          "a positive acceleration [m/s^2]");
  require(planning_tension_fraction > 0 && planning_tension_fraction <= 1,
          "planning_tension_fraction", "a fraction in (0, 1]");
  for (const auto& [key, box] : {std::pair<const char*, const Aabb*>{"workspace", &workspace},
                                 {"uav_workspace", &uav_workspace}})
    require(box->lo.allFinite() && box->hi.allFinite() && (box->lo.array() < box->hi.array()).all(),
            key, "min below max on every axis");
  require(std::isfinite(min_height_platform), "min_height_platform", "a finite height");
  require(std::isfinite(min_height_uav), "min_height_uav", "a finite height");
  require(std::isfinite(min_uav_distance) && min_uav_distance >= 0, "min_uav_distance",
          "a non-negative distance");
  require(std::isfinite(reach_tolerance) && reach_tolerance > 0, "reach_tolerance",
          "a positive distance");
  const double phys[3] = {physical.platform, physical.uav, physical.cable};
  const double plan[3] = {planning.platform, planning.uav, planning.cable};
  for (int k = 0; k < 3; ++k) {
    require(std::isfinite(phys[k]) && phys[k] > 0, "physical_radii", "positive radii");
    require(std::isfinite(plan[k]) && plan[k] >= phys[k], "planning_radii",
            "radii at least the physical ones");
  }
}

}  // namespace ctap
