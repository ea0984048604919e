// The closed loop's failure paths: a failing solver, an obstacle appearing
// inside the safety distance, a dynamic obstacle faster than the robots,
// and a start from which the first horizon is infeasible. Each must stop
// the robots (zero inputs for a dt), re-plan, never execute an unsafe plan
// and never write a NaN.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <memory>
#include <numbers>

#include "coopmmr/global/from_scenario.hpp"
#include "coopmmr/io/run_outputs.hpp"
#include "coopmmr/nmpc/collision_model.hpp"
#include "coopmmr/solver/nlp_solver.hpp"
#include "coopmmr/nmpc/horizon_nlp.hpp"
#include "coopmmr/nmpc/obstacle_clearance.hpp"
#include "coopmmr/scenario/load.hpp"
#include "coopmmr/sim/closed_loop.hpp"
#include "coopmmr/sim/from_scenario.hpp"
#include "support/source_path.hpp"

namespace coopmmr {
namespace {

scenario::Scenario Load(const std::string& relative) {
  return scenario::LoadScenario(coopmmr::testing::SourcePath({relative}));
}

// A backend that fails the horizons it is told to (returning a NaN-filled
// iterate, as a broken solver might) and hands the others to the default.
class FailingSolver : public solver::NlpSolver {
 public:
  explicit FailingSolver(std::function<bool(int)> fails) : fails_(std::move(fails)), inner_(solver::MakeSolver("")) {}
  solver::SolveResult Solve(const solver::Nlp& nlp, const solver::SolverOptions& options, const solver::Multipliers* warm) override {
    if (!fails_(++calls_)) return inner_->Solve(nlp, options, warm);
    solver::SolveResult r;
    r.status = solver::SolveStatus::kFailed;
    r.x.assign(static_cast<std::size_t>(nlp.num_variables()), std::nan(""));
    r.max_violation = std::nan("");
    return r;
  }
  std::string name() const override { return "failing"; }

 private:
  std::function<bool(int)> fails_;
  std::unique_ptr<solver::NlpSolver> inner_;
  int calls_ = 0;
};

struct Outcome {
  sim::RunResult run;
  io::MeasuredRun measured;
};

// A scenario's team, global plan and controller model, as the pipeline
// builds them; the model must outlive a controller made from it.
struct Team {
  robot::FormationResult formation;
  global::GlobalPlan plan;
  nmpc::FormationModel model;
};

Team MakeTeam(const scenario::Scenario& s) {
  Team t;
  t.formation = robot::NominalFormation(s, s.object.start);
  EXPECT_EQ(t.formation.status, robot::FormationStatus::kOk);
  t.plan = global::PlanGlobal(global::MakeGlobalProblem(s, t.formation.radius));
  EXPECT_TRUE(t.plan.ok()) << t.plan.reason;
  t.model = sim::MakeFormationModel(s, t.formation.robots);
  return t;
}

// The scenario's controller options with solve caps far beyond any solve:
// what a test sees must not depend on the machine's speed.
nmpc::ControllerOptions Uncapped(const scenario::Scenario& s, double cold_cap = 1000.0) {
  nmpc::ControllerOptions options = sim::MakeControllerOptions(s);
  options.solver.max_cpu_time = 1000.0;
  options.cold_start_max_cpu_time = cold_cap;
  return options;
}

Outcome RunLoop(const scenario::Scenario& s, std::unique_ptr<solver::NlpSolver> solver, double cold_cap = 1000.0,
                int cold_iterations = 0, bool backup = true) {
  const Team team = MakeTeam(s);
  nmpc::ControllerOptions options = Uncapped(s, cold_cap);
  if (cold_iterations > 0) options.cold_start_max_iterations = cold_iterations;
  options.backup_from_remainder = backup;
  // The failures are told by solver call: Prepare's solves would take some.
  options.prepare_next_plan = false;
  nmpc::NmpcController controller(team.model, sim::MakeRoute(team.plan), options,
                                  solver ? std::move(solver) : solver::MakeSolver(s.planner.solver));
  Outcome o;
  o.run = sim::RunClosedLoop(s, controller, sim::StartState(s, team.formation.robots));
  o.measured = io::MeasureRun(s, o.run, team.plan.path_length);
  return o;
}

// What holds on every path, failing or not.
void ExpectSafe(const Outcome& o) {
  for (const auto& row : o.measured.table.rows)
    for (double v : row) {
      ASSERT_TRUE(std::isfinite(v)) << "a NaN or infinity in the trajectory";
    }
  for (const auto& c : o.measured.measured.checks) {
    if (c.name.rfind("object at the goal", 0) == 0) continue;
    EXPECT_TRUE(c.ok) << c.name << " " << c.value << " at " << c.where;
  }
  for (const auto& h : o.run.horizons)
    if (h.executed) {
      EXPECT_LE(h.max_violation, 1e-6) << "an executed plan broke a constraint at t0 = " << h.t0;
    }
  EXPECT_EQ(o.measured.summary_json.find("NaN"), std::string::npos);
  EXPECT_EQ(o.measured.summary_json.find("nan"), std::string::npos);
}

// Each horizon not executed leaves the robots still for its row.
void ExpectStopsWhereNotExecuted(const Outcome& o) {
  int stops = 0;
  for (const auto& h : o.run.horizons) {
    if (h.executed) continue;
    for (const auto& row : o.run.rows)
      if (std::abs(row.t - h.t0) < 1e-9) {
        for (const auto& u : row.inputs) EXPECT_EQ(u.norm(), 0.0) << "moving after a failed plan at t = " << row.t;
        ++stops;
      }
  }
  EXPECT_GT(stops, 0);
}

TEST(FailurePaths, FailedSolvesStopTheRobotsAndTheRunRecovers) {
  const scenario::Scenario s = Load("tests/data/short_hop.yaml");
  // Solves 2 to 5: one or two horizons, as a failed horizon near a dynamic
  // obstacle (short_hop has one) tries two or three programs: the plan, the
  // reference's regions where they differ, the evasive program. No backup:
  // the robots stop.
  const Outcome o = RunLoop(s, std::make_unique<FailingSolver>([](int call) { return call >= 2 && call <= 5; }), 1000.0, 0,
                            /*backup=*/false);
  ExpectSafe(o);
  ExpectStopsWhereNotExecuted(o);
  EXPECT_GE(o.run.failures, 1);
  EXPECT_LE(o.run.failures, 2);
  EXPECT_TRUE(o.run.reached()) << o.run.reason;
}

TEST(FailurePaths, AfterAFailedSolveTheLastPlansNextPartRunsInstead) {
  const scenario::Scenario s = Load("tests/data/short_hop.yaml");
  // The same failures with the backup (the default): the team does not stop.
  const Outcome o = RunLoop(s, std::make_unique<FailingSolver>([](int call) { return call >= 2 && call <= 5; }));
  ExpectSafe(o);
  EXPECT_EQ(o.run.failures, 0);
  int backups = 0;
  for (const auto& h : o.run.horizons) {
    if (!h.backup) continue;
    ++backups;
    EXPECT_TRUE(h.executed);
    EXPECT_EQ(h.status(), "backup");
    double speed = 0.0;  // the backup's first row moves on
    for (const auto& row : o.run.rows)
      if (std::abs(row.t - h.t0) < 1e-9)
        for (const auto& u : row.inputs) speed += u.norm();
    EXPECT_GT(speed, 0.0) << "standing at a backup at t = " << h.t0;
  }
  EXPECT_GE(backups, 1);
  EXPECT_TRUE(o.run.reached()) << o.run.reason;
  EXPECT_NE(o.measured.summary_json.find("\"backup_horizons\""), std::string::npos);
}

TEST(FailurePaths, TheBackupIsTheLastPlanShiftedAndNotTakenWhereAnObstacleCanReachIt) {
  const scenario::Scenario s = Load("tests/data/short_hop.yaml");
  const Team team = MakeTeam(s);
  const auto make = [&] {
    return std::make_unique<nmpc::NmpcController>(team.model, sim::MakeRoute(team.plan), Uncapped(s),
                                                  std::make_unique<FailingSolver>([](int call) { return call >= 2; }));
  };
  const nmpc::FormationState x0 = sim::StartState(s, team.formation.robots);
  const int n = sim::MakeControllerOptions(s).horizon_steps, ne = sim::MakeControllerOptions(s).execute_steps;
  {
    auto controller = make();
    const nmpc::HorizonPlan first = controller->Plan(x0, {});
    ASSERT_TRUE(first.executable);
    const nmpc::HorizonPlan second = controller->Plan(first.states[static_cast<std::size_t>(ne)], {});
    ASSERT_TRUE(second.backup);
    ASSERT_TRUE(second.executable);
    EXPECT_FALSE(second.solve.converged());
    for (int k = 0; k + ne <= n; ++k)
      EXPECT_NEAR((second.states[static_cast<std::size_t>(k)].object.xy() - first.states[static_cast<std::size_t>(k + ne)].object.xy()).norm(),
                  0.0, 1e-12) << k;
    for (int k = 0; k + ne < n; ++k)
      for (std::size_t i = 0; i < s.robots.size(); ++i)
        EXPECT_EQ(second.inputs[static_cast<std::size_t>(k)][i], first.inputs[static_cast<std::size_t>(k + ne)][i]) << k;
  }
  {
    auto controller = make();
    const nmpc::HorizonPlan first = controller->Plan(x0, {});
    ASSERT_TRUE(first.executable);
    // An obstacle walking (faster than parked) onto where the backup would
    // take the object one step on.
    const nmpc::FormationState& next = first.states[static_cast<std::size_t>(ne + 1)];
    const nmpc::PredictedObstacle walker{next.object.xy(), Eigen::Vector2d(0.1, 0.0), 0.15};
    const nmpc::HorizonPlan second = controller->Plan(first.states[static_cast<std::size_t>(ne)], {walker});
    EXPECT_FALSE(second.backup);
    EXPECT_FALSE(second.executable);
  }
}

// The default backend, but its `stopped`th solve stops after `iterations`
// iterations and says it ran out of time; each solve's start is recorded.
class StoppedOnceSolver : public solver::NlpSolver {
 public:
  struct Call {
    double initial_barrier = 0.0;
    bool warm = false;     ///< started from given multipliers
    bool elastic = false;  ///< the program has the evasive slack
    solver::SolveResult result;
  };
  StoppedOnceSolver(int stopped, int iterations, std::vector<Call>* calls)
      : stopped_(stopped), iterations_(iterations), calls_(calls) {}
  solver::SolveResult Solve(const solver::Nlp& nlp, const solver::SolverOptions& options, const solver::Multipliers* warm) override {
    const bool stop = static_cast<int>(calls_->size()) + 1 == stopped_;
    solver::SolverOptions o = options;
    if (stop) o.max_iterations = iterations_;
    solver::SolveResult r = inner_->Solve(nlp, o, warm);
    if (stop) r.status = solver::SolveStatus::kTimeLimit;
    const auto* horizon = dynamic_cast<const nmpc::HorizonNlp*>(&nlp);
    calls_->push_back({options.initial_barrier, warm != nullptr, horizon && horizon->slack_index() >= 0, r});
    return r;
  }
  std::string name() const override { return "stopped once"; }

