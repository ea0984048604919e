#pragma once
// One piece of a transcription: rows [row0, row0 + num_rows) of g that depend
// only on the variables `vars` (a handful: one robot at one step). A block
// is written once as a function templated on the scalar,
//   template <class T> void operator()(const T* z, T* out) const;
// and evaluated with doubles (values), Jet<N, 1> (Jacobian) or Jet<N, 2>
// (Hessian), N the smallest supported size >= vars.size() (or >= the
// variables it is nonlinear in). A function may also give its Jacobian or
// weighted Hessian in closed form (the grasp and clearance rows do); the
// jets are then its fallback and, in the tests, its reference.

#include <array>
#include <concepts>
#include <memory>
#include <stdexcept>
#include <vector>

#include "coopmmr/nmpc/jet.hpp"

namespace coopmmr::nmpc {

inline constexpr int kMaxBlockVariables = 24;

/// A stage function of num_vars() variables that can give its row-major
/// Jacobian itself, returning false where it cannot; the jets are the
/// fallback.
template <class F>
concept HasClosedFormJacobian = requires(const F& f, const double* z, double* jac) {
  { f.Jacobian(z, jac) } -> std::same_as<bool>;
  { f.num_vars() } -> std::convertible_to<int>;
};

/// A stage function that can give the Hessian of sum_r w[r] out[r] itself
/// (column-major, num_vars x num_vars), returning false where it cannot; the
/// jets are the fallback.
template <class F>
concept HasClosedFormHessian = requires(const F& f, const double* z, const double* w, double* hess) {
  { f.WeightedHessian(z, w, hess) } -> std::same_as<bool>;
};

class StageBlock {
 public:
  StageBlock(std::vector<int> vars, int row0, int num_rows)
      : vars_(std::move(vars)), row0_(row0), num_rows_(num_rows) {}
  virtual ~StageBlock() = default;

  const std::vector<int>& vars() const { return vars_; }
  int row0() const { return row0_; }
  int num_rows() const { return num_rows_; }
  int num_vars() const { return static_cast<int>(vars_.size()); }

  /// out[r] for r < num_rows at local variables z.
  virtual void Values(const double* z, double* out) const = 0;
  /// Row-major num_rows x num_vars Jacobian.
  virtual void Jacobian(const double* z, double* jac) const = 0;
  /// Column-major num_vars x num_vars Hessian of sum_r w[r] out[r].
  virtual void WeightedHessian(const double* z, const double* w, double* hess) const = 0;

 private:
  std::vector<int> vars_;
  int row0_, num_rows_;
};

namespace detail {

template <int N, int O, class F>
void EvaluateJets(const F& f, int n, int rows, const double* z, std::vector<Jet<N, O>>& out) {
  std::array<Jet<N, O>, N> zj;
  for (int i = 0; i < n; ++i) zj[static_cast<std::size_t>(i)] = Jet<N, O>::Variable(z[i], i);
  out.assign(static_cast<std::size_t>(rows), Jet<N, O>());
  f(zj.data(), out.data());
}

template <int N, class F>
void JacobianN(const F& f, int n, int rows, const double* z, double* jac) {
  thread_local std::vector<Jet<N, 1>> out;
  EvaluateJets<N, 1>(f, n, rows, z, out);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < n; ++c) jac[r * n + c] = out[static_cast<std::size_t>(r)].g[c];
}

/// A stage function that can give sum_r w[r] out[r] directly, cheaper than
/// its rows one by one.
template <class F>
concept HasWeightedSum = requires(const F& f, const Jet<4, 2>* z, const double* w) {
  { f.Weighted(z, w) } -> std::convertible_to<Jet<4, 2>>;
};

/// A stage function whose rows are affine, jointly and with constant
/// coefficients, in every local variable outside f.nonlinear_variables()
/// (ascending): its Hessian is zero outside those rows and columns, so the
/// second-order jets need carry only them (4 of a base's 8 variables, 7 of a
/// grasp's 12).
template <class F>
concept HasNonlinearVariables = requires(const F& f) {
  { f.nonlinear_variables() } -> std::convertible_to<std::vector<int>>;
};

/// The Hessian of sum_r w[r] out[r] with jets seeded only at the local
/// variables `seeds` (all others enter as constants); entries outside
/// seeds x seeds are zero.
template <int N, class F>
void HessianN(const F& f, const std::vector<int>& seeds, int n, int rows, const double* z, const double* w,
              double* hess) {
  thread_local std::vector<Jet<N, 2>> zj;  // n constant jets, then the seeds
  zj.assign(z, z + n);
  const int k = static_cast<int>(seeds.size());
  for (int a = 0; a < k; ++a) {
    const int i = seeds[static_cast<std::size_t>(a)];
    zj[static_cast<std::size_t>(i)] = Jet<N, 2>::Variable(z[i], a);
  }
  Eigen::Matrix<double, N, N> h = Eigen::Matrix<double, N, N>::Zero();
  if constexpr (HasWeightedSum<F>) {
    h = f.Weighted(zj.data(), w).h;
  } else {
    thread_local std::vector<Jet<N, 2>> out;
    out.assign(static_cast<std::size_t>(rows), Jet<N, 2>());
    f(zj.data(), out.data());
    for (int r = 0; r < rows; ++r)
      if (w[r] != 0.0) h += w[r] * out[static_cast<std::size_t>(r)].h;
  }
  std::fill(hess, hess + n * n, 0.0);
  for (int b = 0; b < k; ++b)
    for (int a = 0; a < k; ++a)
      hess[seeds[static_cast<std::size_t>(b)] * n + seeds[static_cast<std::size_t>(a)]] = h(a, b);
}

}  // namespace detail

