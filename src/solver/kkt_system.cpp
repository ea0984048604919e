#include "coopmmr/solver/kkt_system.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace coopmmr::solver {

namespace {

using Triplet = Eigen::Triplet<double>;

// Position of (row, col) among the stored values of a compressed matrix.
int SlotOf(const Eigen::SparseMatrix<double>& k, int row, int col) {
  const int* first = k.innerIndexPtr() + k.outerIndexPtr()[col];
  const int* last = k.innerIndexPtr() + k.outerIndexPtr()[col + 1];
  const int* it = std::lower_bound(first, last, row);
  if (it == last || *it != row) throw std::logic_error("KktSystem: entry missing from the pattern");
  return static_cast<int>(it - k.innerIndexPtr());
}

}  // namespace

KktSystem::KktSystem(int n, int m, const SparsityPattern& hessian, const SparsityPattern& jacobian)
    : n_(n), m_(m) {
  Eigen::SparseMatrix<double> k(n + m, n + m);  // K's lower triangle in its own order: the pattern
  std::vector<Triplet> entries;
  entries.reserve(static_cast<std::size_t>(hessian.size() + jacobian.size() + n + m));
  for (int e = 0; e < hessian.size(); ++e)
    if (hessian.rows[e] >= 0 && hessian.cols[e] >= 0) entries.emplace_back(hessian.rows[e], hessian.cols[e], 0.0);
  for (int e = 0; e < jacobian.size(); ++e)
    if (jacobian.rows[e] >= 0 && jacobian.cols[e] >= 0) entries.emplace_back(n + jacobian.rows[e], jacobian.cols[e], 0.0);
  for (int i = 0; i < n + m; ++i) entries.emplace_back(i, i, 0.0);
  k.setFromTriplets(entries.begin(), entries.end());
  k.makeCompressed();
  auto slot = [&](int r, int c) { return r < 0 || c < 0 ? -1 : SlotOf(k, r, c); };
  for (int e = 0; e < hessian.size(); ++e) hessian_slot_.push_back(slot(hessian.rows[e], hessian.cols[e]));
  for (int e = 0; e < jacobian.size(); ++e)
    jacobian_slot_.push_back(jacobian.rows[e] < 0 ? -1 : slot(n + jacobian.rows[e], jacobian.cols[e]));
  for (int i = 0; i < n + m; ++i) diagonal_slot_.push_back(SlotOf(k, i, i));
  Permute(std::move(k));
  ldlt_.analyzePattern(kp_);
}

// The fill-reducing order is found once, and K is kept in that order (the
// upper triangle of P K P^T): a factorisation of it needs no permuted copy,
// which Eigen otherwise makes on every one (3 % of paper_sim's CPU time).
// Each stored entry of k is tagged with its own slot number, so the permuted
// copy says where every original entry went.
void KktSystem::Permute(Eigen::SparseMatrix<double> k) {
  {
    // The self-adjoint overload: the general one first forms A + A^T of
    // the full matrix (half of the ordering's time on compare).
    Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> inverse;
    Eigen::AMDOrdering<int>()(k.selfadjointView<Eigen::Lower>(), inverse);
    permutation_ = inverse.inverse();
  }
  for (Eigen::Index e = 0; e < k.nonZeros(); ++e) k.valuePtr()[e] = static_cast<double>(e + 1);
  kp_.resize(k.rows(), k.cols());
  kp_.selfadjointView<Eigen::Upper>() = k.selfadjointView<Eigen::Lower>().twistedBy(permutation_);
  // Sorted within each column: the symmetric product in Multiply needs it
  // (the permuted copy is not; a transpose of a transpose sorts).
  kp_ = Eigen::SparseMatrix<double>(Eigen::SparseMatrix<double>(kp_.transpose()).transpose());
  kp_.makeCompressed();
  std::vector<int> moved(static_cast<std::size_t>(k.nonZeros()), -1);
  for (Eigen::Index e = 0; e < kp_.nonZeros(); ++e) moved[static_cast<std::size_t>(std::lround(kp_.valuePtr()[e]) - 1)] = static_cast<int>(e);
  for (auto* slots : {&hessian_slot_, &jacobian_slot_, &diagonal_slot_})
    for (int& s : *slots)
      if (s >= 0) s = moved[static_cast<std::size_t>(s)];
}