 private:
  int stopped_, iterations_;
  std::vector<Call>* calls_;
  std::unique_ptr<solver::NlpSolver> inner_ = solver::MakeSolver("");
};

// short_hop's second plan out of time after a few iterations: its backup
// runs, and the third plan goes on from that solve's iterate. With
// resume_unfinished_solves (the default) it starts at that solve's barrier
// and multipliers. Its start breaks the dynamics at step 0 (x0 is where the
// backup took the team, not the iterate's), and only those: it is solved as
// the hard program, not the elastic one, which relaxes obstacle rows.
TEST(FailurePaths, ASolveOutOfTimeIsResumedNextPeriodAsTheHardProgram) {
  const scenario::Scenario s = Load("tests/data/short_hop.yaml");
  const Team team = MakeTeam(s);
  const int ne = sim::MakeControllerOptions(s).execute_steps;
  // Far from the route: it only makes the elastic program possible.
  const std::vector<nmpc::PredictedObstacle> parked{{{3.8, 0.2}, {0.0, 0.0}, 0.1}};
  auto third_plan = [&](bool resume, std::vector<StoppedOnceSolver::Call>* calls) {
    nmpc::ControllerOptions options = Uncapped(s);
    options.resume_unfinished_solves = resume;
    nmpc::NmpcController controller(team.model, sim::MakeRoute(team.plan), options,
                                    std::make_unique<StoppedOnceSolver>(2, 5, calls));
    const nmpc::HorizonPlan first = controller.Plan(sim::StartState(s, team.formation.robots), parked);
    EXPECT_TRUE(first.executable);
    const nmpc::HorizonPlan second = controller.Plan(first.states[static_cast<std::size_t>(ne)], parked);
    EXPECT_TRUE(second.backup) << "the test's premise is wrong: the backup did not run";
    EXPECT_EQ(calls->size(), 2u) << "a solve out of time with a backup at hand should be the period's only one";
    return controller.Plan(second.states[static_cast<std::size_t>(ne)], parked);
  };
  std::vector<StoppedOnceSolver::Call> calls;
  const nmpc::HorizonPlan third = third_plan(true, &calls);
  ASSERT_EQ(calls.size(), 3u);
  const solver::SolveResult& stopped = calls[1].result;
  ASSERT_GT(stopped.barrier, 0.0);
  ASSERT_GT(third.start_violation, 1e-3) << "the test's premise is wrong: the resumed start meets the dynamics";
  EXPECT_FALSE(calls[2].elastic);
  EXPECT_EQ(calls[2].initial_barrier, stopped.barrier);
  EXPECT_TRUE(calls[2].warm);
  ASSERT_TRUE(third.executable) << solver::ToString(third.solve.status);
  EXPECT_LE(third.ExecutedViolation(), 1e-6);

  std::vector<StoppedOnceSolver::Call> without;
  third_plan(false, &without);
  ASSERT_EQ(without.size(), 3u);
  EXPECT_EQ(without[2].initial_barrier, sim::MakeControllerOptions(s).warm_start_barrier);
  EXPECT_FALSE(without[2].warm);
}

// A plan from rest out of time: the team stands, and the next plan from
// the same state goes on from that solve's iterate, barrier and multipliers
// (what lets a cap of one period bind plans from rest too).
TEST(FailurePaths, APlanFromRestOutOfTimeIsResumedWhileTheTeamStands) {
  const scenario::Scenario s = Load("tests/data/short_hop.yaml");
  const Team team = MakeTeam(s);
  const nmpc::FormationState x0 = sim::StartState(s, team.formation.robots);
  auto second_plan = [&](bool resume, std::vector<StoppedOnceSolver::Call>* calls) {
    nmpc::ControllerOptions options = Uncapped(s);
    options.resume_unfinished_solves = resume;
    nmpc::NmpcController controller(team.model, sim::MakeRoute(team.plan), options,
                                    std::make_unique<StoppedOnceSolver>(1, 5, calls));
    const nmpc::HorizonPlan first = controller.Plan(x0, {});
    EXPECT_FALSE(first.executable) << "the test's premise is wrong: 5 iterations from rest gave a plan";
    EXPECT_EQ(calls->size(), 1u);
    return controller.Plan(x0, {});
  };
  std::vector<StoppedOnceSolver::Call> calls;
  const nmpc::HorizonPlan second = second_plan(true, &calls);
  ASSERT_EQ(calls.size(), 2u);
  ASSERT_GT(calls[0].result.barrier, 0.0);
  EXPECT_EQ(calls[1].initial_barrier, calls[0].result.barrier);
  EXPECT_TRUE(calls[1].warm);
  ASSERT_TRUE(second.executable) << solver::ToString(second.solve.status);
  EXPECT_LE(second.ExecutedViolation(), 1e-6);

  std::vector<StoppedOnceSolver::Call> without;
  EXPECT_TRUE(second_plan(false, &without).executable);
  ASSERT_EQ(without.size(), 2u);
  EXPECT_EQ(without[1].initial_barrier, Uncapped(s).solver.initial_barrier);
  EXPECT_FALSE(without[1].warm);
  std::printf("iterations from rest: stopped at 5, then %d resumed, %d restarted\n", calls[1].result.iterations,
              without[1].result.iterations);
}

// short_hop's team after one plan from rest, with controllers whose solves
// all fail after their first: what a backup is made of.
struct AfterOnePlan {
  scenario::Scenario s = Load("tests/data/short_hop.yaml");
  Team team = MakeTeam(s);
  nmpc::ControllerOptions defaults = sim::MakeControllerOptions(s);
  int n = defaults.horizon_steps, ne = defaults.execute_steps;
  double dt = s.planner.dt, margin = s.planner.d_safe_dyn;
  nmpc::FormationState x0 = sim::StartState(s, team.formation.robots);
  nmpc::HorizonPlan first = Controller([](nmpc::ControllerOptions&) {})->Plan(x0, {});

