// The scene generators: the seeded paper suite (docs/model.md section 7), cluttered scenes, and the
// wider scenes of the learned planner's training and validation.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "ctap/model/random.hpp"
#include "ctap/model/scenario.hpp"
#include "ctap/model/statics.hpp"
#include "ctap/model/stopwatch.hpp"

namespace ctap {

// One candidate case from its own random stream; nullopt when it must be rejected.
std::optional<Scenario> random_case(Rng& rng, int index, const CaseRanges& ranges) {
  Scenario s;
  const double sx = rng.uniform(ranges.size_lo.x(), ranges.size_hi.x());
  const double sy = rng.uniform(ranges.size_lo.y(), ranges.size_hi.y());
  const double sz = rng.uniform(ranges.size_lo.z(), ranges.size_hi.z());
  // centre uniform in the disc of radius 0.8 m around the origin
  const double rc = ranges.center_radius * std::sqrt(rng.uniform());
  const double ac = rng.uniform(0.0, 2.0 * M_PI);
  const Vec3 center(rc * std::cos(ac), rc * std::sin(ac), 0.0);
  s.obstacles.push_back(Obstacle::cuboid(center, {sx, sy, sz}));
  s.start = {0.0, 0.0, 0.5};
  s.start_aerial = default_aerial_placement(s.robot, s.start);

  // target around the obstacle: behind it (seen from the start) or in front of it
  const bool back = rng.uniform() < 0.5;
  const double toward = std::atan2(center.y(), center.x());
  const double spread = M_PI / 3.0;
  const double psi = toward + (back ? 0.0 : M_PI) + rng.uniform(-spread, spread);
  const Vec3 dir(std::cos(psi), std::sin(psi), 0.0);
  // distance from the centre to the box boundary along dir, plus a gap
  const double reach = std::min(std::abs(0.5 * sx / (std::abs(dir.x()) + 1e-12)),
                                std::abs(0.5 * sy / (std::abs(dir.y()) + 1e-12)));
  const double gap = rng.uniform(0.15, 0.6);
  // behind the building the target is mostly hidden by it; in front anywhere up to 1.2 m
  const double height = rng.uniform(0.3, back ? std::min(1.2, sz + 0.2) : 1.2);
  s.target = center + (reach + gap) * dir;
  s.target.z() = height;

  char name[48];
  std::snprintf(name, sizeof(name), "%s-%03d", ranges.name.c_str(), index);
  s.name = name;

  // reject what no planner could be asked to do
  const RobotParams& robot = s.robot;
  if (!robot.workspace.contains(s.target)) return std::nullopt;
  if ((s.target - s.start).norm() < 0.3) return std::nullopt;
  if ((s.target - s.start).norm() > ranges.target_max_distance) return std::nullopt;
  const ConfigurationCheck start =
      check_configuration(robot, s.obstacles, s.start_configuration(), robot.planning);
  if (!start.valid()) return std::nullopt;
  if (!find_placement(robot, s.obstacles, s.target, Rng::derive(index, 7))) return std::nullopt;
  try {
    validate_scenario(s, "paper suite");
  } catch (const InputError&) {
    return std::nullopt;
  }
  if (!ranges.with_obstacle) s.obstacles.clear();
  return s;
}

namespace {

void check_count(int count, const std::string& suite) {
  if (count < 1 || count > static_cast<int>(kMaxScenarios))
    throw InputError(suite + " suite: count: expected 1 to " + std::to_string(kMaxScenarios) +
                     " cases, got " + std::to_string(count));
}

}  // namespace

Suite generate_paper_suite(int count, std::uint64_t seed) {
  check_count(count, "paper");
  Suite suite;
  suite.name = "paper";
  for (std::uint64_t attempt = 0; static_cast<int>(suite.scenarios.size()) < count; ++attempt) {
    if (stop_requested()) throw Interrupted(suite.name + " suite: stopped");
    Rng rng(Rng::derive(seed, attempt));
    if (auto s = random_case(rng, static_cast<int>(suite.scenarios.size()), CaseRanges{}))
      suite.scenarios.push_back(std::move(*s));
  }
  return suite;
}

std::optional<Scenario> clutter_case(Rng& rng, int index, int boxes) {
  Scenario s;
  s.start = {0.0, 0.0, 0.5};
  s.start_aerial = default_aerial_placement(s.robot, s.start);
  // target in the annulus 0.8-1.6 m around the start, 0.3-1.0 m up
  const double rt = std::sqrt(rng.uniform(0.8 * 0.8, 1.6 * 1.6)), at = rng.uniform(0, 2 * M_PI);
  s.target = {rt * std::cos(at), rt * std::sin(at), rng.uniform(0.3, 1.0)};
  // boxes anywhere in the disc of radius 1.8 m, except over the start and the target
  for (int b = 0; b < boxes; ++b) {
    const double w = rng.uniform(0.08, 0.2), l = rng.uniform(0.08, 0.2);
    const double h = rng.uniform(0.2, 0.7);
    const double rc = 1.8 * std::sqrt(rng.uniform()), ac = rng.uniform(0, 2 * M_PI);
    const Vec3 c(rc * std::cos(ac), rc * std::sin(ac), 0.0);
    const double keep = 0.25 + 0.5 * std::max(w, l);  // horizontal distance from start, target
    if (std::hypot(c.x() - s.start.x(), c.y() - s.start.y()) < keep ||
        std::hypot(c.x() - s.target.x(), c.y() - s.target.y()) < keep) {
      --b;  // drawn again from the same stream
      continue;
    }
    s.obstacles.push_back(Obstacle::cuboid(c, {w, l, h}));
  }
  char name[48];
  std::snprintf(name, sizeof(name), "clutter%d-%03d", boxes, index);
  s.name = name;
  const RobotParams& robot = s.robot;
  if (!robot.workspace.contains(s.target)) return std::nullopt;
  if (!check_configuration(robot, s.obstacles, s.start_configuration(), robot.planning).valid())
    return std::nullopt;
  if (!find_placement(robot, s.obstacles, s.target, Rng::derive(index, 7))) return std::nullopt;
  try {
    validate_scenario(s, "clutter suite");
  } catch (const InputError&) {
    return std::nullopt;
  }
  return s;
}

Suite generate_clutter_suite(int count, int boxes, std::uint64_t seed) {
  check_count(count, "clutter");
  if (boxes < 0 || boxes > static_cast<int>(kMaxObstacles))
    throw InputError("clutter suite: expected 0 to " + std::to_string(kMaxObstacles) +
                     " boxes, got " + std::to_string(boxes));
  Suite suite;
  suite.name = "clutter" + std::to_string(boxes);
  for (std::uint64_t attempt = 0; static_cast<int>(suite.scenarios.size()) < count; ++attempt) {
    if (stop_requested()) throw Interrupted(suite.name + " suite: stopped");
    if (attempt > 1000u * static_cast<std::uint64_t>(count) + 1000u)
      throw InputError("clutter suite: no feasible start and target among " +
                       std::to_string(attempt) + " draws of " + std::to_string(boxes) + " boxes");
    Rng rng(Rng::derive(seed, 0x10000 + attempt));
    if (auto s = clutter_case(rng, static_cast<int>(suite.scenarios.size()), boxes))
      suite.scenarios.push_back(std::move(*s));
  }
  return suite;
}

namespace {

// a box's distance to the segment a-b, measured horizontally (its footprint as a disc)
double footprint_distance(const Vec3& centre, const Vec3& a, const Vec3& b) {
  const Eigen::Vector2d c = centre.head<2>(), p = a.head<2>(), d = b.head<2>() - a.head<2>();
  const double t = std::clamp((c - p).dot(d) / std::max(1e-12, d.squaredNorm()), 0.0, 1.0);
  return (c - (p + t * d)).norm();
}

}  // namespace

std::optional<Scenario> scene_case(Rng& rng, int index, const SceneRanges& r) {
  Scenario s;
  s.robot = r.robot;
  const RobotParams& robot = s.robot;
  const double rs = r.start_radius * std::sqrt(rng.uniform()), as = rng.uniform(0, 2 * M_PI);
  s.start = {rs * std::cos(as), rs * std::sin(as), rng.uniform(r.start_z_lo, r.start_z_hi)};
  s.start_aerial = default_aerial_placement(robot, s.start);
  auto valid_start = [&] {
    return check_configuration(robot, s.obstacles, s.start_configuration(), robot.planning).valid();
  };
  if (!valid_start()) return std::nullopt;
  const TensionSolution load = solve_tensions(robot, s.start, s.start_aerial);
  for (int k = 0; k < robot.n_cables(); ++k)
    if (!load.feasible || load.tensions[k] > r.start_load * robot.tension_max(k))
      return std::nullopt;
  const int boxes = static_cast<int>(std::floor(rng.uniform(r.boxes_lo, r.boxes_hi + 1 - 1e-9)));
  // the target first when a box must stand in its way; else after the boxes, beside one of them
  auto draw_target_anywhere = [&] {
    const double d = rng.uniform(r.target_lo, r.target_hi), a = rng.uniform(0, 2 * M_PI);
    return Vec3(s.start.x() + d * std::cos(a), s.start.y() + d * std::sin(a),
                rng.uniform(r.target_z_lo, r.target_z_hi));
  };
  if (r.block_line) s.target = draw_target_anywhere();
  auto draw_box = [&](bool in_the_way) {
    const Vec3 size(rng.uniform(r.size_lo.x(), r.size_hi.x()),
                    rng.uniform(r.size_lo.y(), r.size_hi.y()),
                    rng.uniform(r.size_lo.z(), r.size_hi.z()));
    Vec3 c;
    if (in_the_way) {
      const double f = rng.uniform(0.3, 0.7), side = r.length_scale * rng.uniform(-0.15, 0.15);
      const Eigen::Vector2d d = (s.target - s.start).head<2>();
      const Eigen::Vector2d n = Eigen::Vector2d(-d.y(), d.x()).normalized();
      const Eigen::Vector2d xy = s.start.head<2>() + f * d + side * n;
      c = {xy.x(), xy.y(), 0.0};
    } else {
      const double rc = r.box_radius * std::sqrt(rng.uniform()), ac = rng.uniform(0, 2 * M_PI);
      c = {rc * std::cos(ac), rc * std::sin(ac), 0.0};
    }
    return Obstacle::cuboid(c, size);
  };
  for (int b = 0; b < boxes; ++b) {
    // a box that touches the start (or, in the way, the target) is drawn again, a few times
    for (int attempt = 0; attempt < 20; ++attempt) {
      s.obstacles.push_back(draw_box(r.block_line && b == 0));
      const bool clear_of_target =
          !r.block_line ||
          s.obstacles.back().distance(s.target) > robot.planning.platform + 0.1 * r.length_scale;
      if (valid_start() && clear_of_target) break;
      s.obstacles.pop_back();
    }
    if (r.block_line && s.obstacles.empty()) return std::nullopt;  // no box in the way fitted
  }
  if (!r.block_line) {
    if (!s.obstacles.empty() && rng.uniform() < r.near_box) {
      // beside a box, on any side, 0.1-0.7 m from its boundary, at any height in range
      const Obstacle& o =
          s.obstacles[static_cast<size_t>(rng.uniform() * s.obstacles.size()) % s.obstacles.size()];
      const Vec3 c = o.bottom_center(), size = o.size();
      const double psi = rng.uniform(0, 2 * M_PI);
      const Vec3 dir(std::cos(psi), std::sin(psi), 0.0);
      const double reach = std::min(0.5 * size.x() / (std::abs(dir.x()) + 1e-12),
                                    0.5 * size.y() / (std::abs(dir.y()) + 1e-12));
      s.target = c + (reach + r.length_scale * rng.uniform(0.1, 0.7)) * dir;
      s.target.z() = rng.uniform(r.target_z_lo, r.target_z_hi);
    } else {
      s.target = draw_target_anywhere();
    }
  }
  char name[48];
  std::snprintf(name, sizeof(name), "%s-%03d", r.name.c_str(), index);
  s.name = name;
  const double distance = (s.target - s.start).norm();
  if (!robot.workspace.contains(s.target) ||
      distance < std::max(0.3 * r.length_scale, r.target_lo) || distance > r.target_hi)
    return std::nullopt;
  if (r.block_line && footprint_distance(s.obstacles.front().bottom_center(), s.start, s.target) >
                          0.5 * s.obstacles.front().size().head<2>().norm())
    return std::nullopt;  // the box in the way was not kept (it touched the start)
  if (!find_placement(robot, s.obstacles, s.target, Rng::derive(index, 7))) return std::nullopt;
  try {
    validate_scenario(s, "scene generator");
  } catch (const InputError&) {
    return std::nullopt;
  }
  return s;
}

SceneRanges SceneRanges::for_team(const RobotParams& team) const {
  SceneRanges r = *this;
  r.robot = team;
  double mean = 0.0;
  for (double l : team.aerial_cable_lengths) mean += l / team.n_aerial();
  const double k = team.n_aerial() > 0 ? mean / 1.0 : 1.0;  // the paper team's cables: 1 m
  if (k == 1.0) return r;
  r.length_scale *= k;
  r.size_lo *= k;
  r.size_hi *= k;
  for (double* x : {&r.box_radius, &r.start_radius, &r.start_z_lo, &r.start_z_hi, &r.target_lo,
                    &r.target_hi, &r.target_z_lo, &r.target_z_hi})
    *x *= k;
  return r;
}

SceneRanges validation_ranges() {
  SceneRanges r;
  r.name = "validation";
  r.box_radius = 1.7;
  r.start_radius = 0.8;
  r.start_z_lo = 0.35;
  r.start_z_hi = 0.8;
  r.target_lo = 0.6;
  r.target_hi = 2.4;
  r.target_z_lo = 0.25;
  r.target_z_hi = 1.3;
  r.block_line = true;
  return r;
}

Suite generate_validation_suite(int count, std::uint64_t seed, const RobotParams& robot) {
  check_count(count, "validation");
  Suite suite;
  suite.name = "validation";
  const SceneRanges ranges = validation_ranges().for_team(robot);
  for (std::uint64_t attempt = 0; static_cast<int>(suite.scenarios.size()) < count; ++attempt) {
    if (stop_requested()) throw Interrupted(suite.name + " suite: stopped");
    if (attempt > 1000u * static_cast<std::uint64_t>(count) + 1000u)
      throw InputError("validation suite: no feasible case among " + std::to_string(attempt) +
                       " draws");
    Rng rng(Rng::derive(seed, 0x20000000 + attempt));
    if (auto s = scene_case(rng, static_cast<int>(suite.scenarios.size()), ranges))
      suite.scenarios.push_back(std::move(*s));
  }
  return suite;
}

}  // namespace ctap
