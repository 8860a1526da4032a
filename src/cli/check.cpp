// ctap check: validate a scenario (or suite) and report its feasibility; ctap suite: write a
// generated suite; ctap import: turn other projects' problem files into a suite.
#include <fstream>
#include <iomanip>
#include <iostream>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "ctap/api/dynamic_suite.hpp"
#include "ctap/model/coltrans.hpp"
#include "ctap/model/lower_bound.hpp"
#include "ctap/model/scenario.hpp"
#include "ctap/sampling/forest.hpp"

namespace ctap::cli {

namespace {

std::string fmt(const Vec3& v) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(3) << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return os.str();
}

nlohmann::json check_scenario(const Scenario& s) {
  const RobotParams& robot = s.robot;
  const ConfigurationCheck start =
      check_configuration(robot, s.obstacles, s.start_configuration(), robot.planning);
  const auto target = find_placement(robot, s.obstacles, s.target, 1);
  const PathBound bound = path_length_lower_bound(s);
  nlohmann::json j;
  j["scenario"] = s.name;
  j["start_feasible"] = start.valid();
  j["start_reason"] = start.reason(robot);
  j["start_clearance_m"] = start.clearance.value;
  const Eigen::VectorXd& t = start.statics.tensions;
  j["start_tensions_N"] = std::vector<double>(t.data(), t.data() + t.size());
  j["target_feasible"] = target.has_value();
  // (where no place was found, whether none can be: empty when that cannot be shown)
  j["target_reason"] = target ? "" : why_no_placement(robot, s.obstacles, s.target);
  j["target_aerial_example"] = nlohmann::json::array();
  if (target)
    for (const Vec3& p : target->aerial)
      j["target_aerial_example"].push_back({p.x(), p.y(), p.z()});
  j["path_length_lower_bound_m"] = bound.length;
  j["straight_line_m"] = (s.target - s.start).norm();
  return j;
}

void print_report(const Scenario& s, const nlohmann::json& j) {
  const RobotParams& robot = s.robot;
  std::cout << "scenario " << s.name << ": well-formed (" << robot.n_aerial() << " UAVs, "
            << robot.n_ground() << " winches, " << s.obstacles.size() << " obstacles)\n";
  std::cout << "start  " << fmt(s.start) << ": "
            << (j["start_feasible"].get<bool>() ? "feasible" : "infeasible") << " ("
            << j["start_reason"].get<std::string>() << "), clearance " << std::fixed
            << std::setprecision(3) << j["start_clearance_m"].get<double>() << " m\n";
  const auto tensions = j["start_tensions_N"].get<std::vector<double>>();
  if (!tensions.empty()) {
    std::cout << "  tensions [N]:";
    for (int k = 0; k < robot.n_cables(); ++k)
      std::cout << " " << (k < robot.n_aerial() ? "aerial" : "ground")
                << (k < robot.n_aerial() ? k : k - robot.n_aerial()) << "=" << tensions[k];
    std::cout << "\n";
  }
  const std::string target_reason = j["target_reason"].get<std::string>();
  std::cout << "target " << fmt(s.target) << ": "
            << (j["target_feasible"].get<bool>() ? "feasible (a valid UAV placement exists)"
                : !target_reason.empty()
                    ? "infeasible (" + target_reason + ")"
                    : "DOUBTFUL: no valid UAV placement found among 4000 seeded tries (UAVs within "
                      "75 degrees of vertical); a planner may still find one, or end infeasible")
            << "\n";
  std::cout << "path length lower bound " << j["path_length_lower_bound_m"].get<double>()
            << " m (straight line " << j["straight_line_m"].get<double>() << " m)\n";
}

}  // namespace

void add_check(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("check",
                         "Validate a scenario or suite; report start and target feasibility, start "
                         "tensions and the path-length lower bound");
  auto path = std::make_shared<std::string>();
  auto as_json = std::make_shared<bool>(false);
  cmd->add_option("scenario", *path,
                  "Scenario or suite file (default: the paper's real-world case)");
  cmd->add_flag("--json", *as_json, "Print the report as JSON");
  cmd->callback([path, as_json] {
    bool is_suite_file = false;
    Suite suite;
    if (path->empty())
      suite.scenarios.push_back(realworld_scenario());
    else
      suite = load_scenarios(*path, &is_suite_file);
    nlohmann::json reports = nlohmann::json::array();
    int feasible = 0;
    for (const Scenario& s : suite.scenarios) {
      nlohmann::json j = check_scenario(s);
      const bool ok = j["start_feasible"].get<bool>() && j["target_feasible"].get<bool>();
      feasible += ok;
      if (!*as_json) {
        if (is_suite_file) {
          std::cout << std::left << std::setw(14) << s.name << (ok ? "feasible" : "INFEASIBLE")
                    << std::fixed << std::setprecision(3) << "  lower bound "
                    << j["path_length_lower_bound_m"].get<double>() << " m\n";
        } else {
          print_report(s, j);
        }
      }
      reports.push_back(std::move(j));
    }
    if (*as_json) {
      const nlohmann::json out = is_suite_file ? nlohmann::json{{"suite", suite.name},
                                                                {"count", suite.scenarios.size()},
                                                                {"feasible", feasible},
                                                                {"scenarios", reports}}
                                               : reports.front();
      std::cout << out.dump(2) << "\n";
    } else if (is_suite_file) {
      std::cout << feasible << " of " << suite.scenarios.size()
                << " scenarios feasible (start and target)\n";
    }
    // one scenario whose start or target no planner can use: bad input, after the report
    const std::string file = path->empty() ? "realworld" : *path;
    if (!is_suite_file && !reports.front()["start_feasible"].get<bool>())
      throw InputError(
          file + ": start: infeasible: " + reports.front()["start_reason"].get<std::string>());
    if (!is_suite_file && !reports.front()["target_reason"].get<std::string>().empty())
      throw InputError(
          file + ": target: infeasible: " + reports.front()["target_reason"].get<std::string>());
  });
}