  std::unique_ptr<nmpc::NmpcController> Controller(const std::function<void(nmpc::ControllerOptions&)>& adjust) const {
    nmpc::ControllerOptions options = Uncapped(s);
    adjust(options);
    return std::make_unique<nmpc::NmpcController>(team.model, sim::MakeRoute(team.plan), options,
                                                  std::make_unique<FailingSolver>([](int call) { return call >= 2; }));
  }
  /// Step k of the last plan shifted by T_e (the backup's step k).
  const nmpc::FormationState& State(int k) const { return first.states[static_cast<std::size_t>(ne + k)]; }
  /// The second plan of a fresh controller, from where the first one's T_e ends.
  nmpc::HorizonPlan Second(const std::function<void(nmpc::ControllerOptions&)>& adjust,
                           const std::vector<nmpc::PredictedObstacle>& obstacles) const {
    auto controller = Controller(adjust);
    EXPECT_TRUE(controller->Plan(x0, {}).executable);
    return controller->Plan(State(0), obstacles);
  }
};

// Whether each of the backup's executed steps k keeps clear of every disc
// `discs_at(k dt)` gives, to `tolerance`.
template <class DiscsAt>
bool ExecutedPartClearOf(const AfterOnePlan& t, DiscsAt discs_at, double tolerance) {
  for (int k = 1; k <= t.ne; ++k)
    if (!nmpc::KeepsClearOfAll(t.team.model, t.State(k), discs_at(k * t.dt), tolerance)) return false;
  return true;
}

// Whether each of the backup's executed steps keeps clear of o's reach (to
// `tolerance`, negative: by that much at least).
bool ExecutedPartClearOfReach(const AfterOnePlan& t, const nmpc::PredictedObstacle& o, double tolerance) {
  return ExecutedPartClearOf(t, [&](double s) { return std::vector{o.Reach(s, t.margin)}; }, tolerance);
}

// Whether the team standing where the backup starts keeps clear of o's
// prediction over the horizon (to 1e-3 m).
bool StandingClearOfPrediction(const AfterOnePlan& t, const nmpc::PredictedObstacle& o) {
  for (int k = 1; k <= t.n; ++k)
    if (!nmpc::KeepsClearOf(t.team.model, t.State(0), o.Predicted(k * t.dt, t.margin), 1e-3)) return false;
  return true;
}

// The first obstacle (radius 0.15 m, moving at `speed`) that `accept` takes
// on a grid round the team where the backup starts: 0.4 m to `max_rho`
// away, every 15 degrees of bearing and of heading. Empty if none.
std::vector<nmpc::PredictedObstacle> FirstRoundTheTeam(const AfterOnePlan& t, double max_rho, double speed,
                                                       const std::function<bool(const nmpc::PredictedObstacle&)>& accept) {
  const Eigen::Vector2d centre = t.State(0).object.xy();
  for (double rho = 0.4; rho <= max_rho; rho += 0.05)
    for (int a = 0; a < 24; ++a)
      for (int b = 0; b < 24; ++b) {
        const double th = a * std::numbers::pi / 12, ph = b * std::numbers::pi / 12;
        const nmpc::PredictedObstacle o{centre + rho * Eigen::Vector2d(std::cos(th), std::sin(th)),
                                        speed * Eigen::Vector2d(std::cos(ph), std::sin(ph)), 0.15};
        if (accept(o)) return {o};
      }
  return {};
}

// An obstacle that no executed step of the backup can reach within T_e,
// predicted onto one of its later planned steps. Searched for on a grid, each
// condition checked with the controller's own clearance test.
std::vector<nmpc::PredictedObstacle> OnTheBackupsLaterSteps(const AfterOnePlan& t) {
  std::vector<nmpc::PredictedObstacle> found;
  const Eigen::Vector2d target = t.State(t.n - t.ne).object.xy();
  for (double rho = 0.3; rho <= 1.5 && found.empty(); rho += 0.1)
    for (int b = 0; b < 24 && found.empty(); ++b) {
      // On its way to `target` at the last checked step's time.
      const Eigen::Vector2d v = 0.15 * Eigen::Vector2d(std::cos(b * std::numbers::pi / 12), std::sin(b * std::numbers::pi / 12));
      const nmpc::PredictedObstacle o{target - rho * v.normalized() - v * (t.n - t.ne) * t.dt, v, 0.15};
      bool later_clear = true;
      for (int k = t.ne + 1; k <= t.n - t.ne; ++k)
        later_clear = later_clear && nmpc::KeepsClearOf(t.team.model, t.State(k), o.Predicted(k * t.dt, t.margin), 1e-3);
      if (ExecutedPartClearOfReach(t, o, -1e-3) && !later_clear) found.push_back(o);
    }
  return found;
}

// Such an obstacle: the last plan is not followed into its path as the
// backup (with backup_checks_planned_steps, the default); without the check
// it is.
TEST(FailurePaths, TheBackupIsRefusedWhereTheRestOfItsPlanMeetsAPrediction) {
  const AfterOnePlan t;
  ASSERT_TRUE(t.defaults.backup_checks_planned_steps);
  ASSERT_TRUE(t.first.executable);
  const std::vector<nmpc::PredictedObstacle> found = OnTheBackupsLaterSteps(t);
  ASSERT_EQ(found.size(), 1u) << "no obstacle on the grid meets the test's premise";
  auto backup_alone = [](bool check) {
    return [check](nmpc::ControllerOptions& o) {
      o.backup_checks_planned_steps = check;
      o.escape_when_standing_is_struck = false;
    };
  };
  const nmpc::HorizonPlan unchecked = t.Second(backup_alone(false), found);
  EXPECT_TRUE(unchecked.executable && unchecked.backup) << "without the check the backup should run: the premise is wrong";
  const nmpc::HorizonPlan checked = t.Second(backup_alone(true), found);
  EXPECT_FALSE(checked.executable);
  EXPECT_FALSE(checked.backup);
}

// The same obstacle with the second solve out of time: the evasive program
// would get only its floor and execute its own start, the backup, whose
// executed part keeps clear of every reach. The backup runs as the evasive
// plan without that program, and the next solve goes on from the stopped one.
TEST(FailurePaths, OutOfTimeABackupRefusedOnlyAfterItsExecutedPartRunsAsTheEvasivePlan) {
  const AfterOnePlan t;
  ASSERT_TRUE(t.first.executable);
  const std::vector<nmpc::PredictedObstacle> found = OnTheBackupsLaterSteps(t);
  ASSERT_EQ(found.size(), 1u) << "no obstacle on the grid meets the test's premise";
  std::vector<StoppedOnceSolver::Call> calls;
  nmpc::ControllerOptions options = Uncapped(t.s);
  options.escape_when_standing_is_struck = false;
  nmpc::NmpcController controller(t.team.model, sim::MakeRoute(t.team.plan), options,
                                  std::make_unique<StoppedOnceSolver>(2, 5, &calls));
  ASSERT_TRUE(controller.Plan(t.x0, {}).executable);
  const nmpc::HorizonPlan second = controller.Plan(t.State(0), found);
  ASSERT_TRUE(second.executable);
  EXPECT_TRUE(second.backup);
  EXPECT_TRUE(second.evasive);
  EXPECT_FALSE(second.escape);
  EXPECT_EQ(calls.size(), 2u) << "a program was tried after the solve out of time";
  for (int k = 0; k + t.ne <= t.n; ++k)
    EXPECT_NEAR((second.states[static_cast<std::size_t>(k)].object.xy() - t.State(k).object.xy()).norm(), 0.0, 1e-12) << k;
  controller.Plan(second.states[static_cast<std::size_t>(t.ne)], found);
  ASSERT_EQ(calls.size(), 3u);
  ASSERT_GT(calls[1].result.barrier, 0.0);
  EXPECT_EQ(calls[2].initial_barrier, calls[1].result.barrier) << "the next solve did not go on from the stopped one";
}

// The default backend, each solve after the first stopped after 3
// iterations and reporting that it used all the time it was given.
class UsesItsWholeCapSolver : public solver::NlpSolver {
 public:
  explicit UsesItsWholeCapSolver(std::vector<double>* caps) : caps_(caps) {}
  solver::SolveResult Solve(const solver::Nlp& nlp, const solver::SolverOptions& options, const solver::Multipliers* warm) override {
    if (++calls_ == 1) return inner_->Solve(nlp, options, warm);
    caps_->push_back(options.max_cpu_time);
    solver::SolverOptions o = options;
    o.max_iterations = 3;
    solver::SolveResult r = inner_->Solve(nlp, o, warm);
    r.status = solver::SolveStatus::kTimeLimit;
    r.timing.total = options.max_cpu_time;
    return r;
  }
  std::string name() const override { return "uses its whole cap"; }

