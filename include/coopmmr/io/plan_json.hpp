#pragma once
// plan.json (contract: the plan.json section), with extra fields.

#include <string>
#include <vector>

#include "coopmmr/global/planner.hpp"
#include "coopmmr/robot/formation.hpp"

namespace coopmmr::io {

/// The contract's fields (dilation_radius, path, regions with segment, A, b
/// and counter-clockwise vertices, reference.control_points, timing_s) plus
/// status, reason, path_length, the reference samples, the base ellipses,
/// the dilated obstacles and the nominal formation.
std::string PlanToJson(const global::GlobalPlan& plan, const std::vector<robot::RobotConfiguration>& formation);

}  // namespace coopmmr::io
