// A random policy of the right shape for the default robot, for tests.
#pragma once

#include <cmath>

#include "model/env.hpp"
#include "model/random.hpp"
#include "rl/policy.hpp"

namespace ctap::rl {

inline Policy random_policy(std::uint64_t seed, const std::vector<int>& hidden = {32, 32}) {
  Rng rng(seed);
  Policy p;
  const int obs = observation_size_for(RobotParams{});
  const std::vector<int> outs{3, 3, 2};
  const char* names[] = {"aerial_0", "aerial_1", "ground"};
  for (int a = 0; a < 3; ++a) {
    Mlp m;
    int prev = obs;
    std::vector<int> sizes = hidden;
    sizes.push_back(outs[a]);
    for (int h : sizes) {
      Eigen::MatrixXf W(h, prev);
      for (int i = 0; i < W.size(); ++i)
        W.data()[i] = static_cast<float>(rng.normal() / std::sqrt(prev));
      Eigen::VectorXf b(h);
      for (int i = 0; i < h; ++i) b[i] = static_cast<float>(0.1 * rng.normal());
      m.weights.push_back(W);
      m.biases.push_back(b);
      prev = h;
    }
    p.actors.push_back(m);
    p.agents.push_back(names[a]);
  }
  p.header["n_aerial"] = 2;
  p.header["n_ground"] = 2;
  return p;
}

}  // namespace ctap::rl
