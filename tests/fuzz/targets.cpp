#include "fuzz/targets.hpp"

#include <cstdlib>
#include <iostream>

#include <nlohmann/json.hpp>

#include "ctap/model/coltrans.hpp"
#include "ctap/model/scenario.hpp"
#include "ctap/model/yaml.hpp"
#include "ctap/rl/policy.hpp"
#include "ctap/rl/train_config.hpp"

namespace ctap::fuzz {

namespace {

std::string text_of(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// a property of what parsed that does not hold: a bug, reported the way a crash is
[[noreturn]] void broken(const std::string& what) {
  std::cerr << "fuzz target: " << what << "\n";
  std::abort();
}

}  // namespace

void scenario(const std::uint8_t* data, std::size_t size) {
  try {
    const Scenario s = parse_scenario(text_of(data, size), "fuzz.json");
    const nlohmann::json j = to_json(s);
    if (to_json(scenario_from_json(j, "round trip")) != j)
      broken("a scenario does not read back as written");
  } catch (const InputError&) {
  }
}

void coltrans(const std::uint8_t* data, std::size_t size) {
  try {
    const Scenario s =
        coltrans_scenario(parse_yaml_subset(text_of(data, size), "fuzz.yaml"), "fuzz.yaml");
    const nlohmann::json j = to_json(s);
    if (to_json(scenario_from_json(j, "round trip")) != j)
      broken("an imported problem does not read back as written");
  } catch (const InputError&) {
  }
}

void suite(const std::uint8_t* data, std::size_t size) {
  try {
    const Suite s = parse_suite(text_of(data, size), "fuzz.json");
    const nlohmann::json j = to_json(s);
    if (to_json(parse_suite(j.dump(), "round trip")) != j)
      broken("a suite does not read back as written");
  } catch (const InputError&) {
  }
}

void train_config(const std::uint8_t* data, std::size_t size) {
  try {
    const rl::TrainConfig c =
        rl::TrainConfig::from_json(parse_json_text(text_of(data, size), "fuzz.json"), "fuzz.json");
    if (rl::TrainConfig::from_json(c.to_json(), "round trip").to_json() != c.to_json())
      broken("a training config does not read back as written");
  } catch (const InputError&) {
  }
}

void policy(const std::uint8_t* data, std::size_t size) {
  // The file ends in a checksum of the rest, which random mutations nearly always break: an
  // input whose first byte is even (a policy file's is 'C', odd) loses it and gets the rest's
  // correct checksum appended, so that the parser behind the check is reached too.
  std::string bytes = text_of(data, size);
  if (!bytes.empty() && !(bytes[0] & 1)) {
    bytes.erase(0, 1);
    const std::uint64_t h = rl::policy_checksum(bytes);
    bytes.append(reinterpret_cast<const char*>(&h), sizeof h);
  }
  try {
    const rl::Policy p = rl::parse_policy(bytes, "fuzz.ctp");
    const Eigen::VectorXf zero = Eigen::VectorXf::Zero(p.observation_size());
    for (const rl::Mlp& m : p.actors)
      if (m.forward(zero).size() != m.output_size())
        broken("an actor's output size is not its last layer's");
  } catch (const InputError&) {
  }
}

void checkpoint(const std::uint8_t* data, std::size_t size) {
  try {
    const rl::CheckpointState st = rl::CheckpointState::from_json(
        parse_json_text(text_of(data, size), "state.json"), "state.json");
    if (rl::CheckpointState::from_json(st.to_json(), "round trip").to_json() != st.to_json())
      broken("checkpoint metadata does not read back as written");
  } catch (const InputError&) {
  }
}

const std::vector<NamedTarget>& targets() {
  static const std::vector<NamedTarget> all{{"scenario", scenario},         {"suite", suite},
                                            {"train_config", train_config}, {"policy", policy},
                                            {"checkpoint", checkpoint},     {"coltrans", coltrans}};
  return all;
}

}  // namespace ctap::fuzz
