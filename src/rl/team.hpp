// Decentralized execution: each agent decides alone from its own observation, on its own thread,
// with its own copy of its actor. Agents share no state and send no messages; the only contact is
// the world (its sensors give an agent its observation, its actuator takes its action).
#pragma once

#include <memory>
#include <vector>

#include "ctap/rl/policy.hpp"

namespace ctap::rl {

class DecentralizedTeam {
 public:
  // threaded: one thread per agent; otherwise the agents run one after another on the caller's
  // thread (same actions, for comparison and for machines without threads to spare). A residual
  // policy's agents add their network's correction to their guide's action (guide.hpp), each
  // computing its guide for `robot` from its own observation.
  DecentralizedTeam(const Policy& policy, bool threaded, const RobotParams& robot = {});
  ~DecentralizedTeam();
  DecentralizedTeam(const DecentralizedTeam&) = delete;
  DecentralizedTeam& operator=(const DecentralizedTeam&) = delete;

  int size() const;
  // Hand each agent its observation (a copy into that agent's own mailbox) and collect the actions.
  std::vector<Eigen::VectorXf> act(const std::vector<Eigen::VectorXf>& observations);
  // Every decision's latency per agent [s], measured on the agent's own thread around its forward
  // pass (and its guide).
  std::vector<std::vector<double>> latencies() const;

 private:
  struct Agent;
  std::vector<std::unique_ptr<Agent>> agents_;
  bool threaded_;
};

}  // namespace ctap::rl
