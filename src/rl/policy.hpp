// The deployed policy: one actor per agent, evaluated with Eigen alone (no libtorch), loaded from
// a documented file.
//
// File format (little-endian), "ctap policy v1":
//   8 bytes   magic "CTAPPOL\0"
//   u32       format version (1)
//   u32       length of the JSON header in bytes
//   JSON      {"agents": [{"name": "aerial_0", "layers": [37, 256, 256, 256, 3]}, ...],
//              "activation": "leaky_relu", "negative_slope": 0.01, "output": "tanh",
//              "observation_size": 37, "n_aerial": 2, "n_ground": 2, "training": {...}}
//   float32   per agent, per layer: W (out x in, row-major), then b (out)
//   u64       FNV-1a hash of every byte before it
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "ctap/model/robot.hpp"

namespace ctap::rl {

// A multilayer perceptron: leaky-ReLU hidden layers, tanh output.
struct Mlp {
  std::vector<Eigen::MatrixXf> weights;  // [layer] out x in
  std::vector<Eigen::VectorXf> biases;
  float negative_slope = 0.01f;

  int input_size() const { return static_cast<int>(weights.front().cols()); }
  int output_size() const { return static_cast<int>(weights.back().rows()); }
  Eigen::VectorXf forward(const Eigen::VectorXf& x) const;  // std::invalid_argument: wrong size
};

struct Policy {
  std::vector<std::string> agents;
  std::vector<Mlp> actors;
  nlohmann::json header;  // the file's JSON header (training configuration and provenance)
  int observation_size() const { return actors.empty() ? 0 : actors.front().input_size(); }
};

// An untrained policy of the right shape for `robot` (Gaussian weights scaled by 1/sqrt(fan-in)),
// seeded: a baseline, a fixture for tests, a start for experiments.
Policy random_policy(const RobotParams& robot, const std::vector<int>& hidden, std::uint64_t seed);

// Throws InputError naming the file and what is wrong (not a policy file, version, sizes,
// truncated, checksum mismatch).
Policy load_policy(const std::string& path);
// The same from the file's bytes, `source` naming them in messages.
Policy parse_policy(const std::string& bytes, const std::string& source);
// The checksum a policy file ends with (64-bit FNV-1a of everything before it).
std::uint64_t policy_checksum(const std::string& bytes);
void save_policy(const Policy& policy, const std::string& path);

}  // namespace ctap::rl
