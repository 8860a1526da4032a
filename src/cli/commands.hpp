// The ctap subcommands. Each returns the process exit status (0 done, 2 bad input, 1 internal).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "model/scenario.hpp"

namespace ctap::cli {

// `--ipopt NAME=VALUE` (repeatable) as (name, value) pairs; the optimizer checks names and values.
inline std::vector<std::pair<std::string, std::string>> ipopt_pairs(
    const std::vector<std::string>& args) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const std::string& a : args) {
    const size_t eq = a.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == a.size())
      throw InputError("--ipopt: expected NAME=VALUE (an Ipopt option), got '" + a + "'");
    out.emplace_back(a.substr(0, eq), a.substr(eq + 1));
  }
  return out;
}
// `--planners a,b,c`: the names in order; InputError naming `flag` for an empty list or entry, an
// unknown planner (with the known ones) or one named twice.
std::vector<std::string> planner_list(const std::string& text, const std::string& flag);
// An output folder, created before any planning; InputError naming `flag` and the folder when it
// cannot be (a file of that name, no permission, an empty name).
void make_output_folder(const std::string& dir, const std::string& flag);

inline const char* kInflationHelp =
    "Learned planners: the agents see obstacles this many metres larger on every side";
inline const char* kInflationTopHelp = "Learned planners: ... and this many metres higher";
inline const char* kMarlRouteHelp =
    "marl: the platform route its agents follow: ompl (the straight line where the platform and "
    "the winch cables pass clear, else the sampling planner's platform path, string-pulled) or "
    "none (they head for the target)";
inline const char* kCertificateScreeningHelp =
    "[m] Every optimizer solve certifies only the swept bodies (platform, UAV or cable over an "
    "interval, against an obstacle) this near their obstacle along its guess, solving again when "
    "one left out comes too near (0: every body; a solve from the route seed, in opt-route and "
    "auto, keeps 0.3 m unless this is 0)";
inline const char* kHybridStartHelp =
    "Hybrid: how Ipopt starts from the learned guess: resolved (its platform path string-pulled "
    "where it is over 1.1 x the pulled one's length; its UAV placements, tensions, duration and "
    "platform path then re-chosen for the optimizer's cost, then multipliers "
    "estimated at barrier 1e-6, or at 1e-3 where that estimate's KKT residual exceeds 0.05, "
    "and solved with Ipopt's monotone barrier update and fast steps), "
    "primal (the guess's point at Ipopt's defaults) or estimated (the point with multipliers "
    "estimated at barrier 1e-4)";
inline const char* kHybridHandoverHelp =
    "[m] Hybrid: the learned rollout hands the rest of the way over to the optimizer once it is a "
    "straight line this clear of every obstacle (beyond the planning radii), checked at the start "
    "and every 2 s (within 0.5 m of the target every 0.4 s, with the planning radii alone); "
    "negative: the agents drive all the way";
inline const char* kIpoptHelp =
    "Set an Ipopt option of the optimizer planners, NAME=VALUE (repeatable), e.g. mu_init=0.01";

inline const char* kOmplTimeHelp =
    "Sampling planners (ompl, opt-ompl, the hybrid's fallback): OMPL's budget in seconds";
inline const char* kLinearSolverHelp =
    "The KKT solver inside Ipopt: ldl (SuiteSparse AMD + LDL, thread-safe) or mumps";

void add_check(CLI::App& app);
void add_suite(CLI::App& app);
void add_import(CLI::App& app);
void add_plan(CLI::App& app);
void add_bench(CLI::App& app);
void add_train(CLI::App& app);
void add_compare(CLI::App& app);

}  // namespace ctap::cli
