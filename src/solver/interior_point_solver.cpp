// A primal-dual interior-point method after Waechter & Biegler (2006), the
// algorithm of Ipopt, with its Newton step from our quasi-definite sparse
// LDL^T (kkt_system.hpp). The program
//   min f(x)  s.t.  c_E(x) = 0,  d(x) - s = 0,  s_lo <= s <= s_hi,  x_lo <= x <= x_hi
// is solved in scaled form; fixed variables (x_lo = x_hi) are parameters.
// Pieces: gradient-based scaling, centred bound multipliers and
// least-squares equality multipliers at the start, monotone barrier update,
// fraction-to-boundary rule, inertia correction by regularisation, filter
// line search with second-order corrections, and a feasibility restoration
// phase (section 3.3) where the line search or the factorisation fails.

#include <chrono>
#include <cstdio>
#include <cmath>
#include <algorithm>
#include <limits>
#include <utility>

#include "box.hpp"
#include "restoration_nlp.hpp"
#include "coopmmr/solver/kkt_system.hpp"
#include "coopmmr/solver/nlp_solver.hpp"

namespace coopmmr::solver {

namespace {

using detail::Box;
using detail::BoxDuals;
using detail::RestorationNlp;
using Eigen::VectorXd;
using Clock = std::chrono::steady_clock;

std::size_t At(int i) { return static_cast<std::size_t>(i); }
double Seconds(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }

// Ipopt's defaults (Waechter & Biegler 2006, Table 1 and section 3).
constexpr double kKappaEpsilon = 10.0, kTauMin = 0.99, kKappaSigma = 1e10;
constexpr double kGammaTheta = 1e-5, kGammaPhi = 1e-8, kDelta = 1.0, kSTheta = 1.1, kSPhi = 2.3, kEtaPhi = 1e-8;
constexpr double kKappaSoc = 0.99, kGammaAlpha = 0.05, kScaleMax = 100.0, kMaxMultiplierInit = 1e3;
constexpr int kMaxSoc = 4;
constexpr double kMaxInitialBarrier = 0.1;
constexpr double kMaxSigma = 100.0, kMaxBarrier = 1e5;        ///< Ipopt's sigma_max, mu_max
constexpr double kAdaptiveProgress = 0.9999;                   ///< Ipopt's adaptive_mu_kkterror_red_fact
constexpr int kAdaptiveMemory = 4;                             ///< Ipopt's adaptive_mu_kkterror_red_iters
constexpr double kMonotoneRestart = 0.8;                       ///< Ipopt's adaptive_mu_monotone_init_factor
constexpr double kFirstPerturbation = 1e-4, kMinPerturbation = 1e-20, kMaxPerturbation = 1e40;
// Static regularisation making K quasi-definite, so that LDL^T without
// pivoting never meets an exactly zero pivot (a variable without curvature
// or bounds, eliminated first); iterative refinement removes it again.
constexpr double kEqualityRegularisation = 1e-8, kPrimalRegularisation = 1e-8;
constexpr int kRefinementSteps = 3;

struct Filter {
  std::vector<std::pair<double, double>> entries;  ///< (theta, phi)
  bool Acceptable(double theta, double phi) const {
    for (const auto& [t, p] : entries)
      if (theta >= t && phi >= p) return false;
    return true;
  }
};

struct Step {
  VectorXd x, s, y;  ///< x over the free variables only
  BoxDuals zx, zs;
};

class InteriorPointRun {
 public:
  /// `restorations`: how many times a failed line search may call the
  /// restoration phase (0 inside the restoration problem itself).
  InteriorPointRun(const Nlp& nlp, const SolverOptions& options, const Multipliers* warm, int restorations = 3)
      : nlp_(nlp), options_(options), warm_(warm && !warm->empty() ? warm : nullptr), restorations_left_(restorations) {}
  SolveResult Run();

 private:
  /// Sets the iterate to `x` (full) and everything that depends on it:
  /// scaling, slacks, multipliers; returns the starting barrier parameter
  /// (at least mu_floor).
  double Start(const VectorXd& x, double mu_floor);
  /// The restoration phase from the current point: true when it found a
  /// point with at most 0.9 of the current violation, now the iterate.
  bool Restore(double mu);
  void Classify();
  void EvaluateAll(const VectorXd& x, bool derivatives);
  VectorXd Full(const VectorXd& free_x) const;
  // Residuals at the current point.
  VectorXd RowResidual(const VectorXd& g, const VectorXd& s) const;
  VectorXd DualResidualX() const;
  double OptimalityError(double mu, double* dual, double* primal, double* compl_err) const;
  /// The rows' largest bound violation at g; `worst`, when given, is set
  /// to its row (left alone when no row is violated).
  double UnscaledViolation(const VectorXd& g, int* worst = nullptr) const;
  double Phi(double f, const VectorXd& x, const VectorXd& s, double mu) const {
    return scale_f_ * f + mu * (detail::LogBarrier(box_x_, x) + detail::LogBarrier(box_s_, s));
  }
  VectorXd ScaledJacobian() const;
  bool FactorizeWithCorrection(double mu);
  Step Direction(const VectorXd& row_residual, double mu);
  void InitialiseMultipliers();
  void WarmMultipliers();
  void ReportMultipliers();
  double AverageComplementarity() const;
  double ProbedBarrier(double mu_min);
  void Refresh() {
    dual_x_ = DualResidualX();
    row_residual_ = RowResidual(g_, s_);
  }
  double PrimalStepLimit(const VectorXd& dx, const VectorXd& ds, double tau) const {
    return std::min(detail::MaxPrimalStep(box_x_, x_, dx, tau), detail::MaxPrimalStep(box_s_, s_, ds, tau));
  }
  double DualStepLimit(const Step& d, double tau) const {
    return std::min(detail::MaxDualStep(zx_, d.zx, tau), detail::MaxDualStep(zs_, d.zs, tau));
  }
  bool LineSearch(double mu, const Step& d, Filter& filter, double theta_max, double theta_min);

