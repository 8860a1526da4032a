#include "ctap/api/options.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <sstream>
#include <type_traits>

#include <nlohmann/json.hpp>

#include "ctap/api/api.hpp"

namespace ctap {

namespace {

std::string number_text(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

std::string join(const std::vector<std::string>& names, const char* sep) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : sep) + n;
  return out;
}

// a number in [lo, hi] (the ends in or out), else OptionError saying what was expected
void check_range(const char* field, double v, double lo, bool lo_in, double hi, bool hi_in,
                 const std::string& expected) {
  const bool ok = (lo_in ? v >= lo : v > lo) && (hi_in ? v <= hi : v < hi);  // NaN fails
  if (!ok) throw OptionError(field, "expected " + expected + ", got " + number_text(v));
}

void check_choice(const char* field, const std::string& v, const std::vector<std::string>& names) {
  for (const std::string& n : names)
    if (n == v) return;
  throw OptionError(field, "expected one of " + join(names, ", ") + ", got '" + v + "'");
}

constexpr double kInf = std::numeric_limits<double>::infinity();

Option entry(const char* field, const char* key, const char* flag, const char* help,
             decltype(Option::value) value, bool negated = false,
             std::vector<std::string> choices = {}) {
  Option o{field, key, flag, help, value, negated, std::move(choices)};
  return o;
}

}  // namespace

void PlanOptions::validate() const {
  check_choice("planner", planner, planner_names());
  check_range("time_limit_s", time_limit_s, 0.0, true, kInf, true, "seconds >= 0 (0: none)");
  check_range("optimizer.certificate_screening", optimizer.certificate_screening, 0.0, true, kInf,
              false, "a distance >= 0 m (0: every body)");
  if (optimizer.max_iterations < 1)
    throw OptionError("optimizer.max_iterations",
                      "expected at least 1, got " + std::to_string(optimizer.max_iterations));
  check_choice("optimizer.linear_solver", optimizer.linear_solver, optim::linear_solver_names());
  check_range("sampler.time_limit", sampler.time_limit, 0.0, false, kInf, false, "seconds > 0");
  check_choice("sampler.planner", sampler.planner, sampling::sampler_planner_names());
  if (route.ways < 1 || route.ways > 8)
    throw OptionError("route.ways", "expected 1 to 8 ways, got " + std::to_string(route.ways));
  check_range("learned.inflation", learned.inflation, 0.0, true, 1.0, false,
              "a margin in [0, 1) m");
  check_range("learned.inflation_top", learned.inflation_top, 0.0, true, 1.0, false,
              "a margin in [0, 1) m");
  check_choice("marl.route", marl.route, marl_route_names());
  check_choice("hybrid.start", hybrid.start, hybrid_start_names());
  check_range("hybrid.handover", hybrid.handover, -kInf, false, 10.0, true,
              "a clearance <= 10 m (negative: no handover)");
  check_range("replan.period", replan.period, 0.0, false, kTimeLimit, true,
              "seconds in (0, 60] of simulated time");
  check_range("replan.horizon", replan.horizon, 0.0, true, kTimeLimit, true,
              "seconds in [0, 60] of simulated time");
  check_choice("replan.timing", replan.timing, replan_timing_names());
  check_choice("replan.obstacles", replan.obstacles, replan_obstacle_names());
  check_range("replan.cycle_budget", replan.cycle_budget, 0.0, false, kTimeLimit, true,
              "seconds in (0, 60]");
  if (replan.iterations < 1)
    throw OptionError("replan.iterations",
                      "expected at least 1, got " + std::to_string(replan.iterations));
  check_range("sim.sensor_noise", sim.sensor_noise, 0.0, true, 1.0, true, "a noise in [0, 1] m");
  if (sim.failed_actuator < -1)
    throw OptionError("sim.failed_actuator", "expected -1 (none) or an actuator index >= 0, got " +
                                                 std::to_string(sim.failed_actuator));
  if (!(sim.failure_time >= 0.0))
    throw OptionError("sim.failure_time", "expected seconds >= 0 of simulated time, got " +
                                              number_text(sim.failure_time));
  check_range("sim.payload_mass_scale", sim.payload_mass_scale, 0.0, false, 10.0, true,
              "a factor in (0, 10]");
  for (double k : sim.aerial_length_scale)
    check_range("sim.aerial_length_scale", k, 0.0, false, 10.0, true, "factors in (0, 10]");
}

