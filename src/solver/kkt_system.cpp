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

KktSystem::KktSystem(int n, int m, const SparsityPattern& hessian, const SparsityPattern& jacobian,
                     const std::vector<char>& condensed)
    : n_(n), m_(m) {
  if (!condensed.empty() && static_cast<int>(condensed.size()) != m)
    throw std::invalid_argument("KktSystem: condensed needs no flag or one per row");
  std::vector<int> kept_index(static_cast<std::size_t>(m), -1), condensed_index(static_cast<std::size_t>(m), -1);
  for (int r = 0; r < m; ++r) {
    if (!condensed.empty() && condensed[static_cast<std::size_t>(r)]) {
      condensed_index[static_cast<std::size_t>(r)] = static_cast<int>(condensed_rows_.size());
      condensed_rows_.push_back(r);
    } else {
      kept_index[static_cast<std::size_t>(r)] = static_cast<int>(kept_rows_.size());
      kept_rows_.push_back(r);
    }
  }
  const int m_kept = static_cast<int>(kept_rows_.size());
  auto row_in = [&](const std::vector<int>& index, int e) {
    return jacobian.rows[e] < 0 || jacobian.cols[e] < 0 ? -1 : index[static_cast<std::size_t>(jacobian.rows[e])];
  };
  // J_I^T: column i is condensed row i (repeated entries summed).
  std::vector<Triplet> ji;
  for (int e = 0; e < jacobian.size(); ++e)
    if (const int i = row_in(condensed_index, e); i >= 0) ji.emplace_back(jacobian.cols[e], i, 0.0);
  jit_.resize(n, static_cast<Eigen::Index>(condensed_rows_.size()));
  jit_.setFromTriplets(ji.begin(), ji.end());
  jit_.makeCompressed();
  for (int e = 0; e < jacobian.size(); ++e) {
    const int i = row_in(condensed_index, e);
    jit_slot_.push_back(i < 0 ? -1 : SlotOf(jit_, jacobian.cols[e], i));
  }

  const int size = n + m_kept;
  Eigen::SparseMatrix<double> k(size, size);  // K''s lower triangle in its own order: the pattern
  std::vector<Triplet> entries;
  entries.reserve(static_cast<std::size_t>(hessian.size() + jacobian.size() + size));
  for (int e = 0; e < hessian.size(); ++e)
    if (hessian.rows[e] >= 0 && hessian.cols[e] >= 0) entries.emplace_back(hessian.rows[e], hessian.cols[e], 0.0);
  for (int e = 0; e < jacobian.size(); ++e)
    if (const int kept = row_in(kept_index, e); kept >= 0) entries.emplace_back(n + kept, jacobian.cols[e], 0.0);
  // Each condensed row's products of two entries a <= b: (c_b, c_a), the
  // columns sorted within the row.
  auto for_each_product = [&](auto&& f) {
    const int* outer = jit_.outerIndexPtr();
    const int* col = jit_.innerIndexPtr();
    for (Eigen::Index i = 0; i < jit_.outerSize(); ++i)
      for (int a = outer[i]; a < outer[i + 1]; ++a)
        for (int b = a; b < outer[i + 1]; ++b) f(col[b], col[a]);
  };
  for_each_product([&](int r, int c) { entries.emplace_back(r, c, 0.0); });
  for (int i = 0; i < size; ++i) entries.emplace_back(i, i, 0.0);
  k.setFromTriplets(entries.begin(), entries.end());
  k.makeCompressed();
  for (int e = 0; e < hessian.size(); ++e)
    hessian_slot_.push_back(hessian.rows[e] < 0 || hessian.cols[e] < 0 ? -1 : SlotOf(k, hessian.rows[e], hessian.cols[e]));
  for (int e = 0; e < jacobian.size(); ++e) {
    const int kept = row_in(kept_index, e);
    jacobian_slot_.push_back(kept < 0 ? -1 : SlotOf(k, n + kept, jacobian.cols[e]));
  }
  for (int i = 0; i < size; ++i) diagonal_slot_.push_back(SlotOf(k, i, i));
  for_each_product([&](int r, int c) { product_slot_.push_back(SlotOf(k, r, c)); });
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
  for (auto* slots : {&hessian_slot_, &jacobian_slot_, &diagonal_slot_, &product_slot_})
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
  for (std::size_t j = 0; j < kept_rows_.size(); ++j) v[diagonal_slot_[static_cast<std::size_t>(n_) + j]] -= d[kept_rows_[j]];
  last_d_ = d;
  Inertia in;
  bool ok = CondenseRows(jacobian, d, v);
  if (ok) {
    ldlt_.factorize(kp_);
    ok = ldlt_.info() == Eigen::Success;
  }
  if (ok) {
    const Eigen::VectorXd& diag = ldlt_.vectorD();
    for (Eigen::Index i = 0; i < diag.size(); ++i) {
      if (diag[i] > 0) ++in.positive;
      else if (diag[i] < 0) ++in.negative;
      else ++in.zero;
    }
    in.negative += static_cast<int>(condensed_rows_.size());
  } else {
    in.zero = 1;
  }
  if (inertia) *inertia = in;
  return ok;
}

