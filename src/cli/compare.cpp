// ctap compare: every planner on one scenario; a table, results and pictures.
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <utility>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "ctap/api/api.hpp"
#include "ctap/render/html.hpp"
#include "ctap/render/render.hpp"
#include "ctap/render/svg.hpp"

namespace ctap::cli {

namespace {

// [m] to 3 decimals, or "-" where there is nothing to clear
std::string clearance_text(double m) {
  if (m >= kNoClearance) return "-";
  std::ostringstream os;
  os << std::fixed << std::setprecision(3) << m;
  return os.str();
}

}  // namespace

void add_compare(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "compare", "Every planner on one scenario: a table on stdout, results and pictures in DIR");
  struct Args {
    std::string scenario, out = "compare-out",
                          planners = "auto,opt,opt-route,opt-ompl,ompl,marl,hybrid";
    bool no_png = false;
    PlanOptions options;
    std::unique_ptr<OptionFlags> flags;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("scenario", a->scenario, "Scenario file (default: the paper's real-world case)");
  cmd->add_option("--out", a->out, "Output folder (default compare-out)");
  cmd->add_option("--planners", a->planners, "Comma-separated planners");
  cmd->add_flag("--no-png", a->no_png, "Skip the MuJoCo frames");
  a->flags = std::make_unique<OptionFlags>(cmd, &a->options);
  cmd->callback([a] {
    a->flags->apply();
    const std::vector<std::string> names = planner_list(a->planners, "--planners");
    make_output_folder(a->out, "--out");
    const Scenario s = a->scenario.empty() ? realworld_scenario() : load_scenario(a->scenario);
    std::vector<NamedTrajectory> paths;
    std::vector<std::pair<std::string, PlanResult>> results;  // for the viewer
    std::ostringstream table;  // the table again, as HTML beside the viewer
    table << "<table><tr><th>planner</th><th>status</th><th>time [s]</th><th>path [m]</th>"
             "<th>path / bound</th><th>T / rating</th></tr>";
    const PlanOptions& base = a->options;
    warm_up(s, base, names);  // so that the first planner's time is not the process's start-up
    std::cout << std::left << std::setw(10) << "planner" << std::setw(10) << "success"
              << std::setw(14) << "status" << std::right << std::setw(12) << "time [s]"
              << std::setw(11) << "path [m]" << std::setw(9) << "ratio" << std::setw(12)
              << "clear. [m]" << std::setw(11) << "T/rating"
              << "  note\n";
    for (const std::string& name : names) {
      PlanOptions opt = base;
      opt.planner = name;
      PlanResult r;
      try {
        r = solve(s, opt);
      } catch (const InputError& e) {
        // a learned planner without a policy: say so in the table, go on with the others
        std::cout << std::left << std::setw(10) << name << "skipped: " << e.what() << "\n";
        continue;
      }
      write_text_file(a->out + "/" + name + ".json", to_json(r, s).dump(1) + "\n");
      write_text_file(a->out + "/" + name + "-tensions.svg",
                      svg_tensions(s.robot, r.trajectory, r.plan));
      paths.push_back({name, r.trajectory});
      if (!a->no_png && !r.trajectory.empty()) {
        const double T = r.trajectory.t.back();
        render_frames(s, r.trajectory, {0.0, T / 3, 2 * T / 3, T}, a->out + "/" + name + ".png");
      }
      const double ratio =
          r.path_length_lower_bound_m > 0 ? r.path_length_m / r.path_length_lower_bound_m : 1.0;
      double loaded = 0.0;  // the most loaded cable: max control-period mean over its rating
      for (const CableReport& c : r.cables) loaded = std::max(loaded, c.max_n / c.rating_n);
      std::cout << std::left << std::setw(10) << name << std::setw(10) << (r.success ? "yes" : "NO")
                << std::setw(14) << to_string(r.status) << std::right << std::fixed
                << std::setprecision(3) << std::setw(12) << r.planning_time_s << std::setw(11)
                << r.path_length_m << std::setw(9) << ratio << std::setw(12)
                << clearance_text(r.min_clearance_m) << std::setw(11) << loaded << "  " << r.note
                << "\n";
      table << std::fixed << std::setprecision(3) << "<tr><td>" << html_escape(name) << "</td><td"
            << (r.success ? "" : " class=\"bad\"") << ">" << to_string(r.status) << "</td><td>"
            << r.planning_time_s << "</td><td>" << r.path_length_m << "</td><td>" << ratio
            << "</td><td>" << loaded << "</td></tr>";
      results.emplace_back(name, std::move(r));
    }
    table << "</table>";
    std::vector<ViewedRun> runs;
    for (const auto& [label, r] : results) runs.push_back({label, &r});
    write_text_file(a->out + "/index.html",
                    viewer_html(s, runs, "planners on " + s.name, table.str()));
    write_text_file(a->out + "/paths.svg", svg_views(s, paths));
    std::cout << "results, index.html (3D viewer), paths.svg"
              << (a->no_png ? "" : " and frames (PNG)") << " in " << a->out << "\n";
  });
}

}  // namespace ctap::cli