 private:
  std::vector<double>* caps_;
  int calls_ = 0;
  std::unique_ptr<solver::NlpSolver> inner_ = solver::MakeSolver("");
};

// An obstacle whose reach covers the backup's executed part and whose
// prediction keeps clear of the team standing (searched for on a grid):
// no backup may run, and the programs tried after a solve that used its
// whole cap share that cap with it, set-ups included, instead of adding
// their 5 % floors and set-ups to it (which broke the period at T_e = T_c).
TEST(FailurePaths, WhereNoBackupCouldRunTheFallbacksShareThePeriodsCap) {
  const AfterOnePlan t;
  ASSERT_TRUE(t.first.executable);
  const nmpc::FormationState& here = t.State(0);
  const std::vector<nmpc::PredictedObstacle> found = FirstRoundTheTeam(t, 1.5, 0.3, [&](const nmpc::PredictedObstacle& o) {
    return !ExecutedPartClearOfReach(t, o, -1e-3) && StandingClearOfPrediction(t, o);
  });
  ASSERT_EQ(found.size(), 1u) << "no obstacle on the grid meets the test's premise";
  std::vector<double> caps;
  nmpc::ControllerOptions options = Uncapped(t.s);
  nmpc::NmpcController controller(t.team.model, sim::MakeRoute(t.team.plan), options,
                                  std::make_unique<UsesItsWholeCapSolver>(&caps));
  ASSERT_TRUE(controller.Plan(t.x0, {}).executable);
  const nmpc::HorizonPlan second = controller.Plan(here, found);
  EXPECT_FALSE(second.backup);
  ASSERT_GE(caps.size(), 2u) << "no fallback was tried";
  double given = 0;
  for (double c : caps) given += c;
  EXPECT_LT(given, options.solver.max_cpu_time);
  // The stand-in reports each solve as using all it was given: what the
  // horizon's programs took, the last one's set-up included, is the cap's.
  EXPECT_LE(second.solve.timing.total + second.setup_seconds, options.solver.max_cpu_time * (1 + 1e-12));
}

// An obstacle the team standing would meet, near enough that its reach
// covers the last plan's next T_e, but whose prediction that part keeps
// clear of (the team moves out of its way): with every solve failing, the
// escape runs the last plan's next part instead of stopping in its path.
// The obstacle is searched for on a grid, each condition checked with the
// controller's own clearance test.
// Whether each of the backup's executed steps keeps clear of o's way to its
// prediction at that step's time (OnItsWay), to `tolerance`.
bool ExecutedPartClearOfWay(const AfterOnePlan& t, const nmpc::PredictedObstacle& o, double tolerance) {
  return ExecutedPartClearOf(t, [&](double s) { return o.OnItsWay(s, t.margin); }, tolerance);
}

// The first such obstacle (see above) whose way to its prediction the
// backup's executed part keeps clear of (`clear_of_its_way`) or meets.
std::vector<nmpc::PredictedObstacle> StrikingTheTeamStandingButNotTheBackup(const AfterOnePlan& t, bool clear_of_its_way = true) {
  return FirstRoundTheTeam(t, 1.2, 0.2, [&](const nmpc::PredictedObstacle& o) {
    const bool predicted_clear =
        ExecutedPartClearOf(t, [&](double s) { return std::vector{o.Predicted(s, t.margin)}; }, -1e-3);
    const bool way = clear_of_its_way ? ExecutedPartClearOfWay(t, o, -1e-3) : !ExecutedPartClearOfWay(t, o, 1e-3);
    return predicted_clear && way && !ExecutedPartClearOfReach(t, o, 0.0) && !StandingClearOfPrediction(t, o);
  });
}

TEST(FailurePaths, WhereStandingIsStruckAndEverySolveFailsTheLastPlanRunsOnIfItKeepsClearOfThePrediction) {
  const AfterOnePlan t;
  ASSERT_TRUE(t.first.executable);
  const std::vector<nmpc::PredictedObstacle> found = StrikingTheTeamStandingButNotTheBackup(t);
  ASSERT_EQ(found.size(), 1u) << "no obstacle on the grid meets the test's premise";
  auto escape = [](bool on) { return [on](nmpc::ControllerOptions& o) { o.escape_when_standing_is_struck = on; }; };
  const nmpc::HorizonPlan without = t.Second(escape(false), found);
  EXPECT_FALSE(without.executable) << "the reach-guarded backup ran: the premise is wrong";
  const nmpc::HorizonPlan with = t.Second(escape(true), found);
  ASSERT_TRUE(with.executable);
  EXPECT_TRUE(with.backup);
  EXPECT_TRUE(with.escape);
  EXPECT_FALSE(with.solve.converged());
  for (int k = 0; k + t.ne <= t.n; ++k)
    EXPECT_NEAR((with.states[static_cast<std::size_t>(k)].object.xy() - t.State(k).object.xy()).norm(), 0.0, 1e-12) << k;
}

// Such an obstacle whose way to its prediction the backup's executed part
// meets: had it stopped on the way, the team would drive into it (campaign
// seed 500054). With escape_backup_keeps_clear_of_stops (the default) the
// backup does not run; without it, it runs as the escape.
TEST(FailurePaths, AnEscapesBackupDoesNotDriveWhereTheStrikerWouldBeHadItStopped) {
  const AfterOnePlan t;
  ASSERT_TRUE(t.first.executable);
  ASSERT_TRUE(t.defaults.escape_backup_keeps_clear_of_stops);
  const std::vector<nmpc::PredictedObstacle> found = StrikingTheTeamStandingButNotTheBackup(t, false);
  ASSERT_EQ(found.size(), 1u) << "no obstacle on the grid meets the test's premise";
  auto stops = [](bool kept) { return [kept](nmpc::ControllerOptions& o) { o.escape_backup_keeps_clear_of_stops = kept; }; };
  const nmpc::HorizonPlan without = t.Second(stops(false), found);
  ASSERT_TRUE(without.executable) << "the backup did not run even without the check: the premise is wrong";
  EXPECT_TRUE(without.backup && without.escape);
  const nmpc::HorizonPlan with = t.Second(stops(true), found);
  EXPECT_FALSE(with.executable && with.backup);
}

// Where the backup may run as the escape (the obstacle above), it needs no
// solve: the first solve keeps the whole cap (campaign seed 200117 was
// struck standing when its solves were cut to leave time to the escape
// programs that such a backup makes needless).
TEST(FailurePaths, WhereTheBackupMayRunAsTheEscapeTheFirstSolveKeepsTheWholeCap) {
  const AfterOnePlan t;
  ASSERT_TRUE(t.first.executable);
  const std::vector<nmpc::PredictedObstacle> found = StrikingTheTeamStandingButNotTheBackup(t);
  ASSERT_EQ(found.size(), 1u) << "no obstacle on the grid meets the test's premise";
  std::vector<double> caps;
  const nmpc::ControllerOptions options = Uncapped(t.s);
  nmpc::NmpcController controller(t.team.model, sim::MakeRoute(t.team.plan), options,
                                  std::make_unique<UsesItsWholeCapSolver>(&caps));
  ASSERT_TRUE(controller.Plan(t.x0, {}).executable);
  const nmpc::HorizonPlan second = controller.Plan(t.State(0), found);
  ASSERT_FALSE(caps.empty());
  // The whole cap less the program's set-up (milliseconds; a fallback's
  // share of this cap would be 100 s).
  EXPECT_NEAR(caps.front(), options.solver.max_cpu_time, 1.0);
  EXPECT_TRUE(second.backup && second.escape);
}

TEST(FailurePaths, ASolverThatAlwaysFailsEndsTheRunStandingStill) {
  const scenario::Scenario s = Load("tests/data/short_hop.yaml");
  const Outcome o = RunLoop(s, std::make_unique<FailingSolver>([](int) { return true; }));
  ExpectSafe(o);
  ExpectStopsWhereNotExecuted(o);
  EXPECT_EQ(o.run.status, sim::RunStatus::kSolverFailures);
  EXPECT_NE(o.run.reason.find("in a row"), std::string::npos) << o.run.reason;
  for (const auto& row : o.run.rows)
    for (const auto& u : row.inputs) EXPECT_EQ(u.norm(), 0.0);
}

// The point just outside robot i's base disc, `gap` beyond it, on the far
// side from the object's centre.
Eigen::Vector2d BesideBase(const scenario::Scenario& s, int i, double obstacle_radius, double gap) {
  const auto f = robot::NominalFormation(s, s.object.start);
  const Eigen::Vector2d base(f.robots[static_cast<std::size_t>(i)].x, f.robots[static_cast<std::size_t>(i)].y);
  const Eigen::Vector2d out = (base - s.object.start.xy()).normalized();
  const double disc = nmpc::MakeRobotCollisionModel(s.robots[static_cast<std::size_t>(i)].type).base_radius;
  return base + (disc + obstacle_radius + gap) * out;
}

// How much room the team leaves an obstacle at `p` at each row with t in
// [from, to): the largest obstacle disc clear of every dynamic-obstacle disc
// of the formation (what the controller keeps when it plans with a reduced
// margin).
std::vector<double> RoomLeft(const scenario::Scenario& s, const Outcome& o, const Eigen::Vector2d& p, double from, double to) {
  const Team team = MakeTeam(s);
  std::vector<double> room;
  for (const auto& row : o.run.rows)
    if (row.t >= from - 1e-9 && row.t < to - 1e-9) room.push_back(nmpc::ClearObstacleRadius(team.model, row.state, p, 10.0));
  return room;
}

TEST(FailurePaths, AnObstacleInsideTheSafetyDistanceAtTheStartIsNeverApproachedAndTheRunGoesOn) {
  scenario::Scenario s = Load("tests/data/short_hop.yaml");
  // 1 cm outside base 1 (d_safe_dyn is 10 cm) for 2 s, then away to a corner.
  const Eigen::Vector2d p = BesideBase(s, 0, 0.15, 0.01);
  s.dynamic_obstacles = {{"intruder", 0.15, {{0.0, p}, {2.0, p}, {2.01, {3.8, 2.8}}}}};
  const Outcome o = RunLoop(s, nullptr, 5.0);
  ExpectSafe(o);
  // The paper's program is infeasible here (its first step cannot restore
  // the safety distance); the controller plans with the 1 cm the obstacle
  // left instead, so the team moves on without coming closer.
  ASSERT_FALSE(o.run.horizons.empty());
  EXPECT_TRUE(o.run.horizons.front().executed);
  EXPECT_NEAR(o.run.horizons.front().kept_dynamic_margin, 0.01, 1e-3);
  const std::vector<double> room = RoomLeft(s, o, p, 0.0, 2.0);
  ASSERT_FALSE(room.empty());
  for (double v : room) EXPECT_GE(v, room.front() - 1e-3) << "the team came closer to the obstacle";
  EXPECT_TRUE(o.run.reached()) << o.run.reason;
}

TEST(FailurePaths, AnObstacleAppearingInsideTheSafetyDistanceMidRunIsNeverApproached) {
  scenario::Scenario s = Load("tests/data/short_hop.yaml");
  // Where base 1 is at t = 3 s of the undisturbed run, 1 cm beyond its disc
  // ahead of it, from t = 3 s to t = 5 s.
  s.dynamic_obstacles = {};
  const Outcome calm = RunLoop(s, nullptr);
  ASSERT_TRUE(calm.run.reached());
  std::size_t k = 0;
  while (calm.run.rows[k].t < 3.0 - 1e-9) ++k;
  const Eigen::VectorXd& x = calm.run.rows[k].state.robots[0];
  const Eigen::Vector2d heading(std::cos(x[2]), std::sin(x[2]));
  const double disc = nmpc::MakeRobotCollisionModel(s.robots[0].type).base_radius;
  const Eigen::Vector2d p = Eigen::Vector2d(x[0], x[1]) + (disc + 0.15 + 0.01) * heading;
  s.dynamic_obstacles = {{"intruder", 0.15, {{0.0, {3.8, 2.8}}, {2.99, {3.8, 2.8}}, {3.0, p}, {5.0, p}, {5.01, {3.8, 2.8}}}}};
  const Outcome o = RunLoop(s, nullptr, 5.0);
  ExpectSafe(o);
  const auto seen = std::find_if(o.run.horizons.begin(), o.run.horizons.end(), [](const auto& h) { return h.t0 >= 3.0 - 1e-9; });
  ASSERT_NE(seen, o.run.horizons.end());
  ASSERT_LT(seen->t0, 5.0) << "no plan while the obstacle was there";
  EXPECT_LT(seen->kept_dynamic_margin, s.planner.d_safe_dyn) << "the obstacle was not inside the safety distance";
  // From the first plan that saw it on, the team never came closer.
  const std::vector<double> room = RoomLeft(s, o, p, seen->t0, 5.0);
  ASSERT_FALSE(room.empty());
  for (double v : room) EXPECT_GE(v, room.front() - 1e-3) << "a plan moved the team into the obstacle";
}

TEST(FailurePaths, ADynamicObstacleFasterThanTheRobotsIsWaitedFor) {
  // About 2.5 minutes in Release (20 plans near the sweep fail by design);
  // the sanitizer pass, ~5x slower, leaves it out (scripts/test.sh).
  if (const char* skip = std::getenv("COOPMMR_SKIP_SLOW_FAILURE_PATHS"); skip && std::string(skip) == "1")
    GTEST_SKIP() << "COOPMMR_SKIP_SLOW_FAILURE_PATHS=1";
  scenario::Scenario s = Load("scenarios/compare.yaml");
  // Sweeps the doorway above the static obstacle at 1 m/s (bases: 0.3 m/s)
  // for 30 s, then stays at the top wall.
  std::vector<scenario::Waypoint> sweep;
  for (int i = 0; i <= 10; ++i) sweep.push_back({3.0 * i, {3.3, i % 2 ? 4.7 : 1.9}});
  sweep.push_back({32.0, {6.7, 4.7}});
  s.dynamic_obstacles = {{"sprinter", 0.2, sweep}};
  ASSERT_GT((sweep[1].p - sweep[0].p).norm() / 3.0, 3 * s.robots[0].type.v.hi);
  // No time caps at all: under ASan a 5 s cap on cold starts made plans fail
  // near the sweep, and the standing formation was run into (see stress.hpp).
  // Plans near the sweep are infeasible by design (the executed part keeps
  // clear of its reachable set): 150 iterations from rest, not 500, bound
  // what each such plan costs (an iteration count, not a time: the outcome
  // stays the same on every machine).
  const Outcome o = RunLoop(s, nullptr, 1000.0, 150);
  ExpectSafe(o);
  EXPECT_TRUE(o.run.reached()) << o.run.reason;
  EXPECT_GT(o.run.time_to_goal, 32.0) << "it crossed the sprinter's sweep while it swept";
}

// An obstacle as wide as the room coming head-on, faster than the robots: the
// formation can neither sidestep it (the room is too narrow) nor back far
// enough (the wall), so within T_h = 9 s it reaches the formation whatever
// the plan and every hard plan is infeasible. Within T_e = 3 s it does not.
// The paper's policy stands still and waits to be hit; the evasive program
// keeps the executed T_e clear and backs away, shrinking the intrusion.
// compare's team at its start, its walker removed.
struct CompareAtStart {
  scenario::Scenario s = [] {
    scenario::Scenario loaded = Load("scenarios/compare.yaml");
    loaded.dynamic_obstacles.clear();
    return loaded;
  }();
  Team team = MakeTeam(s);
  nmpc::FormationState x0 = sim::StartState(s, team.formation.robots);
};

TEST(FailurePaths, AnIntrusionNoPlanAvoidsIsPutOffByTheEvasiveProgram) {
  const CompareAtStart c;
  const auto& [s, team, x0] = c;
  ASSERT_TRUE(team.plan.ok());
  double front = -1e9;
  for (const auto& r : team.formation.robots) front = std::max(front, r.x);
  const double radius = 2.3, speed = 0.6, gap = 2.0;  // gap: front base disc to obstacle disc, m
  const double reach = nmpc::MakeRobotCollisionModel(s.robots[0].type).base_radius + radius + s.planner.d_safe_dyn;
  const std::vector<nmpc::PredictedObstacle> obstacles{{{front + reach + gap, 2.5}, {-speed, 0.0}, radius}};
  ASSERT_GT(speed * s.planner.horizon, gap) << "it must reach the formation within the horizon";
  ASSERT_LT(speed * s.planner.execute, gap) << "and not within T_e";

  auto plan_with = [&](double evasive_weight) {
    nmpc::ControllerOptions options = Uncapped(s);
    options.evasive_slack_weight = evasive_weight;
    nmpc::NmpcController controller(team.model, sim::MakeRoute(team.plan), options, solver::MakeSolver(s.planner.solver));
    return controller.Plan(x0, obstacles);
  };
  const nmpc::HorizonPlan hard = plan_with(0.0);
  EXPECT_FALSE(hard.executable) << "a hard plan avoided the obstacle; the test's premise is wrong: "
                                << solver::ToString(hard.solve.status) << " " << hard.solve.iterations << " it, violation "
                                << hard.solve.max_violation << (hard.solve.fell_back ? " (Ipopt)" : "")
                                << " front " << front << " reach " << reach;
  EXPECT_FALSE(hard.evasive);
  const nmpc::HorizonPlan evasive = plan_with(1e6);
  ASSERT_TRUE(evasive.executable) << solver::ToString(evasive.solve.status);
  EXPECT_TRUE(evasive.evasive);
  EXPECT_GT(evasive.predicted_intrusion, 0.0);
  EXPECT_LE(evasive.solve.max_violation, 1e-6);
  // The closest any base comes to the predicted obstacle over the horizon:
  // the evasive plan stays further away than standing still would.
  auto closest = [&](auto state_at) {
    double d = 1e9;
    for (int k = 0; k <= static_cast<int>(evasive.states.size()) - 1; ++k) {
      const nmpc::FormationState& x = state_at(k);
      for (const auto& r : x.robots)
        d = std::min(d, (Eigen::Vector2d(r[0], r[1]) - obstacles[0].At(k * s.planner.dt)).norm() - reach);
    }
    return d;
  };
  const double standing = closest([&](int) -> const nmpc::FormationState& { return x0; });
  const double moving = closest([&](int k) -> const nmpc::FormationState& { return evasive.states[static_cast<std::size_t>(k)]; });
  EXPECT_LT(standing, 0.0);
  EXPECT_GT(moving, standing + 0.1) << "standing " << standing << " m, evasive " << moving << " m";
}

// A 1 m/s runner of radius 0.2 m, 1.2 m to the side of the front base (the
// one with the largest x) at x0, whose constant-velocity line cuts 0.2 m
// into that base's margin d_safe_dyn.
nmpc::PredictedObstacle SprinterAcrossTheFront(const scenario::Scenario& s, const nmpc::FormationState& x0) {
  std::size_t front = 0;
  for (std::size_t i = 1; i < x0.robots.size(); ++i)
    if (x0.robots[i][0] > x0.robots[front][0]) front = i;
  const double radius = 0.2, speed = 1.0;
  const double base = nmpc::MakeRobotCollisionModel(s.robots[0].type).base_radius;
  const Eigen::Vector2d front_base(x0.robots[front][0], x0.robots[front][1]);
  return {front_base + Eigen::Vector2d(base + radius + s.planner.d_safe_dyn - 0.2, -1.2), {0.0, speed}, radius};
}

// A sprinter (1 m/s, the bases 0.3 m/s) crossing the team's front: its
// constant-velocity line cuts 0.2 m into the front base's margin, 1.2 m
// from it. Within T_e = 3 s it can reach anywhere within 3 m more, so no
// motion keeps the executed part clear of its reach (the evasive program is
// infeasible too), and standing still it runs into the front base. The
// escape program keeps the executed part clear of its prediction and moves
// the team out of its way.
TEST(FailurePaths, WhereStandingIsStruckAndNoMotionEscapesTheReachTheEscapeKeepsClearOfThePrediction) {
  // Two plans from rest near an obstacle, ~10 s in Release: the sanitizer
  // pass leaves it out with the other slow failure paths.
  if (const char* skip = std::getenv("COOPMMR_SKIP_SLOW_FAILURE_PATHS"); skip && std::string(skip) == "1")
    GTEST_SKIP() << "COOPMMR_SKIP_SLOW_FAILURE_PATHS=1";
  const CompareAtStart c;
  const auto& [s, team, x0] = c;
  ASSERT_TRUE(team.plan.ok());
  const std::vector<nmpc::PredictedObstacle> obstacles{SprinterAcrossTheFront(s, x0)};
  const double radius = obstacles[0].radius;

  auto plan_with = [&](bool escape) {
    nmpc::ControllerOptions options = Uncapped(s);
    options.escape_when_standing_is_struck = escape;
    nmpc::NmpcController controller(team.model, sim::MakeRoute(team.plan), options, solver::MakeSolver(s.planner.solver));
    return controller.Plan(x0, obstacles);
  };
  const nmpc::HorizonPlan without = plan_with(false);
  ASSERT_FALSE(without.executable) << "the test's premise is wrong: a plan kept clear of the reach ("
                                   << (without.evasive ? "evasive" : "hard") << ")";
  const nmpc::HorizonPlan escape = plan_with(true);
  ASSERT_TRUE(escape.executable) << solver::ToString(escape.solve.status);
  EXPECT_TRUE(escape.escape);
  EXPECT_TRUE(escape.evasive);
  EXPECT_LE(escape.solve.max_violation, 1e-6);
  // Over T_e every disc of the team keeps the margin to the predicted
  // obstacle; standing, the front base would not.
  const int ne = static_cast<int>(std::lround(s.planner.execute / s.planner.dt));
  const double margin = radius + s.planner.d_safe_dyn;
  for (int k = 1; k <= ne; ++k) {
    const Eigen::Vector2d at = obstacles[0].At(k * s.planner.dt);
    EXPECT_GE(nmpc::ClearObstacleRadius(team.model, escape.states[static_cast<std::size_t>(k)], at, margin), margin - 1e-6)
        << "step " << k;
  }
  auto closest = [&](auto state_at) {
    double d = 1e9;
    for (int k = 1; k < static_cast<int>(escape.states.size()); ++k) {
      const Eigen::Vector2d at = obstacles[0].At(k * s.planner.dt);
      d = std::min(d, nmpc::ClearObstacleRadius(team.model, state_at(k), at, margin) - margin);
    }
    return d;
  };
  const double standing = closest([&](int) -> const nmpc::FormationState& { return x0; });
  const double moving = closest([&](int k) -> const nmpc::FormationState& { return escape.states[static_cast<std::size_t>(k)]; });
  EXPECT_LT(standing, -0.1) << "standing still, the team would have kept clear";
  EXPECT_GT(moving, standing + 0.1) << "standing " << standing << " m, escaping " << moving << " m";
}

// The sprinter above, and a slow bystander that would not strike the team
// standing, placed where the sprinter's escape enters the bystander's reach
// over T_e but not its prediction (a patrol turning at its lane's end: the
// campaign's seed 200044 ran into one). The escape gives up the reach guard
// against the sprinter only: its executed part keeps clear of the
// bystander's whole reach.
TEST(FailurePaths, AnEscapeKeepsClearOfTheReachOfTheObstaclesThatWouldNotStrikeTheTeamStanding) {
  if (const char* skip = std::getenv("COOPMMR_SKIP_SLOW_FAILURE_PATHS"); skip && std::string(skip) == "1")
    GTEST_SKIP() << "COOPMMR_SKIP_SLOW_FAILURE_PATHS=1";
  const CompareAtStart c;
  const auto& [s, team, x0] = c;
  ASSERT_TRUE(team.plan.ok());
  const nmpc::PredictedObstacle sprinter = SprinterAcrossTheFront(s, x0);
  const int n = static_cast<int>(std::lround(s.planner.horizon / s.planner.dt));
  const int ne = static_cast<int>(std::lround(s.planner.execute / s.planner.dt));
  const double dt = s.planner.dt, margin = s.planner.d_safe_dyn;
  auto plan_among = [&](const std::vector<nmpc::PredictedObstacle>& obstacles) {
    nmpc::NmpcController controller(team.model, sim::MakeRoute(team.plan), Uncapped(s), solver::MakeSolver(s.planner.solver));
    return controller.Plan(x0, obstacles);
  };
  const nmpc::HorizonPlan alone = plan_among({sprinter});
  ASSERT_TRUE(alone.executable && alone.escape) << "the sprinter's escape did not run: the premise is wrong";
  auto state = [&](const nmpc::HorizonPlan& p, int k) -> const nmpc::FormationState& { return p.states[static_cast<std::size_t>(k)]; };
  // The bystander: 0.05 m/s, its prediction clear of the escape and of the
  // team standing over the horizon, its reach over T_e entered by the escape
  // by at most 2 cm. Searched on a ring about the escape's end.
  std::vector<nmpc::PredictedObstacle> found;
  const Eigen::Vector2d end = state(alone, ne).object.xy();
  for (double rho = 0.6; rho <= 2.0 && found.empty(); rho += 0.05)
    for (int a = 0; a < 36 && found.empty(); ++a) {
      const double th = a * std::numbers::pi / 18;
      const Eigen::Vector2d dir(std::cos(th), std::sin(th));
      const nmpc::PredictedObstacle b{end + rho * dir, 0.05 * dir, 0.15};
      bool predicted_clear = true, standing_clear = true, reach_entered = false, reach_near = true;
      for (int k = 1; k <= n; ++k) {
        standing_clear = standing_clear && nmpc::KeepsClearOf(team.model, x0, b.Predicted(k * dt, margin), 1e-3);
        predicted_clear = predicted_clear && nmpc::KeepsClearOf(team.model, state(alone, k), b.Predicted(k * dt, margin), 1e-3);
      }
      for (int k = 1; k <= ne; ++k) {
        reach_entered = reach_entered || !nmpc::KeepsClearOf(team.model, state(alone, k), b.Reach(k * dt, margin), 0.0);
        reach_near = reach_near && nmpc::KeepsClearOf(team.model, state(alone, k), b.Reach(k * dt, margin - 0.02), 0.0);
      }
      if (predicted_clear && standing_clear && reach_entered && reach_near) found.push_back(b);
    }
  ASSERT_EQ(found.size(), 1u) << "no bystander on the ring meets the test's premise";
  const nmpc::HorizonPlan escape = plan_among({sprinter, found[0]});
  ASSERT_TRUE(escape.executable) << solver::ToString(escape.solve.status);
  EXPECT_TRUE(escape.escape);
  EXPECT_LE(escape.solve.max_violation, 1e-6);
  for (int k = 1; k <= ne; ++k) {
    EXPECT_TRUE(nmpc::KeepsClearOf(team.model, state(escape, k), found[0].Reach(k * dt, margin), 1e-5)) << "bystander's reach, step " << k;
    EXPECT_TRUE(nmpc::KeepsClearOf(team.model, state(escape, k), sprinter.Predicted(k * dt, margin), 1e-5)) << "sprinter, step " << k;
  }
}

// Fails every solve after the first whose start moves the object forward
// over the horizon (along +x, short_hop's direction): a stand-in for a team
// whose every plan onward is infeasible. Only a start back the way the team
// came is solved.
class OnlyBackwardsSolver : public solver::NlpSolver {
 public:
  solver::SolveResult Solve(const solver::Nlp& nlp, const solver::SolverOptions& options, const solver::Multipliers* warm) override {
    const auto* horizon = dynamic_cast<const nmpc::HorizonNlp*>(&nlp);
    std::vector<double> x(static_cast<std::size_t>(nlp.num_variables()));
    nlp.InitialPoint(x.data());
    const bool onward = horizon && x[static_cast<std::size_t>(horizon->ObjectIndex(horizon->steps()))] >=
                                       x[static_cast<std::size_t>(horizon->ObjectIndex(0))];
    if (++calls_ == 1 || !onward) return inner_->Solve(nlp, options, warm);
    solver::SolveResult r;
    r.status = solver::SolveStatus::kFailed;
    return r;
  }
  std::string name() const override { return "only backwards"; }

