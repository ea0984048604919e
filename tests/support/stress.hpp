#pragma once
// The randomized stress harness (tests/stress and bench/stress): seeded
// scenarios through the offline plan or the whole run, each case's outcome
// classified, and the one property that may never break checked: no
// trajectory written breaks a constraint the verifier checks.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "coopmmr/nmpc/controller.hpp"
#include "coopmmr/scenario/random_scenario.hpp"
#include "coopmmr/scenario/scenario.hpp"
#include "coopmmr/verify/verify.hpp"

namespace coopmmr::testing {

struct StressCase {
  std::uint64_t seed = 0;
  int robots = 0, dynamic_obstacles = 0;
  bool holonomic = false;  ///< the team's base model
  /// "reached", "plan solved", "invalid: ...", "no plan: <status>",
  /// "not reached: <run status>": the failure modes counted in reports.
  std::string outcome;
  /// A guarantee broke: the plan's regions, an executed plan's constraints,
  /// or a collision while the robots moved.
  bool unsafe = false;
  /// A dynamic obstacle ran into the formation while it stood still after
  /// failed plans (the paper's stop policy; the obstacles do not yield).
  /// The verifier flags such a trajectory too; counted apart from `unsafe`.
  bool struck_while_standing = false;
  /// A run that ended short of its goal leaves the team standing where it
  /// stopped, and the movers do not yield: seconds after the last row at
  /// which one would run into it (StruckAfterTheEnd over the scenario's
  /// T_h), or a negative number when none does. Not a verdict: the written
  /// trajectory ends safe; it says whether "failed safely" only ran out of
  /// trajectory before a strike.
  double struck_after_end_s = -1.0;
  /// For a miss with movers, EarliestClearRouteTiming at d_safe_dyn: when
  /// some timing along the route (with the movers' futures known) would
  /// have arrived, or nullopt when none would; at the reference's pace v_op
  /// and at the bases' top speed. Not computed otherwise
  /// (route_timing_checked false).
  bool route_timing_checked = false;
  std::optional<double> route_timing_s, route_timing_top_speed_s;
  std::string detail;      ///< what broke, or the reason of a failure
  double seconds = 0.0;    ///< wall time of the case
  int horizons = 0, failed_horizons = 0;
};

/// Generates seed's scenario and plans it; a solved plan must meet every
/// region guarantee (CheckPlan).
StressCase StressPlan(std::uint64_t seed, const scenario::RandomScenarioOptions& options);

/// Plans and runs seed's scenario, then verifies the trajectory: every
/// check but arrival must hold and no number may be NaN. `solve_time_cap`
/// as `coopmmr run --solve-time-cap` (<= 0: the scenario's).
/// `adjust_controller` as sim::RunScenarioOptions's.
/// A miss (any verdict but "reached") with a non-empty `keep_misses_in`
/// writes scenario.yaml, trajectory.csv and summary.json to
/// keep_misses_in/seed_<seed>/, so that `coopmmr verify` and `coopmmr plot`
/// can replay what the campaign saw (real-time runs do not repeat).
StressCase StressRun(std::uint64_t seed, const scenario::RandomScenarioOptions& options, double solve_time_cap = 0.0,
                     const std::function<void(nmpc::ControllerOptions&)>& adjust_controller = {},
                     const std::string& keep_misses_in = {});

/// A seed's scenario text (RandomScenarioYaml, RandomMapScenarioYaml, ...).
using ScenarioSource = std::function<std::string(std::uint64_t seed)>;

/// The same for the scenario `source` makes of seed; a source that throws
/// ScenarioError gives an "invalid" case.
StressCase StressRun(std::uint64_t seed, const ScenarioSource& source, double solve_time_cap = 0.0,
                     const std::function<void(nmpc::ControllerOptions&)>& adjust_controller = {},
                     const std::string& keep_misses_in = {});

/// The team held still at `table`'s last row (every input zero from that
/// row on) for `seconds` more, in rows `dt` apart, with the scenario's
/// movers going on along their waypoints: the first time after the last
/// row at which the verifier finds a dynamic margin <= 0, or nullopt.
/// @pre `table` has `s`'s columns (verify::ExpectedColumns) and a row.
/// @throws std::runtime_error from verify::VerifyRun when it has not.
std::optional<double> StruckAfterTheEnd(const scenario::Scenario& s, const verify::TrajectoryTable& table, double seconds,
                                        double dt);

/// Counts per outcome, unsafe cases listed with their seeds (Markdown).
std::string StressReport(const std::vector<StressCase>& cases);

/// The four ways a run ends (issue 14's campaign), worst first:
/// "unsafe while moving" (a guarantee broke), "struck while standing",
/// "failed safely" (not reached, or no plan, nothing broken), "reached".
std::string Verdict(const StressCase& c);

/// The campaign's report (Markdown): runs per verdict, reached by team
/// size, base model and number of movers, and every run that did not reach
/// its goal with its seed, its team and why.
std::string CampaignReport(const std::vector<StressCase>& cases);

}  // namespace coopmmr::testing
