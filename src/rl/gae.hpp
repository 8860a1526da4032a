// Generalized advantage estimation (Schulman et al. 2016) over one environment's rollout, as
// MAPPO uses it: no libtorch, so that it can be checked by hand.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <vector>

namespace ctap::rl {

// Advantages of a rollout of T steps: rewards[t] (a truncated episode's last reward already holds
// gamma x the value of where it was cut off), values[t] = V(s_t), ended[t] = 1 where an episode
// ended after step t (nothing is bootstrapped across it), last_value = V(s_T) for the step after
// the rollout (used unless the last step ended an episode).
//   delta_t = r_t + gamma (1 - ended_t) V(s_{t+1}) - V(s_t)
//   A_t     = delta_t + gamma lambda (1 - ended_t) A_{t+1}
// The value targets are A_t + V(s_t).
inline std::vector<double> gae(const std::vector<double>& rewards,
                               const std::vector<double>& values,
                               const std::vector<std::uint8_t>& ended, double last_value,
                               double gamma, double lambda) {
  const size_t T = rewards.size();
  if (values.size() != T || ended.size() != T)
    throw std::invalid_argument("gae: rewards, values and ended differ in length");
  std::vector<double> adv(T);
  double next_adv = 0.0, next_value = last_value;
  for (size_t k = T; k-- > 0;) {
    const double keep = ended[k] ? 0.0 : 1.0;
    const double delta = rewards[k] + gamma * keep * next_value - values[k];
    adv[k] = delta + gamma * lambda * keep * next_adv;
    next_adv = adv[k];
    next_value = values[k];
  }
  return adv;
}

}  // namespace ctap::rl
