// Two solver settings on the same horizon programs. The closed loop runs on
// setting A (the scenario's own); every program the controller hands A is
// solved with setting B as well, from the same start and warm multipliers,
// and B's answer is only recorded. Two closed-loop runs, one per setting,
// diverge after their first different solve (one plan moves the team
// elsewhere, and every later program differs), so their iteration means move
// by 10-30 % either way; here both settings meet exactly the same programs.
// No time caps: solves end on iteration limits, so the figures do not depend
// on the machine's load.
//
//   ./build/bench/solver_ab VARIANT SCENARIO...
//
// VARIANT: warm_barrier=X (warm starts begin at barrier X instead of the
// controller's), adaptive (Mehrotra's probing barrier), monotone (the
// default, for a check that A and B agree). SCENARIO: a shipped name or a
// YAML file.

#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <iostream>
#include <stdexcept>

#include "coopmmr/scenario/load.hpp"
#include "coopmmr/sim/closed_loop.hpp"
#include "coopmmr/sim/from_scenario.hpp"
#include "coopmmr/sim/pipeline.hpp"

using namespace coopmmr;

namespace {

using Variant = std::function<void(solver::SolverOptions&, bool warm_start)>;

Variant ParseVariant(const std::string& name) {
  if (name == "monotone") return [](solver::SolverOptions&, bool) {};
  if (name == "adaptive") return [](solver::SolverOptions& o, bool) { o.barrier = solver::BarrierStrategy::kAdaptive; };
  const std::string warm = "warm_barrier=";
  if (name.rfind(warm, 0) == 0) {
    const double mu = std::stod(name.substr(warm.size()));
    if (!(mu > 0)) throw std::invalid_argument("warm_barrier must be > 0");
    return [mu](solver::SolverOptions& o, bool warm_start) {
      if (warm_start) o.initial_barrier = mu;
    };
  }
  throw std::invalid_argument("unknown variant '" + name + "' (warm_barrier=X, adaptive, monotone)");
}

bool Converged(const solver::SolveResult& r) {
  return r.status == solver::SolveStatus::kSolved || r.status == solver::SolveStatus::kAcceptable;
}

struct Pair {
  solver::SolveResult a, b;
};

// Solves with A and returns A's result; solves with B beside it and keeps both.
class PairedSolver final : public solver::NlpSolver {
 public:
  PairedSolver(std::unique_ptr<solver::NlpSolver> inner, Variant variant, double warm_barrier)
      : inner_(std::move(inner)), variant_(std::move(variant)), warm_barrier_(warm_barrier) {}
  std::string name() const override { return inner_->name() + " (paired)"; }
  solver::SolveResult Solve(const solver::Nlp& nlp, const solver::SolverOptions& options,
                            const solver::Multipliers* warm) override {
    Pair p;
    p.a = inner_->Solve(nlp, options, warm);
    solver::SolverOptions b = options;
    // The controller marks a warm start by its own initial barrier.
    variant_(b, options.initial_barrier == warm_barrier_);
    p.b = inner_->Solve(nlp, b, warm);
    pairs_.push_back(p);
    return p.a;
  }
  const std::vector<Pair>& pairs() const { return pairs_; }

 private:
  std::unique_ptr<solver::NlpSolver> inner_;
  Variant variant_;
  double warm_barrier_;
  std::vector<Pair> pairs_;
};

scenario::Scenario Load(const std::string& name) {
  const std::string path = std::filesystem::exists(name) ? name : std::string(COOPMMR_SOURCE_DIR) + "/scenarios/" + name + ".yaml";
  return scenario::LoadScenario(path);
}

struct Side {
  int converged = 0, iterations = 0;
  double seconds = 0;
};

void Report(const std::string& scenario, const std::string& variant, const sim::RunResult& run,
            const std::vector<Pair>& pairs) {
  Side a, b;
  int fewer = 0, more = 0, only_a = 0, only_b = 0, cheaper = 0, dearer = 0;
  for (const Pair& p : pairs) {
    for (auto [side, r] : {std::pair{&a, &p.a}, std::pair{&b, &p.b}}) {
      side->converged += Converged(*r);
      side->iterations += r->iterations;
      side->seconds += r->timing.total;
    }
    fewer += p.b.iterations < p.a.iterations;
    more += p.b.iterations > p.a.iterations;
    only_a += Converged(p.a) && !Converged(p.b);
    only_b += Converged(p.b) && !Converged(p.a);
    if (Converged(p.a) && Converged(p.b)) {
      const double tolerance = 1e-6 * (1.0 + std::abs(p.a.cost));
      cheaper += p.b.cost < p.a.cost - tolerance;
      dearer += p.b.cost > p.a.cost + tolerance;
    }
  }
  const double n = std::max<double>(1.0, static_cast<double>(pairs.size()));
  fmt::print("| {} | {} | {} | {} | {}/{} | {}/{} | {:.1f} / {:.1f} | {:.3f} / {:.3f} | {} / {} | {} / {} | {} | {} |\n", scenario,
             variant, sim::ToString(run.status), pairs.size(), a.converged, b.converged, only_a, only_b, a.iterations / n,
             b.iterations / n, a.seconds / n, b.seconds / n, fewer, more, cheaper, dearer,
             run.reached() ? fmt::format("{:.2f} s", run.time_to_goal) : std::string("-"), run.horizons.size());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: solver_ab VARIANT SCENARIO...   (VARIANT: warm_barrier=X | adaptive | monotone)\n";
    return 2;
  }
  try {
    const std::string variant_name = argv[1];
    const Variant variant = ParseVariant(variant_name);
    fmt::print("| scenario | B | closed loop (on A) | programs | converged A/B | only A / only B | iterations A / B | s per solve A / B | B fewer / more iterations | B cheaper / dearer | arrival | horizons |\n");
    fmt::print("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (int i = 2; i < argc; ++i) {
      const scenario::Scenario s = Load(argv[i]);
      const sim::PlannedScenario planned = sim::PlanScenario(s, {});
      if (!planned.plan.ok()) throw std::runtime_error(planned.plan.reason);
      nmpc::ControllerOptions options = sim::MakeControllerOptions(s);
      options.solver.max_cpu_time = options.cold_start_max_cpu_time = 1e9;  // iteration limits only
      auto paired = std::make_unique<PairedSolver>(solver::MakeSolver(s.planner.solver), variant, options.warm_start_barrier);
      const PairedSolver* view = paired.get();
      const nmpc::FormationModel model = sim::MakeFormationModel(s, planned.formation.robots);  // the controller keeps a reference
      nmpc::NmpcController controller(model, sim::MakeRoute(planned.plan), options, std::move(paired));
      const sim::RunResult run = sim::RunClosedLoop(s, controller, sim::StartState(s, planned.formation.robots));
      Report(s.name, variant_name, run, view->pairs());
    }
  } catch (const std::exception& e) {
    std::cerr << "solver_ab: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
