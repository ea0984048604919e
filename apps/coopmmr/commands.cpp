#include "commands.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <iostream>

#include "builtin_scenarios.hpp"
#include "progress.hpp"
#include "coopmmr/global/planner.hpp"
#include "coopmmr/io/atomic_file.hpp"
#include "coopmmr/io/plan_json.hpp"
#include "coopmmr/io/plan_svg.hpp"
#include "coopmmr/io/report_html.hpp"
#include "coopmmr/io/run_outputs.hpp"
#include "coopmmr/io/snapshot_png.hpp"
#include "coopmmr/sim/pipeline.hpp"
#include "coopmmr/verify/verify.hpp"
#include "coopmmr/scenario/import_map.hpp"
#include "coopmmr/scenario/load.hpp"

namespace coopmmr::app {

namespace fs = std::filesystem;

namespace {

// The text of a scenario file, or else of a built-in scenario, and the
// name messages give it.
struct ScenarioSource {
  std::string text, name;
};

ScenarioSource Source(const std::string& what) {
  if (!fs::exists(what)) {
    for (const auto& b : BuiltinScenarios())
      if (what == b.name) return {b.yaml, std::string("<built-in ") + b.name + ">"};
  }
  return {scenario::ReadScenarioText(what), what};
}

scenario::Scenario Load(const std::string& what) {
  const ScenarioSource source = Source(what);
  return scenario::ParseScenario(source.text, source.name);
}

void PrepareOutDir(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error(fmt::format("cannot create output directory {}: {}", dir, ec.message()));
}

// The scenario and its offline plan; false (and the message printed) for
// invalid input.
bool LoadAndPlan(const std::string& what, scenario::Scenario& s, sim::PlannedScenario& planned, int threads) {
  try {
    s = Load(what);
    global::GlobalPlannerOptions options;
    options.threads = threads;
    planned = sim::PlanScenario(s, options);
  } catch (const scenario::ScenarioError& e) {
    std::cerr << "coopmmr: invalid scenario: " << e.what() << "\n";
    return false;
  }
  if (planned.plan.status == global::GlobalPlanStatus::kInvalidProblem) {
    std::cerr << "coopmmr: invalid scenario: " << s.source << ": planner: " << planned.plan.reason << "\n";
    return false;
  }
  return true;
}

// plan.json and plan.svg; false (and the message printed) if they cannot be written.
// `reproducible` writes timing_s as zeros: the one part of plan.json that
// differs between runs of the same scenario.
bool WritePlanFiles(const std::string& dir, const scenario::Scenario& s, const sim::PlannedScenario& planned,
                    bool reproducible) {
  try {
    PrepareOutDir(dir);
    const auto& robots = planned.formation.robots;
    global::GlobalPlan written = planned.plan;
    if (reproducible) written.timing = {};
    io::WriteFileAtomically((fs::path(dir) / "plan.json").string(), io::PlanToJson(written, robots));
    io::WriteFileAtomically((fs::path(dir) / "plan.svg").string(), io::PlanToSvg(s, planned.plan, robots));
    return true;
  } catch (const std::exception& e) {
    std::cerr << "coopmmr: " << e.what() << "\n";
    return false;
  }
}

}  // namespace

int PlanCommand(const std::string& scenario_arg, const std::string& out_dir, const Verbosity& v, bool reproducible,
                int threads) {
  scenario::Scenario s;
  sim::PlannedScenario planned;
  if (!LoadAndPlan(scenario_arg, s, planned, threads)) return kExitInvalid;
  if (v.verbose)
    std::cerr << fmt::format("coopmmr: {} robots, formation radius {:.3f} m{}\n", s.robots.size(), planned.formation_radius,
                             s.planner.has_formation_radius() ? " (from planner.formation_radius)" : "");
  if (!WritePlanFiles(out_dir, s, planned, reproducible)) return kExitInvalid;
  const global::GlobalPlan& plan = planned.plan;
  if (!v.quiet) std::cerr << (v.verbose ? plan.FullReport() : plan.BriefReport() + "\n");
  if (!plan.ok()) {
    std::cerr << "coopmmr: no plan: " << plan.reason << "\n";
    return kExitNoSolution;
  }
  return kExitOk;
}

namespace {

// trajectory.csv, summary.json, report.html and the snapshots; returns
// whether the executed motion passed the verifier.
bool WriteRunFiles(const std::string& dir, const scenario::Scenario& s, const sim::RunResult& run,
                   const global::GlobalPlan& plan, const Verbosity& v, const std::vector<double>& snapshots) {
  const fs::path d(dir);
  const io::MeasuredRun m = io::MeasureRun(s, run, plan.ok() ? plan.path_length : 0.0);
  io::WriteFileAtomically((d / "trajectory.csv").string(), io::TableToCsv(m.table));
  io::WriteFileAtomically((d / "summary.json").string(), m.summary_json);
  io::WriteFileAtomically((d / "report.html").string(), io::RunReportHtml(s, plan, run, m.measured, m.summary_json));
  for (double t : snapshots) {
    const std::string name = SnapshotName(t);
    io::WriteSnapshotPng((d / name).string(), s, plan, run, t);
    if (v.verbose) std::cerr << "coopmmr: wrote " << (d / name).string() << "\n";
  }
  if (v.verbose || (!m.measured.ok() && run.reached())) std::cerr << m.measured.Table();
  return m.measured.ok();
}

}  // namespace

namespace {
constexpr double kUnlimitedSeconds = 1e9;  // "no cap" for the solver
}  // namespace

std::string SnapshotName(double t) { return fmt::format("snapshot_t{:07.2f}.png", t); }

int RunCommand(const std::string& scenario_arg, const std::string& out_dir, const Verbosity& v, const RunFlags& flags) {
  scenario::Scenario s;
  sim::PlannedScenario planned;
  if (!LoadAndPlan(scenario_arg.empty() ? std::string("paper_sim") : scenario_arg, s, planned, flags.threads))
    return kExitInvalid;
  if (!v.quiet && scenario_arg.empty()) std::cerr << "coopmmr: no scenario given: running the built-in paper_sim\n";
  if (!WritePlanFiles(out_dir, s, planned, flags.reproducible)) return kExitInvalid;
  const global::GlobalPlan& plan = planned.plan;
  if (!v.quiet) std::cerr << plan.BriefReport() << "\n";

  Progress progress(plan.ok() ? sim::ExpectedHorizons(s, plan) : 1, !v.verbose && Progress::StderrIsTerminal());
  sim::RunScenarioOptions options;
  // Reproducible: only iteration limits end a solve, so the machine's speed
  // cannot change the trajectory.
  options.solve_time_cap = flags.reproducible ? kUnlimitedSeconds : flags.solve_time_cap;
  options.adjust_controller = [&](nmpc::ControllerOptions& o) {
    if (flags.standing_safe_seconds > 0) o.standing_safe_seconds = flags.standing_safe_seconds;
    o.prepare_next_plan = !flags.no_preparation;
  };
  options.on_horizon = [&](const sim::HorizonRecord& h, double t, int k) {
    if (!v.quiet) progress.Update(k, t, h.solve_time, h.iterations, h.status());
  };
  const sim::RunResult run = sim::RunScenario(s, planned, options);
  progress.Finish();
  bool verified = false;
  try {
    verified = WriteRunFiles(out_dir, s, run, plan, v, flags.snapshots);
  } catch (const std::exception& e) {
    std::cerr << "coopmmr: " << e.what() << "\n";
    return kExitInvalid;
  }
  if (!v.quiet) std::cerr << run.BriefReport() << "\n" << "coopmmr: report: " << (fs::path(out_dir) / "report.html").string() << "\n";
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

namespace {


// Cells the import had to keep free: what the lost shares are of.
double FreeByRule(const scenario::ImportStats& st) {
  return static_cast<double>(st.cols) * st.rows - static_cast<double>(st.blocked_cells);
}

}  // namespace

int ImportMapCommand(const std::string& map_yaml, const ImportMapFlags& f, const Verbosity& v) {
  scenario::ImportedMap imported;
  try {
    const ScenarioSource source = Source(f.template_scenario);
    const scenario::OccupancyMap map = scenario::LoadOccupancyMap(map_yaml);
    scenario::ImportMapOptions o;
    o.start = {f.start.at(0), f.start.at(1)};
    o.goal = {f.goal.at(0), f.goal.at(1)};
    o.unknown_is_free = f.unknown_free;
    o.tolerance = f.tolerance;
    o.output_path = f.out;
    imported = scenario::ImportMap(map, source.text, source.name, o);
  } catch (const scenario::ScenarioError& e) {
    std::cerr << "coopmmr: invalid input: " << e.what() << "\n";
    return kExitInvalid;
  }
  try {
    const fs::path parent = fs::path(f.out).parent_path();
    if (!parent.empty()) PrepareOutDir(parent.string());
    io::WriteFileAtomically(f.out, imported.yaml);
  } catch (const std::exception& e) {
    std::cerr << "coopmmr: " << e.what() << "\n";
    return kExitInvalid;
  }
  const scenario::ImportStats& st = imported.stats;
  if (!v.quiet)
    std::cerr << fmt::format(
        "coopmmr: {} x {} cells ({} free, {} occupied, {} unknown, treated as {}) -> {} polygons, {} vertices; "
        "{:.2f} % of the free area inside them ({} free cells, {:.2f} %, by centre); {:.3f} s\n"
        "coopmmr: wrote {}; next: coopmmr run {} --out DIR\n",
        st.cols, st.rows, st.free_cells, st.occupied_cells,
        st.unknown_cells, f.unknown_free ? "free" : "obstacles", st.polygons, st.vertices, 100.0 * st.free_area_lost,
        st.free_cells_lost, 100.0 * static_cast<double>(st.free_cells_lost) / std::max(1.0, FreeByRule(st)),
        st.seconds, f.out, f.out);
  return kExitOk;
}

int ListScenariosCommand() {
  for (const auto& b : BuiltinScenarios()) std::cout << b.name << "\n";
  return kExitOk;
}

}  // namespace coopmmr::app
