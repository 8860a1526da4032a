#include "ctap/model/scenario.hpp"
#include "ctap/model/trajectory.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>

#include <nlohmann/json.hpp>

#include "ctap/model/lower_bound.hpp"

namespace ctap {
namespace {

const std::string kData = std::string(CTAP_SOURCE_DIR) + "/tests/data/";

std::string error_of(const std::string& file) {
  try {
    load_scenario(kData + "bad/" + file);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Scenario, RealWorldFileEqualsTheEmbeddedDefault) {
  const Scenario file = load_scenario(kData + "realworld.json");
  const Scenario embedded = realworld_scenario();
  EXPECT_EQ(to_json(file).dump(), to_json(embedded).dump());
}

TEST(Scenario, RoundTripThroughJson) {
  const Scenario s = realworld_scenario();
  const Scenario back = scenario_from_json(to_json(s), "round trip");
  EXPECT_EQ(to_json(back).dump(), to_json(s).dump());
}

TEST(Scenario, DefaultsFilledIn) {
  const Scenario s = parse_scenario(R"({"start": [0, 0, 0.5], "target": [0.5, 0.5, 0.8]})", "x");
  EXPECT_EQ(s.robot.n_aerial(), 2);
  EXPECT_EQ(s.robot.n_ground(), 2);
  ASSERT_EQ(s.start_aerial.size(), 2u);
  EXPECT_NEAR(s.start_aerial[0].y(), 0.5, 1e-12);
  EXPECT_NEAR(s.start_aerial[1].y(), -0.5, 1e-12);
  EXPECT_NEAR(s.start_aerial[0].z(), 0.5 + std::sqrt(3.0) / 2, 1e-12);
}

TEST(Scenario, RealWorldCaseIsFeasible) {
  const Scenario s = realworld_scenario();
  const ConfigurationCheck start =
      check_configuration(s.robot, s.obstacles, s.start_configuration(), s.robot.planning);
  EXPECT_TRUE(start.valid()) << start.reason(s.robot);
  EXPECT_TRUE(find_placement(s.robot, s.obstacles, s.target, 1).has_value());
}

struct BadCase {
  const char* file;
  const char* key;
};

class BadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadInput, ClearErrorNamingFileAndKey) {
  const std::string msg = error_of(GetParam().file);
  ASSERT_FALSE(msg.empty()) << GetParam().file << " was accepted";
  EXPECT_NE(msg.find(GetParam().file), std::string::npos) << msg;
  EXPECT_NE(msg.find(GetParam().key), std::string::npos) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
}

INSTANTIATE_TEST_SUITE_P(
    Files, BadInput,
    ::testing::Values(
        BadCase{"malformed.json", "malformed JSON at line 2"},
        BadCase{"unknown_key.json", "targit: unknown key"},
        BadCase{"wrong_type.json", "start: expected"},
        BadCase{"nan.json", "target: expected 3 finite numbers [x, y, z], got [NaN,"},
        BadCase{"infinite.json", "robot.platform_mass"},
        BadCase{"negative_size.json", "obstacles[0].size"},
        BadCase{"start_inside.json", "start: expected a point outside"},
        BadCase{"target_inside.json", "target: expected a point outside"},
        BadCase{"target_outside.json", "target: expected a point inside the workspace"},
        BadCase{"anchor_inside.json", "robot.ground_anchors[0]"},
        BadCase{"aerial_count.json", "start_aerial"},
        BadCase{"cable_type.json", "robot.aerial_cable_lengths[1]"},
        BadCase{"deep_nesting.json", "nested deeper than 64 levels"},
        BadCase{"too_many_obstacles.json", "at most 1000 of them, got 1001"},
        BadCase{"one_cable.json", "ground_anchors: expected at least two cables"},
        BadCase{"duplicate_key.json", "robot: expected once, given twice"},
        BadCase{"duplicate_nested_key.json", "obstacles[0].size: expected once, given twice"},
        BadCase{"path_times.json", "obstacles[0].path[1].t: expected a time after the previous"},
        BadCase{"velocity_and_path.json", "obstacles[0]: give either velocity"}),
    [](const ::testing::TestParamInfo<BadCase>& param_info) {
      const std::string f = param_info.param.file;
      return f.substr(0, f.find('.'));
    });

// Each obstacle its own motion: a constant velocity, or waypoints (linear between them, still
// after the last), written back as read; obstacles_at puts each where its motion has it.
TEST(Scenario, ObstaclesMoveEachTheirOwnWay) {
  const Scenario s = parse_scenario(R"({
    "obstacles": [{"center": [0.45, -0.498, 0], "size": [0.4, 0.4, 0.8], "velocity": [0, 0.2, 0]},
                  {"center": [-1, 1, 0], "size": [0.2, 0.2, 1],
                   "path": [{"t": 2, "offset": [0.4, 0, 0]}, {"t": 3, "offset": [0.4, 0.5, 0]}]},
                  {"center": [1.5, 1.5, 0], "size": [0.2, 0.2, 1]}],
    "start": [0, 0, 0.5], "target": [0.9, -1.096, 0.853]})",
                                    "moving");
  ASSERT_EQ(s.obstacles.size(), 3u);
  EXPECT_TRUE(s.obstacles_move());
  const ObstacleMotion& path = s.obstacles[1].motion();
  EXPECT_TRUE(path.offset(1.0).isApprox(Vec3(0.2, 0, 0)));
  EXPECT_TRUE(path.offset(2.5).isApprox(Vec3(0.4, 0.25, 0)));
  EXPECT_TRUE(path.offset(10.0).isApprox(Vec3(0.4, 0.5, 0)));
  EXPECT_TRUE(path.velocity_at(0.5).isApprox(Vec3(0.2, 0, 0)));
  EXPECT_TRUE(path.velocity_at(2.5).isApprox(Vec3(0, 0.5, 0)));
  EXPECT_TRUE(path.velocity_at(3.5).isZero());
  // a finite-difference check of velocity_at against offset, away from the waypoints
  for (double t : {0.3, 1.7, 2.2, 2.9, 4.0}) {
    const Vec3 fd = (path.offset(t + 1e-6) - path.offset(t - 1e-6)) / 2e-6;
    EXPECT_LT((fd - path.velocity_at(t)).norm(), 1e-6) << t;
  }
  const std::vector<Obstacle> at = obstacles_at(s.obstacles, Vec3(0, 0, 0.1), 2.5);
  EXPECT_TRUE(at[0].bottom_center().isApprox(Vec3(0.45, -0.498 + 0.5, 0.25)));
  EXPECT_TRUE(at[1].bottom_center().isApprox(Vec3(-0.6, 1.25, 0.25)));
  EXPECT_TRUE(at[2].bottom_center().isApprox(Vec3(1.5, 1.5, 0.25)));
  EXPECT_FALSE(at[0].motion().moves());  // where they are then, as obstacles that stay
  EXPECT_TRUE(s.obstacle_velocity_at(1, 2.5).isApprox(Vec3(0, 0.5, 0)));
  const Scenario back = scenario_from_json(to_json(s), "moving round trip");
  EXPECT_EQ(to_json(back).dump(), to_json(s).dump());
  EXPECT_FALSE(realworld_scenario().obstacles_move());
}

