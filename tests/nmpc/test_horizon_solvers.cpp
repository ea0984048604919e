// Our interior-point solver against Ipopt on real NMPC horizons: the
// solver library's generic tests (tests/solver) do not know these programs.

#include <gtest/gtest.h>

#include <cmath>

#include "coopmmr/global/from_scenario.hpp"
#include "coopmmr/nmpc/controller.hpp"
#include "coopmmr/scenario/load.hpp"
#include "coopmmr/sim/from_scenario.hpp"
#include "coopmmr/solver/nlp_solver.hpp"
#include "support/source_path.hpp"

namespace coopmmr::nmpc {
namespace {

std::size_t At(int i) { return static_cast<std::size_t>(i); }

// The first horizon of a scenario from the formation held still, as the
// controller builds it.
void CheckHorizonAgreement(const std::string& name) {
  const auto s = scenario::LoadScenario(coopmmr::testing::ScenarioPath(name));
  const auto formation = robot::NominalFormation(s, s.object.start);
  const auto plan = global::PlanGlobal(global::MakeGlobalProblem(s, formation.radius));
  ASSERT_TRUE(plan.ok());
  const FormationModel model = sim::MakeFormationModel(s, formation.robots);
  const Route route = sim::MakeRoute(plan);
  HorizonData d;
  d.steps = 12;
  d.initial = sim::StartState(s, formation.robots);
  for (int k = 0; k <= d.steps; ++k) {
    d.reference.push_back(route.samples[At(k)]);
    d.faces.push_back(FacesOf(route.regions[At(route.sample_region[0])]));
  }
  HorizonNlp nlp(model, d);
  std::vector<FormationState> states(At(d.steps + 1), d.initial);
  std::vector<std::vector<Eigen::VectorXd>> inputs(At(d.steps));
  for (auto& u : inputs)
    for (const auto& r : model.robots) u.push_back(Eigen::VectorXd::Zero(r.num_inputs()));
  nlp.SetInitialPoint(nlp.Pack(states, inputs));
  solver::SolverOptions options;
  options.max_cpu_time = 1000.0;
  options.max_iterations = 500;
  options.tolerance = 1e-8;
  const solver::SolveResult ipopt = solver::MakeIpoptSolver()->Solve(nlp, options);
  // One decade tighter for ours: with multipliers of ~1e3 (the terminal
  // weight) the cost still moves by y . c at a 1e-8 violation, and ours
  // stopped 4.5e-6 (compare) above Ipopt's optimum at equal tolerances.
  options.tolerance = 1e-9;
  options.constraint_tolerance = 1e-9;
  const solver::SolveResult ours = solver::MakeInteriorPointSolver()->Solve(nlp, options);
  ASSERT_TRUE(ipopt.converged()) << name;
  ASSERT_TRUE(ours.converged()) << name << ": " << ToString(ours.status);
  EXPECT_NEAR(ours.cost, ipopt.cost, 1e-6 * std::abs(ipopt.cost))
      << name << ": " << ToString(ours.status) << " after " << ours.iterations << " iterations";
  EXPECT_LT(ours.max_violation, 1e-8) << name;
  EXPECT_LE(nlp.FullViolation(ours.x), 1e-8) << name;
}

TEST(InteriorPoint, AgreesWithIpoptOnAHorizonDifferentialDrive) { CheckHorizonAgreement("compare"); }
TEST(InteriorPoint, AgreesWithIpoptOnAHorizonHolonomic) { CheckHorizonAgreement("concave_clutter"); }
TEST(InteriorPoint, AgreesWithIpoptOnAHorizonFiveRobots) { CheckHorizonAgreement("paper_sim"); }

}  // namespace
}  // namespace coopmmr::nmpc
