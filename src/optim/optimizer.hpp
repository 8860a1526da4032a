// The centralized optimizer: direct transcription solved with Ipopt (no Ipopt types here).
#pragma once

#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "ctap/model/scenario.hpp"
#include "ctap/model/stopwatch.hpp"
#include "ctap/model/trajectory.hpp"
#include "ctap/optim/transcription.hpp"

namespace ctap::optim {

struct WarmStart;  // optim/warm_start.hpp

struct OptimizerOptions {
  TranscriptionOptions transcription;  // knots, cost weights, certificates
  bool exact_hessian = true;           // false: Ipopt's limited-memory quasi-Newton
  double tolerance = 1e-6;             // Ipopt's tol
  double acceptable_tolerance = 1e-4;  // Ipopt's acceptable_tol
  int max_iterations = 400;
  double max_cpu_time = 10.0;  // [s] of the solving thread's CPU time
  // Stop by this moment with kTimeLimit and the iterate reached: no iteration is begun that would
  // end after it, judged by the longest of the recent ones.
  Deadline deadline;
  // Asked before each solve's setup (0) and at each Ipopt iteration (0, 1, ...) whether to go on;
  // false stops the solve with status kStopped (unset: always on). Solves racing each other stop
  // the losers.
  std::function<bool(int iteration)> proceed;
  // [m] Certify only the swept bodies this near their obstacle (beyond their margins) at the
  // guess's knots; where a solution brings a body left out nearer than its margin, solve again
  // with the bodies near that solution too, and a third time (or after a failed solve) with all.
  // 0: every body.
  double certificate_screening = 0.15;
  // The KKT solver inside Ipopt: "ldl" (AMD + LDL, optim/kkt_solver.hpp; safe in threads) or
  // "mumps" (Debian's sequential MUMPS, whose solves in different threads take turns).
  std::string linear_solver = "ldl";
  // Any other Ipopt option by name, applied last ("name", "value"); an unknown name or a value of
  // the wrong type is an InputError.
  std::vector<std::pair<std::string, std::string>> ipopt;
  int print_level = 0;
  bool derivative_test = false;         // Ipopt's second-order derivative checker (slow)
  bool warm_start_multipliers = false;  // start from the `Multipliers` given to optimize()

  // How Ipopt starts from the guess, as ctap's hybrid and replanning planners choose it
  // (internal); unset: Ipopt's barrier from 0.1 with ctap's adaptive update.
  std::shared_ptr<const WarmStart> warm_start;
};

// The values of OptimizerOptions::linear_solver.
inline std::vector<std::string> linear_solver_names() {
  return {"ldl", "mumps"};
}

// kStopped: OptimizerOptions::proceed said no
enum class SolveStatus {
  kSolved,
  kAcceptable,
  kInfeasible,
  kIterationLimit,
  kTimeLimit,
  kFailed,
  kStopped
};
const char* to_string(SolveStatus s);

// Multipliers of a solve, for warm-starting the next one on the same transcription.
struct Multipliers {
  Eigen::VectorXd z_lower, z_upper, constraints;
};

struct OptimizerResult {
  SolveStatus status = SolveStatus::kFailed;
  std::string ipopt_status;  // Ipopt's own name, e.g. "Solve_Succeeded"
  int iterations = 0;
  double solve_time_s = 0.0;   // wall time of the Ipopt call, setup included
  double ipopt_time_s = 0.0;   // of which inside Ipopt (its iterations and linear algebra)
  long ipopt_clock_reads = 0;  // Ipopt's profiling-clock reads, served by ctap's (ipopt_solver.cpp)
  double objective = 0.0;
  double constraint_violation = 0.0;
  std::string initial_guess;  // which start was used
  int intervals = 0;
  int variables = 0, constraints = 0;
  Trajectory plan;  // the knots as a trajectory
  Eigen::VectorXd x;
  Multipliers multipliers;
  bool deadline_passed = false;        // kTimeLimit came from OptimizerOptions::deadline
  bool time_indexed = false;           // the moving obstacles were time-indexed (fixed_duration)
  double obstacle_horizon = INFINITY;  // [s] time-indexed, moving ones kept clear of until then
  bool ok() const { return status == SolveStatus::kSolved || status == SolveStatus::kAcceptable; }
};

// Solve one scenario. `guess` is any trajectory (nullopt: the straight line). `x0`, when given
// with the transcription's size, is the whole initial point instead (tensions and certificates
// included, e.g. a previous solution of a solve with certificate_screening 0: a start x0 or
// `multipliers` certifies every body); `multipliers` go with it (warm_start_multipliers). A start
// point or multipliers of another size are ignored, and initial_guess says so.
OptimizerResult optimize(const Scenario& scenario, const OptimizerOptions& options,
                         const std::optional<Trajectory>& guess = std::nullopt,
                         const std::string& guess_name = "straight line",
                         const Multipliers* multipliers = nullptr,
                         const Eigen::VectorXd* x0 = nullptr);

}  // namespace ctap::optim
