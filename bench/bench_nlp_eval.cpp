// Cost of one horizon NLP's evaluations (Google Benchmark): values,
// Jacobian and Lagrangian Hessian of the paper_sim and compare horizons at
// the held-still starting point, the parts an interior-point iteration
// needs once (Hessian, Jacobian) or per line-search trial (values).
//
//   ./build/bench/bench_nlp_eval

#include <benchmark/benchmark.h>

#include "coopmmr/global/from_scenario.hpp"
#include "coopmmr/nmpc/controller.hpp"
#include "coopmmr/scenario/load.hpp"
#include "coopmmr/sim/from_scenario.hpp"

using namespace coopmmr;

namespace {

struct Fixture {
  scenario::Scenario scenario;
  nmpc::FormationModel model;
  std::unique_ptr<nmpc::HorizonNlp> nlp;
  std::vector<double> x, lambda;
};

Fixture& Get(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Fixture>> cache;
  auto& f = cache[name];
  if (f) return *f;
  f = std::make_unique<Fixture>();
  f->scenario = scenario::LoadScenario(std::string(COOPMMR_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
  const auto formation = robot::NominalFormation(f->scenario, f->scenario.object.start);
  const auto plan = global::PlanGlobal(global::MakeGlobalProblem(f->scenario, formation.radius));
  f->model = sim::MakeFormationModel(f->scenario, formation.robots);
  const auto options = sim::MakeControllerOptions(f->scenario);
  const nmpc::Route route = sim::MakeRoute(plan);
  nmpc::HorizonData data;
  data.steps = options.horizon_steps;
  data.initial = sim::StartState(f->scenario, formation.robots);
  for (int k = 0; k <= data.steps; ++k) {
    data.reference.push_back(route.samples[static_cast<std::size_t>(std::min<int>(k, static_cast<int>(route.samples.size()) - 1))]);
    data.faces.push_back(nmpc::FacesOf(route.regions[static_cast<std::size_t>(route.sample_region[0])]));
  }
  std::vector<nmpc::FormationState> states(static_cast<std::size_t>(data.steps + 1), data.initial);
  std::vector<std::vector<Eigen::VectorXd>> inputs(static_cast<std::size_t>(data.steps));
  for (auto& u : inputs)
    for (const auto& r : f->model.robots) u.push_back(Eigen::VectorXd::Constant(r.num_inputs(), 0.01));
  f->nlp = std::make_unique<nmpc::HorizonNlp>(f->model, data);
  f->x = f->nlp->Pack(states, inputs);
  f->lambda.assign(static_cast<std::size_t>(f->nlp->num_constraints()), 0.5);
  return *f;
}

void Values(benchmark::State& state, const std::string& name) {
  Fixture& f = Get(name);
  std::vector<double> g(static_cast<std::size_t>(f.nlp->num_constraints()));
  for (auto _ : state) {
    f.nlp->Constraints(f.x.data(), g.data());
    benchmark::DoNotOptimize(g.data());
  }
}

void Jacobian(benchmark::State& state, const std::string& name) {
  Fixture& f = Get(name);
  std::vector<double> v(static_cast<std::size_t>(f.nlp->JacobianPattern().size()));
  for (auto _ : state) {
    f.nlp->JacobianValues(f.x.data(), v.data());
    benchmark::DoNotOptimize(v.data());
  }
}

void Hessian(benchmark::State& state, const std::string& name) {
  Fixture& f = Get(name);
  std::vector<double> v(static_cast<std::size_t>(f.nlp->HessianPattern().size()));
  for (auto _ : state) {
    f.nlp->HessianValues(f.x.data(), 1.0, f.lambda.data(), v.data());
    benchmark::DoNotOptimize(v.data());
  }
}

}  // namespace

BENCHMARK_CAPTURE(Values, compare, std::string("compare"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(Jacobian, compare, std::string("compare"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(Hessian, compare, std::string("compare"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(Values, paper_sim, std::string("paper_sim"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(Jacobian, paper_sim, std::string("paper_sim"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(Hessian, paper_sim, std::string("paper_sim"))->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
