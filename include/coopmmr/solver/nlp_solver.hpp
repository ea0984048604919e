#pragma once
// What any NLP backend takes and returns, so the NMPC does not depend on
// Ipopt (issue 4 puts its own interior-point solver behind this).

#include <memory>
#include <string>
#include <vector>

#include "coopmmr/solver/nlp.hpp"

namespace coopmmr::solver {

enum class SolveStatus {
  kSolved,          ///< converged to the tolerances
  kAcceptable,      ///< converged to the looser "acceptable" tolerances
  kIterationLimit,  ///< stopped at max_iterations
  kTimeLimit,       ///< stopped at max_cpu_time
  kInfeasible,      ///< the solver judged the constraints locally infeasible
  kFailed,          ///< anything else (numerical trouble, evaluation error)
};
const char* ToString(SolveStatus status);

/// How an interior-point backend lowers its barrier parameter.
enum class BarrierStrategy {
  kMonotone,  ///< Fiacco-McCormick: mu fixed until its barrier problem is solved (Waechter & Biegler 2006)
  kAdaptive,  ///< Mehrotra's probing rule each iteration, monotone again when progress stalls
};

struct SolverOptions {
  int max_iterations = 300;            ///< Default 300 (the time cap binds first in the NMPC).
  double tolerance = 1e-6;             ///< optimality (scaled KKT error). Default 1e-6.
  double constraint_tolerance = 1e-8;  ///< absolute constraint violation at convergence. Default 1e-8.
  /// s per solve; keep below T_e. The interior-point solver does not begin
  /// an iteration that, at the pace of the last one, would end past it.
  /// Default 2.5.
  double max_cpu_time = 2.5;
  int print_level = 0;                 ///< backend's own output, 0 = silent. Default 0.
  /// Starting barrier parameter mu of an interior-point backend. Ipopt's
  /// adaptive rule (used here) ignores it: measured on compare.yaml, warm
  /// horizons took 151 iterations in all for mu_init 0.1 to 1e-4, and
  /// 198-234 with a monotone barrier started at 1e-2..1e-4. Default 0.1.
  double initial_barrier = 0.1;
  /// How far a starting point is moved inside its bounds, relative to
  /// max(1, |bound|) (Ipopt's bound_push and bound_frac). A warm start sits
  /// close to the solution: keep it small. Default 1e-6.
  double bound_push = 1e-6;
  /// Our interior-point solver's barrier update (Ipopt keeps its adaptive
  /// rule). Default kMonotone (measured on compare.yaml: 22.5 iterations per horizon adaptive, 16.8 monotone).
  BarrierStrategy barrier = BarrierStrategy::kMonotone;
  /// The monotone update mu <- min(kappa mu, mu^theta) once a barrier
  /// problem is solved (Ipopt's mu_linear_decrease_factor and
  /// mu_superlinear_decrease_power). Defaults 0.2 and 1.5.
  double barrier_decrease_factor = 0.2;
  double barrier_decrease_power = 1.5;
  /// Inertia correction: after an iteration that needed a Hessian
  /// perturbation delta_w, start the next one's from delta_w / 3 instead of
  /// first factorising unperturbed (Waechter & Biegler's Algorithm IC always
  /// tries delta_w = 0 first). On paper_sim 86 % of the iterations after a
  /// perturbed one needed one too. Measured with bench/solver_ab on seven
  /// shipped scenarios: 10-17 % fewer factorisations and 3-10 % less time
  /// per solve, iterations within +-4 %; but a plan from rest then missed a
  /// 150-iteration cap it had made (FailurePaths.ADynamicObstacleFasterThan
  /// TheRobotsIsWaitedFor), so it stays off. Default false.
  bool perturb_after_perturbed = false;
  /// Our interior-point solver ends as kAcceptable after this many
  /// consecutive iterations at an "acceptable" point: scaled KKT error at
  /// most 100 tolerance, violation at most 100 constraint_tolerance (Ipopt's
  /// acceptable_iter; the Ipopt backend keeps its own). 1 ends at the first
  /// such point: on the same NMPC programs 2-17 % fewer iterations
  /// (bench/solver_ab acceptable_iter=1), but closed loops with it were not
  /// better (bench/README.md, stop 39). Default 10.
  int acceptable_iterations = 10;
  /// Our interior-point solver eliminates the inequality rows from the
  /// Newton matrix before factorising it (KktSystem's condensed rows): the
  /// same steps from a smaller factor. Measured on whole plans from rest
  /// (bench/bench_nlp_eval InteriorPointSolve, same iterations either way):
  /// paper_sim 242 -> 211 ms, eight_robots 868 -> 774 ms, compare 94 -> 85 ms.
  /// Default true.
  bool condense_inequalities = true;
  /// Our interior-point solver's objective scale: 0 takes Ipopt's rule,
  /// min(1, 100 / |grad f(x0)|_inf) at the starting point; > 0 uses this one
  /// (SolveResult::objective_scale of a solve to go on from: the same
  /// program started at its solution then meets its tolerance at once,
  /// where a scale taken from the solution's smaller gradient is up to
  /// 100 times larger and puts the warm duals off the central path).
  /// Default 0.
  double objective_scale = 0.0;
  /// Our interior-point solver's first this many iterations take the
  /// Hessian of the objective alone, the constraints' curvature dropped
  /// (a Gauss-Newton Hessian where the objective is least squares): convex,
  /// no inertia correction, nearly full steps far from a solution; exact
  /// Hessians after, for the fast local convergence. Far from a solution of
  /// a nonconvex program the exact Hessian needs a large perturbation
  /// delta_w, and a steep objective (a terminal weight 1e5) then takes
  /// short gradient-like steps. The Ipopt backend ignores it. Default 0.
  int gauss_newton_iterations = 0;
  bool IsValid(std::string* error) const;
};

struct SolveTiming {
  double total = 0.0;          ///< s, wall time of the solve
  double evaluation = 0.0;     ///< s, in f, g and their derivatives
  double linear_solver = 0.0;  ///< s, factorisations and back solves
  int factorizations = 0;      ///< numeric KKT factorisations (own solver only)
  int second_order_corrections = 0;  ///< accepted ones (own solver only)
  SolveTiming& operator+=(const SolveTiming& o) {
    total += o.total;
    evaluation += o.evaluation;
    linear_solver += o.linear_solver;
    factorizations += o.factorizations;
    second_order_corrections += o.second_order_corrections;
    return *this;
  }
};

/// Multipliers of the Lagrangian L = f + y . g - z_lo . (x - x_lo) + z_hi . (x - x_hi),
/// in the program's own (unscaled) units; z are >= 0 and 0 where a bound
/// is absent or the variable fixed.
struct Multipliers {
  std::vector<double> constraints;   ///< y, one per row of g
  std::vector<double> lower, upper;  ///< z_lo, z_hi, one per variable
  bool empty() const { return constraints.empty(); }
};

struct SolveResult {
  SolveStatus status = SolveStatus::kFailed;
  std::vector<double> x;     ///< last iterate
  Multipliers multipliers;   ///< at x (own solver; empty from Ipopt)
  double cost = 0.0;
  double max_violation = 0.0;  ///< of x, as measured by MaxViolation
  int iterations = 0;
  /// Barrier parameter mu of the last iterate (own solver; 0 from Ipopt): a
  /// solve that ran out of time goes on from x, its multipliers and this
  /// mu (SolverOptions::initial_barrier) rather than redoing its barrier
  /// sequence from the top.
  double barrier = 0.0;
  /// The objective scale it solved with (own solver; 0 from Ipopt).
  double objective_scale = 0.0;
  SolveTiming timing;
  bool fell_back = false;  ///< the fallback backend produced this result
  int restorations = 0;    ///< feasibility restoration phases (own solver only)
  bool converged() const { return status == SolveStatus::kSolved || status == SolveStatus::kAcceptable; }
};

class NlpSolver {
 public:
  virtual ~NlpSolver() = default;
  /// `warm`: multipliers to start from (sized to `nlp`); a backend may
  /// ignore them (Ipopt here does).
  virtual SolveResult Solve(const Nlp& nlp, const SolverOptions& options, const Multipliers* warm = nullptr) = 0;
  virtual std::string name() const = 0;
};

/// Ipopt with MUMPS, exact Hessian, options for warm-started MPC.
std::unique_ptr<NlpSolver> MakeIpoptSolver();

/// Our primal-dual interior-point method (Waechter & Biegler 2006) with a
/// sparse quasi-definite LDL^T Newton step and a feasibility restoration
/// phase (their section 3.3) where the line search fails.
std::unique_ptr<NlpSolver> MakeInteriorPointSolver();

/// `primary`, and `fallback` on the same program when the primary does not
/// converge (a failed line search, numerical trouble, a limit), with the
/// time left of max_cpu_time (at least 5 % of it). The result's timing
/// covers both; `fell_back` says it happened.
std::unique_ptr<NlpSolver> MakeSolverWithFallback(std::unique_ptr<NlpSolver> primary,
                                                  std::unique_ptr<NlpSolver> fallback);

/// The backend a scenario names: "ipopt", or "interior_point" / "" (the
/// default: ours alone; its restoration phase replaced the Ipopt fallback,
/// which MakeSolverWithFallback still builds).
/// @throws std::invalid_argument for another name.
std::unique_ptr<NlpSolver> MakeSolver(const std::string& name);

}  // namespace coopmmr::solver
