#pragma once
// What each subcommand does, as functions returning the exit status
// (contract: 0 success, 1 no solution, 2 invalid input).

#include <string>

namespace coopmmr::app {

enum ExitCode : int { kExitOk = 0, kExitNoSolution = 1, kExitInvalid = 2 };

struct Verbosity {
  bool quiet = false;
  bool verbose = false;
};

/// `coopmmr plan SCENARIO --out DIR`.
int PlanCommand(const std::string& scenario, const std::string& out_dir, const Verbosity& v);

/// `coopmmr run [SCENARIO] --out DIR`: offline stage, then the closed loop;
/// writes plan.json, plan.svg, trajectory.csv and summary.json.
/// solve_time_cap > 0 replaces both per-horizon CPU caps (warm 0.9 T_e, from rest 30 s).
int RunCommand(const std::string& scenario, const std::string& out_dir, const Verbosity& v, double solve_time_cap = 0.0);

/// `coopmmr verify SCENARIO DIR`: exit 0 when every check holds.
int VerifyCommand(const std::string& scenario, const std::string& dir, const Verbosity& v);

/// `coopmmr scenarios`: the built-in scenario names.
int ListScenariosCommand();

}  // namespace coopmmr::app
