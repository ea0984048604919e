// Offline stage timings: each stage on paper_sim, and the whole stage on
// generated clutter maps of 10, 30, 100 and 300 obstacles (how cost grows).
//   ./build/bench/bench_offline --benchmark_min_time=0.5

#include <benchmark/benchmark.h>

#include "coopmmr/geometry/dilation.hpp"
#include "coopmmr/geometry/polygon.hpp"
#include "coopmmr/geometry/visibility_graph.hpp"
#include "coopmmr/global/from_scenario.hpp"
#include "coopmmr/global/planner.hpp"
#include "coopmmr/robot/formation.hpp"
#include "coopmmr/scenario/load.hpp"
#include "coopmmr/scenario/random_map.hpp"

namespace {

using namespace coopmmr;

const global::GlobalProblem& PaperSim() {
  static const global::GlobalProblem p = [] {
    const auto s = scenario::LoadScenario(std::string(COOPMMR_SOURCE_DIR) + "/scenarios/paper_sim.yaml");
    return global::MakeGlobalProblem(s, robot::NominalFormation(s, s.object.start).radius);
  }();
  return p;
}

void BM_PaperSim_WholeOfflineStage(benchmark::State& state) {
  global::GlobalPlan plan;
  for (auto _ : state) benchmark::DoNotOptimize(plan = global::PlanGlobal(PaperSim()));
  state.counters["path_ms"] = 1e3 * plan.timing.path;
  state.counters["regions_ms"] = 1e3 * plan.timing.regions;
  state.counters["reference_ms"] = 1e3 * plan.timing.reference;
  state.counters["segments"] = static_cast<double>(plan.regions.size());
}
BENCHMARK(BM_PaperSim_WholeOfflineStage)->Unit(benchmark::kMicrosecond);

void BM_PaperSim_Dilation(benchmark::State& state) {
  std::vector<geometry::Polygon> obs;
  for (const auto& o : PaperSim().obstacles) obs.push_back(geometry::ToPolygon(o));
  for (auto _ : state) {
    auto d = geometry::DilateObstacles(obs, PaperSim().formation_radius);
    benchmark::DoNotOptimize(geometry::FreeSpace(PaperSim().workspace, d, PaperSim().formation_radius));
  }
}
BENCHMARK(BM_PaperSim_Dilation)->Unit(benchmark::kMicrosecond);

void BM_PaperSim_VisibilityGraphSearch(benchmark::State& state) {
  std::vector<geometry::Polygon> obs;
  for (const auto& o : PaperSim().obstacles) obs.push_back(geometry::ToPolygon(o));
  const auto d = geometry::DilateObstacles(obs, PaperSim().formation_radius);
  const auto f = geometry::FreeSpace(PaperSim().workspace, d, PaperSim().formation_radius);
  for (auto _ : state) benchmark::DoNotOptimize(geometry::ShortestPath(f, PaperSim().start, PaperSim().goal));
}
BENCHMARK(BM_PaperSim_VisibilityGraphSearch)->Unit(benchmark::kMicrosecond);

void BM_Clutter_WholeOfflineStage(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  std::vector<global::GlobalProblem> problems;
  for (std::uint64_t seed = 1; problems.size() < 5 && seed < 200; ++seed) {
    const auto m = scenario::GenerateRandomMap(seed, {.num_obstacles = n, .start_clearance = 0.3});
    global::GlobalProblem p{m.workspace, m.obstacles, m.start, m.goal, 0.3, 0.15, 0.25};
    if (global::PlanGlobal(p).ok()) problems.push_back(p);
  }
  std::size_t i = 0;
  double path = 0, regions = 0;
  int runs = 0;
  for (auto _ : state) {
    const auto plan = global::PlanGlobal(problems[i++ % problems.size()]);
    path += plan.timing.path;
    regions += plan.timing.regions;
    ++runs;
  }
  state.counters["path_ms"] = 1e3 * path / runs;
  state.counters["regions_ms"] = 1e3 * regions / runs;
}
BENCHMARK(BM_Clutter_WholeOfflineStage)->Arg(10)->Arg(30)->Arg(100)->Arg(300)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
