#pragma once
// The feasibility restoration problem of Waechter & Biegler (2006, section
// 3.3) for a program min f(x) s.t. g_lo <= g(x) <= g_hi, x_lo <= x <= x_hi,
// at a reference point x_R where the line search failed:
//   min  rho sum_r (p_r + n_r) + zeta/2 sum_i (D_i (x_i - x_R,i))^2
//   s.t. g_lo <= g(x) - p + n <= g_hi,  x_lo <= x <= x_hi,  p, n >= 0,
// D_i = min(1, 1 / |x_R,i|), zeta = sqrt(mu). Its variables are [x | p | n];
// it is feasible at any x, so an interior-point method can always start it,
// and a solution with p = n = 0 is a feasible point of the original near x_R.

#include <vector>

#include "coopmmr/solver/nlp.hpp"

namespace coopmmr::solver::detail {

class RestorationNlp final : public Nlp {
 public:
  /// @pre reference.size() == inner.num_variables(); `inner` outlives this.
  RestorationNlp(const Nlp& inner, std::vector<double> reference, double mu, double rho = 1000.0);

  int num_variables() const override { return n_ + 2 * m_; }
  int num_constraints() const override { return m_; }
  void Bounds(double* x_lo, double* x_hi, double* g_lo, double* g_hi) const override;
  void InitialPoint(double* x) const override;
  double Cost(const double* x) const override;
  void CostGradient(const double* x, double* gradient) const override;
  void Constraints(const double* x, double* g) const override;
  const SparsityPattern& JacobianPattern() const override { return jacobian_; }
  void JacobianValues(const double* x, double* values) const override;
  const SparsityPattern& HessianPattern() const override { return hessian_; }
  void HessianValues(const double* x, double sigma, const double* lambda, double* values) const override;

 private:
  const Nlp& inner_;
  std::vector<double> reference_, weight_;  ///< x_R and zeta D_i^2
  double rho_;
  int n_ = 0, m_ = 0;
  std::vector<double> g_lo_, g_hi_;
  SparsityPattern jacobian_, hessian_;
  std::vector<int> diagonal_;  ///< Hessian value index of (i, i) for each x
  int inner_hessian_size_ = 0;
};

}  // namespace coopmmr::solver::detail
