#pragma once
// plan.svg: a top view of the offline plan (like the paper's Fig. 5e).

#include <string>
#include <vector>

#include "coopmmr/global/planner.hpp"
#include "coopmmr/robot/formation.hpp"
#include "coopmmr/scenario/scenario.hpp"

namespace coopmmr::io {

/// Workspace, obstacles, dilated obstacles, convex regions, path, reference
/// with its control points, start and goal with the formation drawn at the
/// start, a legend and a scale bar.
std::string PlanToSvg(const scenario::Scenario& scenario, const global::GlobalPlan& plan,
                      const std::vector<robot::RobotConfiguration>& formation);

}  // namespace coopmmr::io
