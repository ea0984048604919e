// The horizon's reference runs ahead of a team that lags it
// (ControllerOptions::reference_lead), so that a plan that stands now and
// moves later cannot keep the team standing for ever, and it falls back to
// the paper's lambda (the nearest sample) once the team keeps pace. Where a
// mover's lane lies ahead it may run faster (lane_crossing_pace).

#include <gtest/gtest.h>

#include <cmath>

#include "coopmmr/global/from_scenario.hpp"
#include "coopmmr/nmpc/controller.hpp"
#include "coopmmr/scenario/load.hpp"
#include "coopmmr/sim/from_scenario.hpp"
#include "support/source_path.hpp"

namespace coopmmr {
namespace {

// Returns the program's starting point as its solution: the controller's
// guess (standing, from rest) is feasible on a shipped route, so every plan
// may run and the team stays where it is.
class GuessAsPlan : public solver::NlpSolver {
 public:
  solver::SolveResult Solve(const solver::Nlp& nlp, const solver::SolverOptions&, const solver::Multipliers*) override {
    solver::SolveResult r;
    r.x.resize(static_cast<std::size_t>(nlp.num_variables()));
    nlp.InitialPoint(r.x.data());
    r.max_violation = solver::MaxViolation(nlp, r.x);
    r.status = solver::SolveStatus::kSolved;
    return r;
  }
  std::string name() const override { return "guess"; }
};

struct Team {
  scenario::Scenario s = scenario::LoadScenario(coopmmr::testing::ScenarioPath("compare"));
  robot::FormationResult formation = robot::NominalFormation(s, s.object.start);
  global::GlobalPlan plan = global::PlanGlobal(global::MakeGlobalProblem(s, formation.radius));
  nmpc::FormationModel model = sim::MakeFormationModel(s, formation.robots);
  nmpc::FormationState start = sim::StartState(s, formation.robots);
};

std::vector<int> ReferenceIndices(const Team& team, double lead, int plans) {
  nmpc::ControllerOptions options = sim::MakeControllerOptions(team.s);
  options.reference_lead = lead;
  nmpc::NmpcController controller(team.model, sim::MakeRoute(team.plan), options, std::make_unique<GuessAsPlan>());
  std::vector<int> lambda;
  for (int i = 0; i < plans; ++i) {
    const nmpc::HorizonPlan plan = controller.Plan(team.start, {});
    EXPECT_TRUE(plan.executable);
    EXPECT_EQ(plan.nearest_index, 0);
    lambda.push_back(plan.reference_index);
  }
  return lambda;
}

// Up to the lead while the team lags; past it only because each plan ran
// and the team still stood, by each period's steps (with lambda fixed there,
// every next plan could wait a step more for the same end).
TEST(ReferenceLead, AStandingTeamsReferenceRunsAheadToTheLeadThenOnWhilePlansRun) {
  const Team team;
  ASSERT_TRUE(team.plan.ok());
  const nmpc::ControllerOptions options = sim::MakeControllerOptions(team.s);
  const int max_lead = static_cast<int>(std::lround(0.25 * options.horizon_steps));
  const int step = options.execute_steps;
  const int last = static_cast<int>(sim::MakeRoute(team.plan).samples.size()) - 1;
  ASSERT_GT(max_lead, 1);
  const std::vector<int> lambda = ReferenceIndices(team, 0.25, 6);
  EXPECT_EQ(lambda[0], 0);  // the first plan starts at the nearest sample
  EXPECT_EQ(lambda[1], std::min(max_lead, step));
  std::size_t capped = 1;
  while (capped < lambda.size() && lambda[capped] < max_lead) {
    EXPECT_EQ(lambda[capped], std::min(max_lead, static_cast<int>(capped) * step));
    ++capped;
  }
  ASSERT_LT(capped + 2, lambda.size()) << "the lead should reach its cap within the plans";
  EXPECT_EQ(lambda[capped], max_lead);
  for (std::size_t i = capped + 1; i < lambda.size(); ++i) EXPECT_EQ(lambda[i], std::min(last, lambda[i - 1] + step)) << i;
  EXPECT_GT(lambda.back(), max_lead);
}

TEST(ReferenceLead, WithoutALeadTheReferenceIsThePapersNearestSample) {
  const Team team;
  ASSERT_TRUE(team.plan.ok());
  for (int lambda : ReferenceIndices(team, 0.0, 3)) EXPECT_EQ(lambda, 0);
}

TEST(ReferenceLead, ATeamThatKeepsPaceGetsTheNearestSampleBack) {
  const Team team;
  ASSERT_TRUE(team.plan.ok());
  nmpc::ControllerOptions options = sim::MakeControllerOptions(team.s);
  nmpc::NmpcController controller(team.model, sim::MakeRoute(team.plan), options, std::make_unique<GuessAsPlan>());
  controller.Plan(team.start, {});
  const nmpc::HorizonPlan lagging = controller.Plan(team.start, {});
  ASSERT_GT(lagging.reference_index, lagging.nearest_index);
  // The team now moved on by a whole executed part along the reference.
  const auto& samples = controller.route().samples;
  const std::size_t ahead = static_cast<std::size_t>(2 * options.execute_steps);
  ASSERT_LT(ahead, samples.size());
  const nmpc::FormationState moved = nmpc::MovedRigidly(team.start, samples[ahead], team.start.object.yaw);
  const nmpc::HorizonPlan kept_pace = controller.Plan(moved, {});
  EXPECT_EQ(kept_pace.nearest_index, static_cast<int>(ahead));
  EXPECT_EQ(kept_pace.reference_index, kept_pace.nearest_index);
}

// compare's route runs along y = 2.5 from x = 1 to x = 6; its formation
// reaches about 0.85 m from the object's centre.
nmpc::HorizonPlan PlanWith(const Team& team, int lane_crossing_pace, bool gate, const nmpc::PredictedObstacle& mover) {
  nmpc::ControllerOptions options = sim::MakeControllerOptions(team.s);
  options.lane_crossing_pace = lane_crossing_pace;
  options.lane_gate = gate;
  nmpc::NmpcController controller(team.model, sim::MakeRoute(team.plan), options, std::make_unique<GuessAsPlan>());
  return controller.Plan(team.start, {mover});
}

int PaceWith(const Team& team, int lane_crossing_pace, const nmpc::PredictedObstacle& mover) {
  return PlanWith(team, lane_crossing_pace, false, mover).reference_pace;
}

nmpc::PredictedObstacle Mover(double x, double y, double vx, double vy) {
  nmpc::PredictedObstacle o;
  o.position = {x, y};
  o.velocity = {vx, vy};
  o.radius = 0.2;
  return o;
}

TEST(LaneCrossingPace, TheReferenceHurriesOnlyWhereAMoversLaneLiesAhead) {
  const Team team;
  ASSERT_TRUE(team.plan.ok());
  const nmpc::PredictedObstacle crossing = Mover(3.0, 4.5, 0.0, -0.2);  // its lane x = 3 crosses the route ahead
  EXPECT_EQ(PaceWith(team, 2, crossing), 2);
  EXPECT_EQ(PaceWith(team, 1, crossing), 1);                          // the default: the reference's own pace
  EXPECT_EQ(PaceWith(team, 2, Mover(3.0, 4.5, 0.0, 0.0)), 1);         // parked: no lane
  EXPECT_EQ(PaceWith(team, 2, Mover(3.0, 4.6, 0.2, 0.0)), 1);         // its lane y = 4.6 runs beside the route
  EXPECT_EQ(PaceWith(team, 2, Mover(6.5, 4.5, 0.0, -0.2)), 1);        // its lane is beyond the horizon's reach
  EXPECT_EQ(PaceWith(team, 2, Mover(1.5, 4.5, 0.0, -0.2)), 2);        // the team stands in its lane
}

TEST(LaneGate, TheReferenceWaitsShortOfALaneAMoverReachesFirstAndNotOfOneItLeaves) {
  const Team team;
  ASSERT_TRUE(team.plan.ok());
  const auto& samples = sim::MakeRoute(team.plan).samples;
  // 1.3 m from the crossing at 0.2 m/s: there in a few seconds, before the team is through.
  const nmpc::HorizonPlan coming = PlanWith(team, 2, true, Mover(3.0, 3.8, 0.0, -0.2));
  ASSERT_GE(coming.lane_gate, 0);
  // Short of the lane by the mover's radius and margin and at least the
  // 0.5 m the formation reaches from its centre, but ahead of the team.
  const double gate_x = samples[static_cast<std::size_t>(coming.lane_gate)].x();
  EXPECT_LT(gate_x, 3.0 - 0.2 - team.s.planner.d_safe_dyn - 0.5);
  EXPECT_GT(gate_x, samples[0].x());
  EXPECT_EQ(PlanWith(team, 2, true, Mover(3.0, 3.8, 0.0, 0.2)).lane_gate, -1);   // going away: the gate opens
  EXPECT_EQ(PlanWith(team, 2, true, Mover(3.0, 40.0, 0.0, -0.2)).lane_gate, -1);  // far off: time to cross first
  EXPECT_EQ(PlanWith(team, 2, false, Mover(3.0, 3.8, 0.0, -0.2)).lane_gate, -1);  // the default: no gate
}

nmpc::PredictedObstacle MeasuredAt(nmpc::PredictedObstacle o, double t) {
  o.time = t;
  return o;
}

// A patrol going away from the crossing opens the gate under the paper's
// prediction; one seen to turn back at the top of its lane comes back.
TEST(LaneGate, APatrolSeenToTurnIsWaitedForWhileItGoesAwayToTurnAgain) {
  const Team team;
  ASSERT_TRUE(team.plan.ok());
  for (bool learn : {false, true}) {
    nmpc::ControllerOptions options = sim::MakeControllerOptions(team.s);
    options.lane_crossing_pace = 2;
    options.lane_gate = true;
    options.learn_patrols = learn;
    nmpc::NmpcController controller(team.model, sim::MakeRoute(team.plan), options, std::make_unique<GuessAsPlan>());
    controller.Plan(team.start, {MeasuredAt(Mover(3.0, 4.6, 0.0, 0.2), 0.0)});
    controller.Plan(team.start, {MeasuredAt(Mover(3.0, 5.0, 0.0, -0.2), 3.0)});  // it turned at y = 5.1
    // Much later, going up again 1.7 m past the crossing: back in 10.5 s.
    const nmpc::HorizonPlan away = controller.Plan(team.start, {MeasuredAt(Mover(3.0, 4.2, 0.0, 0.2), 30.0)});
    EXPECT_EQ(away.lane_gate >= 0, learn) << learn;
  }
}

}  // namespace
}  // namespace coopmmr
