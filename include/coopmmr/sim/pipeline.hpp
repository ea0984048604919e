#pragma once
// The two stages end to end for a scenario, as the CLI and the Python module
// both run them: nominal formation and r_f, the offline plan, then the
// closed loop with the NMPC.

#include <functional>

#include "coopmmr/global/planner.hpp"
#include "coopmmr/robot/formation.hpp"
#include "coopmmr/scenario/scenario.hpp"
#include "coopmmr/sim/closed_loop.hpp"

namespace coopmmr::sim {

/// The offline stage's result with what it was planned for.
struct PlannedScenario {
  robot::FormationResult formation;  ///< nominal configurations at the start pose
  double formation_radius = 0.0;     ///< r_f used: planner.formation_radius, else the formation's
  global::GlobalPlan plan;
};

/// Nominal formation, r_f and the global plan, planned with `options`.
/// @throws scenario::ScenarioError naming `robots[i].grasp` when no arm posture
/// holds that grasp (invalid input, not a problem without solution).
PlannedScenario PlanScenario(const scenario::Scenario& s, const global::GlobalPlannerOptions& options = {});

struct RunScenarioOptions {
  /// CPU seconds each solve may take; <= 0 keeps the scenario's (0.9 T_e
  /// warm, 30 s from rest). Default 0.
  double solve_time_cap = 0.0;
  /// Called after every horizon with its record, the time reached and the
  /// horizon's number (from 1). Default: none.
  std::function<void(const HorizonRecord&, double t, int horizon)> on_horizon;
  /// Called with the controller's options as made from the scenario (and
  /// the cap above) before the run, to change them: benches comparing a
  /// setting on the same scenarios. Default: none.
  std::function<void(nmpc::ControllerOptions&)> adjust_controller;
};

/// About how many horizons the run takes: the reference's duration over T_e.
int ExpectedHorizons(const scenario::Scenario& s, const global::GlobalPlan& plan);

/// The closed loop on a planned scenario. Without a global plan the result
/// is a failed run holding the start state only (and the plan's reason).
RunResult RunScenario(const scenario::Scenario& s, const PlannedScenario& planned, const RunScenarioOptions& options = {});

}  // namespace coopmmr::sim