bool KktSystem::Factorize(const double* hessian, double hessian_scale, const double* jacobian, const Eigen::VectorXd& p,
                          const Eigen::VectorXd& d, Inertia* inertia) {
  double* v = kp_.valuePtr();
  std::fill(v, v + kp_.nonZeros(), 0.0);
  if (hessian_scale != 0.0)
    for (std::size_t e = 0; e < hessian_slot_.size(); ++e)
      if (hessian_slot_[e] >= 0) v[hessian_slot_[e]] += hessian_scale * hessian[e];
  for (std::size_t e = 0; e < jacobian_slot_.size(); ++e)
    if (jacobian_slot_[e] >= 0) v[jacobian_slot_[e]] += jacobian[e];
  for (int i = 0; i < n_; ++i) v[diagonal_slot_[static_cast<std::size_t>(i)]] += p[i];
  for (int r = 0; r < m_; ++r) v[diagonal_slot_[static_cast<std::size_t>(n_ + r)]] -= d[r];
  last_d_ = d;
  ldlt_.factorize(kp_);
  Inertia in;
  const bool ok = ldlt_.info() == Eigen::Success;
  if (ok) {
    const Eigen::VectorXd& diag = ldlt_.vectorD();
    for (Eigen::Index i = 0; i < diag.size(); ++i) {
      if (diag[i] > 0) ++in.positive;
      else if (diag[i] < 0) ++in.negative;
      else ++in.zero;
    }
  } else {
    in.zero = 1;
  }
  if (inertia) *inertia = in;
  return ok;
}

namespace {

// Entries of each column of L below its unit diagonal (L as a sparse
// matrix holds the diagonal too: one entry per column less than stored).
std::vector<double> BelowDiagonalPerColumn(const Eigen::SparseMatrix<double>& l) {
  std::vector<double> count;
  for (Eigen::Index j = 0; j < l.outerSize(); ++j) count.push_back(l.outerIndexPtr()[j + 1] - l.outerIndexPtr()[j] - 1);
  return count;
}

}  // namespace

long KktSystem::FactorNonZeros() const {
  const std::vector<double> count = BelowDiagonalPerColumn(ldlt_.matrixL());
  return std::lround(std::accumulate(count.begin(), count.end(), 0.0));
}

double KktSystem::FactorMultiplyAdds() const {
  const std::vector<double> count = BelowDiagonalPerColumn(ldlt_.matrixL());
  return std::inner_product(count.begin(), count.end(), count.begin(), 0.0);
}

Eigen::VectorXd KktSystem::Multiply(const Eigen::VectorXd& v, const Eigen::VectorXd& d, double primal_shift) const {
  const Eigen::VectorXd vp = permutation_ * v;
  Eigen::VectorXd out = permutation_.transpose() * Eigen::VectorXd(kp_.selfadjointView<Eigen::Upper>() * vp);
  out.head(n_) -= primal_shift * v.head(n_);
  // K holds -last_d_ on the row diagonal; swap in -d.
  out.tail(m_) += (last_d_ - d).cwiseProduct(v.tail(m_));
  return out;
}

Eigen::VectorXd KktSystem::Solve(const Eigen::VectorXd& rhs, const Eigen::VectorXd& exact_d, double primal_shift,
                                 int refinement_steps) const {
  auto solve = [&](const Eigen::VectorXd& r) -> Eigen::VectorXd {
    return permutation_.transpose() * Eigen::VectorXd(ldlt_.solve(Eigen::VectorXd(permutation_ * r)));
  };
  Eigen::VectorXd v = solve(rhs);
  const double scale = std::max(1.0, rhs.lpNorm<Eigen::Infinity>());
  for (int step = 0; step < refinement_steps; ++step) {
    const Eigen::VectorXd residual = rhs - Multiply(v, exact_d, primal_shift);
    if (residual.lpNorm<Eigen::Infinity>() <= 1e-12 * scale) break;
    v += solve(residual);
  }
  return v;
}

}  // namespace coopmmr::solver
