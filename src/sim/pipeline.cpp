#include "coopmmr/sim/pipeline.hpp"

#include <cmath>
#include <fmt/format.h>

#include "coopmmr/global/from_scenario.hpp"
#include "coopmmr/solver/nlp_solver.hpp"
#include "coopmmr/scenario/load.hpp"
#include "coopmmr/sim/from_scenario.hpp"

namespace coopmmr::sim {

PlannedScenario PlanScenario(const scenario::Scenario& s, const global::GlobalPlannerOptions& options) {
  PlannedScenario out;
  out.formation = robot::NominalFormation(s, s.object.start);
  if (out.formation.status != robot::FormationStatus::kOk) {
    const std::string field = fmt::format("robots[{}].grasp", out.formation.robot);
    throw scenario::ScenarioError(s.source, field, s.LineOf(field), out.formation.message);
  }
  out.formation_radius = s.planner.has_formation_radius() ? s.planner.formation_radius : out.formation.radius;
  out.plan = global::PlanGlobal(global::MakeGlobalProblem(s, out.formation_radius), options);
  return out;
}

int ExpectedHorizons(const scenario::Scenario& s, const global::GlobalPlan& plan) {
  return static_cast<int>(std::ceil(plan.reference.duration() / s.planner.execute)) + 1;
}

RunResult RunScenario(const scenario::Scenario& s, const PlannedScenario& planned, const RunScenarioOptions& options) {
  const nmpc::FormationState start = StartState(s, planned.formation.robots);
  if (!planned.plan.ok()) {
    RunResult run;
    run.status = RunStatus::kSolverFailures;
    run.reason = "no global plan: " + planned.plan.reason;
    run.rows.push_back({0.0, start, ZeroInputs(s)});
    return run;
  }
  const nmpc::FormationModel model = MakeFormationModel(s, planned.formation.robots);
  nmpc::ControllerOptions controller_options = MakeControllerOptions(s);
  if (options.solve_time_cap > 0)
    controller_options.solver.max_cpu_time = controller_options.cold_start_max_cpu_time = options.solve_time_cap;
  if (options.adjust_controller) options.adjust_controller(controller_options);
  nmpc::NmpcController controller(model, MakeRoute(planned.plan), controller_options, solver::MakeSolver(s.planner.solver));
  RunOptions run_options;
  run_options.on_horizon = options.on_horizon;
  return RunClosedLoop(s, controller, start, run_options);
}

}  // namespace coopmmr::sim