// Adds J_I^T diag(d_I)^-1 J_I into K''s values v (lower triangle: each
// product of two entries of a row once).
bool KktSystem::CondenseRows(const double* jacobian, const Eigen::VectorXd& d, double* v) {
  double* ji = jit_.valuePtr();
  std::fill(ji, ji + jit_.nonZeros(), 0.0);
  for (std::size_t e = 0; e < jit_slot_.size(); ++e)
    if (jit_slot_[e] >= 0) ji[jit_slot_[e]] += jacobian[e];
  const int* outer = jit_.outerIndexPtr();
  std::size_t q = 0;
  for (std::size_t i = 0; i < condensed_rows_.size(); ++i) {
    const double di = d[condensed_rows_[i]];
    if (!(di > 0)) return false;
    for (int a = outer[i]; a < outer[i + 1]; ++a) {
      const double wa = ji[a] / di;
      for (int b = a; b < outer[i + 1]; ++b) v[product_slot_[q++]] += wa * ji[b];
    }
  }
  return true;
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

Eigen::VectorXd KktSystem::MultiplyFactored(const Eigen::VectorXd& v) const {
  const Eigen::VectorXd vp = permutation_ * v;
  return permutation_.transpose() * Eigen::VectorXd(kp_.selfadjointView<Eigen::Upper>() * vp);
}

Eigen::VectorXd KktSystem::Factored(const Eigen::VectorXd& v) const {
  Eigen::VectorXd f(n_ + static_cast<Eigen::Index>(kept_rows_.size()));
  f << v.head(n_), v.tail(m_)(kept_rows_);
  return f;
}

Eigen::VectorXd KktSystem::Multiply(const Eigen::VectorXd& v, const Eigen::VectorXd& d, double primal_shift) const {
  const Eigen::VectorXd kv = MultiplyFactored(Factored(v));
  Eigen::VectorXd out(n_ + m_);
  out.head(n_) = kv.head(n_) - primal_shift * v.head(n_);
  // K' holds -last_d_ on the kept rows' diagonal; swap in -d.
  out.tail(m_)(kept_rows_) = kv.tail(kept_rows_.size()) + (last_d_(kept_rows_) - d(kept_rows_)).cwiseProduct(v.tail(m_)(kept_rows_));
  // A condensed row's part of K' is J_r^T J_r / d_r in the primal block:
  // take it out, and put back its own column J_r^T and row.
  const Eigen::VectorXd jv = jit_.transpose() * v.head(n_), vi = v.tail(m_)(condensed_rows_);
  out.head(n_) += jit_ * (vi - jv.cwiseQuotient(last_d_(condensed_rows_)));
  out.tail(m_)(condensed_rows_) = jv - d(condensed_rows_).cwiseProduct(vi);
  return out;
}

Eigen::VectorXd KktSystem::SolveOnce(const Eigen::VectorXd& rhs) const {
  const Eigen::VectorXd di = last_d_(condensed_rows_), ri = rhs.tail(m_)(condensed_rows_);
  Eigen::VectorXd reduced = Factored(rhs);
  reduced.head(n_) += jit_ * ri.cwiseQuotient(di);
  const Eigen::VectorXd sol = permutation_.transpose() * Eigen::VectorXd(ldlt_.solve(Eigen::VectorXd(permutation_ * reduced)));
  Eigen::VectorXd out(n_ + m_);
  out.head(n_) = sol.head(n_);
  out.tail(m_)(kept_rows_) = sol.tail(kept_rows_.size());
  out.tail(m_)(condensed_rows_) = (jit_.transpose() * sol.head(n_) - ri).cwiseQuotient(di);
  return out;
}

Eigen::VectorXd KktSystem::Solve(const Eigen::VectorXd& rhs, const Eigen::VectorXd& exact_d, double primal_shift,
                                 int refinement_steps) const {
  Eigen::VectorXd v = SolveOnce(rhs);
  const double scale = std::max(1.0, rhs.lpNorm<Eigen::Infinity>());
  for (int step = 0; step < refinement_steps; ++step) {
    const Eigen::VectorXd residual = rhs - Multiply(v, exact_d, primal_shift);
    if (residual.lpNorm<Eigen::Infinity>() <= 1e-12 * scale) break;
    v += SolveOnce(residual);
  }
  return v;
}

}  // namespace coopmmr::solver
