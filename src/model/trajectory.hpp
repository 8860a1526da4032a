// The currency between modules: time-stamped platform, UAV, winch and tension samples.
#pragma once

#include <string>
#include <vector>

#include "ctap/model/configuration.hpp"
#include "ctap/model/obstacle.hpp"
#include "ctap/model/robot.hpp"

namespace ctap {

struct Trajectory {
  std::vector<double> t;                           // [s], increasing
  std::vector<Vec3> platform;                      // one per sample
  std::vector<std::vector<Vec3>> aerial;           // [uav][sample]
  std::vector<std::vector<double>> winch_lengths;  // [winch][sample] [m]
  std::vector<std::vector<double>> tensions;       // [cable][sample] [N], may be empty

  int size() const { return static_cast<int>(t.size()); }
  bool empty() const { return t.empty(); }
  double duration() const { return t.empty() ? 0.0 : t.back() - t.front(); }

  // An empty trajectory sized for the robot's UAVs, winches and cables.
  static Trajectory for_robot(const RobotParams& robot);
  // Append one sample (winch_lengths(robot, q.platform) gives the taut winch lengths).
  void push_back(double time, const Configuration& q, const std::vector<double>& winch,
                 const std::vector<double>& cable_tensions = {});
  Configuration configuration(int k) const;
  // Linear interpolation at time `time` (clamped to the ends).
  Configuration configuration_at(double time) const;
  std::vector<double> winch_lengths_at(double time) const;
  bool has_tensions() const;  // a tension list per cable, each with every sample
  // The tensions at `time`, interpolated (empty without tensions).
  std::vector<double> tensions_at(double time) const;

  // Throws std::invalid_argument when the per-UAV/winch/cable lists disagree in length.
  void validate(const RobotParams& robot) const;
};

struct TrajectoryMetrics {
  double path_length = 0.0;  // platform path length [m]
  double final_error = 0.0;  // |p_end - target| [m]
  Clearance min_clearance;   // over all samples, with the radii given
  double tension_min = 0.0;  // extreme tensions over samples and cables [N] (0 if none stored)
  double tension_max = 0.0;
  double max_uav_speed = 0.0;   // [m/s] between samples
  double max_winch_rate = 0.0;  // [m/s]
};

// Metrics of a trajectory. Obstacles move at `obstacle_velocity` from their positions at t = 0.
TrajectoryMetrics measure(const RobotParams& robot, const std::vector<Obstacle>& obstacles,
                          const Vec3& obstacle_velocity, const Vec3& target, const Trajectory& traj,
                          const BodyRadii& radii);

double path_length(const std::vector<Vec3>& points);

// A configuration path made a trajectory: each step takes the time its slowest actuator needs at
// `speed_margin` times its limit (UAV speed, winch rate), at least `min_step` seconds, and longer
// where an actuator's velocity would change faster than robot.max_acceleration. Winch lengths are
// the taut lengths, tensions from the statics (within the planning margin where possible).
Trajectory time_parameterize(const RobotParams& robot, const std::vector<Configuration>& path,
                             double speed_margin = 0.85, double min_step = 0.02);

// The same path retimed so that it stops at rest (and starts at rest, `from_rest`; else it starts
// at its own first velocity, as a plan joining a moving robot) and no actuator's velocity changes
// faster than robot.max_acceleration: resampled at most `spacing` apart (the plan's own samples
// kept, so the path is the same), segments stretched where needed. Tensions interpolated.
Trajectory limit_acceleration(const RobotParams& robot, const Trajectory& plan,
                              double spacing = 0.05, bool from_rest = true);

// The obstacles where they are at time t, each moved by its own motion and by `velocity` t (a
// scenario's obstacle_velocity), as obstacles that stay there.
std::vector<Obstacle> obstacles_at(const std::vector<Obstacle>& obstacles, const Vec3& velocity,
                                   double time);

}  // namespace ctap
