// The HTML viewer's page: self-contained, the scene's data complete for any team.
#include "ctap/render/html.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

#include <nlohmann/json.hpp>

#include "ctap/api/api.hpp"
#include "ctap/api/bench.hpp"
#include "ctap/render/report.hpp"

namespace ctap {
namespace {

nlohmann::json data_of(const std::string& page) {
  const std::string open = R"(<script id="ctap-data" type="application/json">)";
  const size_t a = page.find(open) + open.size(), b = page.find("</script>", a);
  return nlohmann::json::parse(page.substr(a, b - a));
}

TEST(Viewer, PageHoldsTheSceneAndEveryRunAndNoNetworkResource) {
  const Scenario s = load_scenario(std::string(CTAP_SOURCE_DIR) + "/tests/data/team_3_3.json");
  PlanOptions o;
  o.planner = "ompl";
  const PlanResult r = solve(s, o);
  ASSERT_TRUE(r.success);
  const std::string page =
      viewer_html(s, {{"ompl <1>", &r}, {"again", &r}}, "a & b", "<p>side</p>");
  EXPECT_EQ(page.find("src=\"http"), std::string::npos);
  EXPECT_EQ(page.find("href=\"http"), std::string::npos);
  EXPECT_NE(page.find("<title>a &amp; b - ctap</title>"), std::string::npos);
  EXPECT_NE(page.find("<p>side</p>"), std::string::npos);
  EXPECT_NE(page.find("THREE.OrbitControls"), std::string::npos);  // three.js inlined
  const nlohmann::json d = data_of(page);
  EXPECT_EQ(d["scenario"]["n_aerial"], 3);
  EXPECT_EQ(d["scenario"]["n_ground"], 3);
  EXPECT_EQ(d["scenario"]["anchors"].size(), 3u);
  EXPECT_EQ(d["scenario"]["ratings"].size(), 6u);
  EXPECT_EQ(d["scenario"]["obstacles"].size(), s.obstacles.size());
  ASSERT_EQ(d["runs"].size(), 2u);
  EXPECT_EQ(d["runs"][0]["label"], "ompl &lt;1&gt;");
  const nlohmann::json& ex = d["runs"][0]["executed"];
  EXPECT_EQ(ex["t"].size(), r.trajectory.t.size());
  EXPECT_EQ(ex["aerial"].size(), 3u);
  EXPECT_EQ(ex["tensions"].size(), 6u);
  EXPECT_NEAR(ex["platform"].back()[0].get<double>(), r.trajectory.platform.back().x(), 1e-4);
  EXPECT_FALSE(d["runs"][0]["planned"].is_null());
}

TEST(Report, EveryPlannerAndRunWithBoxPlotsAndViewerLinks) {
  BenchSpec spec;
  spec.count = 3;
  spec.planners = {"ompl", "opt"};
  int seen = 0;
  spec.on_result = [&](int, const Scenario&, const PlanResult& r) {
    seen += !r.trajectory.empty();  // (called on the one worker thread here)
  };
  const nlohmann::json summary = run_bench(spec);
  EXPECT_EQ(seen, 6);
  const std::string page = bench_report_html(summary, [](int i, const std::string& p) {
    return i == 1 ? "viewer/case-" + std::to_string(i) + "-" + p + ".html" : std::string();
  });
  size_t rows = 0;
  for (size_t at = page.find("<tr><td>paper-"); at != std::string::npos;
       at = page.find("<tr><td>paper-", at + 1))
    ++rows;
  EXPECT_EQ(rows, 6u);
  EXPECT_NE(page.find("href=\"viewer/case-1-opt.html\""), std::string::npos);
  EXPECT_EQ(page.find("case-0-opt"), std::string::npos);
  EXPECT_NE(page.find("planning time [s], log scale"), std::string::npos);
  EXPECT_EQ(page.find("src=\"http"), std::string::npos);
  EXPECT_NE(page.find("<svg"), std::string::npos);
}

TEST(Report, RunsThatWereNotSimulatedShowNoTension) {
  // an optimizer that finds no solution runs no simulation: the run has no tension figures
  BenchSpec spec;
  spec.suite = std::string(CTAP_SOURCE_DIR) + "/tests/data/no_solution.json";
  spec.planners = {"opt"};
  const nlohmann::json summary = run_bench(spec);
  ASSERT_FALSE(summary.at("runs").at(0).contains("max_tension_ratio"));
  const std::string page = bench_report_html(summary, nullptr);
  EXPECT_NE(page.find("<td class=\"bad\">"), std::string::npos);
  EXPECT_NE(page.find("&ndash;"), std::string::npos);
}

TEST(Viewer, MissingThreeJsIsBadInputSayingWhatToInstall) {
  setenv("CTAP_THREE_DIR", "/nonexistent-three", 1);
  try {
    viewer_html(realworld_scenario(), {}, "x");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("libjs-three"), std::string::npos) << e.what();
  }
  unsetenv("CTAP_THREE_DIR");
}

}  // namespace
}  // namespace ctap
