// Small SVG pictures with no dependencies: line charts and plan views (top and side).
#pragma once

#include <string>
#include <vector>

#include "ctap/model/scenario.hpp"
#include "ctap/model/trajectory.hpp"

namespace ctap {

struct Series {
  std::string name;
  std::vector<double> x, y;
};

// A line chart of several series with axes, ticks and a legend.
std::string svg_line_chart(const std::string& title, const std::string& x_label,
                           const std::string& y_label, const std::vector<Series>& series);

struct NamedTrajectory {
  std::string name;
  Trajectory trajectory;
};

// Top (x-y) and side (x-z) views of a scenario: obstacles, ground anchors, start and target, and
// for each trajectory the platform path, the UAV paths and the cables at a few key frames.
std::string svg_views(const Scenario& scenario, const std::vector<NamedTrajectory>& trajectories);

// Each cable's executed tension (control-period means) over time, its planned tension where the
// plan has one, and the overload limits (1.1 x each rating): one chart per cable kind.
std::string svg_tensions(const RobotParams& robot, const Trajectory& executed,
                         const Trajectory& plan);

}  // namespace ctap
