#include "ctap/rl/policy.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "ctap/model/random.hpp"
#include "ctap/model/scenario.hpp"
#include "ctap/rl/env.hpp"
#include "ctap/rl/guide.hpp"

namespace ctap::rl {

std::uint64_t policy_checksum(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ULL;  // 64-bit FNV-1a
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

namespace {

constexpr char kMagic[8] = {'C', 'T', 'A', 'P', 'P', 'O', 'L', '\0'};
constexpr std::uint32_t kVersion = 1;

template <class T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

}  // namespace

Eigen::VectorXf Mlp::forward(const Eigen::VectorXf& x) const {
  if (x.size() != input_size())
    throw std::invalid_argument("Mlp::forward: " + std::to_string(x.size()) + " inputs, expected " +
                                std::to_string(input_size()));
  Eigen::VectorXf h = x;
  const size_t n = weights.size();
  for (size_t l = 0; l < n; ++l) {
    Eigen::VectorXf z = biases[l];
    z.noalias() += weights[l] * h;
    if (l + 1 < n) {
      h = z.cwiseMax(negative_slope * z);  // leaky ReLU (slope < 1)
    } else {
      h = z.array().tanh();
    }
  }
  return h;
}

Policy random_policy(const RobotParams& robot, const std::vector<int>& hidden, std::uint64_t seed) {
  Rng rng(seed);
  Policy p;
  const int obs = observation_size_for(robot);
  for (int a = 0; a < robot.n_aerial() + (robot.n_ground() > 0 ? 1 : 0); ++a) {
    const bool aerial = a < robot.n_aerial();
    Mlp m;
    std::vector<int> sizes = hidden;
    sizes.push_back(aerial ? 3 : robot.n_ground());
    int prev = obs;
    for (int h : sizes) {
      Eigen::MatrixXf W(h, prev);
      for (Eigen::Index i = 0; i < W.size(); ++i)
        W.data()[i] = static_cast<float>(rng.normal() / std::sqrt(static_cast<double>(prev)));
      Eigen::VectorXf b(h);
      for (int i = 0; i < h; ++i) b[i] = static_cast<float>(0.1 * rng.normal());
      m.weights.push_back(W);
      m.biases.push_back(b);
      prev = h;
    }
    p.actors.push_back(std::move(m));
    p.agents.push_back(aerial ? "aerial_" + std::to_string(a) : "ground");
  }
  p.header["observation"] = ObservationLayout{}.to_json();
  p.header["n_aerial"] = robot.n_aerial();
  p.header["n_ground"] = robot.n_ground();
  return p;
}

void save_policy(const Policy& policy, const std::string& path) {
  nlohmann::json header = policy.header;
  header["agents"] = nlohmann::json::array();
  for (size_t a = 0; a < policy.actors.size(); ++a) {
    std::vector<int> layers{policy.actors[a].input_size()};
    for (const auto& W : policy.actors[a].weights) layers.push_back(static_cast<int>(W.rows()));
    header["agents"].push_back({{"name", policy.agents[a]}, {"layers", layers}});
  }
  header["activation"] = "leaky_relu";
  header["negative_slope"] = policy.actors.front().negative_slope;
  header["output"] = "tanh";
  header["observation_size"] = policy.observation_size();
  const std::string text = header.dump();
  std::string bytes(kMagic, 8);
  put(bytes, kVersion);
  put(bytes, static_cast<std::uint32_t>(text.size()));
  bytes += text;
  for (const Mlp& m : policy.actors)
    for (size_t l = 0; l < m.weights.size(); ++l) {
      // row-major
      const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> W = m.weights[l];
      bytes.append(reinterpret_cast<const char*>(W.data()), W.size() * sizeof(float));
      bytes.append(reinterpret_cast<const char*>(m.biases[l].data()),
                   m.biases[l].size() * sizeof(float));
    }
  put(bytes, policy_checksum(bytes));
  write_text_file_atomic(path, bytes);
}

Policy load_policy(const std::string& path) {
  return parse_policy(read_text_file(path), path);
}

Policy parse_policy(const std::string& bytes, const std::string& path) {
  auto fail = [&](const std::string& what) { throw InputError(path + ": " + what); };
  if (bytes.size() < 8 + 8 + 8 || std::memcmp(bytes.data(), kMagic, 8) != 0)
    fail("not a ctap policy file (expected the magic bytes CTAPPOL)");
  std::uint32_t version = 0, len = 0;
  std::memcpy(&version, bytes.data() + 8, 4);
  std::memcpy(&len, bytes.data() + 12, 4);
  if (version != kVersion)
    fail("policy format version " + std::to_string(version) + ", expected " +
         std::to_string(kVersion));
  std::uint64_t stored = 0;
  std::memcpy(&stored, bytes.data() + bytes.size() - 8, 8);
  if (policy_checksum(bytes.substr(0, bytes.size() - 8)) != stored)
    fail("checksum mismatch: the file is corrupt or truncated");
  if (16 + static_cast<size_t>(len) > bytes.size() - 8) fail("header length beyond the file");
  Policy p;
  p.header = parse_json_text(bytes.substr(16, len), path + ": header");
  // a residual policy's guide settings checked here, where the file can be named
  if (p.header.contains("guide")) GuideConfig::from_json(p.header.at("guide"), path + ": header");
  size_t pos = 16 + len;
  const size_t end = bytes.size() - 8;
  try {
    // numbers checked before they are converted (nlohmann casts out-of-range ones unchecked)
    const nlohmann::json& s = p.header.at("negative_slope");
    if (!s.is_number() || !(std::abs(s.get<double>()) < 1e3))
      fail("negative_slope: expected a slope");
    const float slope = s.get<float>();
    if (!p.header.at("agents").is_array()) fail("agents: expected a list");
    for (const auto& a : p.header.at("agents")) {
      const nlohmann::json& sizes = a.at("layers");
      if (!sizes.is_array() ||
          !std::all_of(sizes.begin(), sizes.end(), [](const nlohmann::json& v) {
            return v.is_number_integer() && v.get<std::int64_t>() > 0 &&
                   v.get<std::int64_t>() <= std::numeric_limits<int>::max();
          }))
        fail("agents: layers: expected a list of positive integer sizes");
      const auto layers = sizes.get<std::vector<int>>();
      if (layers.size() < 2)
        fail("agent " + a.at("name").get<std::string>() + ": fewer than 2 layer sizes");
      Mlp m;
      m.negative_slope = slope;
      for (size_t l = 0; l + 1 < layers.size(); ++l) {
        const int in = layers[l], out = layers[l + 1];
        if (in <= 0 || out <= 0) fail("layer sizes must be positive");
        // (bounded before multiplying: the weights must fit in the file anyway)
        if (static_cast<size_t>(in) > end || static_cast<size_t>(out) > end)
          fail("a layer size beyond the file's size");
        const size_t need = (static_cast<size_t>(in) * out + out) * sizeof(float);
        if (pos + need > end) fail("weights end before the sizes in the header say");
        Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> W(out, in);
        std::memcpy(W.data(), bytes.data() + pos, static_cast<size_t>(in) * out * sizeof(float));
        pos += static_cast<size_t>(in) * out * sizeof(float);
        Eigen::VectorXf b(out);
        std::memcpy(b.data(), bytes.data() + pos, out * sizeof(float));
        pos += out * sizeof(float);
        m.weights.push_back(W);
        m.biases.push_back(b);
      }
      p.agents.push_back(a.at("name").get<std::string>());
      p.actors.push_back(std::move(m));
    }
  } catch (const nlohmann::json::exception& e) {
    fail(std::string("header lacks a field: ") + e.what());
  }
  if (pos != end) fail("weights do not match the sizes in the header (extra bytes)");
  if (p.actors.empty()) fail("no agents");
  for (const Mlp& m : p.actors)
    if (m.input_size() != p.observation_size()) fail("agents disagree on the observation size");
  return p;
}

}  // namespace ctap::rl