std::vector<Option> options_of(PlanOptions& o) {
  return {
      entry("seed", "seed", "--seed",
            "Seed of the sampling, the learned rollouts and the simulation", &o.seed),
      entry(
          "time_limit_s", "time_limit", "--time-limit",
          "Wall-clock seconds of planning (0: none): an offline planner stops by then with status "
          "time_limit and the best it has (not executed); marl and replan end their episode",
          &o.time_limit_s),
      entry("optimizer.exact_hessian", "exact_hessian", "--lbfgs",
            "Optimizer: a limited-memory Hessian instead of the exact one",
            &o.optimizer.exact_hessian, true),
      entry("optimizer.max_iterations", "max_iterations", "--max-iterations",
            "Optimizer: Ipopt's iteration limit per solve", &o.optimizer.max_iterations),
      entry(
          "optimizer.certificate_screening", "certificate_screening", "--certificate-screening",
          "[m] Every optimizer solve certifies only the swept bodies (platform, UAV or cable over "
          "an "
          "interval, against an obstacle) this near their obstacle along its guess, solving again "
          "when one left out comes too near (0: every body; a solve from the route seed, in "
          "opt-route and auto, keeps 0.3 m unless this is 0)",
          &o.optimizer.certificate_screening),
      entry("optimizer.linear_solver", "linear_solver", "--linear-solver",
            "The KKT solver inside Ipopt: ldl (SuiteSparse AMD + LDL, thread-safe) or mumps",
            &o.optimizer.linear_solver, false, optim::linear_solver_names()),
      entry("optimizer.ipopt", "ipopt", "--ipopt",
            "An Ipopt option of the optimizer planners, NAME=VALUE (repeatable; in Python a dict), "
            "e.g. mu_init=0.01",
            &o.optimizer.ipopt),
      entry(
          "sampler.time_limit", "ompl_time", "--ompl-time",
          "Sampling planners (ompl, opt-ompl, the fallbacks of auto and hybrid): OMPL's budget in "
          "seconds",
          &o.sampler.time_limit),
      entry("sampler.planner", "ompl_planner", "--ompl-planner",
            "Sampling planners: OMPL's planner", &o.sampler.planner, false,
            sampling::sampler_planner_names()),
      entry("route.ways", "route_ways", "--route-ways",
            "opt-route and auto: ways through solved at once on threads (the shortest, then each "
            "next avoiding those before); the one solved in the fewest iterations is kept",
            &o.route.ways),
      entry("learned.policy", "policy", "--policy",
            "Learned planners: the policy file, or guide (each team's hand-written guide alone, no "
            "network); default: of the user's and the shipped policies, the one trained for "
            "the team",
            &o.learned.policy),
      entry("learned.inflation", "marl_inflation", "--marl-inflation",
            "Learned planners: the agents see obstacles this many metres larger on every side",
            &o.learned.inflation),
      entry("learned.inflation_top", "marl_inflation_top", "--marl-inflation-top",
            "Learned planners: ... and this many metres higher", &o.learned.inflation_top),
      entry(
          "marl.route", "marl_route", "--marl-route",
          "marl: the platform route its agents follow: ompl (the straight line where the platform "
          "and the winch cables pass clear, else the sampling planner's platform path, "
          "string-pulled) or none (they head for the target)",
          &o.marl.route, false, marl_route_names()),
      entry("hybrid.start", "hybrid_start", "--hybrid-start",
            "hybrid: how Ipopt starts from the learned guess: resolved (string-pulled where it "
            "detours, its UAV placements, tensions, duration and platform path re-chosen for the "
            "optimizer's cost, multipliers estimated), primal (the guess's point at Ipopt's "
            "defaults) "
            "or estimated (the point with multipliers estimated)",
            &o.hybrid.start, false, hybrid_start_names()),
      entry(
          "hybrid.handover", "hybrid_handover", "--hybrid-handover",
          "[m] hybrid: the learned rollout hands the rest of the way over to the optimizer once it "
          "is a straight line this clear of every obstacle (beyond the planning radii); negative: "
          "the agents drive all the way",
          &o.hybrid.handover),
      entry("replan.period", "replan_period", "--replan-period",
            "replan: simulated seconds between re-solves", &o.replan.period),
      entry("replan.horizon", "replan_horizon", "--replan-horizon",
            "replan: seconds ahead a moving obstacle is swept over (swept), or planned around "
            "where predicting it all the way leaves no plan (timed)",
            &o.replan.horizon),
      entry("replan.timing", "replan_timing", "--replan-timing",
            "replan: how re-solves meet the clock: fixed (the robot keeps to its plan while a "
            "re-solve runs; the new plan, made from where the robot will be, takes effect "
            "--cycle-budget later, rounded up to the control period; deterministic: a longer "
            "solve is counted late, not stopped), wall (the same, the solve stopped at "
            "--cycle-budget of wall time, keeping a feasible iterate or the previous plan) or "
            "paused (the simulation waits for every solve)",
            &o.replan.timing, false, replan_timing_names()),
      entry("replan.obstacles", "replan_obstacles", "--replan-obstacles",
            "replan: how a re-solve sees a moving obstacle: swept (the box it sweeps over the "
            "horizon, static) or timed (moving on at the velocity seen; the re-solve's duration "
            "fixed and each interval kept clear of where the obstacle is then, where that fails "
            "within the horizon only)",
            &o.replan.obstacles, false, replan_obstacle_names()),
      entry("replan.cycle_budget", "cycle_budget", "--cycle-budget",
            "replan: seconds of compute per re-solve (the latency of fixed and wall timing)",
            &o.replan.cycle_budget),
      entry("replan.iterations", "replan_iterations", "--replan-iterations",
            "replan: Ipopt's iteration limit per re-solve attempt (a re-solve with no plan keeps "
            "the previous one; the first plan has --max-iterations)",
            &o.replan.iterations),
      entry("sim.sensor_noise", "sensor_noise", "--sensor-noise",
            "[m] Noise (standard deviation) on the positions the learned agents observe",
            &o.sim.sensor_noise),
      entry("sim.failed_actuator", "failed_actuator", "--failed-actuator",
            "An actuator that stops responding at --failure-time: UAV i (0..) or winch n_uavs + j; "
            "-1: "
            "none",
            &o.sim.failed_actuator),
      entry("sim.failure_time", "failure_time", "--failure-time",
            "Simulated seconds at which --failed-actuator stops responding", &o.sim.failure_time),
      entry("sim.payload_mass_scale", "payload_mass_scale", "--payload-mass-scale",
            "The simulated payload's (platform's) mass over the robot's platform_mass: the "
            "robot off the model the planners are told",
            &o.sim.payload_mass_scale),
      entry("sim.aerial_length_scale", "aerial_length_scale", "--aerial-length-scale",
            "Each simulated UAV cable's length over the robot's, one factor per UAV (e.g. "
            "1.05,0.95; empty: as modelled)",
            &o.sim.aerial_length_scale),
  };
}

