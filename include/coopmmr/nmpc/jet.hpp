#pragma once
// Forward-mode differentiation to second order: a Jet<N, 2> carries a value,
// its gradient g (N) and its Hessian h (N x N, symmetric) with respect to N
// seeded inputs, so one evaluation of a stage function gives its values, its
// Jacobian and the Hessian of every output exactly (no finite differences).
//
// Why not Eigen's AutoDiffScalar nested in itself: measured on the robot's
// forward kinematics (8 inputs) it took 300 us per Hessian against ~15 us
// here, because every nested temporary carries N full inner jets.
//
// Rules (a, b jets; f a scalar function):
//   (a b)' = a' b + a b',  (a b)'' = a'' b + a b'' + a' b'^T + b' a'^T,
//   f(a)'  = f'(a) a',     f(a)''  = f'(a) a'' + f''(a) a' a'^T.

#include <Eigen/Core>
#include <cmath>

namespace coopmmr::nmpc {

template <int N, int Order>
struct Jet {
  static_assert(Order == 1 || Order == 2);
  static constexpr int kHessianSize = Order == 2 ? N : 0;
  using Gradient = Eigen::Matrix<double, N, 1>;
  using Hessian = Eigen::Matrix<double, kHessianSize, kHessianSize>;

  double v = 0.0;
  Gradient g = Gradient::Zero();
  Hessian h = Hessian::Zero();

  Jet() = default;
  Jet(double value) : v(value) {}  // NOLINT: constants enter expressions implicitly

  /// The independent variable number i (0-based) at value x.
  static Jet Variable(double x, int i) {
    Jet j(x);
    j.g[i] = 1.0;
    return j;
  }

  Jet& operator+=(const Jet& o) { return *this = *this + o; }
  Jet& operator-=(const Jet& o) { return *this = *this - o; }
  Jet& operator*=(const Jet& o) { return *this = *this * o; }
  Jet& operator/=(const Jet& o) { return *this = *this / o; }
};

namespace detail {
/// f(a) from f(a.v), f'(a.v), f''(a.v).
template <int N, int O>
Jet<N, O> Chain(const Jet<N, O>& a, double f, double df, double ddf) {
  Jet<N, O> r;
  r.v = f;
  r.g = df * a.g;
  if constexpr (O == 2) r.h = df * a.h + ddf * (a.g * a.g.transpose());
  return r;
}
}  // namespace detail

template <int N, int O>
Jet<N, O> operator+(const Jet<N, O>& a, const Jet<N, O>& b) {
  Jet<N, O> r;
  r.v = a.v + b.v;
  r.g = a.g + b.g;
  if constexpr (O == 2) r.h = a.h + b.h;
  return r;
}
template <int N, int O>
Jet<N, O> operator-(const Jet<N, O>& a, const Jet<N, O>& b) {
  Jet<N, O> r;
  r.v = a.v - b.v;
  r.g = a.g - b.g;
  if constexpr (O == 2) r.h = a.h - b.h;
  return r;
}
template <int N, int O>
Jet<N, O> operator-(const Jet<N, O>& a) {
  Jet<N, O> r;
  r.v = -a.v;
  r.g = -a.g;
  if constexpr (O == 2) r.h = -a.h;
  return r;
}
template <int N, int O>
Jet<N, O> operator*(const Jet<N, O>& a, const Jet<N, O>& b) {
  Jet<N, O> r;
  r.v = a.v * b.v;
  r.g = a.v * b.g + b.v * a.g;
  if constexpr (O == 2) {
    const auto cross = a.g * b.g.transpose();
    r.h = a.v * b.h + b.v * a.h + cross + cross.transpose();
  }
  return r;
}
template <int N, int O>
Jet<N, O> operator/(const Jet<N, O>& a, const Jet<N, O>& b) {
  const double inv = 1.0 / b.v;
  return a * detail::Chain(b, inv, -inv * inv, 2.0 * inv * inv * inv);
}
// Mixed jet/double forms keep constants cheap (no zero gradients to add).
template <int N, int O>
Jet<N, O> operator*(const Jet<N, O>& a, double s) {
  Jet<N, O> r;
  r.v = a.v * s;
  r.g = a.g * s;
  if constexpr (O == 2) r.h = a.h * s;
  return r;
}
template <int N, int O>
Jet<N, O> operator*(double s, const Jet<N, O>& a) {
  return a * s;
}
template <int N, int O>
Jet<N, O> operator+(const Jet<N, O>& a, double s) {
  Jet<N, O> r = a;
  r.v += s;
  return r;
}
template <int N, int O>
Jet<N, O> operator+(double s, const Jet<N, O>& a) {
  return a + s;
}
template <int N, int O>
Jet<N, O> operator-(const Jet<N, O>& a, double s) {
  return a + (-s);
}
template <int N, int O>
Jet<N, O> operator-(double s, const Jet<N, O>& a) {
  return -a + s;
}
template <int N, int O>
Jet<N, O> operator/(const Jet<N, O>& a, double s) {
  return a * (1.0 / s);
}

template <int N, int O>
Jet<N, O> sin(const Jet<N, O>& a) {
  const double s = std::sin(a.v), c = std::cos(a.v);
  return detail::Chain(a, s, c, -s);
}
template <int N, int O>
Jet<N, O> cos(const Jet<N, O>& a) {
  const double s = std::sin(a.v), c = std::cos(a.v);
  return detail::Chain(a, c, -s, -c);
}
/// @pre a.v > 0 (the derivative is unbounded at 0).
template <int N, int O>
Jet<N, O> sqrt(const Jet<N, O>& a) {
  const double r = std::sqrt(a.v);
  return detail::Chain(a, r, 0.5 / r, -0.25 / (r * a.v));
}

// Comparisons look at the value only (for branches that are not
// differentiated through, e.g. choosing a region).
template <int N, int O>
bool operator<(const Jet<N, O>& a, const Jet<N, O>& b) {
  return a.v < b.v;
}
template <int N, int O>
bool operator>(const Jet<N, O>& a, const Jet<N, O>& b) {
  return a.v > b.v;
}

/// The value of a double or a jet.
inline double ValueOf(double x) { return x; }
template <int N, int O>
double ValueOf(const Jet<N, O>& j) {
  return j.v;
}

}  // namespace coopmmr::nmpc

namespace Eigen {
template <int N, int O>
struct NumTraits<coopmmr::nmpc::Jet<N, O>> : NumTraits<double> {
  using Real = coopmmr::nmpc::Jet<N, O>;
  using NonInteger = coopmmr::nmpc::Jet<N, O>;
  using Nested = coopmmr::nmpc::Jet<N, O>;
  using Literal = coopmmr::nmpc::Jet<N, O>;
  enum { IsComplex = 0, IsInteger = 0, IsSigned = 1, RequireInitialization = 1, ReadCost = 1 + N, AddCost = 1 + N,
         MulCost = 1 + N * (O == 2 ? N : 1) };
};
template <int N, int O, typename BinaryOp>
struct ScalarBinaryOpTraits<coopmmr::nmpc::Jet<N, O>, double, BinaryOp> {
  using ReturnType = coopmmr::nmpc::Jet<N, O>;
};
template <int N, int O, typename BinaryOp>
struct ScalarBinaryOpTraits<double, coopmmr::nmpc::Jet<N, O>, BinaryOp> {
  using ReturnType = coopmmr::nmpc::Jet<N, O>;
};
}  // namespace Eigen
