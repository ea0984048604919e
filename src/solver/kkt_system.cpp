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
  kept_index_.assign(static_cast<std::size_t>(m), -1);
  std::vector<int> condensed_of(static_cast<std::size_t>(m), -1);
  for (int r = 0; r < m; ++r) {
    if (!condensed.empty() && condensed[static_cast<std::size_t>(r)]) {
      condensed_of[static_cast<std::size_t>(r)] = static_cast<int>(condensed_rows_.size());
      condensed_rows_.push_back(r);
    } else {
      kept_index_[static_cast<std::size_t>(r)] = m_kept_++;
    }
  }
  // J_I's entries, grouped by row in the order the rows were condensed.
  std::vector<std::vector<std::pair<int, int>>> by_row(condensed_rows_.size());
  for (int e = 0; e < jacobian.size(); ++e) {
    const int r = jacobian.rows[e], c = jacobian.cols[e];
    if (r >= 0 && c >= 0 && condensed_of[static_cast<std::size_t>(r)] >= 0)
      by_row[static_cast<std::size_t>(condensed_of[static_cast<std::size_t>(r)])].emplace_back(c, e);
  }
  ji_start_.push_back(0);
  for (const auto& row : by_row) {
    for (const auto& [c, e] : row) {
      ji_col_.push_back(c);
      ji_value_.push_back(e);
    }
    ji_start_.push_back(static_cast<int>(ji_col_.size()));
  }
  ji_val_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(ji_col_.size()));

  const int size = n + m_kept_;
  Eigen::SparseMatrix<double> k(size, size);  // K''s lower triangle in its own order: the pattern
  std::vector<Triplet> entries;
  entries.reserve(static_cast<std::size_t>(hessian.size() + jacobian.size() + size));
  for (int e = 0; e < hessian.size(); ++e)
    if (hessian.rows[e] >= 0 && hessian.cols[e] >= 0) entries.emplace_back(hessian.rows[e], hessian.cols[e], 0.0);
  auto kept_row = [&](int e) { return jacobian.rows[e] < 0 ? -1 : kept_index_[static_cast<std::size_t>(jacobian.rows[e])]; };
  for (int e = 0; e < jacobian.size(); ++e)
    if (kept_row(e) >= 0 && jacobian.cols[e] >= 0) entries.emplace_back(n + kept_row(e), jacobian.cols[e], 0.0);
  auto for_each_product = [&](auto&& f) {
    for (std::size_t i = 0; i + 1 < ji_start_.size(); ++i)
      for (int a = ji_start_[i]; a < ji_start_[i + 1]; ++a)
        for (int b = a; b < ji_start_[i + 1]; ++b) {
          const int ca = ji_col_[static_cast<std::size_t>(a)], cb = ji_col_[static_cast<std::size_t>(b)];
          f(std::max(ca, cb), std::min(ca, cb));
        }
  };
  for_each_product([&](int r, int c) { entries.emplace_back(r, c, 0.0); });
  for (int i = 0; i < size; ++i) entries.emplace_back(i, i, 0.0);
  k.setFromTriplets(entries.begin(), entries.end());
  k.makeCompressed();
  auto slot = [&](int r, int c) { return r < 0 || c < 0 ? -1 : SlotOf(k, r, c); };
  for (int e = 0; e < hessian.size(); ++e) hessian_slot_.push_back(slot(hessian.rows[e], hessian.cols[e]));
  for (int e = 0; e < jacobian.size(); ++e) jacobian_slot_.push_back(kept_row(e) < 0 ? -1 : slot(n + kept_row(e), jacobian.cols[e]));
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
  for (int r = 0; r < m_; ++r)
    if (const int kept = kept_index_[static_cast<std::size_t>(r)]; kept >= 0) v[diagonal_slot_[static_cast<std::size_t>(n_ + kept)]] -= d[r];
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
    in.negative += m_ - m_kept_;
  } else {
    in.zero = 1;
  }
  if (inertia) *inertia = in;
  return ok;
}