 private:
  std::unique_ptr<solver::NlpSolver> inner_ = solver::MakeSolver("");
  int calls_ = 0;
};

// A mover head-on, predicted into the team standing after its first T_e,
// placed so that the first T_e run backwards keeps clear of its reach. With
// every solve from an onward start failing, the retreat program, started
// back the way the team came, gives a plan whose executed part keeps clear
// of the mover's whole reach (measured: its optimum then moved on, 8.5 cm,
// which the real evasive program might have found too; the stand-in solver
// refuses that start). Without it (the escapes start onward too) the team
// stands.
TEST(FailurePaths, WhereStandingIsStruckAndNoPlanFromOnwardRunsTheRetreatProgramStartsFromTheWayBack) {
  const AfterOnePlan t;
  ASSERT_TRUE(t.first.executable);
  auto back = [&](int k) -> const nmpc::FormationState& { return t.first.states[static_cast<std::size_t>(std::max(0, t.ne - k))]; };
  std::vector<nmpc::PredictedObstacle> found;
  for (double gap = 0.05; gap <= 0.6 && found.empty(); gap += 0.01) {
    const nmpc::FormationState& here = t.State(0);
    double front = -1e9;
    for (const auto& r : here.robots) front = std::max(front, r[0]);
    const nmpc::PredictedObstacle o{{front + 0.18 + 0.15 + t.margin + gap, here.object.y}, {-0.15, 0.0}, 0.15};
    bool struck = false, retreat_clear = true;
    for (int k = 1; k <= t.n; ++k) struck = struck || !nmpc::KeepsClearOf(t.team.model, here, o.Predicted(k * t.dt, t.margin));
    for (int k = 1; k <= t.ne; ++k) retreat_clear = retreat_clear && nmpc::KeepsClearOf(t.team.model, back(k), o.Reach(k * t.dt, t.margin), -0.02);
    if (struck && retreat_clear) found.push_back(o);
  }
  ASSERT_EQ(found.size(), 1u) << "no head-on mover meets the test's premise";
  auto plan_with = [&](bool retreat) {
    nmpc::ControllerOptions options = Uncapped(t.s);
    options.retreat_when_standing_is_struck = retreat;
    nmpc::NmpcController controller(t.team.model, sim::MakeRoute(t.team.plan), options, std::make_unique<OnlyBackwardsSolver>());
    EXPECT_TRUE(controller.Plan(t.x0, {}).executable);
    return controller.Plan(t.State(0), found);
  };
  const nmpc::HorizonPlan without = plan_with(false);
  EXPECT_FALSE(without.executable) << "a plan ran without the retreat: the premise is wrong";
  const nmpc::HorizonPlan with = plan_with(true);
  ASSERT_TRUE(with.executable);
  EXPECT_TRUE(with.retreat);
  EXPECT_TRUE(with.evasive);
  EXPECT_FALSE(with.escape);
  EXPECT_LE(with.solve.max_violation, 1e-6);
  for (int k = 1; k <= t.ne; ++k)
    EXPECT_TRUE(nmpc::KeepsClearOf(t.team.model, with.states[static_cast<std::size_t>(k)], found[0].Reach(k * t.dt, t.margin), 1e-5))
        << "the mover's reach, step " << k;
}

// A mover beside the route, 1.2 m off and going away at 0.15 m/s, on a
// line crossing the route just ahead of the team (once it cruises). The paper's prediction lets the team drive onto that line; a
// patrol that turns back would find it standing there if its next plans
// failed. With standing safety the executed part ends where the formation
// keeps clear of everywhere along the mover's line it can be until T_e + S,
// going on or turning back.
TEST(FailurePaths, WithStandingSafetyTheExecutedPartEndsOffTheLineAMoverCanTurnBackOn) {
  const CompareAtStart c;
  const auto& [s, team, x0] = c;
  const int ne = static_cast<int>(std::lround(s.planner.execute / s.planner.dt));
  const double standing_seconds = 5.0;
  // Controllers alike up to the plan that meets the mover: `cruise` free
  // horizons first, from rest to cruising speed.
  auto plan_after = [&](int cruise, double seconds, const std::vector<nmpc::PredictedObstacle>& obstacles,
                        nmpc::FormationState* x1) {
    nmpc::ControllerOptions options = Uncapped(s);
    options.standing_safe_seconds = seconds;
    nmpc::NmpcController controller(team.model, sim::MakeRoute(team.plan), options, solver::MakeSolver(s.planner.solver));
    *x1 = x0;
    for (int h = 0; h < cruise; ++h) {
      const nmpc::HorizonPlan free = controller.Plan(*x1, {});
      EXPECT_TRUE(free.executable);
      *x1 = free.states[static_cast<std::size_t>(ne)];
    }
    return controller.Plan(*x1, obstacles);
  };
  nmpc::FormationState x1;
  int cruise = 1;
  Eigen::Vector2d heading = Eigen::Vector2d::Zero();
  for (; cruise <= 8; ++cruise) {
    const nmpc::HorizonPlan free = plan_after(cruise, 0.0, {}, &x1);
    ASSERT_TRUE(free.executable);
    heading = free.states[static_cast<std::size_t>(ne)].object.xy() - x1.object.xy();
    if (heading.norm() > 0.25) break;
  }
  ASSERT_GT(heading.x(), 0.8 * heading.norm()) << "the test's premise is wrong: the team does not cruise east";
  double front = -1e9;
  for (const auto& r : x1.robots) front = std::max(front, r[0]);
  const std::vector<nmpc::PredictedObstacle> obstacles{{{front + 0.6, x1.object.y + 1.2}, {0.0, 0.15}, 0.2}};
  const std::vector<nmpc::ObstacleDisc> line =
      obstacles[0].AlongItsLine(ne * s.planner.dt + standing_seconds, s.planner.d_safe_dyn);
  auto intrudes = [&](const nmpc::FormationState& x) {
    return std::any_of(line.begin(), line.end(), [&](const nmpc::ObstacleDisc& d) { return !nmpc::KeepsClearOf(team.model, x, d); });
  };
  ASSERT_FALSE(intrudes(x1)) << "the test's premise is wrong: the team is on the line already";
  const nmpc::HorizonPlan paper = plan_after(cruise, 0.0, obstacles, &x1);
  ASSERT_TRUE(paper.executable) << solver::ToString(paper.solve.status);
  ASSERT_TRUE(intrudes(paper.states[static_cast<std::size_t>(ne)]))
      << "the test's premise is wrong: without standing safety the team stops short of the line anyway (object "
      << x1.object.x << " -> " << paper.states[static_cast<std::size_t>(ne)].object.x << ", front " << front << ")";
  const nmpc::HorizonPlan safe = plan_after(cruise, standing_seconds, obstacles, &x1);
  ASSERT_TRUE(safe.executable) << solver::ToString(safe.solve.status);
  EXPECT_FALSE(intrudes(safe.states[static_cast<std::size_t>(ne)]));
  EXPECT_LE(safe.solve.max_violation, 1e-6);
  EXPECT_GT(safe.states[static_cast<std::size_t>(ne)].object.x, x1.object.x + 0.02) << "it should still move towards the line";
}

// A mover that appears where the last plan, shifted, has the team late in
// the next horizon: the warm start breaks that step's rows.
struct AfterAMoverAppears {
  nmpc::HorizonPlan plan;
  std::vector<nmpc::PredictedObstacle> obstacles;
  int ne = 0;
};
AfterAMoverAppears PlanAfterAMoverAppears(const scenario::Scenario& s, const Team& team, bool elastic, const Eigen::Vector2d& velocity,
                                          std::unique_ptr<solver::NlpSolver> solver = nullptr,
                                          const std::function<void(nmpc::ControllerOptions&)>& adjust = {}) {
  AfterAMoverAppears out;
  out.ne = static_cast<int>(std::lround(s.planner.execute / s.planner.dt));
  nmpc::ControllerOptions options = Uncapped(s);
  options.elastic_when_start_breaks_rows = elastic;
  // The premises below were drawn from the first plan as exact Hessians end
  // it. The Gauss-Newton start ends at the same optimum (compare: cost
  // 6.08606444 either way) but a tolerance apart, and the crossing mover
  // then sends the next horizon to the evasive program instead.
  options.first_plan_gauss_newton_iterations = 0;
  if (adjust) adjust(options);
  nmpc::NmpcController controller(team.model, sim::MakeRoute(team.plan), options,
                                  solver ? std::move(solver) : solver::MakeSolver(s.planner.solver));
  const nmpc::HorizonPlan first = controller.Plan(sim::StartState(s, team.formation.robots), {});
  EXPECT_TRUE(first.executable);
  const int n = static_cast<int>(first.states.size()) - 1;
  // The next guess has the object, at its step 20, where this plan has it at
  // step 20 + T_e/dt; the mover is there then.
  const int k = 20;
  const Eigen::Vector2d spot = first.states[static_cast<std::size_t>(std::min(k + out.ne, n))].object.xy();
  out.obstacles = {{spot - velocity * (k * s.planner.dt), velocity, 0.2}};
  out.plan = controller.Plan(first.states[static_cast<std::size_t>(out.ne)], out.obstacles);
  return out;
}

// Head-on at 0.1 m/s: the elastic program starts where every row holds and
// ends with its slack at zero, so its plan runs as the hard program's
// would, clear of the mover's reach over T_e and of its prediction after.
TEST(FailurePaths, AWarmStartThatBreaksADynamicRowIsSolvedAsTheElasticProgram) {
  const CompareAtStart c;
  const scenario::Scenario& s = c.s;
  const Team& team = c.team;
  const Eigen::Vector2d head_on(-0.1, 0.0);
  const AfterAMoverAppears hard = PlanAfterAMoverAppears(s, team, false, head_on);
  ASSERT_GT(hard.plan.start_violation, 1e-3) << "the test's premise is wrong: the warm start keeps clear of the mover";
  EXPECT_FALSE(hard.plan.elastic);
  const AfterAMoverAppears e = PlanAfterAMoverAppears(s, team, true, head_on);
  ASSERT_TRUE(e.plan.executable) << solver::ToString(e.plan.solve.status);
  EXPECT_TRUE(e.plan.elastic);
  EXPECT_FALSE(e.plan.evasive);
  EXPECT_LE(e.plan.start_violation, 1e-6) << "the elastic program should start where every row holds";
  EXPECT_LE(e.plan.predicted_intrusion, 1e-6);
  EXPECT_LE(e.plan.ExecutedViolation(), 1e-6);
  for (int step = 1; step < static_cast<int>(e.plan.states.size()); ++step) {
    const double t = step * s.planner.dt;
    const nmpc::ObstacleDisc disc =
        step <= e.ne ? e.obstacles[0].Reach(t, s.planner.d_safe_dyn) : e.obstacles[0].Predicted(t, s.planner.d_safe_dyn);
    EXPECT_TRUE(nmpc::KeepsClearOf(team.model, e.plan.states[static_cast<std::size_t>(step)], disc, 1e-5)) << "step " << step;
  }
}

// The elastic program: the evasive slack, with every dynamic row soft.
bool IsElasticProgram(const solver::Nlp& nlp) {
  const auto* horizon = dynamic_cast<const nmpc::HorizonNlp*>(&nlp);
  return horizon && horizon->slack_index() >= 0 && horizon->data().hard_dynamic_steps == 0;
}

// The default backend; records each solve's barrier rule, its starting
// barrier and whether its program is the elastic one (in *calls, which must
// outlive the controller and its copies).
class BarrierRecordingSolver : public solver::NlpSolver {
 public:
  struct Call {
    solver::BarrierStrategy barrier;
    bool elastic;
    int pruned_rows;
    double initial_barrier;
  };
  explicit BarrierRecordingSolver(std::vector<Call>* calls) : calls_(calls) {}
  solver::SolveResult Solve(const solver::Nlp& nlp, const solver::SolverOptions& options, const solver::Multipliers* warm) override {
    const auto* horizon = dynamic_cast<const nmpc::HorizonNlp*>(&nlp);
    calls_->push_back({options.barrier, IsElasticProgram(nlp), horizon ? horizon->num_pruned_rows() : 0, options.initial_barrier});
    return inner_->Solve(nlp, options, warm);
  }
  std::string name() const override { return "barrier recording"; }

