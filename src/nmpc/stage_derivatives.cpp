// Closed-form Jacobians and weighted Hessians of the grasp and clearance
// rows.
//
// Both blocks see the arm only through points P(w) of its local pose (base
// at the origin), w = (phi, q) the 1 + m variables the arm depends on; the
// base position t = (x, y) only translates them, and the object enters
// through its position and yaw in a few simple terms. So with P's gradient
// and Hessian from the (1 + m)-wide jets, the chain rule gives the block's
// Hessian directly: for a disc at p = t + P(w) and an outer term s(p, c, yaw),
//   d2s/dz2 = D^T (d2s/dp2) D + sum_k (ds/dp_k) d2P_k/dw2 + cross terms,
//   D = dp/dz = [I_2 | dP/dw],
// a few small products per disc instead of 12-wide jets through every
// operation; the Jacobian likewise, d row/dz = (d row/dp) D + direct terms. The jets stay as the reference (the derivative tests check
// these against finite differences).

#include <cmath>

#include "coopmmr/nmpc/arm_jets.hpp"
#include "coopmmr/nmpc/collision_model.hpp"
#include "coopmmr/nmpc/stage_functions.hpp"

namespace coopmmr::nmpc {

namespace {

template <int M>
std::array<double, M> ArmVariables(const double* z) {
  std::array<double, M> w{};
  for (int a = 0; a < M; ++a) w[static_cast<std::size_t>(a)] = z[2 + a];
  return w;
}

/// Adds, for a disc at p = t + P(w) (t = z[0..1], w = z[2..M+1]), the terms
/// of an outer function with gradient gp and Hessian hpp I in p and mixed
/// second derivative p_yaw with the variable at `yaw`.
template <int M>
void AddDisc(Eigen::Ref<Eigen::MatrixXd> h, const Vec2T<Jet<M, 2>>& p, const Vec2& gp, double hpp, const Vec2& p_yaw,
             int yaw) {
  Eigen::Matrix<double, 2, M + 2> d;
  d.template leftCols<2>().setIdentity();
  d.template block<1, M>(0, 2) = p[0].g.transpose();
  d.template block<1, M>(1, 2) = p[1].g.transpose();
  if (hpp != 0.0) h.template topLeftCorner<M + 2, M + 2>() += hpp * (d.transpose() * d);
  if (!p_yaw.isZero(0.0)) {
    const Eigen::Matrix<double, M + 2, 1> v = d.transpose() * p_yaw;
    h.col(yaw).template head<M + 2>() += v;
    h.row(yaw).template head<M + 2>() += v.transpose();
  }
  h.template block<M, M>(2, 2) += gp[0] * p[0].h + gp[1] * p[1].h;
}

/// f.template operator()<M>() for M = 1 + joints, false beyond 7 joints.
template <class Call>
bool ForArm(int joints, Call&& call) {
  switch (joints) {
    case 1: return call.template operator()<2>(), true;
    case 2: return call.template operator()<3>(), true;
    case 3: return call.template operator()<4>(), true;
    case 4: return call.template operator()<5>(), true;
    case 5: return call.template operator()<6>(), true;
    case 6: return call.template operator()<7>(), true;
    case 7: return call.template operator()<8>(), true;
    default: return false;
  }
}

/// Writes into a Jacobian row the derivative g . p of a term linear in a
/// disc centre p = t + P(w): g in t, g . dP/dw in w.
template <int M, int O>
void AddDiscRow(double* row, const Vec2T<Jet<M, O>>& p, const Vec2& g) {
  row[0] += g.x();
  row[1] += g.y();
  for (int a = 0; a < M; ++a) row[2 + a] += g.x() * p[0].g[a] + g.y() * p[1].g[a];
}

/// R(yaw) v and its derivative in yaw.
Vec2 Rotated(double c, double s, const Vec2& v) { return {c * v.x() - s * v.y(), s * v.x() + c * v.y()}; }
Vec2 Perp(const Vec2& v) { return {-v.y(), v.x()}; }

}  // namespace

template <int M>
void GraspRows::ClosedFormHessian(const double* z, const double* w, double* hess) const {
  const int m = M - 1, n = M + 6, yaw = 6 + m;
  const robot::ArmPose<Jet<M, 2>>& arm = detail::LocalArmPose<M, 2>(robot->type, ArmVariables<M>(z));
  const auto& e = arm.end_effector;
  const auto& a = arm.approach;
  Eigen::Map<Eigen::MatrixXd> h(hess, n, n);
  h.setZero();
  const double dir = z[yaw] + robot->grasp_yaw, sd = std::sin(dir), cd = std::cos(dir);
  h.template block<M, M>(2, 2) =
      w[0] * e[0].h + w[1] * e[1].h + w[2] * e[2].h + w[3] * (cd * a[1].h - sd * a[0].h) + w[4] * a[2].h;
  const Vec2 r_world = Rotated(std::cos(z[yaw]), std::sin(z[yaw]), robot->grasp_position.head<2>());
  h(yaw, yaw) = w[0] * r_world.x() + w[1] * r_world.y() + w[3] * (a[0].v * sd - a[1].v * cd);
  const Eigen::Matrix<double, M, 1> mixed = -w[3] * (cd * a[0].g + sd * a[1].g);
  h.col(yaw).template segment<M>(2) = mixed;
  h.row(yaw).template segment<M>(2) = mixed.transpose();
}

bool GraspRows::WeightedHessian(const double* z, const double* w, double* hess) const {
  return ForArm(robot->num_joints(), [&]<int M>() { ClosedFormHessian<M>(z, w, hess); });
}

// Rows e_x - o_x - (R r)_x, e_y - o_y - (R r)_y, e_z - o_z - r_z,
// -a_x sin(dir) + a_y cos(dir), a_z.
template <int M>
void GraspRows::ClosedFormJacobian(const double* z, double* jac) const {
  const int m = M - 1, n = M + 6, yaw = 6 + m;
  const robot::ArmPose<Jet<M, 1>>& arm = detail::LocalArmPose<M, 1>(robot->type, ArmVariables<M>(z));
  const auto& e = arm.end_effector;
  const auto& a = arm.approach;
  std::fill(jac, jac + 5 * n, 0.0);
  const Vec2 r_world = Rotated(std::cos(z[yaw]), std::sin(z[yaw]), robot->grasp_position.head<2>());
  const double dir = z[yaw] + robot->grasp_yaw, sd = std::sin(dir), cd = std::cos(dir);
  for (int k = 0; k < 3; ++k) {
    double* row = jac + k * n;
    if (k < 2) row[k] = 1.0;
    for (int b = 0; b < M; ++b) row[2 + b] = e[k].g[b];
    row[3 + m + k] = -1.0;
  }
  jac[yaw] = r_world.y();
  jac[n + yaw] = -r_world.x();
  for (int b = 0; b < M; ++b) {
    jac[3 * n + 2 + b] = cd * a[1].g[b] - sd * a[0].g[b];
    jac[4 * n + 2 + b] = a[2].g[b];
  }
  jac[3 * n + yaw] = -a[0].v * cd - a[1].v * sd;
}

bool GraspRows::Jacobian(const double* z, double* jac) const {
  return ForArm(robot->num_joints(), [&]<int M>() { ClosedFormJacobian<M>(z, jac); });
}

// Rows (weights w) in RobotClearanceRows' order; per disc, with p its centre
// and n = R(yaw) N the weighted wedge normal:
//   static faces  sum w a . p             gradient A in p;
//   wedge sides   -n . (p - c)            -n in p, n in c, p-yaw -n',
//                                         c-yaw n', yaw-yaw n . (p - c);
//   dynamic       -tau |p|^2 + 2 b . p    -2 tau p + 2 b in p, -2 tau I.
template <int M>
void RobotClearanceRows::ClosedFormHessian(const double* z, const double* w, double* hess) const {
  using J = Jet<M, 2>;
  const int m = M - 1, n = M + 5, cx = 3 + m, cy = 4 + m, yaw = 5 + m;
  const robot::ArmPose<J>& arm = detail::LocalArmPose<M, 2>(robot->type, ArmVariables<M>(z));
  Eigen::Map<Eigen::MatrixXd> h(hess, n, n);
  h.setZero();
  const Vec2 t(z[0], z[1]), centre(z[cx], z[cy]);
  const double c = std::cos(z[yaw]), s = std::sin(z[yaw]);
  const std::array<J, 2> origin{J(0.0), J(0.0)};
  const int discs = num_static_discs(), faces_n = static_cast<int>(faces.size()), sides = num_wedge_sides();
  Vec2T<J> p;
  for (int j = 0; j < discs; ++j) {
    StaticDisc(arm, origin.data(), j, p);
    Vec2 gp = Vec2::Zero(), p_yaw = Vec2::Zero();
    for (int f = 0; f < faces_n; ++f) gp += w[j * faces_n + f] * faces[static_cast<std::size_t>(f)].a;
    Vec2 normal = Vec2::Zero();
    for (int k = 0; k < sides; ++k)
      normal += w[discs * faces_n + j * sides + k] * robot->wedge[static_cast<std::size_t>(k)].normal;
    if (!normal.isZero(0.0)) {
      const Vec2 nw = Rotated(c, s, normal), dn = Perp(nw);
      const Vec2 rel = t + Vec2(p[0].v, p[1].v) - centre;
      gp -= nw;
      p_yaw = -dn;
      h(cx, yaw) += dn.x();
      h(cy, yaw) += dn.y();
      h(yaw, cx) += dn.x();
      h(yaw, cy) += dn.y();
      h(yaw, yaw) += nw.dot(rel);
    }
    AddDisc<M>(h, p, gp, 0.0, p_yaw, yaw);
  }
  const int first_dynamic = discs * (faces_n + sides), obstacles_n = static_cast<int>(obstacles.size());
  for (int j = 0; j < num_dynamic_discs() && obstacles_n > 0; ++j) {
    double tau = 0.0;
    Vec2 b = Vec2::Zero();
    for (int o = 0; o < obstacles_n; ++o) {
      const double wr = w[first_dynamic + j * obstacles_n + o];
      tau += wr;
      b += wr * obstacles[static_cast<std::size_t>(o)].centre;
    }
    if (tau == 0.0 && b.isZero(0.0)) continue;
    DynamicDisc(arm, origin.data(), j, p);
    const Vec2 centre_j = t + Vec2(p[0].v, p[1].v);
    AddDisc<M>(h, p, -2.0 * tau * centre_j + 2.0 * b, -2.0 * tau, Vec2::Zero(), yaw);
  }
}

bool RobotClearanceRows::WeightedHessian(const double* z, const double* w, double* hess) const {
  return ForArm(robot->num_joints(), [&]<int M>() { ClosedFormHessian<M>(z, w, hess); });
}

template <int M>
void RobotClearanceRows::ClosedFormJacobian(const double* z, double* jac) const {
  using J = Jet<M, 1>;
  const int m = M - 1, n = M + 5, cx = 3 + m, cy = 4 + m, yaw = 5 + m;
  const robot::ArmPose<J>& arm = detail::LocalArmPose<M, 1>(robot->type, ArmVariables<M>(z));
  std::fill(jac, jac + num_rows() * n, 0.0);
  const Vec2 t(z[0], z[1]), centre(z[cx], z[cy]);
  const double c = std::cos(z[yaw]), s = std::sin(z[yaw]);
  const std::array<J, 2> origin{J(0.0), J(0.0)};
  const int discs = num_static_discs();
  int row = 0;
  Vec2T<J> p;
  for (int j = 0; j < discs; ++j) {
    StaticDisc(arm, origin.data(), j, p);
    for (const Face& f : faces) AddDiscRow<M>(jac + n * row++, p, f.a);
  }
  for (int j = 0; j < discs && with_wedges; ++j) {
    StaticDisc(arm, origin.data(), j, p);
    const Vec2 rel = t + Vec2(p[0].v, p[1].v) - centre;
    for (const WedgeSide& side : robot->wedge) {
      const Vec2 nw = Rotated(c, s, side.normal);
      double* out = jac + n * row++;
      AddDiscRow<M>(out, p, -nw);
      out[cx] = nw.x();
      out[cy] = nw.y();
      out[yaw] = -Perp(nw).dot(rel);
    }
  }
  for (int j = 0; j < num_dynamic_discs(); ++j) {
    DynamicDisc(arm, origin.data(), j, p);
    const Vec2 centre_j = t + Vec2(p[0].v, p[1].v);
    for (const ObstacleDisc& o : obstacles) AddDiscRow<M>(jac + n * row++, p, -2.0 * (centre_j - o.centre));
  }
}

bool RobotClearanceRows::Jacobian(const double* z, double* jac) const {
  return ForArm(robot->num_joints(), [&]<int M>() { ClosedFormJacobian<M>(z, jac); });
}

}  // namespace coopmmr::nmpc
