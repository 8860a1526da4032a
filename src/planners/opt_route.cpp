#include "ctap/planners/opt_route.hpp"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <limits>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "ctap/optim/outcome.hpp"
#include "ctap/optim/screening.hpp"
#include "ctap/optim/warm_start.hpp"

namespace ctap {

namespace {

// [m] The certificate screening distance from a route seed among poles or walls
// (OptimizerOptions::certificate_screening; 0 there, every body, is kept): the seed runs along
// the margins of the gaps, and the solution's bodies move farther from their seed's places than
// from a straight line's. Among boxes the UAVs fly over, the optimizer's own distance.
constexpr double kRouteCertificateScreening = 0.3;

// Ipopt iterations a way runs alone before the next way through joins it (and that way's
// handicap): most ways are solved within it, and only the hard ones pay for a second
constexpr int kRouteWayStagger = 40;

// Among poles or walls, the route seed is first solved on coarse knots (kCoarseKnotSpacing metres
// of platform motion per interval), every planning radius kCoarseCushion larger and to a looser
// tolerance (among boxes the UAVs fly over it costs more than it saves); the full
// solve starts from that plan, multipliers estimated at barrier kFromCoarseMu. The coarse solve
// finds the way's shape and duration at a fraction of the cost per iteration, and its cushion
// leaves the full solve's bodies off their margins (docs/tuning.md, "Coarse knots first"). A
// coarse solve that runs past kCoarseMaxIterations in a solve (rare: most that do end
// infeasible) is given up for the full solve from the seed itself.
constexpr double kCoarseKnotSpacing = 0.25;  // [m]
constexpr int kCoarseMinIntervals = 8;
constexpr int kCoarseMaxIterations = 150;
constexpr double kCoarseCushion = 0.01;  // [m]
constexpr double kCoarseTolerance = 1e-3, kCoarseAcceptableTolerance = 1e-2;
constexpr double kFromCoarseMu = 1e-3;

// The coarse solve of a route seed, or nullopt where it gives no plan or would not be coarser
// than half the full solve's knots; its iterations and time go to `spent`.
std::optional<Trajectory> coarse_plan(const Scenario& scenario,
                                      const optim::OptimizerOptions& options,
                                      const Trajectory& seed, optim::OptimizerResult* spent) {
  optim::OptimizerOptions coarse = options;
  coarse.transcription.knot_spacing = kCoarseKnotSpacing;
  coarse.transcription.min_intervals = kCoarseMinIntervals;
  coarse.tolerance = kCoarseTolerance;
  coarse.acceptable_tolerance = kCoarseAcceptableTolerance;
  coarse.max_iterations = std::min(coarse.max_iterations, kCoarseMaxIterations);
  if (options.transcription.intervals > 0 ||
      2 * optim::interval_count(scenario, coarse.transcription) >
          optim::interval_count(scenario, options.transcription))
    return std::nullopt;
  Scenario cushioned = scenario;
  BodyRadii& r = cushioned.robot.planning;
  r.platform += kCoarseCushion;
  r.uav += kCoarseCushion;
  r.cable += kCoarseCushion;
  *spent = optim::optimize_screened(cushioned, coarse, seed, "route (coarse knots)");
  if (!spent->ok()) return std::nullopt;
  return spent->plan;
}

}  // namespace

namespace {

// Whether `route` goes anywhere farther than `radius` from the routes of the first `count` ways.
bool another_way(const std::vector<Vec3>& route, const std::vector<sampling::CorridorResult>& ways,
                 size_t count, double radius) {
  for (const Vec3& p : route) {
    bool near = false;
    for (size_t k = 0; k < count; ++k)
      near = near || sampling::distance_to_route(ways[k].route, p) <= radius;
    if (!near) return true;
  }
  return count == 0;
}

}  // namespace

std::vector<sampling::CorridorResult> route_candidates(const Scenario& scenario,
                                                       sampling::CorridorOptions corridor) {
  std::vector<sampling::CorridorResult> out;
  corridor.avoid.clear();
  for (int k = 0; k < std::max(1, corridor.ways); ++k) {
    sampling::CorridorResult r = sampling::corridor_guess(scenario, corridor);
    if (!r.found) {
      if (out.empty()) out.push_back(std::move(r));  // (the first one's reason)
      break;
    }
    if (!another_way(r.route, out, out.size(), corridor.avoid_radius)) break;
    corridor.avoid.push_back(r.route);
    out.push_back(std::move(r));
  }
  return out;
}

int raced_iterations(int way, int iterations) {
  return way * kRouteWayStagger + iterations;
}

PlanOutcome solve_route(const Scenario& scenario, optim::OptimizerOptions options,
                        const sampling::CorridorResult& seed) {
  bool walls = false;  // poles or walls the UAVs cannot fly over
  for (const Obstacle& o : scenario.obstacles)
    walls = walls || sampling::spans_uav_height(scenario.robot, o.bounds());
  if (options.certificate_screening > 0.0 && walls)
    options.certificate_screening = kRouteCertificateScreening;
  if (!seed.found) {
    PlanOutcome o;
    o.failure = seed.out_of_time ? PlanStatus::kTimeLimit : PlanStatus::kInfeasible;
    o.initial_guess = "route";
    o.guess = Guess::kRoute;
    o.note = seed.reason;
    return o;
  }
  optim::OptimizerResult coarse;
  const std::optional<Trajectory> refined =
      walls ? coarse_plan(scenario, options, seed.guess, &coarse) : std::nullopt;
  optim::OptimizerOptions full = options;
  if (refined) {
    optim::WarmStart& start = optim::edit_warm_start(full);
    start.estimate_multipliers = true;
    start.estimated_mu = kFromCoarseMu;
  }
  PlanOutcome o = optim::plan_from(scenario, full, refined ? *refined : seed.guess, Guess::kRoute);
  if (refined && !o.ok && o.failure != PlanStatus::kTimeLimit) {  // (a lost race stops at once)
    // from the coarse plan no plan: from the seed itself, as without the coarse solve
    PlanOutcome again = optim::plan_from(scenario, options, seed.guess, Guess::kRoute);
    again.iterations += o.iterations;
    again.solver_time_s += o.solver_time_s;
    again.note = again.note.empty() ? "no plan from the coarse one; from the seed"
                                    : "no plan from the coarse one; from the seed; " + again.note;
    o = std::move(again);
  }
  if (coarse.iterations > 0) {
    o.coarse_iterations = coarse.iterations;
    o.iterations += coarse.iterations;
    o.solver_time_s += coarse.ipopt_time_s;
    std::ostringstream why;
    why << "coarse knots first (" << coarse.intervals << " intervals, " << coarse.iterations
        << " iterations, " << optim::to_string(coarse.status) << ")";
    o.note = o.note.empty() ? why.str() : why.str() + "; " + o.note;
  }
  if (seed.placements_invalid > 0) {
    const std::string why = "the route seed has " + std::to_string(seed.placements_invalid) +
                            " waypoints without a valid formation";
    o.note = o.note.empty() ? why : why + "; " + o.note;
  }
  return o;
}

PlanOutcome plan_from_route(const Scenario& scenario, optim::OptimizerOptions options,
                            sampling::CorridorOptions corridor, const Deadline& deadline,
                            bool* no_way) {
  corridor.deadline = deadline;
  options.deadline = deadline;
  corridor.avoid.clear();
  // (one slot per way, each filled before its solve starts: the solves read only their own)
  const int ways = std::max(1, corridor.ways);
  std::vector<sampling::CorridorResult> seeds(ways);
  seeds[0] = sampling::corridor_guess(scenario, corridor);
  if (no_way) *no_way = seeds[0].no_way;
  if (!seeds[0].found || ways == 1) return solve_route(scenario, options, seeds[0]);
  int n = 1;  // the ways found
  // Way k joins once way k - 1 has taken kRouteWayStagger iterations without a plan (or ended
  // without one), and races with a handicap of k x kRouteWayStagger iterations: a solve stops once
  // its handicapped count exceeds that of a way already solved. The way with the fewest (the
  // first of them on a tie) is never stopped, and none that could have won is left out, so the
  // answer is that of route_candidates' ways solved one by one (solve_route), whatever the timing.
  std::atomic<int> fewest{std::numeric_limits<int>::max()};
  std::vector<PlanOutcome> outcomes(ways);
  std::vector<int> used(ways, 0);  // each way's iterations so far, over all its solves
  std::mutex m;
  std::condition_variable cv;
  int ready = 0;  // the last way whose successor may start
  auto solve = [&](int k) {
    optim::OptimizerOptions o = options;
    const int handicap = k * kRouteWayStagger;
    o.proceed = [&, k, handicap](int iteration) {
      if (iteration > 0 && ++used[k] == kRouteWayStagger) {
        const std::lock_guard<std::mutex> lock(m);
        ready = std::max(ready, k + 1);
        cv.notify_all();
      }
      return handicap + used[k] <= fewest.load();
    };
    outcomes[k] = solve_route(scenario, o, seeds[k]);
    if (outcomes[k].ok) {
      const int mine = handicap + outcomes[k].iterations;
      int now = fewest.load();
      while (mine < now && !fewest.compare_exchange_weak(now, mine)) {
      }
    }
    const std::lock_guard<std::mutex> lock(m);
    ready = std::max(ready, k + 1);
    cv.notify_all();
  };
  std::vector<std::thread> threads;
  threads.emplace_back(solve, 0);
  for (int k = 1; k < ways; ++k) {
    {
      std::unique_lock<std::mutex> lock(m);
      cv.wait(lock, [&] { return ready >= k; });
    }
    // (a way whose handicap alone reaches a plan's count cannot win)
    if (fewest.load() <= k * kRouteWayStagger) break;
    corridor.avoid.push_back(seeds[k - 1].route);
    sampling::CorridorResult r = sampling::corridor_guess(scenario, corridor);
    if (!r.found || !another_way(r.route, seeds, n, corridor.avoid_radius)) break;
    seeds[k] = std::move(r);
    n = k + 1;
    threads.emplace_back(solve, k);
  }
  for (std::thread& t : threads) t.join();
  int best = -1;
  auto count = [&](int k) { return raced_iterations(k, outcomes[k].iterations); };
  for (int k = 0; k < n; ++k)
    if (outcomes[k].ok && (best < 0 || count(k) < count(best))) best = k;
  PlanOutcome o = outcomes[best < 0 ? 0 : best];
  if (n > 1) {
    const std::string way =
        "way " + std::to_string((best < 0 ? 0 : best) + 1) + " of " + std::to_string(n) + " raced";
    o.note = o.note.empty() ? way : way + "; " + o.note;
  }
  return o;
}

PlanOutcome RoutePlanner::plan(const Scenario& scenario) {
  const Deadline deadline = Deadline::after(time_limit_s_);
  bool no_way = false;
  PlanOutcome o = plan_from_route(scenario, options_, corridor_, deadline, &no_way);
  if (o.ok || no_way || o.failure == PlanStatus::kTimeLimit || o.iterations >= 0) return o;
  // the search could not tell: the optimizer from the straight line
  const std::string why = o.note;
  optim::OptimizerOptions options = options_;
  options.deadline = deadline;
  o = optim::plan_from(scenario, options, std::nullopt, Guess::kStraightLine);
  o.fell_back_from.push_back(Guess::kRoute);
  o.note = o.note.empty() ? why + "; solved from the straight line" : why + "; " + o.note;
  return o;
}

}  // namespace ctap
