#include "ctap/api/options.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "ctap/api/api.hpp"
#include "ctap/model/scenario.hpp"

namespace ctap {
namespace {

// A value of the option's type other than its default, as the command line would give it.
std::string other_value(const Option& o) {
  if (!o.choices.empty())
    return o.choices.front() == option_text(o) ? o.choices.back() : o.choices.front();
  if (std::holds_alternative<double*>(o.value)) return "0.375";
  if (std::holds_alternative<int*>(o.value)) return "7";
  if (std::holds_alternative<bool*>(o.value)) return option_text(o) == "true" ? "false" : "true";
  if (std::holds_alternative<std::uint64_t*>(o.value)) return "12345";
  if (std::holds_alternative<IpoptSettings*>(o.value)) return "mu_init=0.01";
  if (std::holds_alternative<std::vector<double>*>(o.value)) return "1.05,0.95";
  return "some-file.ctp";
}

// Every option walked: set on its own, it changes its own key of the record and no other (no
// two options share a field), and the record reads back into the same options.
TEST(Options, EachOptionSetsItsOwnFieldAndRoundTrips) {
  const PlanOptions defaults;
  const nlohmann::json before = options_json(defaults);
  PlanOptions probe;
  std::set<std::string> keys, flags, fields;
  for (const Option& o : options_of(probe)) {
    EXPECT_TRUE(keys.insert(o.key).second) << o.key;
    EXPECT_TRUE(flags.insert(o.flag).second) << o.flag;
    EXPECT_TRUE(fields.insert(o.field).second) << o.field;
    EXPECT_EQ(std::string(o.flag).rfind("--", 0), 0u) << o.flag;
    PlanOptions changed;
    for (const Option& c : options_of(changed))
      if (std::string(c.field) == o.field) set_option(c, other_value(c));
    const nlohmann::json after = options_json(changed);
    ASSERT_EQ(after.size(), before.size());
    for (const auto& [key, value] : before.items())
      EXPECT_EQ(after.at(key) != value, key == o.key) << o.field << " changed " << key;
    PlanOptions read;
    apply_options_json(read, after);
    EXPECT_EQ(options_json(read), after) << o.field;
  }
  EXPECT_EQ(keys.size(), before.size());
}

TEST(Options, ValidateNamesTheLibraryField) {
  auto field_of_error = [](PlanOptions o) -> std::string {
    try {
      o.validate();
    } catch (const OptionError& e) {
      EXPECT_EQ(std::string(e.what()), e.field() + ": " + e.message());
      return e.field();
    }
    return "";
  };
  PlanOptions o;
  EXPECT_EQ(field_of_error(o), "");
  o.optimizer.certificate_screening = -1;
  EXPECT_EQ(field_of_error(o), "optimizer.certificate_screening");
  o = {};
  o.time_limit_s = std::nan("");
  EXPECT_EQ(field_of_error(o), "time_limit_s");
  o = {};
  o.sampler.time_limit = 0;
  EXPECT_EQ(field_of_error(o), "sampler.time_limit");
  o = {};
  o.planner = "nope";
  EXPECT_EQ(field_of_error(o), "planner");
  o = {};
  o.hybrid.start = "warm";
  EXPECT_EQ(field_of_error(o), "hybrid.start");
  o = {};
  o.learned.inflation = 1.5;
  EXPECT_EQ(field_of_error(o), "learned.inflation");
  o = {};
  o.replan.period = 0;
  EXPECT_EQ(field_of_error(o), "replan.period");
  // make_planner validates first
  o = {};
  o.optimizer.max_iterations = 0;
  EXPECT_THROW(make_planner(o), OptionError);
}

TEST(Options, TextThatDoesNotParseIsAnOptionError) {
  PlanOptions o;
  for (const Option& opt : options_of(o)) {
    const std::string key = opt.key;
    if (key == "seed") {
      EXPECT_THROW(set_option(opt, "-1"), OptionError);  // not 2^64 - 1
      EXPECT_THROW(set_option(opt, "18446744073709551616"), OptionError);
      EXPECT_THROW(set_option(opt, "1x"), OptionError);
      set_option(opt, "18446744073709551615");
    } else if (key == "time_limit") {
      EXPECT_THROW(set_option(opt, "soon"), OptionError);
      EXPECT_THROW(set_option(opt, "1e999"), OptionError);
    } else if (key == "linear_solver") {
      EXPECT_THROW(set_option(opt, "ma57"), OptionError);
    } else if (key == "ipopt") {
      EXPECT_THROW(set_option(opt, "=1"), OptionError);
    }
  }
  EXPECT_EQ(o.seed, 18446744073709551615ull);
}

// plan() executes nothing; judge() of its plan is the run solve() makes.
TEST(Options, PlanThenJudgeIsSolve) {
  const Scenario s = realworld_scenario();
  PlanOptions o;
  o.planner = "opt";
  o.seed = 7;
  const PlanOutcome p = plan(s, o);
  ASSERT_TRUE(p.ok) << p.note;
  EXPECT_GT(p.plan.size(), 1);
  EXPECT_GE(p.iterations, 0);
  const PlanResult judged = judge(s, p, o);
  const PlanResult solved = solve(s, o);
  EXPECT_TRUE(judged.success);
  EXPECT_EQ(judged.status, solved.status);
  EXPECT_EQ(judged.iterations, solved.iterations);
  EXPECT_NEAR(judged.path_length_m, solved.path_length_m, 1e-9);
  EXPECT_EQ(judged.seed, 7u);
  EXPECT_EQ(solved.seed, 7u);
  EXPECT_EQ(to_json(solved, s, false).at("seed"), 7);
}

TEST(Options, ALearnedPlannersPlanIsItsOpenLoopRollout) {
  const Scenario s = realworld_scenario();
  PlanOptions o;
  o.planner = "marl";
  const PlanOutcome p = plan(s, o);
  ASSERT_TRUE(p.ok) << to_string(p.failure) << " " << p.note;
  EXPECT_LT((p.plan.platform.back() - s.target).norm(), s.robot.reach_tolerance + 0.02);
  EXPECT_EQ(p.initial_guess, "marl rollout");
}

TEST(Options, APlanFromAnInfeasibleStartSaysSoWithoutPlanning) {
  Scenario s = realworld_scenario();
  s.start_aerial.front() = s.start;  // a UAV inside the platform
  const PlanOutcome p = plan(s, {});
  EXPECT_FALSE(p.ok);
  EXPECT_EQ(p.failure, PlanStatus::kInfeasibleStart);
  EXPECT_FALSE(p.note.empty());
  EXPECT_EQ(judge(s, p).status, PlanStatus::kInfeasibleStart);
}

TEST(Options, AFailedActuatorTheTeamDoesNotHaveIsAnOptionError) {
  PlanOptions o;
  o.sim.failed_actuator = 99;
  try {
    solve(realworld_scenario(), o);
    FAIL() << "accepted";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.field(), "sim.failed_actuator");
  }
}

// The robot simulated off its model: the same plan, executed with a payload 10 % heavier,
// loads the UAVs' cables more (the winches hold their tension law); length factors must be one
// per UAV of the team.
TEST(Options, TheRobotOffItsModelIsWhatTheSimulationExecutes) {
  const Scenario s = realworld_scenario();
  PlanOptions o;
  o.planner = "opt";
  const PlanResult nominal = solve(s, o);
  o.sim.payload_mass_scale = 1.1;
  const PlanResult heavier = solve(s, o);
  EXPECT_EQ(heavier.iterations, nominal.iterations);  // planned alike
  ASSERT_EQ(heavier.cables.size(), nominal.cables.size());
  for (int c = 0; c < s.robot.n_aerial(); ++c)
    EXPECT_GT(heavier.cables[c].mean_n, 1.02 * nominal.cables[c].mean_n) << nominal.cables[c].name;
  o.sim.aerial_length_scale = {1.05};
  try {
    solve(s, o);
    FAIL() << "accepted";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.field(), "sim.aerial_length_scale");
  }
}

TEST(Options, NoObstaclesMeansNoClearanceInTheRecord) {
  Scenario s = realworld_scenario();
  s.obstacles.clear();
  PlanOptions o;
  o.planner = "opt";
  const PlanResult r = solve(s, o);
  ASSERT_TRUE(r.success);
  EXPECT_TRUE(to_json(r, s, false).at("min_clearance_m").is_null());
}

}  // namespace
}  // namespace ctap