// A target no configuration can use is shown to be so: under a low slab every UAV place is too
// low for the cables to lift the platform; a winch cable through a box. The real-world target is
// not.
TEST(Placement, NoPlacementIsShownWhereNoneCanBe) {
  const Scenario slab = load_scenario(kData + "no_placement_at_target.json");
  const std::string why = why_no_placement(slab.robot, slab.obstacles, slab.target);
  EXPECT_NE(why.find("lift at most"), std::string::npos) << why;
  Scenario wall = realworld_scenario();
  wall.target = wall.start + Vec3(0, -1.0, 0);
  wall.obstacles = {Obstacle::cuboid({0.9, -0.4, 0.0}, {0.1, 0.2, 0.3})};
  EXPECT_NE(why_no_placement(wall.robot, wall.obstacles, wall.target).find("ground cable 0"),
            std::string::npos);
  const Scenario open = realworld_scenario();
  EXPECT_EQ(why_no_placement(open.robot, open.obstacles, open.target), "");
  // a ceiling just over a low target: every UAV place below it is under the UAVs' minimum height
  Scenario boxed = realworld_scenario();
  boxed.obstacles = {Obstacle::cuboid({0.0, 0.0, 0.45}, {3.0, 3.0, 0.3})};
  boxed.target = {0.0, 0.0, 0.35};
  EXPECT_NE(why_no_placement(boxed.robot, boxed.obstacles, boxed.target).find("no place"),
            std::string::npos);
}