void add_suite(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "suite",
      "Write a generated suite (the paper's, cluttered scenes, the validation scenes or pole "
      "forests) as a "
      "suite file");
  auto count = std::make_shared<int>(100);
  auto clutter = std::make_shared<int>(-1);
  auto validation = std::make_shared<bool>(false);
  auto forest = std::make_shared<std::string>();
  auto seed = std::make_shared<std::uint64_t>(1);
  auto out = std::make_shared<std::string>();
  cmd->add_option("--count", *count, "Number of cases (default 100)")->check(CLI::Range(1, 100000));
  cmd->add_option("--seed", *seed, "Seed (default 1)");
  cmd->add_option("--clutter", *clutter,
                  "Cluttered scenes of this many small boxes instead of the paper suite")
      ->check(CLI::Range(0, static_cast<int>(kMaxObstacles)));
  cmd->add_flag("--validation", *validation,
                "The learned planner's validation scenes (1-4 boxes, one in the way, wider ranges "
                "than its training)")
      ->excludes("--clutter");
  cmd->add_option("--forest", *forest,
                  "Pole forests (0.1 m poles 3 m tall, one near the straight line, a way through "
                  "for the team) for a team: uavs (2-6 UAVs alone on 0.5 m cables) or paper")
      ->check(CLI::IsMember(sampling::forest_team_names()))
      ->excludes("--clutter")
      ->excludes("--validation");
  auto dynamic_fast = std::make_shared<bool>(false);
  cmd->add_flag("--dynamic-fast", *dynamic_fast,
                "The paper's scenes with 1-3 boxes crossing the way at 0.1-0.5 m/s, kept where "
                "the oracle (the optimizer knowing their motion) solves them (slow: it solves "
                "every scene drawn)")
      ->excludes("--clutter")
      ->excludes("--validation")
      ->excludes("--forest");
  auto robot_file = std::make_shared<std::string>();
  cmd->add_option("--robot", *robot_file,
                  "The validation scenes' team: a JSON file of a robot object, as a scenario's "
                  "\"robot\" key (default: the paper's two UAVs and two winches)")
      ->needs("--validation");
  cmd->add_option("--out", *out, "Suite file to write")->required();
  cmd->callback([count, seed, out, clutter, validation, forest, dynamic_fast, robot_file] {
    RobotParams robot;
    if (!robot_file->empty())
      robot = robot_from_json(parse_json_text(read_text_file(*robot_file), *robot_file),
                              *robot_file, "");
    const Suite suite = *dynamic_fast      ? generate_dynamic_fast_suite(*count, *seed).suite
                        : !forest->empty() ? sampling::generate_forest_suite(*count, *seed, *forest)
                        : *validation      ? generate_validation_suite(*count, *seed, robot)
                        : *clutter >= 0    ? generate_clutter_suite(*count, *clutter, *seed)
                                           : generate_paper_suite(*count, *seed);
    std::ofstream f(*out);
    if (!f) throw InputError(*out + ": cannot open for writing");
    nlohmann::json j = to_json(suite);
    j["seed"] = *seed;
    f << j.dump(1) << "\n";
    std::cerr << "wrote " << suite.scenarios.size() << " scenarios to " << *out
              << (suite.note.empty() ? "" : " (" + suite.note + ")") << "\n";
  });
}

void add_import(CLI::App& app) {
  auto* cmd = app.add_subcommand("import", "Turn other projects' problem files into a ctap suite");
  cmd->require_subcommand(1);
  auto* coltrans = cmd->add_subcommand(
      "coltrans",
      "coltrans-planning problems (YAML; payload carried by UAVs alone) as a suite file; the "
      "values their files lack are stated in benchmarks/README.md");
  auto files = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  auto name = std::make_shared<std::string>("coltrans");
  coltrans->add_option("files", *files, "Problem files (*.yaml)")->required();
  coltrans->add_option("--out", *out, "Suite file to write")->required();
  coltrans->add_option("--name", *name, "The suite's name (default coltrans)");
  coltrans->callback([files, out, name] {
    Suite suite;
    suite.name = *name;
    for (const std::string& f : *files) suite.scenarios.push_back(load_coltrans(f));
    write_text_file_atomic(*out, to_json(suite).dump(1) + "\n");
    std::cerr << "wrote " << suite.scenarios.size() << " scenarios to " << *out << "\n";
  });
}

}  // namespace ctap::cli
