#pragma once
// The sampling baselines of the offline benchmarks: OMPL's planners in the
// plane for a disc of radius r_f, valid where our dilated free space is (the
// same set our planner searches), and mean +- sd of their runs.

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/SimpleSetup.h>

#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <string>
#include <vector>

#include "coopmmr/geometry/dilation.hpp"
#include "coopmmr/geometry/polygon.hpp"
#include "coopmmr/global/planner.hpp"

namespace coopmmr::bench {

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

// OMPL in the plane, a state valid when the disc about it is clear: the
// point lies in our dilated free space (the same set our planner searches).
template <typename Planner>
Stats RunOmpl(const global::GlobalProblem& p, int runs, double time_limit, bool simplify, double resolution = 0.002) {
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
    // A fraction of the space's extent: 0.002 is 2 cm on a 10 m map.
    ss.getSpaceInformation()->setStateValidityCheckingResolution(resolution);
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

}  // namespace coopmmr::bench
