// The offline stage's scaling with the map: random clutter (convex and
// concave obstacles, 40 % concave) from 2 to 600 obstacles, and any scenario
// files given, planned for compare's formation radius. Per map: vertices
// before and after dilation, our path length and the median of 5 warm runs
// of each stage (path, regions, reference), beside OMPL's RRT-Connect (first
// solution, simplified) and PRM* (1 s) for the same disc on the same
// dilated map, each 5 runs (median time, mean length).
//   ./build/bench/offline_scaling [scenario.yaml ...]

#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <iostream>

#include "ompl_baseline.hpp"
#include "coopmmr/global/from_scenario.hpp"
#include "coopmmr/robot/formation.hpp"
#include "coopmmr/scenario/load.hpp"
#include "coopmmr/scenario/random_map.hpp"

namespace {

using namespace coopmmr;
using namespace coopmmr::bench;

constexpr double kCompareRadius = 0.795;  // compare's r_f, m
constexpr int kRuns = 5;

double Median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double Mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return v.empty() ? std::nan("") : s / static_cast<double>(v.size());
}

int Vertices(const std::vector<geometry::VertexList>& obstacles) {
  int n = 0;
  for (const auto& o : obstacles) n += static_cast<int>(o.size());
  return n;
}

void Row(const std::string& name, const global::GlobalProblem& p) {
  std::vector<double> path, regions, reference, total;
  global::GlobalPlan plan;
  for (int k = 0; k < kRuns; ++k) {
    plan = global::PlanGlobal(p);
    path.push_back(plan.timing.path);
    regions.push_back(plan.timing.regions);
    reference.push_back(plan.timing.reference);
    total.push_back(plan.timing.path + plan.timing.regions + plan.timing.reference);
  }
  int dilated = 0;
  for (const auto& poly : plan.dilated_obstacles) {
    dilated += static_cast<int>(poly.outer().size()) - 1;
    for (const auto& h : poly.inners()) dilated += static_cast<int>(h.size()) - 1;
  }
  const Stats rrt = RunOmpl<og::RRTConnect>(p, kRuns, 30.0, true);
  const Stats prm = RunOmpl<og::PRMstar>(p, kRuns, 1.0, false);
  const auto ms = [](double s) { return fmt::format("{:.2f}", 1e3 * s); };
  const auto vs = [&](const Stats& s) {
    if (s.length.empty() || !plan.ok()) return std::string("-");
    return fmt::format("{:+.1f} %", 100.0 * (Mean(s.length) / plan.path_length - 1.0));
  };
  std::cout << fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} ({}/{}) | {} | {} ({}/{}) |\n", name,
                           p.obstacles.size(), Vertices(p.obstacles), dilated,
                           plan.ok() ? fmt::format("{:.2f}", plan.path_length) : std::string(ToString(plan.status)),
                           ms(Median(path)), ms(Median(regions)), ms(Median(reference)), ms(Median(total)),
                           ms(Median(rrt.seconds)), kRuns - rrt.failures, kRuns, vs(rrt), vs(prm), kRuns - prm.failures,
                           kRuns);
}

}  // namespace

int main(int argc, char** argv) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  ompl::RNG::setSeed(20261216);
  std::cout << fmt::format("Offline stage scaling, r_f = {} m unless the scenario sets its own; ours warm (median of {} "
                           "in-process runs), OMPL on the same dilated map ({} runs)\n\n",
                           kCompareRadius, kRuns, kRuns);
  std::cout << "| map | obstacles | vertices | dilated vertices | our path (m) | path (ms) | regions (ms) | reference (ms) "
               "| ours total (ms) | RRT-Connect + simplify (ms) | its length vs ours | PRM* 1 s: length vs ours |\n";
  std::cout << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (int n : {2, 5, 10, 30, 100, 300, 600}) {
    scenario::RandomMapOptions o;
    o.num_obstacles = n;
    o.start_clearance = kCompareRadius + 0.05;
    const auto m = scenario::GenerateRandomMap(static_cast<std::uint64_t>(1000 + n), o);
    global::GlobalProblem p{m.workspace, m.obstacles, m.start, m.goal, kCompareRadius};
    Row(fmt::format("random, {:.0f} m square", (m.workspace.max_corner() - m.workspace.min_corner()).x()), p);
  }
  for (int i = 1; i < argc; ++i) {
    const auto sc = scenario::LoadScenario(argv[i]);
    const double r_f =
        sc.planner.has_formation_radius() ? sc.planner.formation_radius : robot::NominalFormation(sc, sc.object.start).radius;
    Row(sc.name, global::MakeGlobalProblem(sc, r_f));
  }
  return 0;
}
