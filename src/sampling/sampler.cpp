// OMPL planning in the CTAP configuration space: platform position x (polar angle, azimuth) of
// each UAV on its cable sphere.
#include "ctap/sampling/sampler.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SO2StateSpace.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>

#include "ctap/model/random.hpp"
#include "ctap/model/stopwatch.hpp"

namespace ctap::sampling {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

struct Space {
  const RobotParams* robot;
  std::shared_ptr<ob::CompoundStateSpace> space;
  double max_polar;

  // Two UAVs alone hold the platform at rest only in a vertical plane through it: the second
  // UAV's azimuth is the first's plus pi (its own coordinate is unused), so that samples can be
  // valid at all.
  bool opposed() const { return robot->n_aerial() == 2 && robot->n_ground() == 0; }

  Configuration to_configuration(const ob::State* s) const {
    const auto* cs = s->as<ob::CompoundState>();
    Configuration q;
    const auto* pos = cs->as<ob::RealVectorStateSpace::StateType>(0);
    q.platform = Vec3(pos->values[0], pos->values[1], pos->values[2]);
    for (int i = 0; i < robot->n_aerial(); ++i) {
      const double th = cs->as<ob::RealVectorStateSpace::StateType>(1 + 2 * i)->values[0];
      const double ph = i == 1 && opposed()
                            ? cs->as<ob::SO2StateSpace::StateType>(2)->value + M_PI
                            : cs->as<ob::SO2StateSpace::StateType>(2 + 2 * i)->value;
      q.aerial.push_back(q.platform + robot->aerial_cable_lengths[i] *
                                          Vec3(std::sin(th) * std::cos(ph),
                                               std::sin(th) * std::sin(ph), std::cos(th)));
    }
    return q;
  }
  void from_configuration(const Configuration& q, ob::State* s) const {
    auto* cs = s->as<ob::CompoundState>();
    auto* pos = cs->as<ob::RealVectorStateSpace::StateType>(0);
    for (int c = 0; c < 3; ++c) pos->values[c] = q.platform[c];
    for (int i = 0; i < robot->n_aerial(); ++i) {
      const Vec3 d = (q.aerial[i] - q.platform).normalized();
      cs->as<ob::RealVectorStateSpace::StateType>(1 + 2 * i)->values[0] =
          std::min(std::acos(std::clamp(d.z(), -1.0, 1.0)), max_polar);
      cs->as<ob::SO2StateSpace::StateType>(2 + 2 * i)->value = std::atan2(d.y(), d.x());
    }
  }
};

// Uniform sampling with the project's seeded generator, so plans repeat exactly per seed.
class SeededSampler : public ob::StateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, const Space& geo, std::uint64_t seed)
      : ob::StateSampler(space), geo_(geo), rng_(seed) {}
  void sampleUniform(ob::State* s) override {
    auto* cs = s->as<ob::CompoundState>();
    const auto& b = geo_.space->getSubspace(0)->as<ob::RealVectorStateSpace>()->getBounds();
    auto* pos = cs->as<ob::RealVectorStateSpace::StateType>(0);
    for (int c = 0; c < 3; ++c) pos->values[c] = rng_.uniform(b.low[c], b.high[c]);
    for (int i = 0; i < geo_.robot->n_aerial(); ++i) {
      // uniform on the spherical cap
      const double cz = rng_.uniform(std::cos(geo_.max_polar), 1.0);
      cs->as<ob::RealVectorStateSpace::StateType>(1 + 2 * i)->values[0] = std::acos(cz);
      cs->as<ob::SO2StateSpace::StateType>(2 + 2 * i)->value = rng_.uniform(-M_PI, M_PI);
    }
  }
  void sampleUniformNear(ob::State* s, const ob::State* near, double distance) override {
    sampleUniform(s);
    space_->interpolate(near, s,
                        std::min(1.0, distance / std::max(1e-9, space_->distance(near, s))), s);
  }
  void sampleGaussian(ob::State* s, const ob::State* mean, double stddev) override {
    sampleUniformNear(s, mean, std::abs(rng_.normal()) * stddev);
  }

 private:
  const Space& geo_;
  Rng rng_;
};

// deterministic shortcutting: seeded random pairs of waypoints, a shortcut kept when its motion is
// valid; a bounded number of attempts (not a time limit) so the result repeats per seed, unless
// the deadline ends it first (false then)
bool shortcut(const ob::SpaceInformationPtr& si, og::PathGeometric& path, Rng& rng, int attempts,
              const Deadline& deadline) {
  for (int attempt = 0; attempt < attempts; ++attempt) {
    if (deadline.passed()) return false;
    auto& states = path.getStates();
    const int n = static_cast<int>(states.size());
    if (n < 3) break;
    int i = static_cast<int>(rng.uniform() * n), j = static_cast<int>(rng.uniform() * n);
    if (i > j) std::swap(i, j);
    if (j - i < 2) continue;
    if (!si->checkMotion(states[i], states[j])) continue;
    for (int k = i + 1; k < j; ++k) si->freeState(states[k]);
    states.erase(states.begin() + i + 1, states.begin() + j);
  }
  return true;
}

