#include "commands.hpp"

#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <iostream>

#include "builtin_scenarios.hpp"
#include "coopmmr/global/from_scenario.hpp"
#include "coopmmr/global/planner.hpp"
#include "coopmmr/io/atomic_file.hpp"
#include "coopmmr/io/plan_json.hpp"
#include "coopmmr/io/plan_svg.hpp"
#include "coopmmr/io/run_outputs.hpp"
#include "coopmmr/sim/closed_loop.hpp"
#include "coopmmr/sim/from_scenario.hpp"
#include "coopmmr/verify/verify.hpp"
#include "coopmmr/robot/formation.hpp"
#include "coopmmr/scenario/load.hpp"

namespace coopmmr::app {

namespace fs = std::filesystem;

namespace {

// A path to a file, or else the name of a built-in scenario.
scenario::Scenario Load(const std::string& what) {
  if (!fs::exists(what)) {
    for (const auto& b : BuiltinScenarios())
      if (what == b.name) return scenario::ParseScenario(b.yaml, std::string("<built-in ") + b.name + ">");
  }
  return scenario::LoadScenario(what);
}

// The nominal formation at the start, or a ScenarioError for the grasp that
// no arm posture can hold.
robot::FormationResult Formation(const scenario::Scenario& s) {
  robot::FormationResult f = robot::NominalFormation(s, s.object.start);
  if (f.status != robot::FormationStatus::kOk) {
    const std::string field = fmt::format("robots[{}].grasp", f.robot);
    throw scenario::ScenarioError(s.source, field, s.LineOf(field), f.message);
  }
  return f;
}

void PrepareOutDir(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error(fmt::format("cannot create output directory {}: {}", dir, ec.message()));
}

// The scenario and its nominal formation; false (and the message printed)
// for invalid input.
bool LoadWithFormation(const std::string& what, scenario::Scenario& s, robot::FormationResult& formation) {
  try {
    s = Load(what);
    formation = Formation(s);
    return true;
  } catch (const scenario::ScenarioError& e) {
    std::cerr << "coopmmr: invalid scenario: " << e.what() << "\n";
    return false;
  }
}

// plan.json and plan.svg; false (and the message printed) if they cannot be written.
bool WritePlanFiles(const std::string& dir, const scenario::Scenario& s, const global::GlobalPlan& plan,
                    const robot::FormationResult& formation) {
  try {
    PrepareOutDir(dir);
    io::WriteFileAtomically((fs::path(dir) / "plan.json").string(), io::PlanToJson(plan, formation.robots));
    io::WriteFileAtomically((fs::path(dir) / "plan.svg").string(), io::PlanToSvg(s, plan, formation.robots));
    return true;
  } catch (const std::exception& e) {
    std::cerr << "coopmmr: " << e.what() << "\n";
    return false;
  }
}

}  // namespace

int PlanCommand(const std::string& scenario_arg, const std::string& out_dir, const Verbosity& v) {
  scenario::Scenario s;
  robot::FormationResult formation;
  if (!LoadWithFormation(scenario_arg, s, formation)) return kExitInvalid;
  const double r_f = s.planner.has_formation_radius() ? s.planner.formation_radius : formation.radius;
  if (v.verbose)
    std::cerr << fmt::format("coopmmr: {} robots, formation radius {:.3f} m{}\n", s.robots.size(), r_f,
                             s.planner.has_formation_radius() ? " (from planner.formation_radius)" : "");
  const global::GlobalPlan plan = global::PlanGlobal(global::MakeGlobalProblem(s, r_f));
  if (!WritePlanFiles(out_dir, s, plan, formation)) return kExitInvalid;
  if (!v.quiet) std::cerr << (v.verbose ? plan.FullReport() : plan.BriefReport() + "\n");
  if (!plan.ok()) {
    std::cerr << "coopmmr: no plan: " << plan.reason << "\n";
    return kExitNoSolution;
  }
  return kExitOk;
}

namespace {

void WriteRunFiles(const std::string& dir, const scenario::Scenario& s, const sim::RunResult& run,
                   const global::GlobalPlan& plan, const Verbosity& v, bool* verified) {
  const std::string csv = (fs::path(dir) / "trajectory.csv").string();
  io::WriteFileAtomically(csv, io::TrajectoryToCsv(s, run));
  // Margins in the summary are the verifier's exact measurement of the file
  // just written, so summary.json and `coopmmr verify` cannot disagree.
  const verify::VerifyReport report = verify::VerifyRun(s, verify::ReadTrajectoryCsv(csv));
  io::WriteFileAtomically((fs::path(dir) / "summary.json").string(),
                          io::SummaryToJson(run, report, plan.ok() ? plan.path_length : 0.0));
  if (v.verbose || (!report.ok() && run.reached())) std::cerr << report.Table();
  *verified = report.ok();
}

}  // namespace

int RunCommand(const std::string& scenario_arg, const std::string& out_dir, const Verbosity& v, double solve_time_cap) {
  scenario::Scenario s;
  robot::FormationResult formation;
  if (!LoadWithFormation(scenario_arg.empty() ? std::string("paper_sim") : scenario_arg, s, formation))
    return kExitInvalid;
  if (!v.quiet && scenario_arg.empty()) std::cerr << "coopmmr: no scenario given: running the built-in paper_sim\n";
  const double r_f = s.planner.has_formation_radius() ? s.planner.formation_radius : formation.radius;
  const global::GlobalPlan plan = global::PlanGlobal(global::MakeGlobalProblem(s, r_f));
  if (!WritePlanFiles(out_dir, s, plan, formation)) return kExitInvalid;
  if (!v.quiet) std::cerr << plan.BriefReport() << "\n";

  const nmpc::FormationState start = sim::StartState(s, formation.robots);
  sim::RunResult run;
  if (!plan.ok()) {
    run.status = sim::RunStatus::kSolverFailures;
    run.reason = "no global plan: " + plan.reason;
    run.rows.push_back({0.0, start, {}});
    for (const auto& r : s.robots) run.rows.back().inputs.push_back(Eigen::VectorXd::Zero(r.type.num_inputs()));
  } else {
    const nmpc::FormationModel model = sim::MakeFormationModel(s, formation.robots);
    nmpc::ControllerOptions controller_options = sim::MakeControllerOptions(s);
    if (solve_time_cap > 0)
      controller_options.solver.max_cpu_time = controller_options.cold_start_max_cpu_time = solve_time_cap;
    nmpc::NmpcController controller(model, sim::MakeRoute(plan), controller_options, nmpc::MakeSolver(s.planner.solver));
    sim::RunOptions options;
    const int expected = static_cast<int>(std::ceil(plan.reference.duration() / s.planner.execute)) + 1;
    options.on_horizon = [&](const sim::HorizonRecord& h, double t, int k) {
      if (v.quiet) return;
      std::cerr << fmt::format("horizon {:>3} of ~{}: t = {:6.2f} s, solve {:.3f} s, {} iterations, {}\n", k, expected, t,
                               h.solve_time, h.iterations, h.status());
    };
    run = sim::RunClosedLoop(s, controller, start, options);
  }
  bool verified = false;
  try {
    WriteRunFiles(out_dir, s, run, plan, v, &verified);
  } catch (const std::exception& e) {
    std::cerr << "coopmmr: " << e.what() << "\n";
    return kExitInvalid;
  }
  if (!v.quiet) std::cerr << run.BriefReport() << "\n";
  if (!run.reached()) {
    std::cerr << "coopmmr: goal not reached: " << run.reason << "\n";
    return kExitNoSolution;
  }
  if (!verified) {
    std::cerr << "coopmmr: the executed motion fails verification (see the table above)\n";
    return kExitNoSolution;
  }
  return kExitOk;
}

int VerifyCommand(const std::string& scenario_arg, const std::string& dir, const Verbosity& v) {
  scenario::Scenario s;
  try {
    s = Load(scenario_arg);
  } catch (const scenario::ScenarioError& e) {
    std::cerr << "coopmmr: invalid scenario: " << e.what() << "\n";
    return kExitInvalid;
  }
  verify::VerifyReport report;
  try {
    report = verify::VerifyRun(s, verify::ReadTrajectoryCsv((fs::path(dir) / "trajectory.csv").string()));
  } catch (const std::exception& e) {
    std::cerr << "coopmmr: invalid run directory: " << e.what() << "\n";
    return kExitInvalid;
  }
  if (!v.quiet || !report.ok()) std::cout << report.Table();
  return report.ok() ? kExitOk : kExitNoSolution;
}

int ListScenariosCommand() {
  for (const auto& b : BuiltinScenarios()) std::cout << b.name << "\n";
  return kExitOk;
}

}  // namespace coopmmr::app
