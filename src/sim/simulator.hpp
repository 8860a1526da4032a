// The MuJoCo 2.2 simulation of a CTAP: the dynamic truth every planner is judged in.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "ctap/model/configuration.hpp"
#include "ctap/model/scenario.hpp"
#include "ctap/model/trajectory.hpp"

struct mjModel_;
struct mjData_;

namespace ctap {

struct SimOptions {
  double timestep = 0.002;        // [s]
  double platform_damping = 0.2;  // linear drag on the platform [N s/m]
  double cable_timeconst = 0.01;  // stiffness of the cable (tendon limit) constraint [s]
  // [s] a UAV's velocity loop: its velocity follows the command as a first-order lag (a UAV
  // cannot change its velocity within a time step; an instant change would jerk the cable)
  double uav_velocity_timeconst = 0.03;
  double sensor_noise = 0.0;  // std of noise on observed positions [m] (agents only)
  int failed_actuator = -1;   // aerial i (0..n_a-1) or ground n_a+j; -1: none
  double failure_time = std::numeric_limits<double>::infinity();  // when it stops responding [s]
  // The simulated robot off its model (what the planners are told): the platform's (payload's)
  // true mass over `platform_mass`, and each UAV cable's true length over its
  // `aerial_cable_lengths` entry (empty: every one as modelled)
  double payload_mass_scale = 1.0;
  std::vector<double> aerial_length_scale;
  std::uint64_t seed = 1;
};

// What the cables carried over one control period (what the judge looks at).
struct CablePeriod {
  double end_time = 0.0, duration = 0.0;  // [s]
  // per cable, aerial first: mean and peak tension [N], and the fraction of the period it was
  // slack (below tension_min / 2)
  std::vector<double> mean, peak, slack_fraction;
};

// What the simulation knows at one instant.
struct SimState {
  double time = 0.0;
  Vec3 platform = Vec3::Zero(), platform_velocity = Vec3::Zero();
  std::vector<Vec3> aerial, aerial_velocity;
  std::vector<double> winch_lengths;   // each ground cable's length now [m]
  std::vector<double> winch_commands;  // each winch's commanded length l_cmd [m]
  std::vector<double> winch_rates;     // commanded rates [m/s]
  std::vector<double> tensions;        // at the last time step, aerial first, then ground [N]
  CablePeriod period;                  // the cables over the last step() or settle()
  Configuration configuration() const { return {platform, aerial}; }
};

class Simulator {
 public:
  Simulator(const Scenario& scenario, const SimOptions& options = {});
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  // Back to the start configuration (UAVs at start_aerial, winch lengths taut at the start),
  // with the platform settled under gravity.
  void reset();
  // One control period `dt` (the robot's control_period by default) with commanded UAV
  // velocities and winch rates, each clipped to its limit; a failed actuator holds still.
  // `winch_feedforward` (when given) is each winch's feed-forward tension at the end of the
  // period, reached linearly from the current one; without it the feed-forward is kept.
  void step(const std::vector<Vec3>& uav_velocity, const std::vector<double>& winch_rate,
            double dt = -1.0, const std::vector<double>& winch_feedforward = {});
  // Position the actuators directly (a settle from any configuration, for tests): UAV positions
  // and winch commands, and optionally the winches' feed-forward tensions.
  void set_actuators(const std::vector<Vec3>& aerial, const std::vector<double>& winch_commands,
                     const std::vector<double>& winch_feedforward = {});
  const std::vector<double>& winch_feedforward() const;
  // Advance with the actuators held still.
  void settle(double seconds);

  const SimState& state() const { return state_; }
  double time() const { return state_.time; }
  // Obstacles where they are now (they move at the scenario's obstacle velocity).
  std::vector<Obstacle> obstacles() const;
  // Geometric clearance of the platform, UAVs and every cable now (MuJoCo tendons pass through
  // geometry, so cables are checked here).
  Clearance clearance(const BodyRadii& radii) const;
  const Scenario& scenario() const { return scenario_; }
  // The generated MJCF text (for inspection and rendering).
  const std::string& mjcf() const { return mjcf_; }
  int warnings() const;

  // For rendering: the MuJoCo model and data, and placing bodies without simulating.
  const ::mjModel_* model() const;
  ::mjData_* data() const;
  void place_platform(const Vec3& p);
  void place_obstacles(double time);

  struct Impl;

 private:
  void read_state();
  // one time step of length options_.timestep: the winch law, then MuJoCo
  void substep();
  void begin_period();
  Scenario scenario_;
  SimOptions options_;
  std::string mjcf_;
  std::unique_ptr<Impl> impl_;
  SimState state_;
};

// The MJCF model of a scenario: obstacles, platform, UAVs as mocap bodies, aerial cables as
// pull-only spatial tendons (tendon limit at the cable length, tension from its limit force),
// ground cables as spatial tendons pulled by a tendon motor each whose force the winch law sets
// every time step (docs/model.md section 6).
std::string build_mjcf(const Scenario& scenario, const SimOptions& options);

}  // namespace ctap
