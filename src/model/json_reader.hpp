// A strict reader over a JSON value that knows its key path: what every ctap file reader uses to
// name the key of a bad value (scenario files, suites, imported problem files).
#pragma once

#include <cmath>
#include <cstdint>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "ctap/model/geometry.hpp"
#include "ctap/model/scenario.hpp"

namespace ctap {

// A strict reader over a JSON value that knows its key path, for messages such as
// "case.json: obstacles[0].size: expected 3 non-negative numbers, got [-1,0.4,0.8]".
class JsonReader {
 public:
  using json = nlohmann::json;
  JsonReader(const json& j, std::string source, std::string path)
      : j_(j), source_(std::move(source)), path_(std::move(path)) {}

  [[noreturn]] void fail(const std::string& expected) const {
    throw InputError(source_ + ": " + (path_.empty() ? "top level" : path_) + ": expected " +
                     expected + ", got " + shown(j_));
  }
  [[noreturn]] void fail_plain(const std::string& what) const {
    throw InputError(source_ + ": " + (path_.empty() ? "top level" : path_) + ": " + what);
  }

  void require_object(const std::set<std::string>& allowed) const {
    if (!j_.is_object()) fail("an object");
    for (const auto& [key, value] : j_.items())
      if (!allowed.count(key)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        throw InputError(source_ + ": " + child_path(key) + ": unknown key (allowed: " + list +
                         ")");
      }
  }
  bool has(const std::string& key) const { return j_.contains(key); }
  JsonReader operator[](const std::string& key) const {
    if (!j_.contains(key)) throw InputError(source_ + ": " + child_path(key) + ": missing key");
    return {j_.at(key), source_, child_path(key)};
  }
  JsonReader at(size_t i) const {
    return {j_.at(i), source_, path_ + "[" + std::to_string(i) + "]"};
  }
  // the size of an array, at most `max` (ctap's input limits: scenario.hpp)
  size_t array_size(const std::string& expected, size_t max = SIZE_MAX) const {
    if (!j_.is_array()) fail(expected);
    if (j_.size() > max)
      fail_plain("expected " + expected + ", at most " + std::to_string(max) + " of them, got " +
                 std::to_string(j_.size()));
    return j_.size();
  }

  double number(const std::string& expected = "a finite number") const {
    if (!j_.is_number()) fail(expected);
    const double v = j_.get<double>();
    if (!std::isfinite(v)) fail(expected);
    return v;
  }
  double positive() const {
    const double v = number("a positive number");
    if (!(v > 0)) fail("a positive number");
    return v;
  }
  double non_negative() const {
    const double v = number("a non-negative number");
    if (v < 0) fail("a non-negative number");
    return v;
  }
  std::string string() const {
    if (!j_.is_string()) fail("a string");
    return j_.get<std::string>();
  }
  Vec3 vec3(bool non_negative = false) const {
    const std::string expected =
        non_negative ? "3 non-negative numbers [x, y, z]" : "3 finite numbers [x, y, z]";
    if (!j_.is_array() || j_.size() != 3) fail(expected);
    Vec3 v;
    for (int k = 0; k < 3; ++k) {
      const json& e = j_[k];
      if (!e.is_number() || !std::isfinite(e.get<double>())) fail(expected);
      v[k] = e.get<double>();
      if (non_negative && v[k] < 0) fail(expected);
    }
    return v;
  }
  std::vector<Vec3> vec3_list(size_t max) const {
    const size_t n = array_size("a list of [x, y, z] positions", max);
    std::vector<Vec3> out;
    for (size_t i = 0; i < n; ++i) out.push_back(at(i).vec3());
    return out;
  }
  const std::string& path() const { return path_; }
  const std::string& source() const { return source_; }

 private:
  std::string child_path(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }
  static std::string shown(const json& j) {
    // (strings from other readers, YAML's, may hold bytes that are not UTF-8: shown replaced)
    std::string s = j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    // show marked non-finite tokens as they were written: "<marker>NaN" -> NaN
    const std::string marker = std::string("\"") + kNonFinite;
    for (size_t p = s.find(marker); p != std::string::npos; p = s.find(marker, p)) {
      s.erase(p, marker.size());
      const size_t close = s.find('"', p);
      if (close != std::string::npos) s.erase(close, 1);
    }
    if (s.size() > 80) s = s.substr(0, 77) + "...";
    return s;
  }

 public:
  static constexpr const char* kNonFinite = "__ctap_non_finite__:";

 private:
  const json& j_;
  std::string source_, path_;
};

}  // namespace ctap
