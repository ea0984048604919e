#pragma once
// report.html: one self-contained page (no network: the script, style and
// data are inline) showing a run as an animated top view with linked plots
// of margins, solve times, inputs, object height, end-effector distance
// errors, and the summary table.

#include <string>

#include "coopmmr/global/planner.hpp"
#include "coopmmr/scenario/scenario.hpp"
#include "coopmmr/sim/closed_loop.hpp"
#include "coopmmr/verify/verify.hpp"

namespace coopmmr::io {

/// The page's data as JSON (also handy for other front ends): scene, plan,
/// one frame per trajectory row, per-horizon records with the dynamic
/// obstacles' predictions, per-row series, and `summary`.
/// @pre measured was computed on `run`'s rows (one RowMeasure per row).
std::string ReportDataJson(const scenario::Scenario& s, const global::GlobalPlan& plan, const sim::RunResult& run,
                           const verify::VerifyReport& measured, const std::string& summary_json);

/// The page: the embedded template with ReportDataJson inlined.
std::string RunReportHtml(const scenario::Scenario& s, const global::GlobalPlan& plan, const sim::RunResult& run,
                          const verify::VerifyReport& measured, const std::string& summary_json);

}  // namespace coopmmr::io
