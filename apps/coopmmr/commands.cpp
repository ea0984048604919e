#include "commands.hpp"

#include <filesystem>
#include <fmt/format.h>
#include <iostream>

#include "builtin_scenarios.hpp"
#include "coopmmr/global/from_scenario.hpp"
#include "coopmmr/global/planner.hpp"
#include "coopmmr/io/atomic_file.hpp"
#include "coopmmr/io/plan_json.hpp"
#include "coopmmr/io/plan_svg.hpp"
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

}  // namespace

int PlanCommand(const std::string& scenario_arg, const std::string& out_dir, const Verbosity& v) {
  scenario::Scenario s;
  robot::FormationResult formation;
  try {
    s = Load(scenario_arg);
    formation = Formation(s);
  } catch (const scenario::ScenarioError& e) {
    std::cerr << "coopmmr: invalid scenario: " << e.what() << "\n";
    return kExitInvalid;
  }
  const double r_f = s.planner.has_formation_radius() ? s.planner.formation_radius : formation.radius;
  if (v.verbose)
    std::cerr << fmt::format("coopmmr: {} robots, formation radius {:.3f} m{}\n", s.robots.size(), r_f,
                             s.planner.has_formation_radius() ? " (from planner.formation_radius)" : "");
  const global::GlobalPlan plan = global::PlanGlobal(global::MakeGlobalProblem(s, r_f));
  try {
    PrepareOutDir(out_dir);
    io::WriteFileAtomically((fs::path(out_dir) / "plan.json").string(), io::PlanToJson(plan, formation.robots));
    io::WriteFileAtomically((fs::path(out_dir) / "plan.svg").string(), io::PlanToSvg(s, plan, formation.robots));
  } catch (const std::exception& e) {
    std::cerr << "coopmmr: " << e.what() << "\n";
    return kExitInvalid;
  }
  if (!v.quiet) std::cerr << (v.verbose ? plan.FullReport() : plan.BriefReport() + "\n");
  if (!plan.ok()) {
    std::cerr << "coopmmr: no plan: " << plan.reason << "\n";
    return kExitNoSolution;
  }
  return kExitOk;
}

int ListScenariosCommand() {
  for (const auto& b : BuiltinScenarios()) std::cout << b.name << "\n";
  return kExitOk;
}

}  // namespace coopmmr::app
