#pragma once
// What each subcommand does, as functions returning the exit status
// (contract: 0 success, 1 no solution, 2 invalid input).

#include <string>
#include <vector>

#include "coopmmr/global/planner.hpp"

namespace coopmmr::app {

enum ExitCode : int { kExitOk = 0, kExitNoSolution = 1, kExitInvalid = 2 };

struct Verbosity {
  bool quiet = false;
  bool verbose = false;
};

/// `coopmmr plan SCENARIO --out DIR`.
/// reproducible: timing_s written as zeros, so plan.json is byte-identical on every run.
/// threads: global::GlobalPlannerOptions::threads (`--threads`), with its default.
int PlanCommand(const std::string& scenario, const std::string& out_dir, const Verbosity& v, bool reproducible = false,
                int threads = global::GlobalPlannerOptions{}.threads);

struct RunFlags {
  /// > 0 replaces both per-horizon CPU caps (warm 0.9 T_e, from rest 30 s). Default 0.
  double solve_time_cap = 0.0;
  /// > 0: nmpc::ControllerOptions::standing_safe_seconds (`--standing-safe`).
  /// Default 0 (off).
  double standing_safe_seconds = 0.0;
  /// nmpc::ControllerOptions::prepare_next_plan off (`--no-preparation`).
  bool no_preparation = false;
  /// Times (s) of PNG top views to write (`--snapshots 0,32.5`). Default none.
  std::vector<double> snapshots;
  /// No CPU-time caps (iteration limits only) and plan.json timing_s as
  /// zeros: plan.json and trajectory.csv byte-identical on every run and
  /// machine. Not real time. Default false.
  bool reproducible = false;
  /// global::GlobalPlannerOptions::threads for the offline stage (`--threads`), with its default.
  int threads = global::GlobalPlannerOptions{}.threads;
};

/// `coopmmr run [SCENARIO] --out DIR`: offline stage, then the closed loop;
/// writes plan.json, plan.svg, trajectory.csv, summary.json, report.html
/// and one PNG per snapshot time.
int RunCommand(const std::string& scenario, const std::string& out_dir, const Verbosity& v, const RunFlags& flags = {});

/// The file name of the snapshot at t: snapshot_t0032.50.png.
std::string SnapshotName(double t);

/// `coopmmr verify SCENARIO DIR`: exit 0 when every check holds.
int VerifyCommand(const std::string& scenario, const std::string& dir, const Verbosity& v);

struct ImportMapFlags {
  std::string template_scenario;  ///< file or built-in name. Required.
  std::vector<double> start, goal;  ///< x, y each. Required.
  std::string out;                  ///< the scenario file to write. Required.
  bool unknown_free = false;        ///< `--unknown free`. Default: unknown cells are obstacles.
  double tolerance = -1.0;          ///< m; < 0: one cell. Default -1.
};

/// `coopmmr import-map MAP_YAML --template SCENARIO --start X,Y --goal X,Y --out FILE`:
/// a scenario from a ROS map_server map; exit 2 (nothing written) for bad input.
int ImportMapCommand(const std::string& map_yaml, const ImportMapFlags& flags, const Verbosity& v);

/// `coopmmr scenarios`: the built-in scenario names.
int ListScenariosCommand();

}  // namespace coopmmr::app
