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

/// The same table as numbers (header = verify::ExpectedColumns), for the
/// verifier and the Python module without a round trip through text.
verify::TrajectoryTable TrajectoryTableOf(const scenario::Scenario& s, const sim::RunResult& run);

/// A table as trajectory.csv text (%.17g: round-trip exact).
std::string TableToCsv(const verify::TrajectoryTable& table);

/// The contract's fields with margins and grasp error from the verifier's
/// exact measurement of the written trajectory, plus the solver breakdown
/// per horizon and the planned path length.
/// Time in [from, to) during which the object stood still (moved less than
/// 1 mm from one row to the next), s.
double StandingTime(const sim::RunResult& run, double from, double to);
/// StandingTime over horizon h's executed part (up to the next horizon).
double HorizonStanding(const sim::RunResult& run, const sim::HorizonRecord& h);
/// Whether the team made less than 5 cm of progress along the reference in
/// the 12 s before horizon h (the stall the issue-12 work removes; counted
/// in summary.json as stalled_horizons, per horizon as stalled).
bool Stalled(const sim::RunResult& run, const sim::HorizonRecord& h);
/// The longest stretch of rows in which the object stood still, s.
double LongestStanding(const sim::RunResult& run);

std::string SummaryToJson(const sim::RunResult& run, const verify::VerifyReport& measured, double planned_path_length);

/// A run's measured outputs: the trajectory table, the verifier's report
/// on it and summary.json built from that report.
struct MeasuredRun {
  verify::TrajectoryTable table;
  verify::VerifyReport measured;
  std::string summary_json;
};

/// Verifies the run's own rows (the numbers trajectory.csv holds exactly)
/// and builds the summary, so the summary, the report and `coopmmr verify`
/// cannot disagree.
MeasuredRun MeasureRun(const scenario::Scenario& s, const sim::RunResult& run, double planned_path_length);

}  // namespace coopmmr::io