// The configuration space of a scenario with its validity checker (clearance with `radii`).
// Pinned in memory: its callbacks hold `this`.
struct Problem {
  Space geo;
  std::unique_ptr<og::SimpleSetup> ss;
  std::uint64_t sampler_count = 0;
  Problem(const Problem&) = delete;
  Problem& operator=(const Problem&) = delete;
  Problem(const Scenario& scenario, const SamplerOptions& options, const BodyRadii& radii)
      : geo{&scenario.robot, std::make_shared<ob::CompoundStateSpace>(),
            options.max_polar_deg * M_PI / 180} {
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    const RobotParams& robot = scenario.robot;
    for (const Vec3& a : scenario.start_aerial) {
      const Vec3 d = (a - scenario.start).normalized();
      geo.max_polar = std::max(geo.max_polar, std::acos(std::clamp(d.z(), -1.0, 1.0)));
    }
    auto pos = std::make_shared<ob::RealVectorStateSpace>(3);
    ob::RealVectorBounds bounds(3);
    for (int c = 0; c < 3; ++c) {
      bounds.setLow(c, robot.workspace.lo[c]);
      bounds.setHigh(c, robot.workspace.hi[c]);
    }
    bounds.setLow(2, std::max(robot.workspace.lo.z(), robot.min_height_platform));
    pos->setBounds(bounds);
    geo.space->addSubspace(pos, 1.0);
    for (int i = 0; i < robot.n_aerial(); ++i) {
      auto polar = std::make_shared<ob::RealVectorStateSpace>(1);
      polar->setBounds(0.0, geo.max_polar);
      const double L = robot.aerial_cable_lengths[i];
      geo.space->addSubspace(polar, L);  // weights make angles roughly metres of UAV motion
      // (an unused coordinate weighs next to nothing in distances)
      geo.space->addSubspace(std::make_shared<ob::SO2StateSpace>(),
                             i == 1 && geo.opposed() ? 1e-3 * L : 0.5 * L);
    }
    const std::uint64_t seed = options.seed;
    geo.space->setStateSamplerAllocator([this, seed](const ob::StateSpace* s) {
      return std::make_shared<SeededSampler>(s, geo, Rng::derive(seed, sampler_count++));
    });
    ss = std::make_unique<og::SimpleSetup>(geo.space);
    const std::vector<Obstacle>* obstacles = &scenario.obstacles;
    ss->setStateValidityChecker([this, obstacles, radii](const ob::State* s) {
      return check_configuration(*geo.robot, *obstacles, geo.to_configuration(s), radii,
                                 geo.robot->planning_tension_fraction)
          .valid();
    });
    ss->getSpaceInformation()->setStateValidityCheckingResolution(options.resolution);
  }
  // shortcut, densify, shortcut again (later shortcuts can start from mid-segment points), then
  // densify to the output spacing and time-parameterise; `shortened` false when the deadline cut
  // the shortcutting short
  Trajectory finish(og::PathGeometric& path, const SamplerOptions& options, int* states,
                    bool* shortened) {
    const auto& si = ss->getSpaceInformation();
    Rng rng(Rng::derive(options.seed, 77));
    *shortened = shortcut(si, path, rng, options.shortcut_attempts / 2, options.deadline);
    path.interpolate(std::max<unsigned>(2, static_cast<unsigned>(std::ceil(path.length() / 0.1))));
    *shortened =
        *shortened && shortcut(si, path, rng, options.shortcut_attempts / 2, options.deadline);
    path.interpolate(std::max<unsigned>(
        2, static_cast<unsigned>(std::ceil(path.length() / options.waypoint_spacing))));
    std::vector<Configuration> configs;
    for (const ob::State* s : path.getStates()) configs.push_back(geo.to_configuration(s));
    *states = static_cast<int>(configs.size());
    return time_parameterize(*geo.robot, configs, options.speed_margin);
  }
};

// Goal placement g of sample_path (seeded): a valid configuration at the target, if found.
std::optional<Configuration> goal_placement(const Scenario& scenario, const SamplerOptions& options,
                                            int g) {
  return find_placement(scenario.robot, scenario.obstacles, scenario.target,
                        Rng::derive(options.seed, 1000 + g), 1500);
}

}  // namespace