std::string option_text(const Option& option) {
  struct Text {
    std::string operator()(double* v) const { return number_text(*v); }
    std::string operator()(int* v) const { return std::to_string(*v); }
    std::string operator()(bool* v) const { return *v ? "true" : "false"; }
    std::string operator()(std::string* v) const { return *v; }
    std::string operator()(std::uint64_t* v) const { return std::to_string(*v); }
    std::string operator()(IpoptSettings* v) const {
      std::string out;
      for (const auto& [k, val] : *v) out += (out.empty() ? "" : ",") + k + "=" + val;
      return out;
    }
    std::string operator()(std::vector<double>* v) const {
      std::string out;
      for (double x : *v) out += (out.empty() ? "" : ",") + number_text(x);
      return out;
    }
  };
  return std::visit(Text{}, option.value);
}

void set_option(const Option& option, const std::string& text) {
  const char* field = option.field;
  auto bad = [&](const std::string& expected) {
    return OptionError(field, "expected " + expected + ", got '" + text + "'");
  };
  struct Set {
    const Option& option;
    const std::string& text;
    const std::function<OptionError(const std::string&)> bad;
    void operator()(double* v) const {
      char* end = nullptr;
      errno = 0;
      const double x = std::strtod(text.c_str(), &end);
      if (text.empty() || *end != '\0' || errno == ERANGE) throw bad("a number");
      *v = x;
    }
    void operator()(int* v) const {
      char* end = nullptr;
      errno = 0;
      const long x = std::strtol(text.c_str(), &end, 10);
      if (text.empty() || *end != '\0' || errno == ERANGE || x < std::numeric_limits<int>::min() ||
          x > std::numeric_limits<int>::max())
        throw bad("an integer");
      *v = static_cast<int>(x);
    }
    void operator()(bool* v) const {
      if (text == "true" || text == "1") {
        *v = true;
      } else if (text == "false" || text == "0") {
        *v = false;
      } else {
        throw bad("true or false");
      }
    }
    void operator()(std::string* v) const {
      if (!option.choices.empty()) check_choice(option.field, text, option.choices);
      *v = text;
    }
    void operator()(std::uint64_t* v) const {
      // (strtoull takes "-1" as 2^64 - 1)
      char* end = nullptr;
      errno = 0;
      const unsigned long long x = std::strtoull(text.c_str(), &end, 10);
      if (text.empty() || text[0] < '0' || text[0] > '9' || *end != '\0' || errno == ERANGE)
        throw bad("an integer in [0, 18446744073709551615]");
      *v = x;
    }
    void operator()(std::vector<double>* v) const {
      std::vector<double> out;  // (empty text: the empty list)
      for (size_t at = 0; !text.empty() && at <= text.size();) {
        const size_t comma = std::min(text.find(',', at), text.size());
        const std::string item = text.substr(at, comma - at);
        char* end = nullptr;
        errno = 0;
        const double x = std::strtod(item.c_str(), &end);
        if (item.empty() || *end != '\0' || errno == ERANGE)
          throw bad("numbers separated by commas");
        out.push_back(x);
        at = comma + 1;
      }
      *v = std::move(out);
    }
    void operator()(IpoptSettings* v) const {
      const size_t eq = text.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
        throw bad("NAME=VALUE (an Ipopt option)");
      v->emplace_back(text.substr(0, eq), text.substr(eq + 1));
    }
  };
  std::visit(Set{option, text, bad}, option.value);
}

