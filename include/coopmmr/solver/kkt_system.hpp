#pragma once
// The Newton system of a primal-dual interior-point step, slacks
// eliminated:
//
//   K = [ H + diag(p)   J^T      ]      p: primal diagonal (barrier + delta_w)
//       [ J            -diag(d)  ]      d: row diagonal (>= 0)
//
// a sparse symmetric quasi-definite matrix of size n + m, factorised as
// P K P^T = L D L^T (Eigen SimplicialLDLT; P the AMD ordering) without
// pivoting. The ordering and the symbolic analysis are done once when the
// system is built, and K is stored already permuted; each Factorize is
// numeric only. The inertia is read off
// D: the step is a descent direction for the barrier problem iff D has
// exactly n positive and m negative entries.

#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <vector>

#include "coopmmr/solver/nlp.hpp"

namespace coopmmr::solver {

struct Inertia {
  int positive = 0, negative = 0, zero = 0;
};

class KktSystem {
 public:
  /// `hessian` (lower triangle, in primal indices) and `jacobian` (row,
  /// primal column) entries, in the order their values will be given;
  /// an entry with a negative index is dropped (a fixed variable's).
  /// @pre rows >= cols for every Hessian entry; indices < n (or m).
  KktSystem(int n, int m, const SparsityPattern& hessian, const SparsityPattern& jacobian);

  int num_primal() const { return n_; }
  int num_rows() const { return m_; }
  int size() const { return n_ + m_; }

  /// Numeric factorisation of K with Hessian values scaled by
  /// `hessian_scale` (0 leaves H out). Returns false when a pivot is
  /// exactly zero (K singular in this ordering); `inertia` is set either way.
  bool Factorize(const double* hessian, double hessian_scale, const double* jacobian, const Eigen::VectorXd& p,
                 const Eigen::VectorXd& d, Inertia* inertia);

  /// Solves K v = rhs with the last factorisation, refined against the
  /// matrix whose row diagonal is `exact_d` and whose primal diagonal is
  /// the factorised one less `primal_shift` (the static regularisation the
  /// caller wants removed). At most `refinement_steps` corrections; stops
  /// when the residual is below 1e-12 (relative).
  Eigen::VectorXd Solve(const Eigen::VectorXd& rhs, const Eigen::VectorXd& exact_d, double primal_shift,
                        int refinement_steps) const;

  /// The last factor L: its entries below the unit diagonal, and the
  /// multiply-adds a numeric factorisation takes (the sum over L's columns
  /// of their entry counts squared). What the ordering costs each iteration.
  /// @pre Factorize succeeded once.
  long FactorNonZeros() const;
  double FactorMultiplyAdds() const;

  /// K v with the last factorised values, row diagonal `d` and primal
  /// diagonal less `primal_shift`.
  Eigen::VectorXd Multiply(const Eigen::VectorXd& v, const Eigen::VectorXd& d, double primal_shift) const;

 private:
  /// Sets permutation_ and kp_ from K's lower triangle `k`, and moves the
  /// slots from k's values to kp_'s.
  void Permute(Eigen::SparseMatrix<double> k);

  int n_ = 0, m_ = 0;
  Eigen::SparseMatrix<double> kp_;  ///< upper triangle of P K P^T, column-major
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> permutation_;  ///< P
  std::vector<int> hessian_slot_, jacobian_slot_, diagonal_slot_;  ///< into kp_.valuePtr()
  Eigen::VectorXd last_d_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Upper, Eigen::NaturalOrdering<int>> ldlt_;
};

}  // namespace coopmmr::solver