 private:
  std::vector<Call>* calls_;
  std::unique_ptr<solver::NlpSolver> inner_ = solver::MakeSolver("");
};

// The head-on mover again: the elastic program is solved with its own
// barrier rule (monotone by default, or adaptive), every other program with
// the solver's (monotone), and the elastic plan runs with either rule.
TEST(FailurePaths, TheElasticProgramIsSolvedWithItsOwnBarrierRule) {
  const CompareAtStart c;
  EXPECT_EQ(nmpc::ControllerOptions{}.elastic_barrier, solver::BarrierStrategy::kMonotone);
  for (const solver::BarrierStrategy rule : {solver::BarrierStrategy::kMonotone, solver::BarrierStrategy::kAdaptive}) {
    std::vector<BarrierRecordingSolver::Call> calls;
    const AfterAMoverAppears e =
        PlanAfterAMoverAppears(c.s, c.team, true, Eigen::Vector2d(-0.1, 0.0), std::make_unique<BarrierRecordingSolver>(&calls),
                               [rule](nmpc::ControllerOptions& o) { o.elastic_barrier = rule; });
    ASSERT_TRUE(e.plan.elastic) << "the test's premise is wrong: no elastic plan ran";
    int elastic_calls = 0;
    for (const auto& call : calls) {
      elastic_calls += call.elastic ? 1 : 0;
      EXPECT_EQ(call.barrier, call.elastic ? rule : solver::BarrierStrategy::kMonotone);
    }
    EXPECT_EQ(elastic_calls, 1);
  }
}

// The head-on mover again: the elastic program keeps every row by default
// and is pruned as the hard one is with prune_elastic_program; its plan
// runs either way.
TEST(FailurePaths, TheElasticProgramIsPrunedOnlyWhenAsked) {
  const CompareAtStart c;
  for (const bool prune : {false, true}) {
    std::vector<BarrierRecordingSolver::Call> calls;
    const AfterAMoverAppears e =
        PlanAfterAMoverAppears(c.s, c.team, true, Eigen::Vector2d(-0.1, 0.0), std::make_unique<BarrierRecordingSolver>(&calls),
                               [prune](nmpc::ControllerOptions& o) { o.prune_elastic_program = prune; });
    ASSERT_TRUE(e.plan.elastic) << "the test's premise is wrong: no elastic plan ran";
    const auto elastic = std::find_if(calls.begin(), calls.end(), [](const auto& call) { return call.elastic; });
    ASSERT_NE(elastic, calls.end());
    if (prune) EXPECT_GT(elastic->pruned_rows, 0);
    else EXPECT_EQ(elastic->pruned_rows, 0);
  }
}

// Walking north across the route at 0.05 m/s: from the warm start the
// elastic program settles where the team still intrudes (a local optimum
// of the worst intrusion), so the hard program is solved after it, and its
// plan runs.
TEST(FailurePaths, WhereTheElasticProgramStillIntrudesTheHardProgramRuns) {
  const CompareAtStart c;
  const scenario::Scenario& s = c.s;
  const Team& team = c.team;
  const AfterAMoverAppears a = PlanAfterAMoverAppears(s, team, true, Eigen::Vector2d(0.0, 0.05));
  ASSERT_TRUE(a.plan.executable) << solver::ToString(a.plan.solve.status);
  EXPECT_FALSE(a.plan.elastic) << "the test's premise is wrong: the elastic program found a plan clear of the mover";
  EXPECT_FALSE(a.plan.evasive);
  EXPECT_GT(a.plan.start_violation, 1e-3) << "not the hard program's plan";
  EXPECT_LE(a.plan.ExecutedViolation(), 1e-6);
}

// Solves every program, but reports the elastic one (every dynamic row
// soft) as out of time, with its optimum as the last iterate, and counts
// those in *elastic_solves (which must outlive the solver's controller).
class ElasticOutOfTimeSolver : public solver::NlpSolver {
 public:
  explicit ElasticOutOfTimeSolver(int* elastic_solves) : elastic_solves_(elastic_solves) {}
  solver::SolveResult Solve(const solver::Nlp& nlp, const solver::SolverOptions& options, const solver::Multipliers* warm) override {
    solver::SolveResult r = inner_->Solve(nlp, options, warm);
    if (IsElasticProgram(nlp)) {
      r.status = solver::SolveStatus::kTimeLimit;
      ++*elastic_solves_;
    }
    return r;
  }
  std::string name() const override { return "elastic out of time"; }

