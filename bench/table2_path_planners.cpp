// The paper's Table 2 for this implementation: path length and computation
// time, mean +- sd over 10 runs, for our offline stage beside OMPL's
// RRT-Connect and PRM* planning for the same disc of radius r_f on the same
// map, with our geometry (the dilated free space) as their validity checker.
//   ./build/bench/table2_path_planners [scenario.yaml ...]
// Prints a markdown table.

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <iostream>

#include "ompl_baseline.hpp"
#include "coopmmr/geometry/dilation.hpp"
#include "coopmmr/geometry/polygon.hpp"
#include "coopmmr/global/from_scenario.hpp"
#include "coopmmr/global/planner.hpp"
#include "coopmmr/robot/formation.hpp"
#include "coopmmr/scenario/load.hpp"

namespace {

using namespace coopmmr;
using namespace coopmmr::bench;

Stats RunOurs(const global::GlobalProblem& p, int runs) {
  Stats s;
  for (int i = 0; i < runs; ++i) {
    const auto t0 = Clock::now();
    const auto plan = global::PlanGlobal(p);
    const double dt = std::chrono::duration<double>(Clock::now() - t0).count();
    if (!plan.ok()) {
      ++s.failures;
      continue;
    }
    s.length.push_back(plan.path_length);
    s.seconds.push_back(dt);
  }
  return s;
}

void Row(const std::string& name, const Stats& s, int runs) {
  std::cout << fmt::format("| {} | {} | {} | {}/{} |\n", name, Stats::MeanSd(s.length, 2), Stats::MeanSd(s.seconds, 4),
                           runs - s.failures, runs);
}

}  // namespace

int main(int argc, char** argv) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  ompl::RNG::setSeed(20261214);  // the runs differ from each other, the table from run to run does not
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) files.emplace_back(argv[i]);
  if (files.empty()) files.push_back(std::string(COOPMMR_SOURCE_DIR) + "/scenarios/paper_sim.yaml");
  const int runs = 10;
  for (const std::string& f : files) {
    const auto sc = scenario::LoadScenario(f);
    const auto formation = robot::NominalFormation(sc, sc.object.start);
    const double r_f = sc.planner.has_formation_radius() ? sc.planner.formation_radius : formation.radius;
    const auto p = global::MakeGlobalProblem(sc, r_f);
    std::cout << fmt::format("\n### {} (r_f = {:.3f} m, {} runs each)\n\n", sc.name, r_f, runs);
    std::cout << "| planner | path length mean ± sd (m) | computation time mean ± sd (s) | solved |\n";
    std::cout << "|---|---|---|---|\n";
    Row("coopmmr (path + regions + reference)", RunOurs(p, runs), runs);
    Row("OMPL RRT-Connect (raw path)", RunOmpl<og::RRTConnect>(p, runs, 10.0, false), runs);
    Row("OMPL RRT-Connect + simplifier", RunOmpl<og::RRTConnect>(p, runs, 10.0, true), runs);
    Row("OMPL PRM* (1 s budget, path only)", RunOmpl<og::PRMstar>(p, runs, 1.0, false), runs);
  }
  return 0;
}
