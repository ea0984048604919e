// What every backend shares: statuses, option checks, the fallback chain
// and the choice by name.

#include <cmath>
#include "coopmmr/solver/nlp_solver.hpp"

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace coopmmr::solver {

namespace {

std::size_t Index(int i) { return static_cast<std::size_t>(i); }

class FallbackSolver final : public NlpSolver {
 public:
  FallbackSolver(std::unique_ptr<NlpSolver> primary, std::unique_ptr<NlpSolver> fallback)
      : primary_(std::move(primary)), fallback_(std::move(fallback)) {}
  std::string name() const override { return primary_->name(); }
  SolveResult Solve(const Nlp& nlp, const SolverOptions& options, const Multipliers* warm) override {
    SolveResult first = primary_->Solve(nlp, options, warm);
    if (first.converged()) return first;
    SolverOptions rest = options;
    rest.max_cpu_time = std::max(0.05 * options.max_cpu_time, options.max_cpu_time - first.timing.total);
    SolveResult second = fallback_->Solve(nlp, rest);
    second.fell_back = true;
    second.timing += first.timing;
    second.iterations += first.iterations;
    second.restorations += first.restorations;
    return second;
  }

 private:
  std::unique_ptr<NlpSolver> primary_, fallback_;
};

}  // namespace

std::unique_ptr<NlpSolver> MakeSolverWithFallback(std::unique_ptr<NlpSolver> primary,
                                                  std::unique_ptr<NlpSolver> fallback) {
  return std::make_unique<FallbackSolver>(std::move(primary), std::move(fallback));
}

std::unique_ptr<NlpSolver> MakeSolver(const std::string& name) {
  if (name == "ipopt") return MakeIpoptSolver();
  if (name.empty() || name == "interior_point") return MakeInteriorPointSolver();
  throw std::invalid_argument("unknown NLP solver '" + name + "' (expected ipopt or interior_point)");
}

const char* ToString(SolveStatus status) {
  switch (status) {
    case SolveStatus::kSolved: return "solved";
    case SolveStatus::kAcceptable: return "acceptable";
    case SolveStatus::kIterationLimit: return "iteration_limit";
    case SolveStatus::kTimeLimit: return "time_limit";
    case SolveStatus::kInfeasible: return "infeasible";
    case SolveStatus::kFailed: return "failed";
  }
  return "failed";
}

bool SolverOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error) *error = m;
    return false;
  };
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  if (!(tolerance > 0)) return fail("tolerance must be > 0");
  if (!(constraint_tolerance > 0)) return fail("constraint_tolerance must be > 0");
  if (!(max_cpu_time > 0)) return fail("max_cpu_time must be > 0");
  if (!(initial_barrier > 0)) return fail("initial_barrier must be > 0");
  if (!(objective_scale >= 0) || !std::isfinite(objective_scale)) return fail("objective_scale must be finite and >= 0");
  if (!(bound_push > 0 && bound_push < 0.5)) return fail("bound_push must be in (0, 0.5)");
  if (!(barrier_decrease_factor > 0 && barrier_decrease_factor < 1)) return fail("barrier_decrease_factor must be in (0, 1)");
  if (!(barrier_decrease_power > 1)) return fail("barrier_decrease_power must be > 1");
  if (acceptable_iterations < 1) return fail("acceptable_iterations must be >= 1");
  if (gauss_newton_iterations < 0) return fail("gauss_newton_iterations must be >= 0");
  return true;
}

double MaxViolation(const Nlp& nlp, const std::vector<double>& x) {
  const int n = nlp.num_variables(), m = nlp.num_constraints();
  std::vector<double> xl(Index(n)), xu(Index(n)), gl(Index(m)), gu(Index(m)), g(Index(m));
  nlp.Bounds(xl.data(), xu.data(), gl.data(), gu.data());
  nlp.Constraints(x.data(), g.data());
  double worst = 0.0;
  for (int i = 0; i < n; ++i) worst = std::max({worst, xl[Index(i)] - x[Index(i)], x[Index(i)] - xu[Index(i)]});
  for (int r = 0; r < m; ++r) worst = std::max({worst, gl[Index(r)] - g[Index(r)], g[Index(r)] - gu[Index(r)]});
  return worst;
}

}  // namespace coopmmr::solver
