// The guide of a residual policy: a hand-written decentralized controller that every agent
// computes alone from its own observation, to which the agent's network adds a learned
// correction (residual reinforcement learning: Johannink et al. 2019, Silver et al. 2018).
//
// Every agent works out the same team intent from what it observes: a platform velocity toward
// the target that a box near any body or cable stops from moving into it (and pushes away from
// it by the `repel` share) and that slides along a box that blocks the way; a standing box's
// push on a winch cable starts nearer than `influence` where the cable passes it closer with the
// platform at the target (the route's point ahead, when following a route), so the push does not
// hold the platform off its target; each UAV keeps its cable taut in its current direction and
// eases off when its cable's tension nears its rating; each winch reels at the rate that the
// platform's motion asks of its cable and pays out or reels in toward a moderate tension. The
// agent then takes its own part of that intent. With the same observation every agent derives
// the same intent, so the team coordinates without messages; with noisy sensors their intents
// differ as their observations do.
#pragma once

#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "ctap/model/robot.hpp"

namespace ctap {

struct ObservationLayout;
namespace rl {
struct Policy;
}

struct GuideConfig {
  double speed = 0.15;        // [m/s] the platform's speed toward the target
  double slow_radius = 0.3;   // [m] inside it the speed falls linearly toward the target ...
  double min_speed = 0.25;    // ... down to this fraction of the speed
  double fade_radius = 0.6;   // [m] inside it the boxes' push fades linearly ...
  double min_fade = 0.0;      // ... down to this fraction at the target
  double repel = 0.0;         // the share of the push added to the platform's motion (the rest
                              // only stops motion into a box)
  double aerial_repel = 0.5;  // the same for each UAV's own push
  // [m] a box blocking the platform with its top at most this above it: over it, else around
  double over_height = 0.6;
  double influence = 0.2;         // [m] clearance (over the planning radius) where pushing starts,
  double least_influence = 0.08;  // [m] or nearer, down to this, where the target leaves less room
  double push = 0.3;              // [m/s] the push at zero clearance
  double taut_gain = 1.0;         // [1/s] UAV correction toward its cable's length
  double aerial_tension = 0.6;    // fraction of the rating above which a UAV eases off
  double ground_tension = 0.15;   // fraction of the rating each winch regulates toward
  double tension_gain = 0.2;      // [m/s] per unit of tension fraction off the above
  // the residual's share: the action is guide + residual_scale * network, clamped to [-1, 1]
  double residual_scale = 0.5;
  nlohmann::json to_json() const;
  // a policy header's "guide"; InputError naming `source` when bad
  static GuideConfig from_json(const nlohmann::json& j, const std::string& source);
};

// Agent `agent`'s guide action (in [-1, 1], scaled as the environment's actions) from its
// observation in `layout` (version 2 or 3).
Eigen::VectorXf guide_action(const RobotParams& robot, const ObservationLayout& layout,
                             const GuideConfig& config, const Eigen::VectorXf& observation,
                             int agent);

// A residual policy's action: the guide's plus residual_scale x the network's `residual`
// (clamped to [-1, 1] first), clamped to [-1, 1].
Eigen::VectorXf residual_action(const RobotParams& robot, const ObservationLayout& layout,
                                const GuideConfig& config, const Eigen::VectorXf& observation,
                                int agent, const Eigen::VectorXf& residual);

// The guide alone as a policy for `robot`'s team (observation layout 2, the 4 nearest boxes):
// every agent's network outputs zero, so each agent acts as its guide. The hand-written baseline
// beside the learned policies (`--policy guide`).
rl::Policy guide_policy(const RobotParams& robot, const GuideConfig& config = {});

}  // namespace ctap
