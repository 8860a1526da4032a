// The seeded paper suite (model.md section 7).
#include <cmath>
#include <cstdio>

#include "model/random.hpp"
#include "model/scenario.hpp"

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

Suite generate_paper_suite(int count, std::uint64_t seed) {
  Suite suite;
  suite.name = "paper";
  for (std::uint64_t attempt = 0; static_cast<int>(suite.scenarios.size()) < count; ++attempt) {
    Rng rng(Rng::derive(seed, attempt));
    if (auto s = random_case(rng, static_cast<int>(suite.scenarios.size()), CaseRanges{}))
      suite.scenarios.push_back(std::move(*s));
  }
  return suite;
}

}  // namespace ctap