 private:
  int* elastic_solves_;
  std::unique_ptr<solver::NlpSolver> inner_ = solver::MakeSolver("");
};

// The crossing mover above, the elastic program out of time with a plan
// that still intrudes (its rows hold only with the slack): that plan goes
// to the backup rules and the programs after it, and never runs. Whatever
// runs keeps the mover's reach over T_e, and its prediction after unless
// it is the evasive program's.
TEST(FailurePaths, AnElasticPlanOutOfTimeThatStillIntrudesNeverRuns) {
  const CompareAtStart c;
  const scenario::Scenario& s = c.s;
  const Team& team = c.team;
  int elastic_solves = 0;
  const AfterAMoverAppears a = PlanAfterAMoverAppears(s, team, true, Eigen::Vector2d(0.0, 0.05),
                                                      std::make_unique<ElasticOutOfTimeSolver>(&elastic_solves));
  ASSERT_EQ(elastic_solves, 1) << "the test's premise is wrong: no elastic program was solved";
  EXPECT_FALSE(a.plan.elastic);
  ASSERT_TRUE(a.plan.executable) << "a program after the elastic one should run (uncapped)";
  for (int step = 1; step < static_cast<int>(a.plan.states.size()); ++step) {
    if (step > a.ne && a.plan.evasive) break;
    const double t = step * s.planner.dt;
    const nmpc::ObstacleDisc disc =
        step <= a.ne ? a.obstacles[0].Reach(t, s.planner.d_safe_dyn) : a.obstacles[0].Predicted(t, s.planner.d_safe_dyn);
    EXPECT_TRUE(nmpc::KeepsClearOf(team.model, a.plan.states[static_cast<std::size_t>(step)], disc, 1e-5)) << "step " << step;
  }
}

// compare's team with a walker 4 m ahead beside its route: the first plan,
// the next one prepared for the walker going on, then that next horizon
// with the walker measured as predicted or turned (still far away, so the
// prepared motion meets its rows). Returns the starting barrier of the
// next horizon's first solve, and its plan.
std::pair<double, nmpc::HorizonPlan> NextHorizonBarrier(bool turned, bool prepare) {
  const CompareAtStart c;
  nmpc::ControllerOptions options = Uncapped(c.s);
  options.prepare_next_plan = prepare;
  std::vector<BarrierRecordingSolver::Call> calls;
  nmpc::NmpcController controller(c.team.model, sim::MakeRoute(c.team.plan), options,
                                  std::make_unique<BarrierRecordingSolver>(&calls));
  const nmpc::PredictedObstacle walker{c.x0.object.xy() + Eigen::Vector2d(4.0, 2.0), Eigen::Vector2d(0.0, 0.1), 0.2};
  const nmpc::HorizonPlan first = controller.Plan(c.x0, {walker});
  EXPECT_TRUE(first.executable);
  controller.Prepare({walker});
  nmpc::PredictedObstacle measured = walker.After(options.execute_steps * c.s.planner.dt);
  if (turned) measured.velocity = Eigen::Vector2d(0.1, 0.0);
  calls.clear();
  nmpc::HorizonPlan next = controller.Plan(first.states[static_cast<std::size_t>(options.execute_steps)], {measured});
  EXPECT_FALSE(calls.empty());
  return {calls.empty() ? -1.0 : calls.front().initial_barrier, std::move(next)};
}

// A horizon whose walker turned since its plan was prepared starts from the
// prepared motion at ControllerOptions::prepared_guess_barrier; without a
// preparation it starts from the shifted plan at warm_start_barrier. One
// whose walker went on as predicted goes on from the prepared solve at that
// solve's own barrier.
TEST(PreparedPlans, AHorizonWhoseMoverTurnedStartsFromThePreparedMotionAtItsOwnBarrier) {
  const nmpc::ControllerOptions defaults;
  ASSERT_NE(defaults.prepared_guess_barrier, defaults.warm_start_barrier);
  const auto [turned_barrier, turned] = NextHorizonBarrier(true, true);
  EXPECT_FALSE(turned.prepared);
  EXPECT_TRUE(turned.executable);
  EXPECT_DOUBLE_EQ(turned_barrier, defaults.prepared_guess_barrier);
  const auto [kept_barrier, kept] = NextHorizonBarrier(false, true);
  EXPECT_TRUE(kept.prepared);
  EXPECT_NE(kept_barrier, defaults.prepared_guess_barrier);
  const auto [unprepared_barrier, unprepared] = NextHorizonBarrier(true, false);
  EXPECT_FALSE(unprepared.prepared);
  EXPECT_DOUBLE_EQ(unprepared_barrier, defaults.warm_start_barrier);
  nmpc::ControllerOptions invalid;
  invalid.prepared_guess_barrier = 0.0;
  std::string error;
  EXPECT_FALSE(invalid.IsValid(&error));
  EXPECT_NE(error.find("prepared_guess_barrier"), std::string::npos);
}

}  // namespace
}  // namespace coopmmr
