#pragma once
// First-order models of a mobile manipulator and their RK4 discretisation
// (the paper's q^{k+1} = f(q^k, u^k)), templated on the scalar so the NMPC
// can differentiate them.
//
// State  s = [x, y, phi, q_1 .. q_m]  (base pose in the world, arm joints).
// Input  u = [v, omega, dq_1 .. dq_m]          differential drive, or
//        u = [vx, vy, omega, dq_1 .. dq_m]     holonomic (base-frame velocities).

#include <Eigen/Core>
#include <cmath>

#include "coopmmr/scenario/scenario.hpp"

namespace coopmmr::robot {

using scenario::BaseModel;

template <typename T>
using VecT = Eigen::Matrix<T, Eigen::Dynamic, 1>;

/// ds/dt = F(s, u):
///   differential drive: x' = v cos phi, y' = v sin phi, phi' = omega;
///   holonomic: [x', y'] = R(phi) [vx, vy], phi' = omega;
///   every joint: q_j' = dq_j.
/// @pre s.size() == 3 + m, u.size() == (2 or 3) + m for the model.
template <typename T, typename S, typename U>
VecT<T> StateDerivative(BaseModel model, const S& s, const U& u) {
  using std::cos, std::sin;
  const Eigen::Index m = s.size() - 3;
  VecT<T> d(s.size());
  const T c = cos(T(s[2])), sn = sin(T(s[2]));
  if (model == BaseModel::kDifferentialDrive) {
    d[0] = T(u[0]) * c;
    d[1] = T(u[0]) * sn;
    d[2] = T(u[1]);
    for (Eigen::Index j = 0; j < m; ++j) d[3 + j] = T(u[2 + j]);
  } else {
    d[0] = c * T(u[0]) - sn * T(u[1]);
    d[1] = sn * T(u[0]) + c * T(u[1]);
    d[2] = T(u[2]);
    for (Eigen::Index j = 0; j < m; ++j) d[3 + j] = T(u[3 + j]);
  }
  return d;
}

/// One classic Runge-Kutta 4 step of length dt with u held constant:
///   k1 = F(s), k2 = F(s + dt/2 k1), k3 = F(s + dt/2 k2), k4 = F(s + dt k3),
///   s+ = s + dt/6 (k1 + 2 k2 + 2 k3 + k4).
template <typename T, typename S, typename U>
VecT<T> Rk4Step(BaseModel model, const S& s, const U& u, double dt) {
  const VecT<T> s0 = s.template cast<T>();
  const T h(dt), half(0.5 * dt);
  const VecT<T> k1 = StateDerivative<T>(model, s0, u);
  const VecT<T> k2 = StateDerivative<T>(model, VecT<T>(s0 + half * k1), u);
  const VecT<T> k3 = StateDerivative<T>(model, VecT<T>(s0 + half * k2), u);
  const VecT<T> k4 = StateDerivative<T>(model, VecT<T>(s0 + h * k3), u);
  return s0 + (h / T(6)) * (k1 + T(2) * k2 + T(2) * k3 + k4);
}

}  // namespace coopmmr::robot
