// ctap plan: solve one scenario with one planner, executed and judged in the simulation.
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <iterator>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "ctap/api/api.hpp"
#include "ctap/render/html.hpp"
#include "ctap/render/render.hpp"
#include "ctap/render/svg.hpp"

namespace ctap::cli {

namespace {

// [s] since this process started (the kernel's start time in /proc/self/stat against the boot
// clock; 10 ms resolution), 0 when it cannot be read
double process_age_s() {
  std::ifstream f("/proc/self/stat");
  std::string stat((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const size_t close = stat.rfind(')');  // the command name may hold spaces
  if (close == std::string::npos) return 0.0;
  std::istringstream rest(stat.substr(close + 2));
  std::string field;
  for (int k = 3; k <= 22 && rest >> field; ++k)
    if (k == 22) {
      timespec now{};
      clock_gettime(CLOCK_BOOTTIME, &now);
      const double started = std::strtod(field.c_str(), nullptr) / sysconf(_SC_CLK_TCK);
      return std::max(0.0, now.tv_sec + now.tv_nsec * 1e-9 - started);
    }
  return 0.0;
}

}  // namespace

void print_result(const PlanResult& r, std::ostream& os) {
  os << std::fixed << std::setprecision(3);
  os << "planner " << r.planner << " on " << r.scenario_name << ": "
     << (r.success ? "SUCCESS" : "FAILURE") << " (" << to_string(r.status) << ")\n";
  os << "  planning time   " << r.planning_time_s << " s";
  if (r.iterations >= 0) os << ", " << r.iterations << " iterations";
  if (!r.solver_status.empty()) os << " (" << r.solver_status << ")";
  if (!r.initial_guess.empty()) os << ", initial guess: " << r.initial_guess;
  os << "\n";
  if (r.decision_time_s)
    os << "  decision time   mean " << r.decision_time_s->first * 1e6 << " us, max "
       << r.decision_time_s->second * 1e6 << " us\n";
  if (!r.trajectory.empty()) {
    os << "  path length     " << r.path_length_m << " m executed, " << r.planned_path_length_m
       << " m planned, lower bound " << r.path_length_lower_bound_m << " m\n";
    os << "  final error     " << r.final_error_m << " m";
    if (r.reach_time_s >= 0)
      os << ", reached at t = " << std::setprecision(1) << r.reach_time_s << " s";
    os << std::setprecision(3) << "\n  min clearance   ";
    if (r.min_clearance_m >= kNoClearance)
      os << "none to keep (no obstacles)\n";
    else
      os << r.min_clearance_m << " m (" << r.min_clearance_body << ")\n";
    if (!r.plan.empty())  // learned planners have no plan to track
      os << "  tracking        platform rms " << r.tracking.platform_rms << " m, max "
         << r.tracking.platform_max << " m\n";
  }
  if (!r.cables.empty()) {
    os << "  tensions [N]    max of control-period means / rating (peak at any step):\n   ";
    for (const CableReport& c : r.cables)
      os << " " << c.name << " " << c.max_n << "/" << c.rating_n << " (" << c.peak_n << ")";
    os << "\n";
  }
  if (r.overload)
    os << "  overload        " << r.overload->name << " carried " << r.overload->tension_n
       << " N over a control period at t = " << std::setprecision(1) << r.overload->time_s
       << std::setprecision(3) << " s (limit " << r.overload->limit_n << " N)\n";
  if (!r.note.empty()) os << "  note: " << r.note << "\n";
}

void add_plan(CLI::App& app) {
  auto* cmd = app.add_subcommand("plan",
                                 "Solve one scenario; the plan is executed in the MuJoCo "
                                 "simulation and judged there");
  struct Args {
    std::string scenario, out;
    std::string svg, png, tensions_svg, html, video;
    double video_fps = 25.0;
    PlanOptions options;
    std::unique_ptr<OptionFlags> flags;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("scenario", a->scenario, "Scenario file (default: the paper's real-world case)");
  std::string names;
  for (const auto& n : planner_names()) names += (names.empty() ? "" : "|") + n;
  cmd->add_option("--planner", a->options.planner, "Planner: " + names + " (default auto)");
  cmd->add_option("--out", a->out, "Write the result (with trajectories) as JSON");
  a->flags = std::make_unique<OptionFlags>(cmd, &a->options);
  cmd->add_option("--svg", a->svg, "Draw top and side views of the executed path (SVG)");
  cmd->add_option("--png", a->png, "Render frames of the execution in MuJoCo (PNG, headless)");
  cmd->add_option("--html", a->html,
                  "Write a 3D viewer of the run (one self-contained HTML file: animated, cables "
                  "coloured by tension, per-cable tension plots)");
  cmd->add_option("--video", a->video,
                  "Film the execution in MuJoCo as an MP4 video, time-stamped (needs ffmpeg)");
  cmd->add_option("--video-fps", a->video_fps, "Frames per simulated second of the video")
      ->check(CLI::Range(1.0, 240.0))
      ->capture_default_str();
  cmd->add_option("--tensions-svg", a->tensions_svg,
                  "Chart each cable's executed and planned tension against its limit (SVG)");
  cmd->callback([a, cmd] {
    a->flags->apply();
    // every output checked before the planning that would fill it
    for (const char* flag : {"--out", "--svg", "--png", "--html", "--video", "--tensions-svg"})
      if (cmd->get_option(flag)->count() > 0)
        check_output_file(cmd->get_option(flag)->as<std::string>(), flag);
    const Scenario s = a->scenario.empty() ? realworld_scenario() : load_scenario(a->scenario);
    PlanOptions opt = a->options;
    // the limit counts from the command's start: loading the libraries and the scenario too
    if (opt.time_limit_s > 0) opt.time_limit_s = std::max(1e-6, opt.time_limit_s - process_age_s());
    PlanResult r;
    try {
      r = solve(s, opt);
    } catch (const OptionError& e) {  // (an option that does not fit this scenario's team)
      throw a->flags->named(e);
    }
    print_result(r, std::cout);
    if (!a->svg.empty())
      write_text_file(a->svg, svg_views(s, {{r.planner + " (executed)", r.trajectory}}));
    if (!a->tensions_svg.empty())
      write_text_file(a->tensions_svg, svg_tensions(s.robot, r.trajectory, r.plan));
    if (!a->video.empty()) {
      if (r.trajectory.empty())  // (a run that ended before executing anything, as --png)
        std::cerr << "ctap: no video: the run executed nothing\n";
      else
        render_video(s, r.trajectory, a->video, a->video_fps);
    }
    if (!a->html.empty())
      write_text_file(a->html, viewer_html(s, {{r.planner, &r}}, r.planner + " on " + s.name));
    if (!a->png.empty() && !r.trajectory.empty()) {
      const double T = r.trajectory.t.back();
      render_frames(s, r.trajectory, {0.0, T / 3, 2 * T / 3, T}, a->png);
    }
    if (!a->out.empty()) {
      std::ofstream f(a->out);
      if (!f) throw InputError(a->out + ": cannot open for writing");
      f << to_json(r, s).dump(1) << "\n";
    }
  });
}

}  // namespace ctap::cli
