// Ipopt behind NlpSolver: a TNLP that forwards to the Nlp and times its
// evaluations.

#include <IpIpoptApplication.hpp>
#include <IpIpoptData.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <chrono>

#include "coopmmr/solver/nlp_solver.hpp"

namespace coopmmr::solver {

namespace {

using Ipopt::Index;
using Ipopt::Number;
using Clock = std::chrono::steady_clock;

class ScopedTimer {
 public:
  explicit ScopedTimer(double& sink) : sink_(sink), start_(Clock::now()) {}
  ~ScopedTimer() { sink_ += std::chrono::duration<double>(Clock::now() - start_).count(); }
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;

 private:
  double& sink_;
  Clock::time_point start_;
};

class TnlpAdapter final : public Ipopt::TNLP {
 public:
  TnlpAdapter(const Nlp& nlp, SolveResult& result) : nlp_(nlp), result_(result) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h, IndexStyleEnum& style) override {
    n = nlp_.num_variables();
    m = nlp_.num_constraints();
    nnz_jac = nlp_.JacobianPattern().size();
    nnz_h = nlp_.HessianPattern().size();
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index, Number* xl, Number* xu, Index, Number* gl, Number* gu) override {
    nlp_.Bounds(xl, xu, gl, gu);
    return true;
  }
  bool get_starting_point(Index, bool init_x, Number* x, bool init_z, Number*, Number*, Index, bool init_lambda,
                          Number*) override {
    if (init_z || init_lambda) return false;
    if (init_x) nlp_.InitialPoint(x);
    return true;
  }
  bool eval_f(Index, const Number* x, bool, Number& f) override {
    ScopedTimer t(result_.timing.evaluation);
    f = nlp_.Cost(x);
    return true;
  }
  bool eval_grad_f(Index, const Number* x, bool, Number* grad) override {
    ScopedTimer t(result_.timing.evaluation);
    nlp_.CostGradient(x, grad);
    return true;
  }
  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    ScopedTimer t(result_.timing.evaluation);
    nlp_.Constraints(x, g);
    return true;
  }
  bool eval_jac_g(Index, const Number* x, bool, Index, Index, Index* rows, Index* cols, Number* values) override {
    ScopedTimer t(result_.timing.evaluation);
    if (values == nullptr) {
      const SparsityPattern& p = nlp_.JacobianPattern();
      std::copy(p.rows.begin(), p.rows.end(), rows);
      std::copy(p.cols.begin(), p.cols.end(), cols);
    } else {
      nlp_.JacobianValues(x, values);
    }
    return true;
  }
  bool eval_h(Index, const Number* x, bool, Number sigma, Index, const Number* lambda, bool, Index, Index* rows,
              Index* cols, Number* values) override {
    ScopedTimer t(result_.timing.evaluation);
    if (values == nullptr) {
      const SparsityPattern& p = nlp_.HessianPattern();
      std::copy(p.rows.begin(), p.rows.end(), rows);
      std::copy(p.cols.begin(), p.cols.end(), cols);
    } else {
      nlp_.HessianValues(x, sigma, lambda, values);
    }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*, const Number*, Index,
                         const Number*, const Number*, Number obj, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    result_.x.assign(x, x + n);
    result_.cost = obj;
  }

 private:
  const Nlp& nlp_;
  SolveResult& result_;
};

SolveStatus FromIpopt(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return SolveStatus::kSolved;
    case Ipopt::Solved_To_Acceptable_Level: return SolveStatus::kAcceptable;
    case Ipopt::Maximum_Iterations_Exceeded: return SolveStatus::kIterationLimit;
    case Ipopt::Maximum_CpuTime_Exceeded: return SolveStatus::kTimeLimit;
    case Ipopt::Infeasible_Problem_Detected: return SolveStatus::kInfeasible;
    default: return SolveStatus::kFailed;
  }
}

class IpoptSolver final : public NlpSolver {
 public:
  IpoptSolver() : app_(IpoptApplicationFactory()) {}

  std::string name() const override { return "ipopt"; }

  SolveResult Solve(const Nlp& nlp, const SolverOptions& options, const Multipliers* /*warm*/) override {
    SolveResult result;
    auto& o = *app_->Options();
    o.SetIntegerValue("print_level", options.print_level);
    o.SetStringValue("sb", "yes");  // no banner
    o.SetIntegerValue("max_iter", options.max_iterations);
    o.SetNumericValue("tol", options.tolerance);
    o.SetNumericValue("constr_viol_tol", options.constraint_tolerance);
    o.SetNumericValue("acceptable_constr_viol_tol", 100 * options.constraint_tolerance);
    o.SetNumericValue("max_cpu_time", options.max_cpu_time);
    o.SetStringValue("linear_solver", "mumps");
    o.SetIntegerValue("mumps_pivot_order", 0);  // AMD: measured fastest here (vs METIS, PORD, auto)
    o.SetStringValue("mu_strategy", "adaptive");
    o.SetNumericValue("mu_init", options.initial_barrier);
    // A warm start sits close to the solution: do not push it far from bounds.
    o.SetNumericValue("bound_push", options.bound_push);
    o.SetNumericValue("bound_frac", options.bound_push);
    // Bounds are joint and input limits: never relax them.
    o.SetNumericValue("bound_relax_factor", 0.0);
    if (app_->Initialize() != Ipopt::Solve_Succeeded) return result;
    const auto start = Clock::now();
    Ipopt::SmartPtr<Ipopt::TNLP> tnlp = new TnlpAdapter(nlp, result);
    const Ipopt::ApplicationReturnStatus status = app_->OptimizeTNLP(tnlp);
    result.timing.total = std::chrono::duration<double>(Clock::now() - start).count();
    result.status = FromIpopt(status);
    if (auto stats = app_->Statistics(); Ipopt::IsValid(stats)) result.iterations = stats->IterationCount();
    if (auto data = app_->IpoptDataObject(); Ipopt::IsValid(data)) {
      auto& t = data->TimingStats();
      // The primal-dual system solves: MUMPS factorisations (Ipopt 3.11 books
      // them here, not under LinearSystemFactorization), inertia corrections
      // and back solves.
      result.timing.linear_solver = t.PDSystemSolverTotal().TotalWallclockTime();
    }
    if (result.x.size() == static_cast<std::size_t>(nlp.num_variables()))
      result.max_violation = MaxViolation(nlp, result.x);
    else
      result.status = SolveStatus::kFailed;
    return result;
  }

 private:
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app_;
};

}  // namespace

std::unique_ptr<NlpSolver> MakeIpoptSolver() { return std::make_unique<IpoptSolver>(); }

}  // namespace coopmmr::solver
