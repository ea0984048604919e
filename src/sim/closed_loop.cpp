#include "coopmmr/sim/closed_loop.hpp"

#include <fmt/format.h>

#include <cmath>

#include "coopmmr/robot/dynamics.hpp"

namespace coopmmr::sim {

std::vector<nmpc::PredictedObstacle> MeasuredObstacles(const scenario::Scenario& s, double t) {
  std::vector<nmpc::PredictedObstacle> seen;
  for (const auto& o : s.dynamic_obstacles) {
    nmpc::PredictedObstacle m{o.PositionAt(t), o.VelocityAt(t), o.radius};
    m.time = t;
    seen.push_back(m);
  }
  return seen;
}

std::vector<Eigen::VectorXd> ZeroInputs(const scenario::Scenario& s) {
  std::vector<Eigen::VectorXd> u;
  for (const auto& r : s.robots) u.push_back(Eigen::VectorXd::Zero(r.type.num_inputs()));
  return u;
}

namespace {

bool AtGoal(const scenario::Scenario& s, const nmpc::FormationState& x) {
  return (x.object.xy() - s.object.goal.xy()).norm() <= s.planner.goal_tolerance;
}

}  // namespace

const char* ToString(RunStatus s) {
  switch (s) {
    case RunStatus::kReached: return "reached";
    case RunStatus::kTimeLimit: return "time_limit";
    case RunStatus::kSolverFailures: return "solver_failures";
  }
  return "failed";
}

std::string HorizonRecord::status() const {
  if (!executed) return "failed";
  if (backup) return "backup";
  return solver_status == solver::SolveStatus::kSolved || solver_status == solver::SolveStatus::kAcceptable ? "solved"
                                                                                                      : "feasible";
}

std::string RunResult::BriefReport() const {
  double total = 0.0, worst = 0.0;
  for (const auto& h : horizons) {
    total += h.solve_time;
    worst = std::max(worst, h.solve_time);
  }
  const double mean = horizons.empty() ? 0.0 : total / static_cast<double>(horizons.size());
  return fmt::format("{}{}: {:.2f} s simulated, {} horizons ({} not executed), solve mean {:.3f} s, max {:.3f} s",
                     ToString(status), reason.empty() ? "" : " (" + reason + ")",
                     rows.empty() ? 0.0 : rows.back().t, horizons.size(), failures, mean, worst);
}

RunResult RunClosedLoop(const scenario::Scenario& s, nmpc::NmpcController& controller,
                        const nmpc::FormationState& start, const RunOptions& options) {
  RunResult run;
  const double dt = s.planner.dt;
  const int ne = controller.options().execute_steps;
  nmpc::FormationState x = start;
  int step = 0;  // rows executed so far; t = step * dt keeps times exact multiples of dt
  int consecutive_failures = 0;
  nmpc::HorizonPlan preparation;  // of the coming horizon, made while the last plan executed
  auto t_of = [&](int k) { return k * dt; };
  auto add_row = [&](const nmpc::FormationState& state, std::vector<Eigen::VectorXd> u) {
    run.rows.push_back({t_of(step), state, std::move(u)});
  };

  while (true) {
    if (AtGoal(s, x)) {
      run.status = RunStatus::kReached;
      run.time_to_goal = t_of(step);
      break;
    }
    if (t_of(step) >= s.planner.max_time - 1e-9) {
      run.status = RunStatus::kTimeLimit;
      run.reason = fmt::format("max_time {:.1f} s reached {:.2f} m from the goal", s.planner.max_time,
                               (x.object.xy() - s.object.goal.xy()).norm());
      break;
    }
    const nmpc::HorizonPlan plan = controller.Plan(x, MeasuredObstacles(s, t_of(step)));
    HorizonRecord h;
    h.t0 = t_of(step);
    // Every program's set-up and solve: what the horizon waited for.
    h.solve_time = plan.solve.timing.total + plan.setup_seconds;
    h.setup_time = plan.setup_seconds;
    h.eval_time = plan.solve.timing.evaluation;
    h.linear_solver_time = plan.solve.timing.linear_solver;
    h.iterations = plan.solve.iterations;
    h.fell_back = plan.solve.fell_back;
    h.restorations = plan.solve.restorations;
    h.solver_status = plan.solve.status;
    h.executed = plan.executable;
    h.evasive = plan.evasive;
    h.elastic = plan.elastic;
    h.escape = plan.escape;
    h.retreat = plan.retreat;
    h.backup = plan.backup;
    h.max_violation = plan.ExecutedViolation();
    h.num_variables = plan.num_variables;
    h.num_constraints = plan.num_constraints;
    h.progress = controller.Progress(plan.nearest_index);
    h.region = plan.first_region;
    h.pulled = plan.pulled;
    h.kept_dynamic_margin = plan.kept_dynamic_margin;
    h.prepared = plan.prepared;
    h.preparation_time = preparation.solve.timing.total + preparation.setup_seconds;
    h.preparation_iterations = preparation.solve.iterations;
    preparation = {};
    run.horizons.push_back(h);
    if (options.on_horizon) options.on_horizon(h, t_of(step), static_cast<int>(run.horizons.size()));

    if (!plan.executable) {
      // Stop where we are for one step; the controller plans again from rest.
      ++run.failures;
      if (++consecutive_failures >= options.max_consecutive_failures) {
        run.status = RunStatus::kSolverFailures;
        run.reason = fmt::format("{} plans in a row failed (last solver status: {}) at t = {:.2f} s",
                                 consecutive_failures, solver::ToString(plan.solve.status), t_of(step));
        break;
      }
      add_row(x, ZeroInputs(s));
      ++step;
      continue;
    }
    consecutive_failures = 0;
    // While this plan's T_e executes, the next horizon's plan is prepared
    // (a robot computer would run it beside the execution).
    preparation = controller.Prepare(MeasuredObstacles(s, t_of(step)));
    for (int k = 0; k < ne && t_of(step) < s.planner.max_time - 1e-9; ++k) {
      const std::vector<Eigen::VectorXd>& u = plan.inputs[static_cast<std::size_t>(k)];
      add_row(x, u);
      nmpc::FormationState next;
      next.object = plan.states[static_cast<std::size_t>(k + 1)].object;  // held by the grasps
      for (std::size_t i = 0; i < s.robots.size(); ++i)
        next.robots.push_back(robot::Rk4Step<double>(s.robots[i].type.base_model, x.robots[i], u[i], dt));
      x = std::move(next);
      ++step;
      if (AtGoal(s, x)) break;
    }
  }
  add_row(x, ZeroInputs(s));
  return run;
}

}  // namespace coopmmr::sim
