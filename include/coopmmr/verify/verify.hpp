#pragma once
// The independent check of an executed run (`coopmmr verify`). It shares no
// constraint code with the planner: its own DH chain (4x4 transforms), its
// own RK4, and exact polygons (base rectangles, object footprint, arm link
// ground projections) against the original obstacles, the border and the
// true dynamic obstacles, at every row and at sub-steps between rows.

#include <string>
#include <vector>

#include "coopmmr/scenario/scenario.hpp"

namespace coopmmr::verify {

/// trajectory.csv as read: header names and numeric rows.
struct TrajectoryTable {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
};

/// @throws std::runtime_error naming the line for a malformed file.
TrajectoryTable ReadTrajectoryCsv(const std::string& path);

/// The contract's column names for a scenario's robots.
std::vector<std::string> ExpectedColumns(const scenario::Scenario& s);

struct VerifyOptions {
  int substeps = 4;               ///< checks between rows (RK4 with the row's input). Default 4.
  double rk4_tolerance = 1e-4;    ///< executed state vs RK4 image. Default 1e-4.
  double limit_tolerance = 1e-9;  ///< on joint and input limits. Default 1e-9.
  double grasp_tolerance = 1e-3;  ///< m, end effector to grasp point. Default 1 mm.
  double approach_tolerance = 0.01;  ///< rad, approach axis to grasp direction. Default 0.01.
};

struct Check {
  std::string name;
  bool ok = true;
  double value = 0.0;   ///< worst value found (margin, error, ...)
  std::string limit;    ///< what it is compared with
  std::string where;    ///< where the worst value was found
};

/// What the verifier measured at one row (the smallest over the row and
/// its sub-steps), for plots against time.
struct RowMeasure {
  double t = 0.0;
  double static_margin = 0.0;   ///< m, bodies to obstacles and border
  double dynamic_margin = 0.0;  ///< m, bodies to dynamic obstacles (infinite without any)
  double grasp_error = 0.0;     ///< m, the worst end effector to its grasp point
};

struct VerifyReport {
  std::vector<Check> checks;
  std::vector<RowMeasure> rows;     ///< one per trajectory row
  double min_static_margin = 0.0;   ///< m, bodies to obstacles and border (< 0: never, = 0: touching)
  double min_dynamic_margin = 0.0;  ///< m, bodies to dynamic obstacles
  double min_base_separation = 0.0; ///< m, between any two bases
  double max_grasp_error = 0.0;     ///< m
  double max_approach_error = 0.0;  ///< rad
  double max_rk4_error = 0.0;
  bool ok() const;
  std::string Table() const;
};

/// @throws std::runtime_error when the table does not have the scenario's
/// columns (then nothing else can be checked).
VerifyReport VerifyRun(const scenario::Scenario& s, const TrajectoryTable& table, const VerifyOptions& options = {});

}  // namespace coopmmr::verify
