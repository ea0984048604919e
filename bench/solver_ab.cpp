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
// VARIANT (B; A is always the scenario's own setting):
//   monotone                 the default, for a check that A and B agree
//   trace                    the default with the solver's trace (print
//                            level 2) on stderr, and each program's rows
//   adaptive                 Mehrotra's probing barrier
//   perturb_after_perturbed  SolverOptions::perturb_after_perturbed on
//   textbook_inertia         perturb_after_perturbed off on every start (the
//                            controller turns it on for warm starts: B is
//                            the setting before ControllerOptions::
//                            warm_start_perturb_after_perturbed)
//   whole_kkt                SolverOptions::condense_inequalities off
//   warm_barrier=X           warm starts begin at barrier X
//   cold_push=X              plans from rest with bound_push X
//   decrease=X, power=X      the monotone barrier update's kappa and theta
//   acceptable_iter=X        SolverOptions::acceptable_iterations (warm_...: warm starts only)
// SCENARIO: a shipped name or a YAML file. The table goes to stdout, one
// line per program (start, status, iterations, factorisations) to stderr.

#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <iostream>
#include <stdexcept>

#include "coopmmr/nmpc/horizon_nlp.hpp"
#include "coopmmr/scenario/load.hpp"
#include "coopmmr/sim/closed_loop.hpp"
#include "coopmmr/sim/from_scenario.hpp"
#include "coopmmr/sim/pipeline.hpp"
#include "coopmmr/solver/retained_memory.hpp"

using namespace coopmmr;

namespace {

using Variant = std::function<void(solver::SolverOptions&, bool warm_start)>;

constexpr const char* kVariants =
    "monotone | trace | adaptive | perturb_after_perturbed | textbook_inertia | whole_kkt | warm_barrier=X | cold_push=X | decrease=X | power=X | "
    "acceptable_iter=X | warm_acceptable_iter=X";

Variant ParseVariant(const std::string& name) {
  if (name == "monotone") return [](solver::SolverOptions&, bool) {};
  if (name == "trace") return [](solver::SolverOptions& o, bool) { o.print_level = 2; };
  if (name == "adaptive") return [](solver::SolverOptions& o, bool) { o.barrier = solver::BarrierStrategy::kAdaptive; };
  if (name == "perturb_after_perturbed") return [](solver::SolverOptions& o, bool) { o.perturb_after_perturbed = true; };
  if (name == "textbook_inertia") return [](solver::SolverOptions& o, bool) { o.perturb_after_perturbed = false; };
  if (name == "whole_kkt") return [](solver::SolverOptions& o, bool) { o.condense_inequalities = false; };
  // KEY=X: one number, to the program starts the setting names.
  struct Numeric {
    const char* key;
    void (*set)(solver::SolverOptions&, double);
    enum { kAll, kWarm, kCold } starts;
  };
  static constexpr Numeric kNumeric[] = {
      {"warm_barrier=", [](solver::SolverOptions& o, double v) { o.initial_barrier = v; }, Numeric::kWarm},
      {"cold_push=", [](solver::SolverOptions& o, double v) { o.bound_push = v; }, Numeric::kCold},
      {"decrease=", [](solver::SolverOptions& o, double v) { o.barrier_decrease_factor = v; }, Numeric::kAll},
      {"power=", [](solver::SolverOptions& o, double v) { o.barrier_decrease_power = v; }, Numeric::kAll},
      {"acceptable_iter=", [](solver::SolverOptions& o, double v) { o.acceptable_iterations = static_cast<int>(v); }, Numeric::kAll},
      {"warm_acceptable_iter=", [](solver::SolverOptions& o, double v) { o.acceptable_iterations = static_cast<int>(v); }, Numeric::kWarm},
  };
  for (const Numeric& k : kNumeric) {
    const std::string key = k.key;
    if (name.rfind(key, 0) != 0) continue;
    const double v = std::stod(name.substr(key.size()));
    solver::SolverOptions check;
    k.set(check, v);
    if (std::string error; !check.IsValid(&error)) throw std::invalid_argument(name + ": " + error);
    return [k, v](solver::SolverOptions& o, bool warm_start) {
      if (k.starts == Numeric::kAll || (k.starts == Numeric::kWarm) == warm_start) k.set(o, v);
    };
  }
  throw std::invalid_argument("unknown variant '" + name + "' (" + kVariants + ")");
}

bool Converged(const solver::SolveResult& r) {
  return r.status == solver::SolveStatus::kSolved || r.status == solver::SolveStatus::kAcceptable;
}

struct Pair {
  solver::SolveResult a, b;
};

// For a trace: what each row of the program is, so the solver's "step cut
// by the bound of row R" lines can be read (HorizonNlp::RowKeys' layout).
void PrintRows(std::size_t program, const solver::Nlp& nlp) {
  const auto* horizon = dynamic_cast<const nmpc::HorizonNlp*>(&nlp);
  if (!horizon) return;
  std::fprintf(stderr, "rows of program %zu (%d variables): row kind robot step\n", program, nlp.num_variables());
  const std::vector<std::uint64_t>& keys = horizon->RowKeys();
  for (std::size_t r = 0; r < keys.size(); ++r) {
    const nmpc::HorizonNlp::RowKeyParts key = nmpc::HorizonNlp::DecodeKey(keys[r]);
    std::fprintf(stderr, "row %zu %d %d %d\n", r, key.kind, key.robot, key.step);
  }
}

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
    const bool warm_start = options.initial_barrier == warm_barrier_;
    variant_(b, warm_start);
    if (b.print_level > 0) PrintRows(pairs_.size(), nlp);
    p.b = inner_->Solve(nlp, b, warm);
    // One line per program on stderr: where the two settings differ.
    std::fprintf(stderr, "program %zu %s start: A %s %d iterations %d factorisations, B %s %d iterations %d factorisations\n",
                 pairs_.size(), warm_start ? "warm" : "cold", solver::ToString(p.a.status),
                 p.a.iterations, p.a.timing.factorizations, solver::ToString(p.b.status), p.b.iterations,
                 p.b.timing.factorizations);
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
  int converged = 0, iterations = 0, factorizations = 0;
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
      side->factorizations += r->timing.factorizations;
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
  fmt::print("| {} | {} | {} | {} | {}/{} | {}/{} | {:.1f} / {:.1f} | {:.1f} / {:.1f} | {:.3f} / {:.3f} | {} / {} | {} / {} | {} | {} |\n",
             scenario, variant, sim::ToString(run.status), pairs.size(), a.converged, b.converged, only_a, only_b,
             a.iterations / n, b.iterations / n, a.factorizations / n, b.factorizations / n, a.seconds / n, b.seconds / n, fewer, more, cheaper, dearer,
             run.reached() ? fmt::format("{:.2f} s", run.time_to_goal) : std::string("-"), run.horizons.size());
}

}  // namespace

int main(int argc, char** argv) {
  coopmmr::solver::RetainFreedMemory();  // as the CLI does: the same solve times
  if (argc < 3) {
    std::cerr << "usage: solver_ab VARIANT SCENARIO...   (VARIANT: " << kVariants << ")\n";
    return 2;
  }
  try {
    const std::string variant_name = argv[1];
    const Variant variant = ParseVariant(variant_name);
    fmt::print("| scenario | B | closed loop (on A) | programs | converged A/B | only A / only B | iterations A / B | factorisations A / B | s per solve A / B | B fewer / more iterations | B cheaper / dearer | arrival | horizons |\n");
    fmt::print("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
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
