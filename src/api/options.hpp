// How to plan: what every planner shares, and one options struct per planner (declared beside
// it). The command line and Python set the same fields through one table (options_of), with the
// same names, defaults and checks.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "ctap/optim/optimizer.hpp"
#include "ctap/planners/hybrid.hpp"
#include "ctap/planners/learned.hpp"
#include "ctap/planners/marl.hpp"
#include "ctap/planners/replan.hpp"
#include "ctap/sampling/corridor.hpp"
#include "ctap/sampling/sampler.hpp"
#include "ctap/sim/simulator.hpp"

namespace ctap {

struct PlanOptions {
  std::string planner = "auto";  // one of planner_names()
  std::uint64_t seed = 1;        // of the sampling, the learned rollouts and the simulation
  // [s] of wall time (<= 0 or infinite: none). Offline planners stop planning by then with status
  // time_limit and the best they have as the plan, not executed; online ones (marl, replan) end
  // their episode, simulation included.
  double time_limit_s = 0.0;
  optim::OptimizerOptions optimizer;  // every planner that runs the optimizer
  sampling::SamplerOptions sampler;   // ompl, opt-ompl, and where auto and hybrid fall back
  sampling::CorridorOptions route;    // the route seed of opt-route and auto
  LearnedOptions learned;             // marl, hybrid, and replan's second warm start
  MarlOptions marl;
  HybridOptions hybrid;
  ReplanOptions replan;
  SimOptions sim;  // the simulation that executes and judges (its seed is `seed`)

  // Throws OptionError naming the field (e.g. "optimizer.certificate_screening") and what was
  // expected, for the first value out of its range.
  void validate() const;
};

// Bad input in one option: `field` names it in PlanOptions; what() is "field: message".
class OptionError : public InputError {
 public:
  OptionError(std::string field, const std::string& message)
      : InputError(field + ": " + message), field_(std::move(field)), message_(message) {}
  const std::string& field() const { return field_; }
  const std::string& message() const { return message_; }  // without the field

 private:
  std::string field_, message_;
};

using IpoptSettings = std::vector<std::pair<std::string, std::string>>;

// One option as the library, the command line and Python name it.
struct Option {
  const char* field;  // in PlanOptions, e.g. "optimizer.certificate_screening"
  const char* key;    // the Python keyword and the key in results, e.g. "certificate_screening"
  const char* flag;   // the command line's, e.g. "--certificate-screening"
  const char* help;
  std::variant<double*, int*, bool*, std::string*, std::uint64_t*, IpoptSettings*,
               std::vector<double>*>
      value;                         // (a list of numbers: comma-separated on the command line)
  bool negated = false;              // a flag that sets the bool false (--lbfgs: exact_hessian)
  std::vector<std::string> choices;  // the values a string may take (empty: any)
};

// Every option a user sets, pointing into `options` (planner aside: one per plan() call).
std::vector<Option> options_of(PlanOptions& options);
// The option's value as text ("0.15", "true", "ldl", "mu_init=0.01,tol=1e-8", "1.05,0.95").
std::string option_text(const Option& option);
// Sets the option from text as the command line gives it; OptionError when it does not parse.
void set_option(const Option& option, const std::string& text);
// Every option by key (what results and summaries record), and back.
nlohmann::json options_json(const PlanOptions& options);
void apply_options_json(PlanOptions& options, const nlohmann::json& j);

}  // namespace ctap
