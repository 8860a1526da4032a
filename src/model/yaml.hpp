// The subset of YAML that robotics problem files use, read into JSON values: block mappings and
// sequences by indentation, flow sequences and mappings ([1, 2], {a: 1}, across lines), plain and
// quoted scalars, comments. Anchors, aliases, tags, block scalars and several documents are
// refused by name. Errors are InputError "SOURCE: line N: what", nesting is limited to
// kMaxJsonDepth levels and the text to kMaxInputBytes.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace ctap {

nlohmann::json parse_yaml_subset(const std::string& text, const std::string& source);

}  // namespace ctap
