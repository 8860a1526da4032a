// The coltrans-planning importer and the YAML it reads.
#include "ctap/model/coltrans.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "ctap/model/statics.hpp"
#include "ctap/model/yaml.hpp"

namespace ctap {
namespace {

const std::string kColtrans = std::string(CTAP_SOURCE_DIR) + "/benchmarks/coltrans/";

std::string yaml_error(const std::string& text) {
  try {
    parse_yaml_subset(text, "t.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Yaml, BlockAndFlowCollectionsScalarsAndComments) {
  const nlohmann::json j = parse_yaml_subset(R"(# a comment
name: 'it''s'   # trailing comment
count: 3
ratio: -1.5e-1
flag: true
none: ~
list:
  - 1
  - [2, 3.5, "x#y"]
  - key: a
    other: {p: 1, q: [1,
      2]}
same_indent:
- a
- b
nested:
  deeper:
    value: plain text here
)",
                                             "t.yaml");
  EXPECT_EQ(j["name"], "it's");
  EXPECT_EQ(j["count"], 3);
  EXPECT_DOUBLE_EQ(j["ratio"].get<double>(), -0.15);
  EXPECT_EQ(j["flag"], true);
  EXPECT_TRUE(j["none"].is_null());
  ASSERT_EQ(j["list"].size(), 3u);
  EXPECT_EQ(j["list"][0], 1);
  EXPECT_EQ(j["list"][1], nlohmann::json::parse(R"([2, 3.5, "x#y"])"));
  EXPECT_EQ(j["list"][2]["key"], "a");
  EXPECT_EQ(j["list"][2]["other"], nlohmann::json::parse(R"({"p": 1, "q": [1, 2]})"));
  EXPECT_EQ(j["same_indent"], nlohmann::json::parse(R"(["a", "b"])"));
  EXPECT_EQ(j["nested"]["deeper"]["value"], "plain text here");
}

TEST(Yaml, BadInputIsOneLineWithItsLineNumber) {
  EXPECT_NE(yaml_error("a: 1\na: 2\n").find("line 2: the key 'a' appears twice"),
            std::string::npos);
  EXPECT_NE(yaml_error("a: [1, 2\nb: 3\n").find("line 1: a [ or { that is never closed"),
            std::string::npos);
  EXPECT_NE(yaml_error("a: 1]\n").find("line 1: a ] or } that closes nothing"), std::string::npos);
  EXPECT_NE(yaml_error("a:\n\t- 1\n").find("line 2: a tab in the indentation"), std::string::npos);
  EXPECT_NE(yaml_error("a: *ref\n").find("unsupported YAML feature '*'"), std::string::npos);
  EXPECT_NE(yaml_error("a: |\n  text\n").find("unsupported YAML feature '|'"), std::string::npos);
  EXPECT_NE(yaml_error("a: 1\n---\nb: 2\n").find("line 2: a second document"), std::string::npos);
  EXPECT_NE(yaml_error("a: 1\n    b: 2\n").find("line 2: unexpected indentation"),
            std::string::npos);
  EXPECT_NE(yaml_error("just text\n").find("line 1: expected 'key: value'"), std::string::npos);
  EXPECT_NE(yaml_error("a: 'open\n").find("line 1: an unterminated quoted string"),
            std::string::npos);
  EXPECT_NE(yaml_error("a: 1\nb: 'x\xff'\n").find("line 2: a byte sequence that is not UTF-8"),
            std::string::npos);
  EXPECT_EQ(yaml_error("a: 'caf\xc3\xa9'\n"), "");  // UTF-8 is read
  // deep nesting is refused before it recurses, in flow and in block collections
  EXPECT_NE(yaml_error("a: " + std::string(100000, '[') + std::string(100000, ']'))
                .find("nested deeper than 64 levels"),
            std::string::npos);
  std::string deep;
  for (int k = 0; k < 200; ++k) deep += std::string(k, ' ') + "k:\n";
  EXPECT_NE(yaml_error(deep).find("nested deeper than 64 levels"), std::string::npos);
  std::string dashes = "a: ";
  for (int k = 0; k < 200; ++k) dashes += "- ";
  EXPECT_NE(yaml_error("a:\n  " + dashes.substr(3) + "1\n").find("nested deeper than 64 levels"),
            std::string::npos);
}

TEST(Coltrans, WindowInstanceBecomesAScenarioOfTwoUavsAlone) {
  const Scenario s = load_coltrans(kColtrans + "window_2robots.yaml");
  EXPECT_EQ(s.name, "window_2robots");
  EXPECT_EQ(s.robot.n_aerial(), 2);
  EXPECT_EQ(s.robot.n_ground(), 0);
  EXPECT_TRUE(s.start.isApprox(Vec3(-1.0, 0.0, 0.0)));
  EXPECT_TRUE(s.target.isApprox(Vec3(1.0, 0.0, 0.0)));
  // the payload's box is the platform's workspace; no ground below it
  EXPECT_TRUE(s.robot.workspace.lo.isApprox(Vec3(-1.5, -0.4, -0.1)));
  EXPECT_TRUE(s.robot.workspace.hi.isApprox(Vec3(1.5, 0.4, 0.2)));
  EXPECT_DOUBLE_EQ(s.robot.min_height_platform, -0.1);
  EXPECT_GT(s.robot.uav_workspace.hi.z(), s.robot.workspace.hi.z());
  // boxes by their centres: a pole 3 m tall centred at z = 0 reaches from -1.5 to 1.5
  ASSERT_EQ(s.obstacles.size(), 2u);
  EXPECT_TRUE(s.obstacles[0].bottom_center().isApprox(Vec3(0.0, 0.4, -1.5)));
  EXPECT_TRUE(s.obstacles[0].size().isApprox(Vec3(0.3, 0.3, 3.0)));
  // UAVs at azimuth ~pi/2 and ~3 pi/2, elevation 1 rad, on their 0.5 m cables, exactly opposed
  for (const Vec3& a : s.start_aerial) {
    EXPECT_NEAR((a - s.start).norm(), 0.5, 1e-12);
    EXPECT_NEAR(a.z() - s.start.z(), 0.5 * std::sin(1.0), 1e-12);
    EXPECT_NEAR(a.x() - s.start.x(), 0.0, 1e-3);
  }
  const Vec3 sum = (s.start_aerial[0] - s.start) + (s.start_aerial[1] - s.start);
  EXPECT_NEAR(sum.x(), 0.0, 1e-12);
  EXPECT_NEAR(sum.y(), 0.0, 1e-12);
  EXPECT_NEAR(s.start_aerial[0].y(), 0.5 * std::cos(1.0), 1e-3);
  EXPECT_NEAR(s.start_aerial[1].y(), -0.5 * std::cos(1.0), 1e-3);
  // the stated team values
  const ColtransTeam team;
  EXPECT_DOUBLE_EQ(s.robot.platform_mass, team.payload_mass);
  EXPECT_DOUBLE_EQ(s.robot.tension_max_aerial, team.tension_max);
  EXPECT_DOUBLE_EQ(s.robot.physical.uav, team.uav_radius);
  EXPECT_DOUBLE_EQ(s.robot.planning.uav, team.uav_radius + team.margin);
  EXPECT_DOUBLE_EQ(s.robot.physical.platform, 0.01);
}

TEST(Coltrans, EveryInstanceImportsAndRoundTripsThroughASuiteFile) {
  for (const char* f :
       {"empty_2robots.yaml", "empty_3robots.yaml", "forest_2robots.yaml", "window_2robots.yaml"}) {
    SCOPED_TRACE(f);
    const Scenario s = load_coltrans(kColtrans + f);
    const Scenario back = scenario_from_json(to_json(s), "round trip");
    EXPECT_EQ(to_json(back).dump(), to_json(s).dump());
  }
  const Scenario forest = load_coltrans(kColtrans + "forest_2robots.yaml");
  EXPECT_EQ(forest.obstacles.size(), 9u);
  const Scenario three = load_coltrans(kColtrans + "empty_3robots.yaml");
  EXPECT_EQ(three.robot.n_aerial(), 3);
  EXPECT_TRUE(solve_tensions(three.robot, three.start, three.start_aerial).feasible);
}

TEST(Coltrans, AnyTeamSize) {
  // the benchmark's larger teams (benchmarks/coltrans/)
  const std::string dir = std::string(CTAP_SOURCE_DIR) + "/benchmarks/coltrans/";
  for (int n = 3; n <= 6; ++n) {
    const Scenario s = load_coltrans(dir + "forest_" + std::to_string(n) + "robots.yaml");
    EXPECT_EQ(s.robot.n_aerial(), n);
    EXPECT_TRUE(solve_tensions(s.robot, s.start, s.start_aerial).feasible) << n;
  }
}

}  // namespace
}  // namespace ctap