nlohmann::json options_json(const PlanOptions& options) {
  PlanOptions copy = options;
  nlohmann::json j = nlohmann::json::object();
  for (const Option& o : options_of(copy)) {
    std::visit(
        [&](auto* v) {
          using T = std::decay_t<decltype(*v)>;
          if constexpr (std::is_same_v<T, IpoptSettings>) {
            nlohmann::json m = nlohmann::json::object();
            for (const auto& [k, val] : *v) m[k] = val;
            j[o.key] = m;
          } else if constexpr (std::is_same_v<T, double>) {
            j[o.key] = std::isfinite(*v) ? nlohmann::json(*v) : nlohmann::json(number_text(*v));
          } else {
            j[o.key] = *v;
          }
        },
        o.value);
  }
  return j;
}

void apply_options_json(PlanOptions& options, const nlohmann::json& j) {
  for (const Option& o : options_of(options)) {
    if (!j.contains(o.key)) continue;
    const nlohmann::json& v = j.at(o.key);
    if (auto* ipopt = std::get_if<IpoptSettings*>(&o.value)) {
      (*ipopt)->clear();
      for (const auto& [k, val] : v.items()) (*ipopt)->emplace_back(k, val.get<std::string>());
    } else if (auto* list = std::get_if<std::vector<double>*>(&o.value); list && v.is_array()) {
      std::string text;
      for (const nlohmann::json& x : v) text += (text.empty() ? "" : ",") + x.dump();
      set_option(o, text);
    } else {
      set_option(o, v.is_string() ? v.get<std::string>() : v.dump());
    }
  }
}

}  // namespace ctap
