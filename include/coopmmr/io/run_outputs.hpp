#pragma once
// trajectory.csv and summary.json (contract: those sections).

#include <string>

#include "coopmmr/scenario/scenario.hpp"
#include "coopmmr/sim/closed_loop.hpp"
#include "coopmmr/verify/verify.hpp"

namespace coopmmr::io {

/// Header t, obj_x .. obj_yaw, then per robot state and inputs; one row per
/// dt; numbers printed round-trip exact (%.17g).
std::string TrajectoryToCsv(const scenario::Scenario& s, const sim::RunResult& run);

/// The contract's fields with margins and grasp error from the verifier's
/// exact measurement of the written trajectory, plus the solver breakdown
/// per horizon and the planned path length.
std::string SummaryToJson(const sim::RunResult& run, const verify::VerifyReport& measured, double planned_path_length);

}  // namespace coopmmr::io