// Adds J_I^T diag(d_I)^-1 J_I into K''s values v (lower triangle: each
// product of two entries of a row once, twice where both sit in one column).
bool KktSystem::CondenseRows(const double* jacobian, const Eigen::VectorXd& d, double* v) {
  std::size_t q = 0;
  for (std::size_t i = 0; i < condensed_rows_.size(); ++i) {
    const double di = d[condensed_rows_[i]];
    if (!(di > 0)) return false;
    const double w = 1.0 / di;
    const int first = ji_start_[i], last = ji_start_[i + 1];
    for (int a = first; a < last; ++a) ji_val_[a] = jacobian[ji_value_[static_cast<std::size_t>(a)]];
    for (int a = first; a < last; ++a) {
      const double wa = w * ji_val_[a];
      v[product_slot_[q++]] += wa * ji_val_[a];
      for (int b = a + 1; b < last; ++b)
        v[product_slot_[q++]] += (ji_col_[static_cast<std::size_t>(a)] == ji_col_[static_cast<std::size_t>(b)] ? 2.0 : 1.0) * wa * ji_val_[b];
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

// J_r . v_x for condensed row i.
double KktSystem::RowTimes(std::size_t i, const Eigen::VectorXd& v) const {
  double s = 0.0;
  for (int e = ji_start_[i]; e < ji_start_[i + 1]; ++e) s += ji_val_[e] * v[ji_col_[static_cast<std::size_t>(e)]];
  return s;
}

void KktSystem::AddRowTransposed(std::size_t i, double t, Eigen::VectorXd& v) const {
  for (int e = ji_start_[i]; e < ji_start_[i + 1]; ++e) v[ji_col_[static_cast<std::size_t>(e)]] += ji_val_[e] * t;
}

Eigen::VectorXd KktSystem::Factored(const Eigen::VectorXd& v) const {
  Eigen::VectorXd f(n_ + m_kept_);
  f.head(n_) = v.head(n_);
  for (int r = 0; r < m_; ++r)
    if (const int kept = kept_index_[static_cast<std::size_t>(r)]; kept >= 0) f[n_ + kept] = v[n_ + r];
  return f;
}

Eigen::VectorXd KktSystem::Multiply(const Eigen::VectorXd& v, const Eigen::VectorXd& d, double primal_shift) const {
  const Eigen::VectorXd kv = MultiplyFactored(Factored(v));
  Eigen::VectorXd out(n_ + m_);
  out.head(n_) = kv.head(n_) - primal_shift * v.head(n_);
  // K' holds -last_d_ on the kept rows' diagonal; swap in -d.
  for (int r = 0; r < m_; ++r)
    if (const int kept = kept_index_[static_cast<std::size_t>(r)]; kept >= 0)
      out[n_ + r] = kv[n_ + kept] + (last_d_[r] - d[r]) * v[n_ + r];
  // A condensed row's part of K' is J_r^T J_r / d_r in the primal block:
  // take it out, and put back its own column J_r^T and row.
  for (std::size_t i = 0; i < condensed_rows_.size(); ++i) {
    const int r = condensed_rows_[i];
    const double jv = RowTimes(i, v);
    AddRowTransposed(i, v[n_ + r] - jv / last_d_[r], out);
    out[n_ + r] = jv - d[r] * v[n_ + r];
  }
  return out;
}

Eigen::VectorXd KktSystem::SolveOnce(const Eigen::VectorXd& rhs) const {
  Eigen::VectorXd reduced = Factored(rhs);
  for (std::size_t i = 0; i < condensed_rows_.size(); ++i) {
    const int r = condensed_rows_[i];
    AddRowTransposed(i, rhs[n_ + r] / last_d_[r], reduced);
  }
  const Eigen::VectorXd sol = permutation_.transpose() * Eigen::VectorXd(ldlt_.solve(Eigen::VectorXd(permutation_ * reduced)));
  Eigen::VectorXd out(n_ + m_);
  out.head(n_) = sol.head(n_);
  for (int r = 0; r < m_; ++r)
    if (const int kept = kept_index_[static_cast<std::size_t>(r)]; kept >= 0) out[n_ + r] = sol[n_ + kept];
  for (std::size_t i = 0; i < condensed_rows_.size(); ++i) {
    const int r = condensed_rows_[i];
    out[n_ + r] = (RowTimes(i, out) - rhs[n_ + r]) / last_d_[r];
  }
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
