#pragma once
// The offline problem a scenario poses, once its formation radius is known.

#include "coopmmr/global/planner.hpp"
#include "coopmmr/scenario/scenario.hpp"

namespace coopmmr::global {

/// Workspace, obstacles, the object's start and goal centres, r_f, v_op, dt.
GlobalProblem MakeGlobalProblem(const scenario::Scenario& scenario, double formation_radius);

}  // namespace coopmmr::global
