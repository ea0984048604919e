// Our interior-point solver against Ipopt on real NMPC horizons: the
// solver library's generic tests (tests/solver) do not know these programs.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "coopmmr/global/from_scenario.hpp"
#include "coopmmr/nmpc/controller.hpp"
#include "coopmmr/scenario/load.hpp"
#include "coopmmr/sim/from_scenario.hpp"
#include "coopmmr/solver/nlp_solver.hpp"
#include "support/source_path.hpp"

namespace coopmmr::nmpc {
namespace {

std::size_t At(int i) { return static_cast<std::size_t>(i); }

// The first `steps` of a scenario's route from the formation held still,
// as the controller builds its first horizon.
struct FirstHorizon {
  FormationModel model;
  HorizonData data;
  std::unique_ptr<HorizonNlp> nlp;
};

std::unique_ptr<FirstHorizon> MakeFirstHorizon(const std::string& name, int steps) {
  const auto s = scenario::LoadScenario(coopmmr::testing::ScenarioPath(name));
  const auto formation = robot::NominalFormation(s, s.object.start);
  const auto plan = global::PlanGlobal(global::MakeGlobalProblem(s, formation.radius));
  if (!plan.ok()) return nullptr;
  auto h = std::make_unique<FirstHorizon>();
  h->model = sim::MakeFormationModel(s, formation.robots);
  const Route route = sim::MakeRoute(plan);
  HorizonData& d = h->data;
  d.steps = steps;
  d.initial = sim::StartState(s, formation.robots);
  for (int k = 0; k <= d.steps; ++k) {
    d.reference.push_back(route.samples[At(std::min<int>(k, static_cast<int>(route.samples.size()) - 1))]);
    d.faces.push_back(FacesOf(route.regions[At(route.sample_region[0])]));
  }
  h->nlp = std::make_unique<HorizonNlp>(h->model, d);
  std::vector<FormationState> states(At(d.steps + 1), d.initial);
  std::vector<std::vector<Eigen::VectorXd>> inputs(At(d.steps));
  for (auto& u : inputs)
    for (const auto& r : h->model.robots) u.push_back(Eigen::VectorXd::Zero(r.num_inputs()));
  h->nlp->SetInitialPoint(h->nlp->Pack(states, inputs));
  return h;
}

void CheckHorizonAgreement(const std::string& name) {
  const auto h = MakeFirstHorizon(name, 12);
  ASSERT_TRUE(h) << name;
  const HorizonNlp& nlp = *h->nlp;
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

// A whole horizon from rest (the controller's first plan): the exact
// Hessian is indefinite there and the terminal weight (1e5) steep, so
// Newton steps are cut short; a few iterations with the objective's
// Hessian alone reach the same optimum in fewer iterations.
TEST(InteriorPoint, AGaussNewtonStartReachesTheSameOptimumFromRestInFewerIterations) {
  for (const std::string name : {"paper_sim", "warehouse_beam"}) {
    const auto h = MakeFirstHorizon(name, 36);
    ASSERT_TRUE(h) << name;
    solver::SolverOptions exact;
    exact.max_cpu_time = 1000.0;
    exact.max_iterations = 500;
    solver::SolverOptions gauss_newton = exact;
    gauss_newton.gauss_newton_iterations = ControllerOptions{}.first_plan_gauss_newton_iterations;
    ASSERT_GT(gauss_newton.gauss_newton_iterations, 0);
    const solver::SolveResult a = solver::MakeInteriorPointSolver()->Solve(*h->nlp, exact);
    const solver::SolveResult b = solver::MakeInteriorPointSolver()->Solve(*h->nlp, gauss_newton);
    ASSERT_TRUE(a.converged()) << name << ": " << ToString(a.status);
    ASSERT_TRUE(b.converged()) << name << ": " << ToString(b.status);
    EXPECT_NEAR(b.cost, a.cost, 1e-5 * std::abs(a.cost)) << name << ": another local optimum";
    EXPECT_LT(b.iterations, a.iterations) << name;
    EXPECT_LE(h->nlp->FullViolation(b.x), 1e-8) << name;
  }
}

}  // namespace
}  // namespace coopmmr::nmpc
