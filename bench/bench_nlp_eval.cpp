// Cost of one horizon NLP's evaluations (Google Benchmark): values,
// Jacobian and Lagrangian Hessian of the paper_sim and compare horizons at
// the held-still starting point, the parts an interior-point iteration
// needs once (Hessian, Jacobian) or per line-search trial (values); and
// the numeric factorisation and a solve of its Newton matrix (issue 13's
// linear algebra), for teams of 2, 5 and 8 robots and horizons of 12 to 72
// steps, with the factor's size and multiply-adds as counters.
//
//   ./build/bench/bench_nlp_eval
//   ./build/bench/bench_nlp_eval --benchmark_filter=Newton
//   ./build/bench/bench_nlp_eval --benchmark_filter=InteriorPointSolve

#include <benchmark/benchmark.h>

#include "coopmmr/global/from_scenario.hpp"
#include "coopmmr/nmpc/controller.hpp"
#include "coopmmr/scenario/load.hpp"
#include "coopmmr/sim/from_scenario.hpp"
#include "coopmmr/solver/kkt_system.hpp"
#include "coopmmr/solver/nlp_solver.hpp"

using namespace coopmmr;

namespace {

struct Fixture {
  scenario::Scenario scenario;
  nmpc::FormationModel model;
  std::unique_ptr<nmpc::HorizonNlp> nlp;
  std::vector<double> x, lambda;
};

Fixture& Get(const std::string& name, int steps = 0) {
  static std::map<std::pair<std::string, int>, std::unique_ptr<Fixture>> cache;
  auto& f = cache[{name, steps}];
  if (f) return *f;
  f = std::make_unique<Fixture>();
  f->scenario = scenario::LoadScenario(std::string(COOPMMR_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
  const auto formation = robot::NominalFormation(f->scenario, f->scenario.object.start);
  const auto plan = global::PlanGlobal(global::MakeGlobalProblem(f->scenario, formation.radius));
  f->model = sim::MakeFormationModel(f->scenario, formation.robots);
  const auto options = sim::MakeControllerOptions(f->scenario);
  const nmpc::Route route = sim::MakeRoute(plan);
  nmpc::HorizonData data;
  data.steps = steps > 0 ? steps : options.horizon_steps;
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

// The Newton matrix an iteration factorises (solver::KktSystem: AMD order,
// simplicial LDL^T), every row of the program kept, primal diagonal 1,
// row diagonal 1e-2 for inequalities (the barrier's) and 1e-8 for
// equalities (the static regularisation). The values do not change the
// work: the factorisation does not pivot.
struct Newton {
  std::unique_ptr<solver::KktSystem> kkt;
  std::vector<double> hessian, jacobian;
  Eigen::VectorXd p, d;
};

Newton MakeNewton(const Fixture& f) {
  const solver::Nlp& nlp = *f.nlp;
  const int n = nlp.num_variables(), m = nlp.num_constraints();
  Newton k;
  k.kkt = std::make_unique<solver::KktSystem>(n, m, nlp.HessianPattern(), nlp.JacobianPattern());
  k.hessian.resize(static_cast<std::size_t>(nlp.HessianPattern().size()));
  k.jacobian.resize(static_cast<std::size_t>(nlp.JacobianPattern().size()));
  nlp.HessianValues(f.x.data(), 1.0, f.lambda.data(), k.hessian.data());
  nlp.JacobianValues(f.x.data(), k.jacobian.data());
  std::vector<double> x_lo(static_cast<std::size_t>(n)), x_hi(x_lo), g_lo(static_cast<std::size_t>(m)), g_hi(g_lo);
  nlp.Bounds(x_lo.data(), x_hi.data(), g_lo.data(), g_hi.data());
  k.p = Eigen::VectorXd::Ones(n);
  k.d.resize(m);
  for (int r = 0; r < m; ++r) k.d[r] = g_lo[static_cast<std::size_t>(r)] == g_hi[static_cast<std::size_t>(r)] ? 1e-8 : 1e-2;
  return k;
}

void NewtonFactorize(benchmark::State& state, const std::string& name) {
  Newton k = MakeNewton(Get(name, static_cast<int>(state.range(0))));
  for (auto _ : state) benchmark::DoNotOptimize(k.kkt->Factorize(k.hessian.data(), 1.0, k.jacobian.data(), k.p, k.d, nullptr));
  state.counters["size"] = k.kkt->size();
  state.counters["nnz_L"] = static_cast<double>(k.kkt->FactorNonZeros());
  state.counters["multiply_adds"] = k.kkt->FactorMultiplyAdds();
}

void NewtonSolve(benchmark::State& state, const std::string& name) {
  Newton k = MakeNewton(Get(name, static_cast<int>(state.range(0))));
  k.kkt->Factorize(k.hessian.data(), 1.0, k.jacobian.data(), k.p, k.d, nullptr);
  const Eigen::VectorXd rhs = Eigen::VectorXd::Ones(k.kkt->size());
  for (auto _ : state) benchmark::DoNotOptimize(k.kkt->Solve(rhs, k.d, 0.0, 0));
}

// One whole solve by our interior-point solver of the program above from
// its held-still start (a plan from rest; no time cap): what the solver's
// linear algebra and evaluations cost together, with its iterations.
// Argument: SolverOptions::condense_inequalities (1) or not (0).
void InteriorPointSolve(benchmark::State& state, const std::string& name) {
  Fixture& f = Get(name);
  f.nlp->SetInitialPoint(f.x);
  solver::SolverOptions options;
  options.condense_inequalities = state.range(0) != 0;
  options.max_cpu_time = 1e3;
  options.max_iterations = 500;
  const auto solver = solver::MakeInteriorPointSolver();
  solver::SolveResult r;
  for (auto _ : state) r = solver->Solve(*f.nlp, options);
  state.counters["iterations"] = r.iterations;
  state.counters["factorizations"] = r.timing.factorizations;
  state.counters["linear_solver_s"] = r.timing.linear_solver;
  state.counters["evaluation_s"] = r.timing.evaluation;
  state.counters["solved"] = r.converged() ? 1 : 0;
}

}  // namespace

BENCHMARK_CAPTURE(InteriorPointSolve, compare, std::string("compare"))->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(InteriorPointSolve, paper_sim, std::string("paper_sim"))->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(InteriorPointSolve, eight_robots, std::string("eight_robots"))->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(NewtonFactorize, compare, std::string("compare"))->Arg(36)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(NewtonFactorize, eight_robots, std::string("eight_robots"))->Arg(36)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(NewtonFactorize, paper_sim, std::string("paper_sim"))
    ->Arg(12)->Arg(24)->Arg(36)->Arg(48)->Arg(72)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(NewtonSolve, compare, std::string("compare"))->Arg(36)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(NewtonSolve, paper_sim, std::string("paper_sim"))->Arg(36)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(Values, compare, std::string("compare"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(Jacobian, compare, std::string("compare"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(Hessian, compare, std::string("compare"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(Values, paper_sim, std::string("paper_sim"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(Jacobian, paper_sim, std::string("paper_sim"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(Hessian, paper_sim, std::string("paper_sim"))->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
