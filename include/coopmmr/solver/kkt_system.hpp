#pragma once
// The Newton system of a primal-dual interior-point step, slacks
// eliminated:
//
//   K = [ H + diag(p)   J^T      ]      p: primal diagonal (barrier + delta_w)
//       [ J            -diag(d)  ]      d: row diagonal (>= 0)
//
// a sparse symmetric quasi-definite matrix of size n + m. Rows marked
// `condensed` (the inequalities, whose d > 0) are eliminated first: with
// J = [J_E; J_I] and d = (d_E, d_I),
//
//   K' = [ H + diag(p) + J_I^T diag(d_I)^-1 J_I   J_E^T     ]
//        [ J_E                                    -diag(d_E) ]
//
// of size n + m_E, and v_I = diag(d_I)^-1 (J_I v_x - r_I) after. K' is
// factorised as P K' P^T = L D L^T (Eigen SimplicialLDLT; P the AMD
// ordering) without pivoting. The ordering and the symbolic analysis are
// done once when the system is built, and K' is stored already permuted;
// each Factorize is numeric only. K has the inertia of K' plus m_I negative
// entries (Sylvester: the eliminated block -diag(d_I) is negative definite),
// so the step is a descent direction for the barrier problem iff D has
// exactly n positive and m_E negative entries.
//
// Why condense: each inequality row is a column of L with as many entries
// as the row has; eliminating it up front is the same arithmetic in a
// dense loop, and L loses those columns (paper_sim's full program: 91 k ->
// 60 k entries of L, 1.26 -> 0.97 ms per factorisation; bench/README.md,
// stop 39).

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
  /// `condensed`: empty (no row condensed) or one flag per row; a flagged
  /// row's d must be > 0 at every Factorize.
  /// @throws std::invalid_argument if `condensed` is neither empty nor of size m.
  KktSystem(int n, int m, const SparsityPattern& hessian, const SparsityPattern& jacobian,
            const std::vector<char>& condensed = {});

  int num_primal() const { return n_; }
  int num_rows() const { return m_; }
  int size() const { return n_ + m_; }
  /// Rows of K' (those not condensed) plus n: the size of what is factorised.
  int factored_size() const { return n_ + static_cast<int>(kept_rows_.size()); }

  /// Numeric factorisation of K with Hessian values scaled by
  /// `hessian_scale` (0 leaves H out). Returns false when a pivot is
  /// exactly zero (K singular in this ordering) or a condensed row's d is
  /// not > 0; `inertia` (of K, the condensed rows' negatives included) is
  /// set either way.
  bool Factorize(const double* hessian, double hessian_scale, const double* jacobian, const Eigen::VectorXd& p,
                 const Eigen::VectorXd& d, Inertia* inertia);

  /// Solves K v = rhs with the last factorisation, refined against the
  /// matrix whose row diagonal is `exact_d` and whose primal diagonal is
  /// the factorised one less `primal_shift` (the static regularisation the
  /// caller wants removed). At most `refinement_steps` corrections; stops
  /// when the residual is below 1e-12 (relative).
  Eigen::VectorXd Solve(const Eigen::VectorXd& rhs, const Eigen::VectorXd& exact_d, double primal_shift,
                        int refinement_steps) const;

  /// The last factor L (of K'): its entries below the unit diagonal, and the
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

  /// K' v' for v' over the primal variables and the kept rows.
  Eigen::VectorXd MultiplyFactored(const Eigen::VectorXd& v) const;
  /// K^-1 rhs through the factor of K'.
  Eigen::VectorXd SolveOnce(const Eigen::VectorXd& rhs) const;
  /// Adds the condensed rows' J_I^T diag(d_I)^-1 J_I into K''s values;
  /// false where a condensed row's d is not > 0.
  bool CondenseRows(const double* jacobian, const Eigen::VectorXd& d, double* v);
  /// A vector of K's size cut to K''s: the primal part and the kept rows.
  Eigen::VectorXd Factored(const Eigen::VectorXd& v) const;

  int n_ = 0, m_ = 0;
  Eigen::SparseMatrix<double> kp_;  ///< upper triangle of P K' P^T, column-major
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> permutation_;  ///< P
  std::vector<int> hessian_slot_, jacobian_slot_, diagonal_slot_;  ///< into kp_.valuePtr()
  std::vector<int> kept_rows_, condensed_rows_;  ///< K's rows kept in K' and condensed, in order
  /// J_I^T (n x condensed rows) with its last values, the slot in it of
  /// each Jacobian value (-1: a kept row's), and product_slot_: row by row,
  /// the slot in kp_ of each product of two of a row's entries a <= b.
  Eigen::SparseMatrix<double> jit_;
  std::vector<int> jit_slot_, product_slot_;
  Eigen::VectorXd last_d_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Upper, Eigen::NaturalOrdering<int>> ldlt_;
};

}  // namespace coopmmr::solver