// Sound: wherever a placement is found, none is claimed impossible (the validation scenes of the
// selection seed, 64-box clutter, pole forests).
TEST(Placement, NeverClaimedImpossibleWhereOneIsFound) {
  std::vector<Scenario> cases = generate_validation_suite(60, 2).scenarios;
  for (const Scenario& s : generate_clutter_suite(10, 64, 1).scenarios) cases.push_back(s);
  int found = 0;
  for (const Scenario& s : cases) {
    if (!find_placement(s.robot, s.obstacles, s.target, 1, 400)) continue;
    ++found;
    EXPECT_EQ(why_no_placement(s.robot, s.obstacles, s.target), "") << s.name;
  }
  EXPECT_GT(found, 60);
}

TEST(Scenario, ConvexMeshObstacleParses) {
  const Scenario s = parse_scenario(R"({
    "obstacles": [{"vertices": [[0.5,0.5,0],[0.8,0.5,0],[0.5,0.8,0],[0.5,0.5,0.6]],
                   "faces": [[0,1,2],[0,1,3],[0,2,3],[1,2,3]]}],
    "start": [0, 0, 0.5], "target": [-0.5, 0.5, 0.8]})",
                                    "mesh");
  ASSERT_EQ(s.obstacles.size(), 1u);
  EXPECT_FALSE(s.obstacles[0].is_cuboid());
  EXPECT_EQ(s.obstacles[0].halfspaces().A.rows(), 4);
  const Scenario back = scenario_from_json(to_json(s), "mesh round trip");
  EXPECT_EQ(to_json(back).dump(), to_json(s).dump());
}

TEST(Scenario, BadFaceIndexIsNamed) {
  try {
    parse_scenario(
        R"({"obstacles": [{"vertices": [[0.5,0.5,0],[0.8,0.5,0],[0.5,0.8,0],[0.5,0.5,0.6]],
                   "faces": [[0,1,2],[0,1,3],[0,2,3],[1,2,9]]}],
                   "start": [0, 0, 0.5], "target": [-0.5, 0.5, 0.8]})",
        "mesh.json");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("obstacles[0].faces[3][2]"), std::string::npos)
        << e.what();
  }
}