  const Nlp& nlp_;
  const SolverOptions& options_;
  const Multipliers* warm_;
  int restorations_left_ = 0;
  bool restoration_converged_ = false;  ///< the last restoration phase converged
  SolveResult result_;
  Clock::time_point start_;
  int n_ = 0, m_ = 0, nf_ = 0;
  std::vector<int> free_;        ///< free variable -> index in x
  std::vector<int> ineq_;        ///< slack -> row
  std::vector<int> slack_of_;    ///< row -> slack or -1
  VectorXd x_lo_, x_hi_, g_lo_, g_hi_;
  Box box_x_, box_s_;            ///< in free / slack coordinates, scaled for s
  double scale_f_ = 1.0;
  VectorXd scale_g_;
  std::unique_ptr<KktSystem> kkt_;
  // The current point and its evaluations (unscaled f, g, grad, Jacobian).
  VectorXd full_x_, x_, s_, y_;
  BoxDuals zx_, zs_;
  double f_ = 0.0;
  VectorXd g_, grad_, jac_;
  std::vector<double> hess_;
  VectorXd sigma_s_;             ///< Sigma_s + delta_w of the last factorisation
  VectorXd row_d_, exact_row_d_;
  double delta_w_last_ = 0.0, delta_w_ = 0.0;
  double last_alpha_ = 0.0, last_alpha_z_ = 0.0, last_alpha_max_ = 0.0;
  // Of the current point and multipliers (Refresh): every direction, the
  // line search and each barrier test of an iteration read them.
  VectorXd dual_x_, row_residual_;
};

void InteriorPointRun::Classify() {
  n_ = nlp_.num_variables();
  m_ = nlp_.num_constraints();
  x_lo_.resize(n_);
  x_hi_.resize(n_);
  g_lo_.resize(m_);
  g_hi_.resize(m_);
  nlp_.Bounds(x_lo_.data(), x_hi_.data(), g_lo_.data(), g_hi_.data());
  std::vector<int> free_of(At(n_), -1);
  for (int i = 0; i < n_; ++i)
    if (x_lo_[i] != x_hi_[i]) {
      free_of[At(i)] = static_cast<int>(free_.size());
      free_.push_back(i);
    }
  nf_ = static_cast<int>(free_.size());
  box_x_.Resize(nf_);
  for (int j = 0; j < nf_; ++j) box_x_.Set(j, x_lo_[free_[At(j)]], x_hi_[free_[At(j)]]);
  slack_of_.assign(At(m_), -1);
  for (int r = 0; r < m_; ++r)
    if (g_lo_[r] != g_hi_[r]) {
      slack_of_[At(r)] = static_cast<int>(ineq_.size());
      ineq_.push_back(r);
    }
  // The KKT pattern over free variables and all rows.
  SparsityPattern hessian = nlp_.HessianPattern(), jacobian = nlp_.JacobianPattern();
  for (int e = 0; e < hessian.size(); ++e) {
    hessian.rows[At(e)] = free_of[At(hessian.rows[At(e)])];
    hessian.cols[At(e)] = free_of[At(hessian.cols[At(e)])];
    if (hessian.rows[At(e)] < 0) hessian.cols[At(e)] = -1;
    if (hessian.cols[At(e)] < 0) hessian.rows[At(e)] = -1;
  }
  for (int e = 0; e < jacobian.size(); ++e) jacobian.cols[At(e)] = free_of[At(jacobian.cols[At(e)])];
  // Inequality rows always have d = 1 / sigma_s + delta_c > 0: they can be
  // eliminated before the factorisation.
  std::vector<char> condensed;
  if (options_.condense_inequalities)
    for (int r = 0; r < m_; ++r) condensed.push_back(slack_of_[At(r)] >= 0 ? 1 : 0);
  kkt_ = std::make_unique<KktSystem>(nf_, m_, hessian, jacobian, condensed);
}

VectorXd InteriorPointRun::Full(const VectorXd& free_x) const {
  VectorXd x = full_x_;
  for (int j = 0; j < nf_; ++j) x[free_[At(j)]] = free_x[j];
  return x;
}

void InteriorPointRun::EvaluateAll(const VectorXd& x, bool derivatives) {
  const auto t = Clock::now();
  f_ = nlp_.Cost(x.data());
  g_.resize(m_);
  nlp_.Constraints(x.data(), g_.data());
  if (derivatives) {
    grad_.resize(n_);
    nlp_.CostGradient(x.data(), grad_.data());
    jac_.resize(nlp_.JacobianPattern().size());
    nlp_.JacobianValues(x.data(), jac_.data());
  }
  result_.timing.evaluation += Seconds(t);
}

VectorXd InteriorPointRun::ScaledJacobian() const {
  const SparsityPattern& p = nlp_.JacobianPattern();
  VectorXd j(jac_.size());
  for (int e = 0; e < p.size(); ++e) j[e] = scale_g_[p.rows[At(e)]] * jac_[e];
  return j;
}

// c(x, s): scaled equality residuals and d(x) - s.
VectorXd InteriorPointRun::RowResidual(const VectorXd& g, const VectorXd& s) const {
  VectorXd c(m_);
  for (int r = 0; r < m_; ++r) {
    const int k = slack_of_[At(r)];
    c[r] = k < 0 ? scale_g_[r] * (g[r] - g_lo_[r]) : scale_g_[r] * g[r] - s[k];
  }
  return c;
}

// grad f + J^T y - z_L + z_U over the free variables (scaled).
VectorXd InteriorPointRun::DualResidualX() const {
  VectorXd full = scale_f_ * grad_;
  const SparsityPattern& p = nlp_.JacobianPattern();
  for (int e = 0; e < p.size(); ++e) full[p.cols[At(e)]] += jac_[e] * scale_g_[p.rows[At(e)]] * y_[p.rows[At(e)]];
  VectorXd r(nf_);
  for (int j = 0; j < nf_; ++j) r[j] = full[free_[At(j)]] - zx_.lo[j] + zx_.hi[j];
  return r;
}

double InteriorPointRun::OptimalityError(double mu, double* dual, double* primal, double* compl_err) const {
  VectorXd rs(static_cast<Eigen::Index>(ineq_.size()));
  for (std::size_t k = 0; k < ineq_.size(); ++k)
    rs[static_cast<Eigen::Index>(k)] = -y_[ineq_[k]] - zs_.lo[static_cast<Eigen::Index>(k)] + zs_.hi[static_cast<Eigen::Index>(k)];
  const double d = std::max(dual_x_.lpNorm<Eigen::Infinity>(), rs.size() ? rs.lpNorm<Eigen::Infinity>() : 0.0);
  const double p = m_ ? row_residual_.lpNorm<Eigen::Infinity>() : 0.0;
  const double c = std::max(detail::ComplementarityError(box_x_, x_, zx_, mu), detail::ComplementarityError(box_s_, s_, zs_, mu));
  const int bounds = box_x_.num_bounds() + box_s_.num_bounds();
  const double z1 = zx_.L1() + zs_.L1();
  const double sd = std::max(kScaleMax, (y_.lpNorm<1>() + z1) / std::max(1, m_ + bounds)) / kScaleMax;
  const double sc = std::max(kScaleMax, z1 / std::max(1, bounds)) / kScaleMax;
  if (dual) *dual = d;
  if (primal) *primal = p;
  if (compl_err) *compl_err = c;
  return std::max({d / sd, p, c / sc});
}

double InteriorPointRun::UnscaledViolation(const VectorXd& g, int* worst) const {
  double v = 0.0;
  for (int r = 0; r < m_; ++r)
    if (const double e = std::max(g_lo_[r] - g[r], g[r] - g_hi_[r]); e > v) {
      v = e;
      if (worst) *worst = r;
    }
  return v;
}

// Factorises the Newton matrix at the current point, regularising until its
// inertia is (n, m) (Waechter & Biegler Algorithm IC).
bool InteriorPointRun::FactorizeWithCorrection(double mu) {
  const VectorXd jac = ScaledJacobian();
  const VectorXd sigma_x = detail::Sigma(box_x_, x_, zx_);
  const VectorXd sigma_s = detail::Sigma(box_s_, s_, zs_);
  double delta_c = 0.0;
  auto attempt = [&](double delta_w) {
    sigma_s_ = sigma_s.array() + delta_w;
    row_d_.resize(m_);
    exact_row_d_.resize(m_);
    for (int r = 0; r < m_; ++r) {
      const int k = slack_of_[At(r)];
      exact_row_d_[r] = (k < 0 ? 0.0 : 1.0 / sigma_s_[k]) + delta_c;
      row_d_[r] = exact_row_d_[r] + (k < 0 ? kEqualityRegularisation : 0.0);
    }
    Inertia inertia;
    const auto t = Clock::now();
    const bool ok =
        kkt_->Factorize(hess_.data(), 1.0, jac.data(), sigma_x.array() + (delta_w + kPrimalRegularisation), row_d_, &inertia);
    result_.timing.linear_solver += Seconds(t);
    ++result_.timing.factorizations;
    if (options_.print_level > 1)
      std::fprintf(stderr, "  factor dw %.1e dc %.1e: ok %d +%d -%d 0%d (want +%d -%d)\n", delta_w, delta_c, ok, inertia.positive,
                   inertia.negative, inertia.zero, nf_, m_);
    if (!ok || inertia.zero > 0) return -1;  // singular
    return inertia.positive == nf_ && inertia.negative == m_ ? 1 : 0;
  };
  // Where the last iteration needed a perturbation the next one nearly
  // always does too (paper_sim: 86 % of such iterations): optionally start there.
  const bool skip_unperturbed = options_.perturb_after_perturbed && delta_w_ > 0.0;
  int outcome = skip_unperturbed ? 0 : attempt(0.0);
  if (outcome == 1) {
    delta_w_ = 0.0;
    return true;
  }
  if (outcome < 0) delta_c = 1e-8 * std::pow(mu, 0.25);
  double delta_w = delta_w_last_ == 0.0 ? kFirstPerturbation : std::max(kMinPerturbation, delta_w_last_ / 3.0);
  while (delta_w <= kMaxPerturbation) {
    outcome = attempt(delta_w);
    if (outcome == 1) {
      delta_w_ = delta_w_last_ = delta_w;
      return true;
    }
    if (outcome < 0 && delta_c == 0.0) delta_c = 1e-8 * std::pow(mu, 0.25);
    delta_w *= delta_w_last_ == 0.0 ? 100.0 : 8.0;
  }
  return false;
}

// The Newton direction for the barrier problem with the factorised matrix,
// given the row part of the right-hand side (c, or a second-order correction).
Step InteriorPointRun::Direction(const VectorXd& row_residual, double mu) {
  const int mi = static_cast<int>(ineq_.size());
  VectorXd rhs(nf_ + m_);
  rhs.head(nf_) = -(dual_x_ + zx_.lo - zx_.hi + detail::BarrierGradient(box_x_, x_, mu));
  const VectorXd barrier_s = detail::BarrierGradient(box_s_, s_, mu);
  VectorXd rs(mi);
  for (int k = 0; k < mi; ++k) rs[k] = barrier_s[k] - y_[ineq_[At(k)]];
  for (int r = 0; r < m_; ++r) {
    const int k = slack_of_[At(r)];
    rhs[nf_ + r] = -row_residual[r] - (k < 0 ? 0.0 : rs[k] / sigma_s_[k]);
  }
  const auto t = Clock::now();
  const VectorXd sol = kkt_->Solve(rhs, exact_row_d_, kPrimalRegularisation, kRefinementSteps);
  result_.timing.linear_solver += Seconds(t);
  Step d;
  d.x = sol.head(nf_);
  d.y = sol.tail(m_);
  d.s.resize(mi);
  for (int k = 0; k < mi; ++k) d.s[k] = (d.y[ineq_[At(k)]] - rs[k]) / sigma_s_[k];
  d.zx = detail::DualDirection(box_x_, x_, d.x, zx_, mu);
  d.zs = detail::DualDirection(box_s_, s_, d.s, zs_, mu);
  return d;
}

double InteriorPointRun::AverageComplementarity() const {
  const int bounds = box_x_.num_bounds() + box_s_.num_bounds();
  if (bounds == 0) return 0.0;
  const VectorXd zero_x = VectorXd::Zero(nf_), zero_s = VectorXd::Zero(static_cast<Eigen::Index>(ineq_.size()));
  return (detail::ComplementaritySum(box_x_, x_, zero_x, 0.0, zx_, zx_, 0.0) +
          detail::ComplementaritySum(box_s_, s_, zero_s, 0.0, zs_, zs_, 0.0)) /
         bounds;
}

// Mehrotra's probing rule (Ipopt's mu_oracle probing): the affine-scaling
// step (mu = 0) from the same factorisation, and sigma = (mu_aff / mu)^3.
double InteriorPointRun::ProbedBarrier(double mu_min) {
  const int bounds = box_x_.num_bounds() + box_s_.num_bounds();
  const double mu_now = AverageComplementarity();
  if (bounds == 0 || mu_now <= 0.0) return mu_min;
  const Step affine = Direction(row_residual_, 0.0);
  const double a = PrimalStepLimit(affine.x, affine.s, 1.0), az = DualStepLimit(affine, 1.0);
  const double mu_affine = (detail::ComplementaritySum(box_x_, x_, affine.x, a, zx_, affine.zx, az) +
                            detail::ComplementaritySum(box_s_, s_, affine.s, a, zs_, affine.zs, az)) /
                           bounds;
  const double sigma = std::min(kMaxSigma, std::pow(mu_affine / mu_now, 3.0));
  return std::clamp(sigma * mu_now, mu_min, kMaxBarrier);
}

// Given multipliers, in the scaled program: y~ = y sf / sg, z~ = sf z, and
// the slack bounds' multipliers from y (dL/ds = 0). Each bound multiplier is
// kept at least at its centred value (set before), so that no
// complementarity starts at zero.
void InteriorPointRun::WarmMultipliers() {
  y_ = VectorXd::Zero(m_);
  for (int r = 0; r < m_; ++r)
    if (At(r) < warm_->constraints.size()) y_[r] = warm_->constraints[At(r)] * scale_f_ / scale_g_[r];
  for (int j = 0; j < nf_; ++j) {
    const std::size_t i = At(free_[At(j)]);
    if (box_x_.has_lo[At(j)] && i < warm_->lower.size()) zx_.lo[j] = std::max(zx_.lo[j], scale_f_ * warm_->lower[i]);
    if (box_x_.has_hi[At(j)] && i < warm_->upper.size()) zx_.hi[j] = std::max(zx_.hi[j], scale_f_ * warm_->upper[i]);
  }
  for (std::size_t k = 0; k < ineq_.size(); ++k) {
    const auto kk = static_cast<Eigen::Index>(k);
    const double y = y_[ineq_[k]];
    if (box_s_.has_hi[k] && y > 0) zs_.hi[kk] = std::max(zs_.hi[kk], y);
    if (box_s_.has_lo[k] && y < 0) zs_.lo[kk] = std::max(zs_.lo[kk], -y);
  }
}

void InteriorPointRun::ReportMultipliers() {
  Multipliers& out = result_.multipliers;
  out.constraints.assign(At(m_), 0.0);
  for (int r = 0; r < m_; ++r) out.constraints[At(r)] = y_[r] * scale_g_[r] / scale_f_;
  out.lower.assign(At(n_), 0.0);
  out.upper.assign(At(n_), 0.0);
  for (int j = 0; j < nf_; ++j) {
    out.lower[At(free_[At(j)])] = zx_.lo[j] / scale_f_;
    out.upper[At(free_[At(j)])] = zx_.hi[j] / scale_f_;
  }
}

// Least-squares equality multipliers (Ipopt's constr_mult_init), discarded
// when large.
void InteriorPointRun::InitialiseMultipliers() {
  y_ = VectorXd::Zero(m_);
  if (m_ == 0) return;
  const VectorXd jac = ScaledJacobian();
  VectorXd d(m_), exact(m_);
  for (int r = 0; r < m_; ++r) {
    exact[r] = slack_of_[At(r)] < 0 ? 0.0 : 1.0;
    d[r] = exact[r] + (slack_of_[At(r)] < 0 ? kEqualityRegularisation : 0.0);
  }
  const auto t = Clock::now();
  const bool ok = kkt_->Factorize(hess_.data(), 0.0, jac.data(), VectorXd::Ones(nf_), d, nullptr);
  ++result_.timing.factorizations;
  if (ok) {
    VectorXd rhs = VectorXd::Zero(nf_ + m_);
    rhs.head(nf_) = -(DualResidualX());  // y = 0 here: grad f - z_L + z_U
    for (std::size_t k = 0; k < ineq_.size(); ++k) {
      const auto kk = static_cast<Eigen::Index>(k);
      rhs[nf_ + ineq_[k]] = -(-zs_.lo[kk] + zs_.hi[kk]);
    }
    const VectorXd sol = kkt_->Solve(rhs, exact, 0.0, kRefinementSteps);
    if (sol.tail(m_).lpNorm<Eigen::Infinity>() <= kMaxMultiplierInit) y_ = sol.tail(m_);
  }
  result_.timing.linear_solver += Seconds(t);
}

bool InteriorPointRun::LineSearch(double mu, const Step& d, Filter& filter, double theta_max, double theta_min) {
  const double tau = std::max(kTauMin, 1.0 - mu);
  const VectorXd& c = row_residual_;
  const double theta = c.lpNorm<1>();
  const double phi = Phi(f_, x_, s_, mu);
  VectorXd grad_free(nf_);
  for (int j = 0; j < nf_; ++j) grad_free[j] = scale_f_ * grad_[free_[At(j)]];
  const double slope = (grad_free + detail::BarrierGradient(box_x_, x_, mu)).dot(d.x) +
                       detail::BarrierGradient(box_s_, s_, mu).dot(d.s);
  // Which bound cuts the step (a variable, or a row's slack) is only printed.
  int variable = -1, slack = -1;
  const double ax = detail::MaxPrimalStep(box_x_, x_, d.x, tau, &variable);
  const double as = detail::MaxPrimalStep(box_s_, s_, d.s, tau, &slack);
  const double alpha_max = last_alpha_max_ = std::min(ax, as);
  if (options_.print_level > 1) {
    if (ax <= as && variable >= 0) std::fprintf(stderr, "  step cut to %.1e by the bound of variable %d\n", ax, free_[At(variable)]);
    if (as < ax && slack >= 0) std::fprintf(stderr, "  step cut to %.1e by the bound of row %d\n", as, ineq_[At(slack)]);
  }
  double alpha_min = kGammaTheta;
  if (slope < 0) {
    alpha_min = std::min(kGammaTheta, kGammaPhi * theta / -slope);
    if (theta <= theta_min) alpha_min = std::min(alpha_min, kDelta * std::pow(theta, kSTheta) / std::pow(-slope, kSPhi));
  }
  alpha_min *= kGammaAlpha;

  // Numerically tiny steps are taken whole (Ipopt's tiny_step_tol).
  double tiny = 0.0;
  for (int j = 0; j < nf_; ++j) tiny = std::max(tiny, std::abs(d.x[j]) / (1.0 + std::abs(x_[j])));
  const bool tiny_step = tiny < 10.0 * std::numeric_limits<double>::epsilon();

  VectorXd g_trial(m_);
  double f_trial = 0.0;
  auto evaluate = [&](const VectorXd& x) {
    const auto t = Clock::now();
    const VectorXd full = Full(x);
    f_trial = nlp_.Cost(full.data());
    nlp_.Constraints(full.data(), g_trial.data());
    result_.timing.evaluation += Seconds(t);
  };
  bool armijo_type = false;
  auto acceptable = [&](double alpha, double theta_t, double phi_t) {
    if (!std::isfinite(phi_t) || !std::isfinite(theta_t) || theta_t > theta_max) return false;
    const bool switching = slope < 0 && alpha * std::pow(-slope, kSPhi) > kDelta * std::pow(theta, kSTheta);
    armijo_type = theta <= theta_min && switching;
    const bool decrease = armijo_type ? phi_t <= phi + kEtaPhi * alpha * slope
                                      : theta_t <= (1 - kGammaTheta) * theta || phi_t <= phi - kGammaPhi * theta;
    return decrease && filter.Acceptable(theta_t, phi_t);
  };

  VectorXd x_new, s_new;
  double alpha = alpha_max, alpha_accepted = -1.0;
  for (bool first = true; alpha >= alpha_min || tiny_step; first = false, alpha *= 0.5) {
    x_new = x_ + alpha * d.x;
    s_new = s_ + alpha * d.s;
    evaluate(x_new);
    const VectorXd c_trial = RowResidual(g_trial, s_new);
    const double theta_t = c_trial.lpNorm<1>(), phi_t = Phi(f_trial, x_new, s_new, mu);
    if (tiny_step || acceptable(alpha, theta_t, phi_t)) {
      alpha_accepted = alpha;
      break;
    }
    if (!first || theta_t < theta) continue;
    // Second-order corrections of the full step (Waechter & Biegler ).
    VectorXd c_soc = alpha * c + c_trial;
    double theta_old = theta;
    for (int p = 0; p < kMaxSoc; ++p) {
      const Step soc = Direction(c_soc, mu);
      const double a_soc = PrimalStepLimit(soc.x, soc.s, tau);
      VectorXd xs = x_ + a_soc * soc.x, ss = s_ + a_soc * soc.s;
      evaluate(xs);
      const VectorXd c_soc_trial = RowResidual(g_trial, ss);
      const double theta_soc = c_soc_trial.lpNorm<1>(), phi_soc = Phi(f_trial, xs, ss, mu);
      if (acceptable(alpha, theta_soc, phi_soc)) {
        x_new = std::move(xs);
        s_new = std::move(ss);
        alpha_accepted = alpha;
        ++result_.timing.second_order_corrections;
        break;
      }
      if (theta_soc > kKappaSoc * theta_old) break;
      theta_old = theta_soc;
      c_soc = a_soc * c_soc + c_soc_trial;
    }
    if (alpha_accepted > 0) break;
  }
  if (alpha_accepted < 0) return false;
  last_alpha_ = alpha_accepted;
  if (!armijo_type && !tiny_step) filter.entries.emplace_back((1 - kGammaTheta) * theta, phi - kGammaPhi * theta);

  // Accept: primal, equality multipliers with alpha, bound multipliers with
  // their own fraction-to-boundary step.
  const double alpha_z = DualStepLimit(d, tau);
  last_alpha_z_ = alpha_z;
  x_ = std::move(x_new);
  s_ = std::move(s_new);
  y_ += alpha_accepted * d.y;
  zx_.lo += alpha_z * d.zx.lo;
  zx_.hi += alpha_z * d.zx.hi;
  zs_.lo += alpha_z * d.zs.lo;
  zs_.hi += alpha_z * d.zs.hi;
  detail::SafeguardDuals(box_x_, x_, mu, kKappaSigma, zx_);
  detail::SafeguardDuals(box_s_, s_, mu, kKappaSigma, zs_);
  full_x_ = Full(x_);
  EvaluateAll(full_x_, true);
  Refresh();
  return true;
}

double InteriorPointRun::Start(const VectorXd& x0, double mu_floor) {
  full_x_ = x0;
  x_.resize(nf_);
  for (int j = 0; j < nf_; ++j) x_[j] = full_x_[free_[At(j)]];
  detail::PushInside(box_x_, options_.bound_push, x_);
  full_x_ = Full(x_);
  EvaluateAll(full_x_, true);

  // Gradient-based scaling at the starting point (Ipopt's default).
  scale_f_ = options_.objective_scale > 0 ? options_.objective_scale
                                          : std::min(1.0, kScaleMax / std::max(1e-300, grad_.lpNorm<Eigen::Infinity>()));
  scale_g_ = VectorXd::Ones(m_);
  {
    VectorXd row_max = VectorXd::Zero(m_);
    const SparsityPattern& p = nlp_.JacobianPattern();
    for (int e = 0; e < p.size(); ++e) row_max[p.rows[At(e)]] = std::max(row_max[p.rows[At(e)]], std::abs(jac_[e]));
    for (int r = 0; r < m_; ++r) scale_g_[r] = std::min(1.0, kScaleMax / std::max(1e-300, row_max[r]));
  }
  const int mi = static_cast<int>(ineq_.size());
  box_s_.Resize(mi);
  s_.resize(mi);
  for (int k = 0; k < mi; ++k) {
    const int r = ineq_[At(k)];
    box_s_.Set(k, g_lo_[r], g_hi_[r], scale_g_[r]);
    s_[k] = scale_g_[r] * g_[r];
  }
  detail::PushInside(box_s_, options_.bound_push, s_);

  // A low starting barrier suits a start near the solution; one that breaks
  // constraints (a warm start entering a new region) crawled along the
  // boundary with steps of 1e-3 at mu = 1e-5: start the barrier at the
  // violation then (at most 0.1).
  const double violation0 = m_ ? RowResidual(g_, s_).lpNorm<Eigen::Infinity>() : 0.0;
  const double mu = std::max(mu_floor, std::min(kMaxInitialBarrier, violation0));
  zx_ = detail::CentredDuals(box_x_, x_, mu);
  zs_ = detail::CentredDuals(box_s_, s_, mu);
  hess_.assign(At(nlp_.HessianPattern().size()), 0.0);
  if (warm_)
    WarmMultipliers();
  else
    InitialiseMultipliers();
  Refresh();
  return mu;
}

bool InteriorPointRun::Restore(double mu) {
  if (restorations_left_ <= 0) return false;
  --restorations_left_;
  const double before = UnscaledViolation(g_);
  const RestorationNlp restoration(nlp_, std::vector<double>(full_x_.data(), full_x_.data() + n_), mu);
  SolverOptions options = options_;
  options.max_cpu_time = std::max(1e-3, options_.max_cpu_time - Seconds(start_));
  options.max_iterations = std::max(1, options_.max_iterations - result_.iterations);
  options.initial_barrier = std::max(mu, options_.initial_barrier);
  options.objective_scale = 0.0;  // another objective
  const SolveResult r = InteriorPointRun(restoration, options, nullptr, 0).Run();
  restoration_converged_ = r.converged();
  result_.timing += r.timing;
  result_.iterations += r.iterations;
  ++result_.restorations;
  if (r.x.size() != At(restoration.num_variables())) return false;
  const VectorXd full = Eigen::Map<const VectorXd>(r.x.data(), n_);  // its x comes first
  VectorXd g(m_);
  nlp_.Constraints(full.data(), g.data());
  if (!g.allFinite() || UnscaledViolation(g) > 0.9 * before) return false;
  // The least-squares multipliers of the restored point, not the last ones.
  warm_ = nullptr;
  Start(full, mu);
  return true;
}

SolveResult InteriorPointRun::Run() {
  start_ = Clock::now();
  Classify();
  VectorXd x0(n_);
  nlp_.InitialPoint(x0.data());
  double mu = Start(x0, options_.initial_barrier);
  if (options_.print_level > 1) {
    int worst = -1;
    const double v = UnscaledViolation(g_, &worst);
    std::fprintf(stderr, "start: worst row %d violated by %.3e\n", worst, v);
  }

  Filter filter;
  double theta_max = 0.0, theta_min = 0.0;
  auto bound_violation = [&] {
    const double theta0 = row_residual_.lpNorm<1>();
    theta_max = 1e4 * std::max(1.0, theta0);
    theta_min = 1e-4 * std::max(1.0, theta0);
  };
  bound_violation();
  const double mu_min = options_.tolerance / 10.0;
  int acceptable_count = 0;
  bool free_mode = options_.barrier == BarrierStrategy::kAdaptive;
  std::vector<double> recent_errors;
  result_.status = SolveStatus::kIterationLimit;
  // Where the line search or the factorisation fails: the restoration
  // phase, then the filter and its bounds start again from the new point.
  auto restored = [&] {
    if (!Restore(mu)) return false;
    filter.entries.clear();
    bound_violation();
    acceptable_count = 0;
    recent_errors.clear();
    return true;
  };
  // An iteration that would end past the cap, at the last one's pace, is
  // not begun: the cap is what is left of a control period, and iterations
  // begun just before it (8 ms each on paper_sim, longer with a restoration)
  // took solves to 0.25-0.26 s at T_e = T_c = 0.25 s.
  double checked_at = Seconds(start_), pace = 0.0;
  for (int it = result_.iterations;; it = ++result_.iterations) {
    double dual = 0, primal = 0, compl_err = 0;
    const double error = OptimalityError(0.0, &dual, &primal, &compl_err);
    const double violation = UnscaledViolation(g_);
    if (error <= options_.tolerance && violation <= options_.constraint_tolerance) {
      result_.status = SolveStatus::kSolved;
      break;
    }
    const bool acceptable_point = error <= 100 * options_.tolerance && violation <= 100 * options_.constraint_tolerance;
    acceptable_count = acceptable_point ? acceptable_count + 1 : 0;
    if (acceptable_count >= options_.acceptable_iterations) {
      result_.status = SolveStatus::kAcceptable;
      break;
    }
    const double now = Seconds(start_);
    pace = now - std::exchange(checked_at, now);
    if (it >= options_.max_iterations || now + pace >= options_.max_cpu_time) {
      const bool out_of_time = it < options_.max_iterations;
      result_.status = acceptable_point ? SolveStatus::kAcceptable
                       : out_of_time    ? SolveStatus::kTimeLimit
                                        : SolveStatus::kIterationLimit;
      break;
    }
    // Adaptive (free) mode while the KKT error keeps falling; monotone
    // otherwise, and after a stall for good.
    if (free_mode) {
      recent_errors.push_back(error);
      if (recent_errors.size() > kAdaptiveMemory + 1) recent_errors.erase(recent_errors.begin());
      const double reference = *std::max_element(recent_errors.begin(), recent_errors.end() - 1);
      if (recent_errors.size() == kAdaptiveMemory + 1 && error > kAdaptiveProgress * reference) {
        free_mode = false;
        mu = std::max(mu_min, kMonotoneRestart * AverageComplementarity());
        filter.entries.clear();
      }
    }
    if (!free_mode) {
      // Monotone update, repeated while the barrier problem is solved.
      while (mu > mu_min && OptimalityError(mu, nullptr, nullptr, nullptr) <= kKappaEpsilon * mu) {
        mu = std::max(mu_min, std::min(options_.barrier_decrease_factor * mu, std::pow(mu, options_.barrier_decrease_power)));
        filter.entries.clear();
      }
    }
    {
      const auto t = Clock::now();
      // A Gauss-Newton iteration takes the objective's curvature alone.
      const VectorXd weights = it < options_.gauss_newton_iterations ? VectorXd::Zero(m_) : VectorXd(scale_g_.cwiseProduct(y_));
      nlp_.HessianValues(full_x_.data(), scale_f_, weights.data(), hess_.data());
      result_.timing.evaluation += Seconds(t);
    }
    // Where the iteration cannot go on, an acceptable point still counts; a
    // point whose violation a converged restoration phase cannot reduce is
    // locally infeasible.
    auto stopped = [&] {
      return acceptable_point         ? SolveStatus::kAcceptable
             : restoration_converged_ ? SolveStatus::kInfeasible
                                      : SolveStatus::kFailed;
    };
    if (!FactorizeWithCorrection(mu)) {
      if (!acceptable_point && restored()) continue;
      result_.status = stopped();
      break;
    }
    if (free_mode) {
      mu = ProbedBarrier(mu_min);
      filter.entries.clear();  // each iteration is its own barrier problem
    }
    const Step d = Direction(row_residual_, mu);
    if (options_.print_level > 0)
      std::fprintf(stderr, "ip %3d  mu %.1e  err %.2e  dual %.2e  primal %.2e  compl %.2e  f %.6e  dw %.1e  a %.1e (max %.1e) az %.1e\n",
                   it, mu, error, dual, primal, compl_err, f_, delta_w_, last_alpha_, last_alpha_max_, last_alpha_z_);
    if (!d.x.allFinite() || !d.y.allFinite() || !LineSearch(mu, d, filter, theta_max, theta_min)) {
      if (!acceptable_point && restored()) continue;
      result_.status = stopped();
      break;
    }
  }
  result_.x.assign(full_x_.data(), full_x_.data() + n_);
  result_.barrier = mu;
  result_.objective_scale = scale_f_;
  ReportMultipliers();
  result_.cost = f_;
  result_.max_violation = MaxViolation(nlp_, result_.x);
  result_.timing.total = Seconds(start_);
  return result_;
}

class InteriorPointSolver final : public NlpSolver {
 public:
  std::string name() const override { return "interior_point"; }
  SolveResult Solve(const Nlp& nlp, const SolverOptions& options, const Multipliers* warm) override {
    return InteriorPointRun(nlp, options, warm).Run();
  }
};

}  // namespace

std::unique_ptr<NlpSolver> MakeInteriorPointSolver() { return std::make_unique<InteriorPointSolver>(); }

}  // namespace coopmmr::solver
