// The closed loop end to end on a short scenario, and the verifier's
// ability to see what it must see (each check fails on a tampered run).

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <functional>
#include <fstream>

#include "coopmmr/global/from_scenario.hpp"
#include "coopmmr/io/run_outputs.hpp"
#include "coopmmr/robot/dynamics.hpp"
#include "coopmmr/scenario/load.hpp"
#include "coopmmr/sim/closed_loop.hpp"
#include "coopmmr/sim/from_scenario.hpp"
#include "coopmmr/verify/verify.hpp"
#include "support/scratch.hpp"
#include "support/source_path.hpp"

namespace coopmmr {
namespace {

namespace fs = std::filesystem;

scenario::Scenario ShortHop() {
  return scenario::LoadScenario(coopmmr::testing::SourcePath({"tests/data/short_hop.yaml"}));
}

struct LoopRun {
  sim::RunResult result;
  verify::TrajectoryTable table;
};

LoopRun RunScenario(const scenario::Scenario& s, const std::function<void(nmpc::ControllerOptions&)>& tweak = {}) {
  const auto formation = robot::NominalFormation(s, s.object.start);
  EXPECT_EQ(formation.status, robot::FormationStatus::kOk);
  const auto plan = global::PlanGlobal(global::MakeGlobalProblem(s, formation.radius));
  EXPECT_TRUE(plan.ok()) << plan.reason;
  const auto model = sim::MakeFormationModel(s, formation.robots);
  // Lifted time caps: what a test sees must not depend on the machine's speed.
  nmpc::ControllerOptions options = sim::MakeControllerOptions(s);
  options.solver.max_cpu_time = options.cold_start_max_cpu_time = 1000.0;
  if (tweak) tweak(options);
  nmpc::NmpcController controller(model, sim::MakeRoute(plan), options, solver::MakeSolver(s.planner.solver));
  LoopRun run;
  run.result = sim::RunClosedLoop(s, controller, sim::StartState(s, formation.robots));
  const fs::path csv = coopmmr::testing::ScratchPath("run_" + s.name + ".csv");
  std::ofstream(csv) << io::TrajectoryToCsv(s, run.result);
  run.table = verify::ReadTrajectoryCsv(csv.string());
  fs::remove(csv);
  return run;
}

const LoopRun& ShortHopRun() {
  static const LoopRun run = RunScenario(ShortHop());
  return run;
}

int Column(const verify::TrajectoryTable& t, const std::string& name) {
  for (std::size_t i = 0; i < t.header.size(); ++i)
    if (t.header[i] == name) return static_cast<int>(i);
  ADD_FAILURE() << "no column " << name;
  return 0;
}

const verify::Check& Find(const verify::VerifyReport& r, const std::string& prefix) {
  for (const auto& c : r.checks)
    if (c.name.rfind(prefix, 0) == 0) return c;
  static verify::Check none;
  ADD_FAILURE() << "no check " << prefix;
  return none;
}

TEST(ClosedLoop, ShortHopReachesTheGoalAndEveryCheckHolds) {
  const LoopRun& run = ShortHopRun();
  ASSERT_TRUE(run.result.reached()) << run.result.reason;
  EXPECT_EQ(run.result.failures, 0);
  const auto report = verify::VerifyRun(ShortHop(), run.table);
  EXPECT_TRUE(report.ok()) << report.Table();
  EXPECT_LT(report.max_grasp_error, 1e-6);
  EXPECT_GT(report.min_static_margin, 0.0);
  EXPECT_GT(report.min_dynamic_margin, 0.0);
}

TEST(ClosedLoop, ExecutedStatesAreTheRk4ImageOfTheInputs) {
  const scenario::Scenario s = ShortHop();
  const auto& rows = ShortHopRun().result.rows;
  ASSERT_GT(rows.size(), 2u);
  for (std::size_t k = 1; k < rows.size(); ++k)
    for (std::size_t i = 0; i < s.robots.size(); ++i) {
      const Eigen::VectorXd image = robot::Rk4Step<double>(s.robots[i].type.base_model, rows[k - 1].state.robots[i],
                                                           rows[k - 1].inputs[i], s.planner.dt);
      EXPECT_LT((image - rows[k].state.robots[i]).cwiseAbs().maxCoeff(), 1e-12) << "row " << k;
    }
}

TEST(ClosedLoop, EveryHorizonIsRecordedWithItsSolverStatus) {
  const auto& run = ShortHopRun().result;
  ASSERT_FALSE(run.horizons.empty());
  for (const auto& h : run.horizons) {
    // A prepared plan can meet the tolerance before its first step.
    if (!h.prepared) {
      EXPECT_GT(h.iterations, 0);
    }
    EXPECT_GT(h.num_variables, 0);
    EXPECT_TRUE(h.executed);
    EXPECT_LE(h.max_violation, 1e-6);
  }
}

TEST(ClosedLoop, RunThatCannotArriveInTimeReportsTheTimeLimit) {
  scenario::Scenario s = ShortHop();
  s.planner.max_time = 2.0;
  const LoopRun run = RunScenario(s);
  EXPECT_EQ(run.result.status, sim::RunStatus::kTimeLimit);
  EXPECT_NE(run.result.reason.find("max_time"), std::string::npos);
  EXPECT_NEAR(run.result.rows.back().t, 2.0, 1e-9);
  const auto report = verify::VerifyRun(s, run.table);
  EXPECT_FALSE(Find(report, "object at the goal").ok);
}

TEST(ClosedLoop, HolonomicBasesReachTheGoal) {
  scenario::Scenario s = ShortHop();
  for (auto& r : s.robots) {
    r.type.base_model = scenario::BaseModel::kHolonomic;
    s.planner.weights.control = {0.05, 0.05, 0.25, 2.5, 2.5, 2.5, 5.0, 2.5};
  }
  const LoopRun run = RunScenario(s);
  ASSERT_TRUE(run.result.reached()) << run.result.reason;
  const auto report = verify::VerifyRun(s, run.table);
  EXPECT_TRUE(report.ok()) << report.Table();
}

TEST(ClosedLoop, IpoptStaysSelectableAndReachesTheGoal) {
  scenario::Scenario s = ShortHop();
  s.planner.solver = "ipopt";
  const LoopRun run = RunScenario(s);
  ASSERT_TRUE(run.result.reached()) << run.result.reason;
  EXPECT_TRUE(verify::VerifyRun(s, run.table).ok());
}

TEST(ClosedLoop, ShiftedMultipliersWithALowBarrierReachTheGoal) {
  const scenario::Scenario s = ShortHop();
  const LoopRun run = RunScenario(s, [](nmpc::ControllerOptions& o) {
    o.warm_start_multipliers = true;
    o.warm_start_barrier = 1e-5;
  });
  ASSERT_TRUE(run.result.reached()) << run.result.reason;
  EXPECT_TRUE(verify::VerifyRun(s, run.table).ok());
}

// ---- The verifier sees tampering -------------------------------------------

TEST(Verify, NudgedStateBreaksRk4Consistency) {
  verify::TrajectoryTable t = ShortHopRun().table;
  t.rows[t.rows.size() / 2][static_cast<std::size_t>(Column(t, "r1_x"))] += 1e-3;
  const auto report = verify::VerifyRun(ShortHop(), t);
  EXPECT_FALSE(Find(report, "states = RK4").ok);
  EXPECT_FALSE(report.ok());
}

TEST(Verify, JointBeyondItsLimitFails) {
  verify::TrajectoryTable t = ShortHopRun().table;
  const scenario::Scenario s = ShortHop();
  t.rows[3][static_cast<std::size_t>(Column(t, "r2_q2"))] = s.robots[1].type.joint_limits[1].hi + 0.01;
  EXPECT_FALSE(Find(verify::VerifyRun(s, t), "joint and input limits").ok);
}

TEST(Verify, InputBeyondItsLimitFails) {
  verify::TrajectoryTable t = ShortHopRun().table;
  t.rows[3][static_cast<std::size_t>(Column(t, "r1_v"))] = 0.31;
  EXPECT_FALSE(Find(verify::VerifyRun(ShortHop(), t), "joint and input limits").ok);
}

TEST(Verify, ObjectMovedOffTheGraspFails) {
  verify::TrajectoryTable t = ShortHopRun().table;
  t.rows[5][static_cast<std::size_t>(Column(t, "obj_x"))] += 0.002;  // 2 mm
  EXPECT_FALSE(Find(verify::VerifyRun(ShortHop(), t), "grasp position").ok);
}

TEST(Verify, BaseInsideAnObstacleFails) {
  verify::TrajectoryTable t = ShortHopRun().table;
  auto& row = t.rows[4];
  row[static_cast<std::size_t>(Column(t, "r1_x"))] = 2.2;  // the obstacle spans x 2.0..2.4, y 0..0.7
  row[static_cast<std::size_t>(Column(t, "r1_y"))] = 0.3;
  const auto report = verify::VerifyRun(ShortHop(), t);
  EXPECT_FALSE(Find(report, "static margin").ok);
  EXPECT_LE(report.min_static_margin, 0.0);
}

TEST(Verify, DynamicObstacleOnTheFormationFails) {
  scenario::Scenario s = ShortHop();
  const auto& t = ShortHopRun().table;
  const auto& mid = t.rows[t.rows.size() / 2];
  const double time = mid[0];
  const geometry::Vec2 at(mid[static_cast<std::size_t>(Column(t, "r2_x"))], mid[static_cast<std::size_t>(Column(t, "r2_y"))]);
  s.dynamic_obstacles.front().waypoints = {{0.0, at}, {time + 100.0, at}};
  EXPECT_FALSE(Find(verify::VerifyRun(s, t), "dynamic margin").ok);
}

TEST(Verify, OverlappingBasesFail) {
  verify::TrajectoryTable t = ShortHopRun().table;
  auto& row = t.rows[2];
  for (const char* c : {"x", "y", "phi"})
    row[static_cast<std::size_t>(Column(t, std::string("r2_") + c))] = row[static_cast<std::size_t>(Column(t, std::string("r1_") + c))];
  EXPECT_FALSE(Find(verify::VerifyRun(ShortHop(), t), "base separation").ok);
}

TEST(Verify, WrongColumnsAreRefusedByName) {
  verify::TrajectoryTable t = ShortHopRun().table;
  t.header[6] = "r1_why";
  try {
    verify::VerifyRun(ShortHop(), t);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("r1_why"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace coopmmr

namespace coopmmr {
namespace {

// Every shipped scenario run to the goal and checked by the verifier.
// COOPMMR_TEST_SCENARIO_RUNS picks which: "fast" (default: the ones that
// take seconds), "all" (adds the minutes-long ones), "none" (the sanitizer
// build, where they would take too long).
class ScenarioRunTest : public ::testing::TestWithParam<std::pair<const char*, bool>> {};

TEST_P(ScenarioRunTest, ReachesTheGoalAndVerifies) {
  const auto [name, fast] = GetParam();
  const char* env = std::getenv("COOPMMR_TEST_SCENARIO_RUNS");
  const std::string which = env ? env : "fast";
  if (which == "none" || (which == "fast" && !fast))
    GTEST_SKIP() << name << ": set COOPMMR_TEST_SCENARIO_RUNS=all to run it";
  const scenario::Scenario s = scenario::LoadScenario(coopmmr::testing::ScenarioPath(name));
  const LoopRun run = RunScenario(s);
  ASSERT_TRUE(run.result.reached()) << name << ": " << run.result.reason;
  const auto report = verify::VerifyRun(s, run.table);
  EXPECT_TRUE(report.ok()) << name << "\n" << report.Table();
}

INSTANTIATE_TEST_SUITE_P(Shipped, ScenarioRunTest,
                         ::testing::Values(std::pair{"compare", true}, std::pair{"paper_hw", true},
                                           std::pair{"concave_clutter", true}, std::pair{"hairpin", true},
                                           std::pair{"switchback", false}, std::pair{"corridor_mouth_parked", false},
                                           std::pair{"hairpin_five", false}, std::pair{"paper_sim", false},
                                           std::pair{"maze", false}, std::pair{"warehouse_beam", false},
                                           std::pair{"eight_robots", false}, std::pair{"depot", false}),
                         [](const auto& param_info) { return std::string(param_info.param.first); });

}  // namespace
}  // namespace coopmmr

namespace coopmmr {
namespace {

sim::RunResult WithProgress(const std::vector<double>& progress) {
  sim::RunResult run;
  for (std::size_t k = 0; k < progress.size(); ++k) {
    sim::HorizonRecord h;
    h.t0 = 3.0 * static_cast<double>(k);
    h.progress = progress[k];
    run.horizons.push_back(h);
  }
  return run;
}

TEST(Progress, AStallIsLessThanFiveCentimetresAlongTheReferenceInTwelveSeconds) {
  const sim::RunResult crawling = WithProgress({0.0, 0.45, 0.46, 0.47, 0.48, 0.49});
  EXPECT_FALSE(io::Stalled(crawling, crawling.horizons[3])) << "the window reaches back to the moving horizon";
  EXPECT_FALSE(io::Stalled(crawling, crawling.horizons[4]));
  EXPECT_TRUE(io::Stalled(crawling, crawling.horizons[5]));
  const sim::RunResult moving = WithProgress({0.0, 0.45, 0.9, 1.35, 1.8, 2.25});
  for (const auto& h : moving.horizons) EXPECT_FALSE(io::Stalled(moving, h)) << h.t0;
}

}  // namespace
}  // namespace coopmmr

namespace coopmmr {
namespace {

// Advanced-step NMPC: a horizon goes on from the plan prepared during the
// last T_e only where it starts as that plan assumed and the walker kept the
// velocity it was measured with; a turn (short_hop's walker starts at 4 s and
// parks at 14 s) plans afresh. A prepared horizon's solve is a correction.
TEST(PreparedPlans, OnlyHorizonsWhoseMoverKeptItsVelocityGoOnFromThePreparedPlan) {
  const scenario::Scenario s = ShortHop();
  const LoopRun& run = ShortHopRun();
  ASSERT_TRUE(run.result.reached()) << run.result.reason;
  ASSERT_EQ(s.dynamic_obstacles.size(), 1u);
  const auto& walker = s.dynamic_obstacles.front();
  const double te = s.planner.execute;
  int as_predicted = 0, prepared = 0, turns = 0;
  for (std::size_t i = 1; i < run.result.horizons.size(); ++i) {
    const sim::HorizonRecord &h = run.result.horizons[i], &before = run.result.horizons[i - 1];
    const bool after_whole_te = before.executed && std::abs(h.t0 - before.t0 - te) < 1e-9;
    const bool kept = (walker.VelocityAt(h.t0) - walker.VelocityAt(before.t0)).norm() < 1e-9;
    if (!after_whole_te) {
      EXPECT_FALSE(h.prepared) << "t0 = " << h.t0;
      continue;
    }
    if (!kept) {
      ++turns;
      EXPECT_FALSE(h.prepared) << "a plan prepared for a walker that then turned ran at t0 = " << h.t0;
      continue;
    }
    ++as_predicted;
    if (!h.prepared) continue;
    ++prepared;
    EXPECT_GT(h.preparation_time, 0.0);
    EXPECT_LE(h.iterations, 5) << "t0 = " << h.t0;
  }
  EXPECT_GE(turns, 1);
  EXPECT_GT(as_predicted, 0);
  EXPECT_GE(2 * prepared, as_predicted);
}

TEST(PreparedPlans, WithoutPreparationTheRunIsMadeAsBeforeAndBothVerify) {
  const scenario::Scenario s = ShortHop();
  const LoopRun off = RunScenario(s, [](nmpc::ControllerOptions& o) { o.prepare_next_plan = false; });
  ASSERT_TRUE(off.result.reached()) << off.result.reason;
  for (const auto& h : off.result.horizons) {
    EXPECT_FALSE(h.prepared);
    EXPECT_EQ(h.preparation_time, 0.0);
  }
  EXPECT_TRUE(verify::VerifyRun(s, off.table).ok());
  EXPECT_TRUE(verify::VerifyRun(s, ShortHopRun().table).ok());
  // Prepared horizons cost a correction where the others solve afresh.
  int on_iterations = 0, off_iterations = 0;
  for (const auto& h : ShortHopRun().result.horizons) on_iterations += h.iterations;
  for (const auto& h : off.result.horizons) off_iterations += h.iterations;
  EXPECT_LT(on_iterations, off_iterations);
}

}  // namespace
}  // namespace coopmmr
