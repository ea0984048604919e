#pragma once
// The closed loop of the paper: plan a horizon, execute its first T_e,
// re-plan from the reached state; on a failed plan the robots stop and the
// planner starts again from rest. The simulator integrates the executed
// inputs with the same RK4 as the planner's model, so the executed states
// are exactly the image of the inputs, and moves the dynamic obstacles
// along their true waypoints (the planner only sees their position and
// velocity at each re-plan).

#include <functional>
#include <string>
#include <vector>

#include "coopmmr/nmpc/controller.hpp"
#include "coopmmr/scenario/scenario.hpp"

namespace coopmmr::sim {

/// One row of the executed motion: the state at t and the inputs held on
/// [t, t + dt) (zero on the last row).
struct TrajectoryRow {
  double t = 0.0;
  nmpc::FormationState state;
  std::vector<Eigen::VectorXd> inputs;
};

struct HorizonRecord {
  double t0 = 0.0;
  double solve_time = 0.0;     ///< s, wall time of every program tried, set-ups included
  double setup_time = 0.0;     ///< s, building the NLP
  double eval_time = 0.0;      ///< s, in function and derivative evaluation
  double linear_solver_time = 0.0;  ///< s
  int iterations = 0;
  solver::SolveStatus solver_status = solver::SolveStatus::kFailed;
  bool executed = false;       ///< false: the robots stopped instead
  bool fell_back = false;      ///< a fallback chain (solver::MakeSolverWithFallback) handed this horizon to Ipopt
  int restorations = 0;        ///< feasibility restoration phases of our solver
  /// The warm start broke rows and the elastic program's plan, which keeps
  /// every row of the hard one, ran (ControllerOptions::elastic_when_start_breaks_rows).
  bool elastic = false;
  /// The hard plan could not run; the evasive one did (controller option
  /// evasive_slack_weight), keeping every guarantee over what was executed.
  bool evasive = false;
  /// Of those, the escape program's: the executed T_e kept clear of the
  /// predictions, not of the obstacles' whole reach
  /// (ControllerOptions::escape_when_standing_is_struck).
  bool escape = false;
  /// Of those, the retreat program's: back the way the team came
  /// (ControllerOptions::retreat_when_standing_is_struck).
  bool retreat = false;
  /// Every program failed; the last executed plan's next T_e ran instead
  /// (ControllerOptions::backup_from_remainder).
  bool backup = false;
  double max_violation = 0.0;
  int num_variables = 0, num_constraints = 0;
  /// Progress: distance along the reference to the sample nearest the
  /// object at t0 (m), and the route region the plan started in.
  double progress = 0.0;
  int region = 0;
  bool pulled = false;  ///< pulled into the next region (ControllerOptions::pull_weight)
  /// A dynamic obstacle was nearer than d_safe_dyn at t0; the plan kept this
  /// margin instead (m; infinity when none was).
  double kept_dynamic_margin = solver::kInfinity;
  /// Advanced-step NMPC (ControllerOptions::prepare_next_plan): whether the
  /// plan went on from the one prepared while the last plan executed, and
  /// what preparing this horizon's plan cost then (s, 0 if none was made).
  /// solve_time is the latency once the horizon starts, preparation_time
  /// comes before it, overlapping the last plan's execution.
  bool prepared = false;
  double preparation_time = 0.0;
  int preparation_iterations = 0;
  std::string status() const;  ///< "solved", "feasible" (limit hit, plan safe) or "failed"
};

enum class RunStatus { kReached, kTimeLimit, kSolverFailures };
const char* ToString(RunStatus s);

struct RunOptions {
  /// Give up after this many failed plans in a row. Default 20.
  int max_consecutive_failures = 20;
  /// Called after every horizon (progress on long runs).
  std::function<void(const HorizonRecord&, double t, int horizon)> on_horizon;
};

struct RunResult {
  RunStatus status = RunStatus::kTimeLimit;
  std::string reason;  ///< empty when reached
  double time_to_goal = 0.0;
  std::vector<TrajectoryRow> rows;
  std::vector<HorizonRecord> horizons;
  int failures = 0;  ///< horizons whose plan was not executed
  bool reached() const { return status == RunStatus::kReached; }
  std::string BriefReport() const;
};

/// What the planner is given of the dynamic obstacles at time t: each one's
/// true position and velocity then (it predicts them at constant velocity).
std::vector<nmpc::PredictedObstacle> MeasuredObstacles(const scenario::Scenario& s, double t);

/// One zero input vector per robot: the robots standing still.
std::vector<Eigen::VectorXd> ZeroInputs(const scenario::Scenario& s);

/// @pre the controller was built for `s` (same robots, dt).
RunResult RunClosedLoop(const scenario::Scenario& s, nmpc::NmpcController& controller,
                        const nmpc::FormationState& start, const RunOptions& options = {});

}  // namespace coopmmr::sim
