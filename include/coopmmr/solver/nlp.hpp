#pragma once
// A smooth nonlinear program with exact sparse derivatives, independent of
// the solver that minimises it:
//   min f(x)  s.t.  g_lo <= g(x) <= g_hi,  x_lo <= x <= x_hi.
// Structures are fixed when the program is built; values are asked for at
// any x. Infinite bounds are +-kInfinity.

#include <vector>

namespace coopmmr::solver {

inline constexpr double kInfinity = 1e20;

/// Coordinates of structurally nonzero entries; for a Hessian only the lower
/// triangle (row >= col).
struct SparsityPattern {
  std::vector<int> rows, cols;
  int size() const { return static_cast<int>(rows.size()); }
};

class Nlp {
 public:
  virtual ~Nlp() = default;
  virtual int num_variables() const = 0;
  virtual int num_constraints() const = 0;
  virtual void Bounds(double* x_lo, double* x_hi, double* g_lo, double* g_hi) const = 0;
  virtual void InitialPoint(double* x) const = 0;
  virtual double Cost(const double* x) const = 0;
  virtual void CostGradient(const double* x, double* gradient) const = 0;
  virtual void Constraints(const double* x, double* g) const = 0;
  virtual const SparsityPattern& JacobianPattern() const = 0;
  virtual void JacobianValues(const double* x, double* values) const = 0;
  /// Lower triangle of sigma * Hess f + sum_i lambda_i Hess g_i.
  virtual const SparsityPattern& HessianPattern() const = 0;
  virtual void HessianValues(const double* x, double sigma, const double* lambda, double* values) const = 0;
};

/// Largest bound or constraint violation of x (0 when feasible).
double MaxViolation(const Nlp& nlp, const std::vector<double>& x);

}  // namespace coopmmr::solver
