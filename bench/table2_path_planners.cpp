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

#include "coopmmr/geometry/dilation.hpp"
#include "coopmmr/geometry/polygon.hpp"
#include "coopmmr/global/from_scenario.hpp"
#include "coopmmr/global/planner.hpp"
#include "coopmmr/robot/formation.hpp"
#include "coopmmr/scenario/load.hpp"

namespace {

using namespace coopmmr;
namespace ob = ompl::base;
namespace og = ompl::geometric;
namespace bg = boost::geometry;
using Clock = std::chrono::steady_clock;

struct Stats {
  std::vector<double> length, seconds;
  int failures = 0;
  static std::string MeanSd(const std::vector<double>& v, int digits) {
    if (v.empty()) return "-";
    double mean = 0, var = 0;
    for (double x : v) mean += x;
    mean /= static_cast<double>(v.size());
    for (double x : v) var += (x - mean) * (x - mean);
    const double sd = v.size() > 1 ? std::sqrt(var / static_cast<double>(v.size() - 1)) : 0.0;
    return fmt::format("{:.{}f} ± {:.{}f}", mean, digits, sd, digits);
  }
};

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

// OMPL in the plane, a state valid when the disc about it is clear: the
// point lies in our dilated free space (the same set our planner searches).
template <typename Planner>
Stats RunOmpl(const global::GlobalProblem& p, int runs, double time_limit, bool simplify) {
  std::vector<geometry::Polygon> obstacles;
  for (const auto& o : p.obstacles) obstacles.push_back(geometry::ToPolygon(o));
  const auto dilated = geometry::DilateObstacles(obstacles, p.formation_radius);
  const auto free = geometry::FreeSpace(p.workspace, dilated, p.formation_radius);
  Stats s;
  for (int i = 0; i < runs; ++i) {
    auto space = std::make_shared<ob::RealVectorStateSpace>(2);
    ob::RealVectorBounds bounds(2);
    bounds.setLow(0, p.workspace.min_corner().x());
    bounds.setHigh(0, p.workspace.max_corner().x());
    bounds.setLow(1, p.workspace.min_corner().y());
    bounds.setHigh(1, p.workspace.max_corner().y());
    space->setBounds(bounds);
    og::SimpleSetup ss(space);
    ss.setStateValidityChecker([&free](const ob::State* st) {
      const auto* v = st->as<ob::RealVectorStateSpace::StateType>();
      return bg::covered_by(geometry::Vec2(v->values[0], v->values[1]), free);
    });
    ss.getSpaceInformation()->setStateValidityCheckingResolution(0.002);  // 2 mm on a 10 m map
    ob::ScopedState<> start(space), goal(space);
    start[0] = p.start.x();
    start[1] = p.start.y();
    goal[0] = p.goal.x();
    goal[1] = p.goal.y();
    ss.setStartAndGoalStates(start, goal);
    ss.setPlanner(std::make_shared<Planner>(ss.getSpaceInformation()));
    const auto t0 = Clock::now();
    const ob::PlannerStatus status = ss.solve(time_limit);
    if (status != ob::PlannerStatus::EXACT_SOLUTION) {
      ++s.failures;
      continue;
    }
    if (simplify) ss.simplifySolution();
    const double dt = std::chrono::duration<double>(Clock::now() - t0).count();
    s.length.push_back(ss.getSolutionPath().length());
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
