// A team standing legally anywhere along a shipped route must find "stay put
// for the whole horizon" feasible in the program the controller builds there:
// a plan from rest can then fail only because of a dynamic obstacle.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "coopmmr/global/from_scenario.hpp"
#include "coopmmr/nmpc/controller.hpp"
#include "coopmmr/nmpc/static_discs.hpp"
#include "coopmmr/scenario/load.hpp"
#include "coopmmr/sim/from_scenario.hpp"

namespace coopmmr {
namespace {

namespace fs = std::filesystem;

// Records how far the program's starting point (the standing formation) is
// from feasible, and solves nothing.
class StartingPointProbe : public solver::NlpSolver {
 public:
  solver::SolveResult Solve(const solver::Nlp& nlp, const solver::SolverOptions&, const solver::Multipliers*) override {
    std::vector<double> x(static_cast<std::size_t>(nlp.num_variables()));
    nlp.InitialPoint(x.data());
    violation = solver::MaxViolation(nlp, x);
    solver::SolveResult r;
    r.status = solver::SolveStatus::kFailed;
    r.x = x;
    r.max_violation = violation;
    return r;
  }
  std::string name() const override { return "probe"; }
  double violation = -1.0;
};

// COOPMMR_STANDING_SAMPLES: reference samples tried per route (default 24;
// the sanitizer pass takes fewer, its programs build ~8x slower).
int Places() {
  const char* env = std::getenv("COOPMMR_STANDING_SAMPLES");
  return env ? std::max(4, std::atoi(env)) : 24;
}

struct StandingCase {
  std::string scenario;
  int tested = 0;
};

// The formation at the start, moved rigidly to reference samples along the
// route at its reference yaw and turned from it; kept where it fits a region
// (a formation the controller could have left standing there).
StandingCase CheckRoute(const fs::path& file) {
  StandingCase result{file.stem().string()};
  const scenario::Scenario s = scenario::LoadScenario(file.string());
  const auto formation = robot::NominalFormation(s, s.object.start);
  const double r_f = s.planner.has_formation_radius() ? s.planner.formation_radius : formation.radius;
  const auto plan = global::PlanGlobal(global::MakeGlobalProblem(s, r_f));
  if (!plan.ok()) ADD_FAILURE() << file << ": " << plan.reason;
  if (!plan.ok()) return result;
  const nmpc::FormationModel model = sim::MakeFormationModel(s, formation.robots);
  const nmpc::FormationState start = sim::StartState(s, formation.robots);
  const nmpc::Route route = sim::MakeRoute(plan);
  const std::vector<double> yaws = nmpc::FittingYaws(nmpc::MakeRigidFormation(model, start), route.samples, route.regions,
                                                     route.sample_region, start.object.yaw, model.dt);
  const int stride = std::max(1, static_cast<int>(route.samples.size()) / Places());
  for (std::size_t j = 0; j < route.samples.size(); j += static_cast<std::size_t>(stride))
    for (double turn : {0.0, 0.5}) {
      const nmpc::FormationState standing = nmpc::MovedRigidly(start, route.samples[j], yaws[j] + turn);
      bool legal = false;
      for (const auto& region : route.regions) legal = legal || nmpc::StaticViolation(model, standing, region) <= 0.0;
      if (!legal) continue;
      auto probe = std::make_unique<StartingPointProbe>();
      StartingPointProbe* seen = probe.get();
      nmpc::ControllerOptions options = sim::MakeControllerOptions(s);
      options.evasive_slack_weight = 0.0;
      nmpc::NmpcController controller(model, route, options, std::move(probe));
      controller.Plan(standing, {});
      // Executed plans keep their rows to feasibility_tolerance, so a team
      // left standing by one does too; the program's start must be no worse.
      EXPECT_LE(seen->violation, options.feasibility_tolerance) << result.scenario << ": standing at sample " << j << " ("
                                       << route.samples[j].transpose() << "), yaw " << yaws[j] + turn;
      ++result.tested;
    }
  return result;
}

TEST(StandingFeasible, EveryLegalStandingFormationAlongTheShippedRoutesIsAFeasiblePoint) {
  int scenarios = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(COOPMMR_SOURCE_DIR) / "scenarios")) {
    if (entry.path().extension() != ".yaml") continue;
    const StandingCase c = CheckRoute(entry.path());
    // Enough standing places on every route for the check to mean something.
    EXPECT_GE(c.tested, Places() * 3 / 4) << c.scenario;
    ++scenarios;
  }
  EXPECT_GE(scenarios, 11);
}

}  // namespace
}  // namespace coopmmr