SamplerResult sample_path(const Scenario& scenario, const SamplerOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const RobotParams& robot = scenario.robot;
  SamplerResult result;
  Problem problem(scenario, options, robot.planning);
  const Space& geo = problem.geo;
  og::SimpleSetup& ss = *problem.ss;
  const auto& si = ss.getSpaceInformation();

  ob::ScopedState<> start(geo.space);
  geo.from_configuration(scenario.start_configuration(), start.get());
  ss.setStartState(start);
  auto goals = std::make_shared<ob::GoalStates>(si);
  for (int g = 0; g < options.goal_placements && !options.deadline.passed(); ++g) {
    const auto place = goal_placement(scenario, options, g);
    if (!place) continue;
    ob::ScopedState<> s(geo.space);
    geo.from_configuration(*place, s.get());
    if (si->isValid(s.get())) goals->addState(s);
  }
  if (!goals->hasStates() || !si->isValid(start.get())) {
    result.out_of_time = options.deadline.passed();
    result.status = result.out_of_time   ? "Time limit (placing the goal)"
                    : goals->hasStates() ? "Invalid start"
                                         : "Invalid goal";
    result.time_s = seconds_since(t0);
    return result;
  }
  ss.setGoal(goals);

  ob::PlannerPtr planner;
  if (options.planner == "rrtstar") {
    planner = std::make_shared<og::RRTstar>(si);
  } else if (options.planner == "prm") {
    planner = std::make_shared<og::PRM>(si);
  } else {
    auto rrt = std::make_shared<og::RRTConnect>(si);
    rrt->setNearestNeighbors<ompl::NearestNeighborsLinear>();  // deterministic
    planner = rrt;
  }
  ss.setPlanner(planner);
  const double budget = std::min(options.time_limit, options.deadline.remaining_s());
  const ob::PlannerStatus st = ss.solve(budget);
  result.status = st.asString();
  if (st == ob::PlannerStatus::EXACT_SOLUTION) {
    og::PathGeometric path = ss.getSolutionPath();
    // the platform ends exactly at the target (the goal state's position)
    result.trajectory = problem.finish(path, options, &result.states, &result.shortened);
    result.solved = true;
  } else if (budget < options.time_limit) {
    // stopped by the deadline: the best it has is OMPL's approximate path, as it is
    result.out_of_time = true;
    result.status = "Time limit (" + result.status + ")";
    if (st == ob::PlannerStatus::APPROXIMATE_SOLUTION) {
      std::vector<Configuration> configs;
      for (const ob::State* s : ss.getSolutionPath().getStates())
        configs.push_back(geo.to_configuration(s));
      result.states = static_cast<int>(configs.size());
      result.trajectory = time_parameterize(robot, configs, options.speed_margin);
    }
  }
  result.time_s = seconds_since(t0);
  return result;
}

SamplerResult shortcut_path(const Scenario& scenario, const Trajectory& path,
                            const SamplerOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  SamplerResult result;
  if (path.size() == 0) {
    result.status = "Empty path";
    result.time_s = seconds_since(t0);
    return result;
  }
  const RobotParams& robot = scenario.robot;
  SamplerOptions wide = options;  // the space must hold every state of the path
  for (int k = 0; k < path.size(); ++k)
    for (int i = 0; i < robot.n_aerial(); ++i) {
      const Vec3 d = (path.aerial[i][k] - path.platform[k]).normalized();
      wide.max_polar_deg =
          std::max(wide.max_polar_deg, std::acos(std::clamp(d.z(), -1.0, 1.0)) * 180 / M_PI);
    }
  Problem problem(scenario, wide, robot.planning);
  const auto& si = problem.ss->getSpaceInformation();
  si->setup();  // the motion validator's resolution (solve() does this for sample_path)
  og::PathGeometric geometric(si);
  ob::ScopedState<> s(problem.geo.space);
  for (int k = 0; k < path.size(); ++k) {
    problem.geo.from_configuration(path.configuration(k), s.get());
    geometric.append(s.get());
  }
  // End exactly at the target. Goals, tried in turn: the last configuration carried there (on its
  // cable spheres, repaired onto feasible tensions if need be), then sample_path's seeded
  // placements. The path is cut at its latest valid state with a valid motion to the goal (a
  // rollout's last states may have slack cables, which the planning model does not allow).
  auto& states = geometric.getStates();
  auto join = [&](const Configuration& goal) {
    problem.geo.from_configuration(goal, s.get());
    if (!si->isValid(s.get())) return false;
    for (int k = static_cast<int>(states.size()) - 1; k >= 0; --k) {
      if (!si->isValid(states[k]) || !si->checkMotion(states[k], s.get())) continue;
      for (size_t j = k + 1; j < states.size(); ++j) si->freeState(states[j]);
      states.resize(k + 1);
      geometric.append(s.get());
      return true;
    }
    return false;
  };
  Configuration end = path.configuration(path.size() - 1);
  const Vec3 shift = scenario.target - end.platform;
  end.platform += shift;
  for (Vec3& a : end.aerial) a += shift;
  problem.geo.from_configuration(end, s.get());
  end = problem.geo.to_configuration(s.get());
  if (!check_configuration(robot, scenario.obstacles, end, robot.planning).valid()) {
    const RepairResult fixed = repair_configuration(robot, scenario.obstacles, end, true);
    if (fixed.valid) end = fixed.q;
  }
  bool joined = join(end);
  for (int g = 0; g < options.goal_placements && !joined; ++g)
    if (const auto place = goal_placement(scenario, options, g)) joined = join(*place);
  if (!joined) {
    result.status = "No valid motion from the path to the target";
    result.time_s = seconds_since(t0);
    return result;
  }
  result.trajectory = problem.finish(geometric, options, &result.states, &result.shortened);
  result.solved = true;
  result.status = "Shortcut";
  result.time_s = seconds_since(t0);
  return result;
}

}  // namespace ctap::sampling
