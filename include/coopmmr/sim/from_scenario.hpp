#pragma once
// The NMPC's inputs from a scenario: the team model and the start state.

#include <vector>

#include "coopmmr/global/planner.hpp"
#include "coopmmr/nmpc/controller.hpp"
#include "coopmmr/nmpc/formation_model.hpp"
#include "coopmmr/robot/formation.hpp"
#include "coopmmr/scenario/scenario.hpp"

namespace coopmmr::sim {

/// The team model. Wedge margins are each disc's radius, reduced where the
/// nominal formation `nominal` (at the start pose) itself keeps less.
nmpc::FormationModel MakeFormationModel(const scenario::Scenario& s,
                                        const std::vector<robot::RobotConfiguration>& nominal);

/// The state at t = 0: the object at its start pose, robots as `nominal`.
nmpc::FormationState StartState(const scenario::Scenario& s, const std::vector<robot::RobotConfiguration>& nominal);

/// The route of a solved global plan (reference samples and regions).
nmpc::Route MakeRoute(const global::GlobalPlan& plan);

/// Controller options from the scenario's planner section: N_h = T_h / dt,
/// T_e / dt executed, solver time cap below T_e.
nmpc::ControllerOptions MakeControllerOptions(const scenario::Scenario& s);

}  // namespace coopmmr::sim
