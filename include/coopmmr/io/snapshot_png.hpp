#pragma once
// PNG top views of a run at chosen times (the paper's Fig. 8a-d), drawn
// with Cairo: workspace, dilated obstacles (faint), regions, path, the
// object's trace so far, object, bases with headings, arm links, grasp
// points, dynamic obstacles with the current horizon's predictions.

#include <string>

#include "coopmmr/global/planner.hpp"
#include "coopmmr/scenario/scenario.hpp"
#include "coopmmr/sim/closed_loop.hpp"

namespace coopmmr::io {

struct SnapshotOptions {
  int width_px = 1000;  ///< image width; the height follows the workspace. Default 1000.
};

/// Writes the top view at the last row at or before `t` to `path` (PNG).
/// @pre run has at least one row.
/// @throws std::runtime_error when the file cannot be written.
void WriteSnapshotPng(const std::string& path, const scenario::Scenario& s, const global::GlobalPlan& plan,
                      const sim::RunResult& run, double t, const SnapshotOptions& options = {});

}  // namespace coopmmr::io