// A team's geometry from the robot keys: boxes, heights, spacing, radii; read back as written.
TEST(Scenario, TeamGeometryKeys) {
  const Scenario s = parse_scenario(R"({"robot": {
      "workspace": {"min": [-1, -1, -0.5], "max": [1, 1, 1]},
      "uav_workspace": {"min": [-2, -2, -0.5], "max": [2, 2, 2.5]},
      "min_height_platform": -0.5, "min_height_uav": -0.5, "min_uav_distance": 0.3,
      "physical_radii": {"platform": 0.02, "uav": 0.1, "cable": 0.004},
      "planning_radii": {"platform": 0.05, "uav": 0.15, "cable": 0.02},
      "reach_tolerance": 0.03},
    "start": [0, 0, -0.2], "target": [0.5, 0.5, 0.3]})",
                                    "team.json");
  EXPECT_TRUE(s.robot.workspace.lo.isApprox(Vec3(-1, -1, -0.5)));
  EXPECT_TRUE(s.robot.uav_workspace.hi.isApprox(Vec3(2, 2, 2.5)));
  EXPECT_DOUBLE_EQ(s.robot.min_height_platform, -0.5);
  EXPECT_DOUBLE_EQ(s.robot.min_uav_distance, 0.3);
  EXPECT_DOUBLE_EQ(s.robot.physical.uav, 0.1);
  EXPECT_DOUBLE_EQ(s.robot.planning.cable, 0.02);
  EXPECT_DOUBLE_EQ(s.robot.reach_tolerance, 0.03);
  EXPECT_EQ(to_json(scenario_from_json(to_json(s), "back")).dump(), to_json(s).dump());
  // without uav_workspace the UAVs share the platform's box
  const Scenario same = parse_scenario(
      R"({"robot": {"workspace": {"min": [-1, -1, 0], "max": [1, 1, 2]}},
          "start": [0, 0, 0.5], "target": [0.5, 0.5, 0.8]})",
      "same.json");
  EXPECT_TRUE(same.robot.uav_workspace.hi.isApprox(Vec3(1, 1, 2)));
  auto error = [](const std::string& robot) {
    try {
      parse_scenario(
          R"({"robot": )" + robot + R"(, "start": [0, 0, 0.5], "target": [0.5, 0.5, 0.8]})",
          "bad.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error(R"({"workspace": {"min": [1, -1, 0], "max": [-1, 1, 2]}})")
                .find("bad.json: robot.workspace: expected min below max"),
            std::string::npos);
  EXPECT_NE(error(R"({"planning_radii": {"platform": 0.01, "uav": 0.2, "cable": 0.03}})")
                .find("planning_radii: expected radii at least the physical ones"),
            std::string::npos);
  EXPECT_NE(error(R"({"physical_radii": {"platform": 0.05, "uav": 0.15}})")
                .find("robot.physical_radii.cable: missing key"),
            std::string::npos);
  EXPECT_NE(error(R"({"workspace": {"min": [-1, -1, 0], "max": [0.4, 1, 2]}})")
                .find("target: expected a point inside the workspace [-1, 0.4] x [-1, 1] x [0, 2]"),
            std::string::npos);
}

// Inputs over ctap's limits are refused before they are read or built (scenario.hpp): a file
// over kMaxInputBytes, a mesh or a robot beyond its counts.
TEST(Scenario, InputsOverTheLimitsAreBadInput) {
  const std::string big = ::testing::TempDir() + "ctap_big.json";
  {
    std::ofstream f(big, std::ios::binary);
    const std::string block(1 << 20, ' ');
    for (size_t mb = 0; mb <= kMaxInputBytes >> 20; ++mb) f << block;
  }
  auto error = [](auto&& f) {
    try {
      f();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error([&] { load_scenario(big); }).find("larger than 64 MiB"), std::string::npos);
  std::filesystem::remove(big);
  EXPECT_NE(
      error([] { parse_scenario(std::string(kMaxInputBytes + 1, ' '), "text"); }).find("at most"),
      std::string::npos);
  std::string vertices = "[";
  for (size_t i = 0; i <= kMaxMeshVertices; ++i)
    vertices += (i ? ",[0,0," : "[0,0,") + std::to_string(i) + "]";
  vertices += "]";
  EXPECT_NE(error([&] {
              parse_scenario(R"({"obstacles": [{"vertices": )" + vertices + R"(, "faces": []}]})",
                             "mesh.json");
            }).find("obstacles[0].vertices: expected a list of [x, y, z] positions, at most"),
            std::string::npos);
  std::string lengths = "[";
  for (size_t i = 0; i <= kMaxCables; ++i) lengths += std::string(i ? "," : "") + "1.0";
  EXPECT_NE(
      error([&] {
        parse_scenario(R"({"robot": {"aerial_cable_lengths": )" + lengths + "]}}", "r.json");
      }).find("robot.aerial_cable_lengths: expected a list of positive cable lengths, at most 16"),
      std::string::npos);
}

TEST(PaperSuite, DeterministicPerSeed) {
  const Suite a = generate_paper_suite(20, 1), b = generate_paper_suite(20, 1);
  const Suite c = generate_paper_suite(20, 2);
  EXPECT_EQ(to_json(a).dump(), to_json(b).dump());
  EXPECT_NE(to_json(a).dump(), to_json(c).dump());
  // a prefix of a longer suite is the shorter suite
  const Suite longer = generate_paper_suite(25, 1);
  for (int k = 0; k < 20; ++k)
    EXPECT_EQ(to_json(a.scenarios[k]).dump(), to_json(longer.scenarios[k]).dump());
}

TEST(ClutterSuite, ScenesFollowTheirRangesAndRepeatPerSeed) {
  const Suite a = generate_clutter_suite(2, 16, 7), b = generate_clutter_suite(2, 16, 7);
  EXPECT_EQ(to_json(a).dump(), to_json(b).dump());
  EXPECT_NE(to_json(a).dump(), to_json(generate_clutter_suite(1, 16, 8)).dump());
  ASSERT_EQ(a.scenarios.size(), 2u);
  EXPECT_EQ(a.scenarios[0].name, "clutter16-000");
  for (const Scenario& s : a.scenarios) {
    ASSERT_EQ(s.obstacles.size(), 16u);
    for (const Obstacle& o : s.obstacles) {
      const Vec3 size = o.size();
      EXPECT_GE(std::min(size.x(), size.y()), 0.08);
      EXPECT_LE(std::max(size.x(), size.y()), 0.2);
      EXPECT_GE(size.z(), 0.2);
      EXPECT_LE(size.z(), 0.7);
      EXPECT_LE(o.bottom_center().head<2>().norm(), 1.8 + 1e-12);
    }
    const double d = (s.target - s.start).head<2>().norm();
    EXPECT_GE(d, 0.8 - 1e-12);
    EXPECT_LE(d, 1.6 + 1e-12);
    EXPECT_TRUE(check_configuration(s.robot, s.obstacles, s.start_configuration(), s.robot.planning)
                    .valid());
    EXPECT_TRUE(find_placement(s.robot, s.obstacles, s.target, 1).has_value());
  }
  EXPECT_THROW(generate_clutter_suite(1, 100000, 1), InputError);
}

TEST(ValidationSuite, ScenesFollowTheirRangesWithABoxInTheWay) {
  const Suite a = generate_validation_suite(20, 1), b = generate_validation_suite(20, 1);
  EXPECT_EQ(to_json(a).dump(), to_json(b).dump());
  EXPECT_NE(to_json(a).dump(), to_json(generate_validation_suite(20, 2)).dump());
  ASSERT_EQ(a.scenarios.size(), 20u);
  EXPECT_EQ(a.scenarios[0].name, "validation-000");
  const SceneRanges r = validation_ranges();
  std::set<size_t> counts;
  for (const Scenario& s : a.scenarios) {
    ASSERT_GE(s.obstacles.size(), 1u);
    ASSERT_LE(s.obstacles.size(), 4u);
    counts.insert(s.obstacles.size());
    for (const Obstacle& o : s.obstacles) {
      const Vec3 size = o.size();
      EXPECT_GE(size.minCoeff(), 0.05);
      EXPECT_LE(std::max(size.x(), size.y()), 0.8);
      EXPECT_LE(size.z(), 1.5);
    }
    // the first box stands across the segment from start to target (its footprint meets it)
    const Eigen::Vector2d p = s.start.head<2>(), d = (s.target - s.start).head<2>();
    const Eigen::Vector2d c = s.obstacles[0].bottom_center().head<2>();
    const double t = std::clamp((c - p).dot(d) / d.squaredNorm(), 0.0, 1.0);
    EXPECT_LE((c - p - t * d).norm(), 0.5 * s.obstacles[0].size().head<2>().norm() + 1e-12);
    EXPECT_LE(s.start.head<2>().norm(), r.start_radius + 1e-12);
    const double dist = (s.target - s.start).norm();
    EXPECT_GE(dist, r.target_lo - 1e-12);
    EXPECT_LE(dist, r.target_hi + 1e-12);
    EXPECT_TRUE(check_configuration(s.robot, s.obstacles, s.start_configuration(), s.robot.planning)
                    .valid());
    EXPECT_TRUE(find_placement(s.robot, s.obstacles, s.target, 1).has_value());
  }
  EXPECT_GE(counts.size(), 3u);  // several box counts among 20 cases
}

TEST(PaperSuite, CasesFollowTheProtocol) {
  const Suite suite = generate_paper_suite(100, 1);
  ASSERT_EQ(suite.scenarios.size(), 100u);
  int behind = 0;
  for (const Scenario& s : suite.scenarios) {
    ASSERT_EQ(s.obstacles.size(), 1u);
    const Vec3 size = s.obstacles[0].size();
    EXPECT_GE(size.x(), 0.1);
    EXPECT_LE(size.x(), 0.5);
    EXPECT_GE(size.y(), 0.1);
    EXPECT_LE(size.y(), 0.5);
    EXPECT_GE(size.z(), 0.2);
    EXPECT_LE(size.z(), 1.0);
    EXPECT_LE(s.obstacles[0].bottom_center().norm(), 0.8 + 1e-12);
    EXPECT_EQ(s.start, Vec3(0, 0, 0.5));
    // behind: the obstacle blocks the straight line from start to target
    const PathBound b = path_length_lower_bound(s.start, s.target, s.obstacles, 0.08);
    behind += b.length > (s.target - s.start).norm() + 1e-6;
  }
  EXPECT_GT(behind, 20);  // both sides are represented
  EXPECT_LT(behind, 90);
}

TEST(Suite, ParseSuiteNamesTheScenario) {
  try {
    parse_suite(R"({"name": "s", "scenarios": [{"start": [0,0,0.5], "target": [0.5,0.5,0.8]},
                                               {"start": [0,0,0.5]}]})",
                "suite.json");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("suite.json: scenarios[1]: target: missing key"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace ctap
