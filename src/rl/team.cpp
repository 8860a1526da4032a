#include "ctap/rl/team.hpp"

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "ctap/rl/rollout.hpp"

namespace ctap::rl {

struct DecentralizedTeam::Agent {
  Mlp actor;  // this agent's own copy
  // a residual policy's guide, computed by the agent from its own observation
  bool guided = false;
  RobotParams robot;
  EnvConfig env;  // its observation layout and guide
  int index = 0;
  std::mutex m;
  std::condition_variable cv;
  Eigen::VectorXf inbox, outbox;
  bool has_input = false, has_output = false, stop = false;
  std::vector<double> latency;
  std::thread thread;

  void decide() {
    const auto t0 = std::chrono::steady_clock::now();
    Eigen::VectorXf action = actor.forward(inbox);
    if (guided) action = residual_action(robot, env.observation, env.guide, inbox, index, action);
    const auto t1 = std::chrono::steady_clock::now();
    latency.push_back(std::chrono::duration<double>(t1 - t0).count());
    outbox = std::move(action);
  }
  void run() {
    std::unique_lock<std::mutex> lock(m);
    for (;;) {
      cv.wait(lock, [&] { return has_input || stop; });
      if (stop) return;
      has_input = false;
      decide();
      has_output = true;
      cv.notify_all();
    }
  }
};

DecentralizedTeam::DecentralizedTeam(const Policy& policy, bool threaded, const RobotParams& robot)
    : threaded_(threaded) {
  EnvConfig env;
  configure_for(policy, env);
  for (const Mlp& actor : policy.actors) {
    auto a = std::make_unique<Agent>();
    a->actor = actor;
    a->guided = env.guided;
    a->robot = robot;
    a->env = env;
    a->index = static_cast<int>(agents_.size());
    agents_.push_back(std::move(a));
  }
  if (threaded_)
    for (auto& a : agents_) a->thread = std::thread([p = a.get()] { p->run(); });
}

DecentralizedTeam::~DecentralizedTeam() {
  for (auto& a : agents_) {
    {
      std::lock_guard<std::mutex> lock(a->m);
      a->stop = true;
    }
    a->cv.notify_all();
    if (a->thread.joinable()) a->thread.join();
  }
}

int DecentralizedTeam::size() const {
  return static_cast<int>(agents_.size());
}

std::vector<Eigen::VectorXf> DecentralizedTeam::act(
    const std::vector<Eigen::VectorXf>& observations) {
  const int n = size();
  if (!threaded_) {
    std::vector<Eigen::VectorXf> out;
    for (int i = 0; i < n; ++i) {
      agents_[i]->inbox = observations.at(i);
      agents_[i]->decide();
      out.push_back(agents_[i]->outbox);
    }
    return out;
  }
  for (int i = 0; i < n; ++i) {
    std::lock_guard<std::mutex> lock(agents_[i]->m);
    agents_[i]->inbox = observations.at(i);
    agents_[i]->has_input = true;
    agents_[i]->cv.notify_all();
  }
  std::vector<Eigen::VectorXf> out(n);
  for (int i = 0; i < n; ++i) {
    std::unique_lock<std::mutex> lock(agents_[i]->m);
    agents_[i]->cv.wait(lock, [&] { return agents_[i]->has_output; });
    agents_[i]->has_output = false;
    out[i] = agents_[i]->outbox;
  }
  return out;
}

std::vector<std::vector<double>> DecentralizedTeam::latencies() const {
  std::vector<std::vector<double>> l;
  for (const auto& a : agents_) l.push_back(a->latency);
  return l;
}

}  // namespace ctap::rl
