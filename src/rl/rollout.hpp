// The learned agents rolled out: an episode run to its end by the decentralized team, and the
// quasi-static rollout the planners take as an initial guess.
#pragma once

#include <optional>
#include <string>

#include "ctap/model/stopwatch.hpp"
#include "ctap/rl/env.hpp"
#include "ctap/rl/policy.hpp"
#include "ctap/sim/result.hpp"

namespace ctap::rl {

// Roll the agents out in an environment until the episode ends; the trajectory of what happened.
struct Rollout {
  Trajectory trajectory;
  EnvInfo last;
  bool terminated = false, truncated = false;
  std::vector<CableReport> cables;  // the judge's tension figures over the episode
  std::optional<Overload> overload;
  std::vector<std::vector<double>> latencies;  // [agent][decision] [s]
  bool out_of_time = false;                    // ended by the deadline
  // ended by a handover (planning_rollout): the straight way to the target appended, not driven
  bool handed_over = false;
  double handover_time_s = 0.0;                                 // [s] where the straight way begins
  bool reached() const { return last.reached || handed_over; }  // the trajectory ends there
};
// What the policy observes (its file's "observation" header; version 1 when absent).
ObservationLayout observation_layout(const Policy& policy);
// The environment as the policy was trained in: its observation layout and, for a residual
// policy (its header has a "guide"), its guide; InputError when the header is bad.
void configure_for(const Policy& policy, EnvConfig& config);
// Why `policy` cannot drive this robot's team (its agents or observations differ: the policy was
// trained for another team), naming both; empty when it can.
std::string team_mismatch(const Policy& policy, const RobotParams& robot);
// How well `policy` fits this robot: -1 it cannot drive it (team_mismatch), 0 the same agents and
// observations, 1 also the same cables and winch anchors, 2 trained for exactly this robot.
int team_fit(const Policy& policy, const RobotParams& robot);

// (the environment observes in the policy's layout; throws InputError with team_mismatch's
// reason when the policy does not fit)
Rollout rollout(const Policy& policy, const Scenario& scenario, const EnvConfig& env, bool threaded,
                std::uint64_t seed, const Deadline& deadline = {},
                double handover_clearance = -1.0);

// The rollout planners use as an initial guess: the quasi-static model, no noise, the judge's
// time limit, agents run sequentially, deciding every kPlanningControlStride control periods (the
// quasi-static model has no dynamics to resolve; a guess needs half the decisions); an overload
// does not end it (the optimizer re-chooses the tensions).
// handover_clearance >= 0 [m]: the agents hand the rest of the way over once it is a straight
// line. At the start and every kHandoverPeriod steps, the robot as it stands is moved straight to
// the target (every UAV with the platform, at kHandoverSpeed of its speed limits); when every body
// stays this far beyond its planning radius from every obstacle, in the workspace, above its
// minimum height and the UAVs apart all the way, the episode stops there and that line ends the
// trajectory (Rollout::handed_over; its statics are the optimizer's to settle). Within
// kHandoverNearRadius of the target the line is short: it is tried every kHandoverNearPeriod
// steps, with the planning radii alone (the agents' slow final approach is left out). Static
// obstacles only. Negative: never.
inline constexpr int kPlanningControlStride = 2;
inline constexpr int kHandoverPeriod = 10;
inline constexpr double kHandoverSpeed = 0.9;
inline constexpr double kHandoverNearRadius = 0.5;  // [m]
inline constexpr int kHandoverNearPeriod = 2;
Rollout planning_rollout(const Policy& policy, const Scenario& scenario, std::uint64_t seed,
                         double obstacle_inflation = kDefaultObstacleInflation,
                         double obstacle_inflation_top = kDefaultObstacleInflationTop,
                         const Deadline& deadline = {}, double handover_clearance = -1.0);

// The straight way from q to the target as `planning_rollout` hands over (samples at the control
// period after time t0, the target last, with the statics' tensions where there are any, else
// mid-range), or nothing when it does not pass as planning_rollout says.
std::optional<Trajectory> straight_handover(const Scenario& scenario, const Configuration& q,
                                            double t0, double clearance);

}  // namespace ctap::rl
