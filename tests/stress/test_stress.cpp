// Randomized stress (issue: reliability): seeded scenarios with concave
// clutter, 2 to 6 robots, objects of several shapes and 0 to 3 dynamic
// obstacles. Hundreds through the offline plan, dozens through the whole
// closed loop and the verifier. A run may fail to arrive; no trajectory may
// ever break what the verifier checks while it moves under an executed plan
// (a formation standing still after failed plans can be run into by an
// obstacle that does not yield: counted and printed, see stress.hpp).
// bench/stress runs larger batches.
//   COOPMMR_STRESS_PLANS (default 300), COOPMMR_STRESS_RUNS (default 24)

#include <gtest/gtest.h>

#include <array>
#include <cstdlib>
#include <iostream>
#include <set>

#include <fmt/format.h>

#include "coopmmr/io/run_outputs.hpp"
#include "coopmmr/scenario/load.hpp"
#include "coopmmr/sim/from_scenario.hpp"
#include "coopmmr/sim/pipeline.hpp"

#include "support/route_timing.hpp"
#include "support/source_path.hpp"
#include "support/stress.hpp"

namespace coopmmr::testing {
namespace {

int FromEnv(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v ? std::atoi(v) : fallback;
}

// The CI's short runs: small rooms, so a run takes seconds.
scenario::RandomScenarioOptions ShortRuns() {
  scenario::RandomScenarioOptions o;
  o.workspace_size = 5.5;
  o.min_obstacles = 2;
  o.max_obstacles = 4;
  return o;
}

TEST(StressPlan, HundredsOfRandomScenariosPlanWithEveryRegionGuarantee) {
  const int n = FromEnv("COOPMMR_STRESS_PLANS", 300);
  std::vector<StressCase> cases;
  int solved = 0, invalid = 0;
  for (int seed = 1; seed <= n; ++seed) {
    cases.push_back(StressPlan(static_cast<std::uint64_t>(seed), {}));
    const StressCase& c = cases.back();
    EXPECT_FALSE(c.unsafe) << "seed " << seed << ": " << c.detail;
    solved += c.outcome == "plan solved";
    invalid += c.outcome.rfind("invalid", 0) == 0;
    if (c.outcome != "plan solved") {
      EXPECT_FALSE(c.detail.empty()) << "seed " << seed << " failed without a reason";
    }
  }
  std::cout << StressReport(cases);
  // The generator promises valid files and clear starts; most maps connect.
  EXPECT_EQ(invalid, 0);
  EXPECT_GE(solved, n * 8 / 10);
}

class StressRunShard : public ::testing::TestWithParam<int> {};

TEST_P(StressRunShard, NoTrajectoryBreaksAVerifiedConstraint) {
  constexpr int kShards = 4;
  const int n = FromEnv("COOPMMR_STRESS_RUNS", 24);
  std::vector<StressCase> cases;
  for (int seed = 1001 + GetParam(); seed <= 1000 + n; seed += kShards) {
    // 2 s per solve, warm or from rest: a chain of 20 failed plans then
    // costs 40 s, not 20 x 30 s. Safety must hold whatever the cap does.
    cases.push_back(StressRun(static_cast<std::uint64_t>(seed), ShortRuns(), 2.0));
    const StressCase& c = cases.back();
    EXPECT_FALSE(c.unsafe) << "seed " << seed << ": " << c.detail;
    EXPECT_EQ(c.outcome.rfind("invalid", 0), std::string::npos) << "seed " << seed << ": " << c.detail;
    // Struck while standing (the obstacle ran into the stopped formation) is
    // reported, not failed: see StressCase::struck_while_standing. The
    // report below lists each such case.
  }
  std::cout << StressReport(cases);
}

INSTANTIATE_TEST_SUITE_P(Shards, StressRunShard, ::testing::Range(0, 4));

}  // namespace
}  // namespace coopmmr::testing