/// A StageBlock from a functor F with `int num_rows() const` and the
/// templated call operator.
template <class F>
class FunctorBlock final : public StageBlock {
 public:
  FunctorBlock(std::vector<int> vars, int row0, F f) : StageBlock(std::move(vars), row0, f.num_rows()), f_(std::move(f)) {
    if (num_vars() > kMaxBlockVariables) throw std::invalid_argument("stage block has too many variables");
    if constexpr (detail::HasNonlinearVariables<F>) {
      hessian_seeds_ = f_.nonlinear_variables();
    } else {
      for (int i = 0; i < num_vars(); ++i) hessian_seeds_.push_back(i);
    }
  }
  const F& functor() const { return f_; }

  void Values(const double* z, double* out) const override { f_(z, out); }

  void Jacobian(const double* z, double* jac) const override {
    if constexpr (HasClosedFormJacobian<F>)
      if (f_.Jacobian(z, jac)) return;
    const int n = num_vars(), m = num_rows();
    if (n <= 4) return detail::JacobianN<4>(f_, n, m, z, jac);
    if (n <= 8) return detail::JacobianN<8>(f_, n, m, z, jac);
    if (n <= 12) return detail::JacobianN<12>(f_, n, m, z, jac);
    if (n <= 16) return detail::JacobianN<16>(f_, n, m, z, jac);
    return detail::JacobianN<kMaxBlockVariables>(f_, n, m, z, jac);
  }

  void WeightedHessian(const double* z, const double* w, double* hess) const override {
    if constexpr (HasClosedFormHessian<F>)
      if (f_.WeightedHessian(z, w, hess)) return;
    const int n = num_vars(), m = num_rows(), k = static_cast<int>(hessian_seeds_.size());
    const std::vector<int>& s = hessian_seeds_;
    if (k <= 4) return detail::HessianN<4>(f_, s, n, m, z, w, hess);
    if (k <= 8) return detail::HessianN<8>(f_, s, n, m, z, w, hess);
    if (k <= 12) return detail::HessianN<12>(f_, s, n, m, z, w, hess);
    if (k <= 16) return detail::HessianN<16>(f_, s, n, m, z, w, hess);
    return detail::HessianN<kMaxBlockVariables>(f_, s, n, m, z, w, hess);
  }

 private:
  F f_;
  std::vector<int> hessian_seeds_;  ///< local variables the Hessian's jets carry
};

template <class F>
std::unique_ptr<StageBlock> MakeBlock(std::vector<int> vars, int row0, F f) {
  return std::make_unique<FunctorBlock<F>>(std::move(vars), row0, std::move(f));
}

}  // namespace coopmmr::nmpc