namespace coopmmr::testing {
namespace {

TEST(StressCampaign, VerdictsTakeTheWorstAndEveryMissIsListedWithItsCause) {
  StressCase reached, stopped;
  reached.seed = 1;
  reached.robots = 2;
  reached.outcome = "reached";
  stopped.seed = 2;
  stopped.robots = 3;
  stopped.dynamic_obstacles = 1;
  stopped.holonomic = true;
  stopped.outcome = "not reached: failed";
  stopped.detail = "20 plans failed";
  StressCase struck = stopped;
  stopped.struck_after_end_s = 1.25;
  struck.seed = 3;
  struck.struck_while_standing = true;
  struck.route_timing_checked = true;  // none at the reference's pace, one at top speed
  struck.route_timing_top_speed_s = 12.5;
  StressCase unsafe = struck;
  unsafe.seed = 4;
  unsafe.unsafe = true;
  EXPECT_EQ(Verdict(reached), "reached");
  EXPECT_EQ(Verdict(stopped), "failed safely");
  EXPECT_EQ(Verdict(struck), "struck while standing");
  EXPECT_EQ(Verdict(unsafe), "unsafe while moving");
  const std::string report = CampaignReport({reached, stopped, struck, unsafe});
  EXPECT_NE(report.find("| reached | 1 | 25.0 % |"), std::string::npos) << report;
  EXPECT_NE(report.find("| unsafe while moving | 1 | 25.0 % |"), std::string::npos) << report;
  EXPECT_NE(report.find("| 3 | 3 | 0 | 0.0 % |"), std::string::npos) << report;  // three robots, none reached
  for (const char* miss : {"| 2 | 3 | holonomic | 1 | failed safely |", "| 3 |", "| 4 |"})
    EXPECT_NE(report.find(miss), std::string::npos) << miss << "\n" << report;
  EXPECT_EQ(report.find("| 1 | 2 |"), std::string::npos) << "a reached run listed as a miss";
  EXPECT_NE(report.find("Of the 1 failed safely, 1 end with the team standing where a mover runs into it within T_h of "
                        "the last row: 2 (1.25 s)"),
            std::string::npos)
      << report;
  EXPECT_NE(report.find("; a mover runs into the standing team 1.25 s after the end |"), std::string::npos) << report;
  EXPECT_NE(report.find("Of the 2 misses with movers, 2 have no timing along their route at the reference's pace"),
            std::string::npos)
      << report;
  EXPECT_NE(report.find("clear of them: 3, 4; 0 have none even at the bases' top speed\n"), std::string::npos) << report;
  EXPECT_NE(report.find("; a timing along the route with foresight: at v_op none, at top speed arrives at 12.50 s |"),
            std::string::npos)
      << report;
}

// short_hop with its walker replaced by one on `waypoints` (YAML flow list).
scenario::Scenario ShortHopWithWalker(const std::string& waypoints) {
  std::string text = scenario::ReadScenarioText(SourcePath({"tests/data/short_hop.yaml"}));
  const std::size_t at = text.find("    waypoints:");
  text.replace(at, text.find('\n', at) - at, "    waypoints: " + waypoints);
  return scenario::ParseScenario(text, "short_hop_walker.yaml");
}

// A run that ended at t = 0: one row, the team standing at its start.
verify::TrajectoryTable StandingAtTheStart(const scenario::Scenario& s) {
  sim::RunResult run;
  sim::TrajectoryRow row;
  row.state = sim::StartState(s, sim::PlanScenario(s).formation.robots);
  for (const auto& r : s.robots) row.inputs.push_back(Eigen::VectorXd::Zero(r.type.num_inputs()));
  run.rows.push_back(row);
  return io::TrajectoryTableOf(s, run);
}

TEST(StruckAfterTheEnd, AMoverWalkingAtTheStandingTeamRunsIntoItInsideTheWindowOnlyAndOneWalkingAwayNever) {
  // The object's centre is at (0.9, 1.5); the walker starts 2 m to its right at 0.3 m/s.
  const scenario::Scenario towards = ShortHopWithWalker("[[0.0, 2.9, 1.5], [8.0, 0.5, 1.5]]");
  const verify::TrajectoryTable table = StandingAtTheStart(towards);
  const std::optional<double> struck = StruckAfterTheEnd(towards, table, 6.0, towards.planner.dt);
  ASSERT_TRUE(struck.has_value());
  EXPECT_GT(*struck, 1.0);  // it has 2 m less the team's and its own size to cover
  EXPECT_LT(*struck, 6.0);
  EXPECT_FALSE(StruckAfterTheEnd(towards, table, *struck - 0.5, towards.planner.dt).has_value());
  const scenario::Scenario away = ShortHopWithWalker("[[0.0, 2.9, 1.5], [8.0, 3.8, 2.8]]");
  EXPECT_FALSE(StruckAfterTheEnd(away, StandingAtTheStart(away), 6.0, away.planner.dt).has_value());
}

// compare.yaml (a 5 m trip) with its walker replaced by one mover on `waypoints` (t, x, y).
scenario::Scenario CompareWithMover(const std::vector<std::array<double, 3>>& waypoints) {
  scenario::Scenario s = scenario::LoadScenario(ScenarioPath("compare"));
  scenario::DynamicObstacle mover;
  mover.name = "mover";
  mover.radius = 0.2;
  for (const auto& [t, x, y] : waypoints) mover.waypoints.push_back({t, Eigen::Vector2d(x, y)});
  s.dynamic_obstacles = {mover};
  return s;
}

TEST(EarliestClearRouteTiming, WaitsForAMoverThatLeavesTheRouteAndFindsNoneForOneParkedOnIt) {
  const scenario::Scenario free = CompareWithMover({{0.0, 6.8, 4.8}, {80.0, 6.8, 4.8}});
  const sim::PlannedScenario planned = sim::PlanScenario(free);
  ASSERT_TRUE(planned.plan.ok());
  const std::vector<Eigen::Vector2d> samples = sim::MakeRoute(planned.plan).samples;
  const int steps = static_cast<int>(samples.size()) - 1;  // v_op dt apart
  const double dt = free.planner.dt, v_op = free.planner.v_op, top = TopBaseSpeed(free), margin = free.planner.d_safe_dyn;
  ASSERT_DOUBLE_EQ(top, 2 * v_op);  // two samples a step
  EXPECT_DOUBLE_EQ(*EarliestClearRouteTiming(free, planned, margin, v_op), steps * dt);
  EXPECT_DOUBLE_EQ(*EarliestClearRouteTiming(free, planned, margin, top), ((steps + 1) / 2) * dt);

  const Eigen::Vector2d mid = samples[samples.size() / 2];
  const scenario::Scenario parked = CompareWithMover({{0.0, mid.x(), mid.y()}, {80.0, mid.x(), mid.y()}});
  EXPECT_FALSE(EarliestClearRouteTiming(parked, planned, margin, top).has_value());
  // Parked there until t = 20 s, then gone to the far corner by 30 s.
  const scenario::Scenario leaving =
      CompareWithMover({{0.0, mid.x(), mid.y()}, {20.0, mid.x(), mid.y()}, {30.0, 6.8, 4.8}});
  const std::optional<double> waited = EarliestClearRouteTiming(leaving, planned, margin, v_op);
  ASSERT_TRUE(waited.has_value());
  EXPECT_GT(*waited, 20.0);
  EXPECT_LE(*waited, 30.0 + steps * dt);  // waiting at the start, then crossing, is one such timing
}

TEST(RandomScenario, ValidFilesWithTeamsObjectsAndObstaclesSlowerThanTheRobots) {
  std::set<std::size_t> teams, dynamic_counts;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    const std::string yaml = scenario::RandomScenarioYaml(seed);
    EXPECT_EQ(yaml, scenario::RandomScenarioYaml(seed)) << "not deterministic";
    const scenario::Scenario s = scenario::ParseScenario(yaml, "random.yaml");
    teams.insert(s.robots.size());
    dynamic_counts.insert(s.dynamic_obstacles.size());
    // The formation's estimate (object + 0.55 m), the start's margin and
    // d_safe_dyn: no mover is on the team while it makes its first plan.
    double object = 0.0;
    for (const auto& p : s.object.footprint) object = std::max(object, p.norm());
    const Eigen::Vector2d start(s.object.start.x, s.object.start.y);
    for (const auto& d : s.dynamic_obstacles)
      for (double t = 0.0; t <= 5.0; t += 0.25) {
        EXPECT_GE((d.PositionAt(t) - start).norm(), object + 0.55 + 0.15 + s.planner.d_safe_dyn + d.radius - 1e-3)
            << "seed " << seed << " " << d.name << " at t = " << t;
      }
    for (const auto& d : s.dynamic_obstacles)
      for (std::size_t k = 1; k < d.waypoints.size(); ++k) {
        const auto& a = d.waypoints[k - 1];
        const auto& b = d.waypoints[k];
        EXPECT_LE((b.p - a.p).norm() / (b.t - a.t), 0.25 + 1e-3) << "seed " << seed << " " << d.name << " leg " << k;
      }
  }
  EXPECT_EQ(teams, (std::set<std::size_t>{2, 3, 4, 5, 6}));
  EXPECT_EQ(dynamic_counts, (std::set<std::size_t>{0, 1, 2, 3}));
}

}  // namespace
}  // namespace coopmmr::testing
