#pragma once
// The constraint rows of one robot (or the object) at one step of the
// horizon, written once for any scalar (see stage_block.hpp). Every row is
// an equality (= 0) or an inequality (<= 0) as its builder says.

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <vector>

#include "coopmmr/nmpc/arm_jets.hpp"
#include "coopmmr/nmpc/formation_model.hpp"
#include "coopmmr/nmpc/stage_block.hpp"
#include "coopmmr/robot/dynamics.hpp"
#include "coopmmr/robot/kinematics.hpp"

namespace coopmmr::nmpc {

/// A half-plane a . p <= b of a convex region.
struct Face {
  Vec2 a = Vec2::Zero();
  double b = 0.0;
};

/// A dynamic obstacle's predicted disc at the block's step.
struct ObstacleDisc {
  Vec2 centre = Vec2::Zero();
  double radius = 0.0;  ///< r_dyn + d_safe_dyn: body discs add their own
};

template <typename T>
using VecXT = Eigen::Matrix<T, Eigen::Dynamic, 1>;

/// Base pose rows of q^{k+1} = f(q^k, u^k) (RK4):
/// z = [x, y, phi, base inputs (2 or 3), x+, y+, phi+]; 3 equalities
/// next - RK4(current, u).
struct BaseDynamics {
  scenario::BaseModel model;
  int num_base_inputs;
  double dt;
  int num_rows() const { return 3; }
  /// The motion depends on the yaw and the inputs only; the positions and
  /// the next pose enter additively.
  std::vector<int> nonlinear_variables() const {
    std::vector<int> v{2};
    for (int i = 0; i < num_base_inputs; ++i) v.push_back(3 + i);
    return v;
  }
  template <typename T>
  void operator()(const T* z, T* out) const {
    VecXT<T> s(3), u(num_base_inputs);
    for (int i = 0; i < 3; ++i) s[i] = z[i];
    for (int i = 0; i < num_base_inputs; ++i) u[i] = z[3 + i];
    const VecXT<T> next = robot::Rk4Step<T>(model, s, u, dt);
    for (int i = 0; i < 3; ++i) out[i] = z[3 + num_base_inputs + i] - next[i];
  }
};

/// One joint's row of the dynamics, exact under RK4 because it is linear:
/// z = [q, dq, q+]; q+ - q - dt dq = 0.
struct JointDynamics {
  double dt;
  int num_rows() const { return 1; }
  template <typename T>
  void operator()(const T* z, T* out) const {
    out[0] = z[2] - z[0] - z[1] * dt;
  }
};

/// Rigid grasp g_i = 0 (paper Eq. 21), 5 equalities:
/// z = [x, y, phi, q_1..q_m, ox, oy, oz, oyaw];
/// end effector - (o + R(oyaw) r_i) (3 rows); approach axis a against the
/// grasp direction d = (cos, sin)(oyaw + yaw_i): a . d_perp and a_z (2 rows,
/// which with |a| = 1 fix a = d near the solution without the rank loss of
/// three rows for a unit vector).
struct GraspRows {
  const RobotModel* robot;
  int num_rows() const { return 5; }
  int num_vars() const { return 7 + robot->num_joints(); }
  /// The base position and the object's position only translate the rows.
  std::vector<int> nonlinear_variables() const {
    const int m = robot->num_joints();
    std::vector<int> v;
    for (int i = 2; i < 3 + m; ++i) v.push_back(i);
    v.push_back(6 + m);
    return v;
  }
  /// Row-major Jacobian and column-major Hessian of sum_r w[r] out[r] at
  /// z, assembled in closed form from the arm's (1 + m)-wide local jets
  /// (stage_derivatives.cpp): the same numbers as the block's jets at a
  /// fraction of their cost. False (output untouched) for an arm the local
  /// jets do not cover (over 7 joints).
  bool Jacobian(const double* z, double* jac) const;
  bool WeightedHessian(const double* z, const double* w, double* hess) const;
  template <typename T>
  void operator()(const T* z, T* out) const {
    using std::cos, std::sin;
    const int m = robot->num_joints();
    Eigen::Map<const VecXT<T>> q(z + 3, m);
    const robot::ArmPose<T> arm = ArmPoseOf(robot->type, z[0], z[1], z[2], q);
    const T& ox = z[3 + m];
    const T& oy = z[4 + m];
    const T& oz = z[5 + m];
    const T& yaw = z[6 + m];
    const T c = cos(yaw), s = sin(yaw);
    const Eigen::Vector3d& r = robot->grasp_position;
    out[0] = arm.end_effector[0] - (ox + c * r.x() - s * r.y());
    out[1] = arm.end_effector[1] - (oy + s * r.x() + c * r.y());
    out[2] = arm.end_effector[2] - (oz + r.z());
    const T dir = yaw + robot->grasp_yaw;
    out[3] = -arm.approach[0] * sin(dir) + arm.approach[1] * cos(dir);
    out[4] = arm.approach[2];
  }
 private:
  template <int M>
  void ClosedFormJacobian(const double* z, double* jac) const;
  template <int M>
  void ClosedFormHessian(const double* z, const double* w, double* hess) const;
};

/// Two base centres kept apart (a FormationModel::BasePair):
/// z = [x_i, y_i, x_j, y_j]; one inequality separation^2 - |p_i - p_j|^2.
struct BaseSeparationRows {
  double separation = 0.0;
  int num_rows() const { return 1; }
  int num_vars() const { return 4; }
  template <typename T>
  void operator()(const T* z, T* out) const {
    const T dx = z[0] - z[2], dy = z[1] - z[3];
    out[0] = separation * separation - (dx * dx + dy * dy);
  }
};

/// Every inequality (<= 0) that keeps one robot clear at one step:
/// z = [x, y, phi, q_1..q_m, ox, oy, oyaw]. In order:
///  static: for each disc (base, then arm points) and face,  a.c + r + d_safe - b;
///  wedge:  for each disc and wedge side,                    margin - n_w . (c - o);
///  dynamic: for each disc (base, then links) and obstacle,  (r + R)^2 - |c - p|^2.
struct RobotClearanceRows {
  const RobotModel* robot;
  std::vector<Face> faces;
  std::vector<ObstacleDisc> obstacles;
  double d_safe = 0.0;
  bool with_wedges = true;  ///< false: only the static and dynamic rows

  int num_wedge_sides() const { return with_wedges ? static_cast<int>(robot->wedge.size()) : 0; }
  int num_vars() const { return 6 + robot->num_joints(); }
  int num_static_discs() const { return 1 + static_cast<int>(robot->collision.arm_points.size()); }
  int num_dynamic_discs() const { return 1 + static_cast<int>(robot->collision.link_discs.size()); }
  /// The dynamic rows, which come last (the evasive SlackRelaxedRows rely on it).
  int num_dynamic_rows() const { return num_dynamic_discs() * static_cast<int>(obstacles.size()); }
  int num_rows() const {
    return num_static_discs() * (static_cast<int>(faces.size()) + num_wedge_sides()) + num_dynamic_rows();
  }

  /// Row-major Jacobian and column-major Hessian of sum_r w[r] out[r] at
  /// z, assembled in closed form from the arm's (1 + m)-wide local jets
  /// (stage_derivatives.cpp): the same numbers as the block's jets at a
  /// fraction of their cost. False (output untouched) for an arm the local
  /// jets do not cover (over 7 joints).
  bool Jacobian(const double* z, double* jac) const;
  bool WeightedHessian(const double* z, const double* w, double* hess) const;
  template <typename T>
  void operator()(const T* z, T* out) const {
    using std::cos, std::sin;
    const int m = robot->num_joints();
    Eigen::Map<const VecXT<T>> q(z + 3, m);
    const robot::ArmPose<T> arm = ArmPoseOf(robot->type, z[0], z[1], z[2], q);
    const Vec2T<T> centre(z[3 + m], z[4 + m]);
    const T c = cos(z[5 + m]), s = sin(z[5 + m]);

    int row = 0;
    const int discs = num_static_discs();
    Vec2T<T> p;
    for (int j = 0; j < discs; ++j) {
      const double r = StaticDisc(arm, z, j, p);
      for (const Face& f : faces) out[row++] = p[0] * f.a.x() + p[1] * f.a.y() + (r + d_safe - f.b);
    }
    for (int j = 0; j < discs && with_wedges; ++j) {
      StaticDisc(arm, z, j, p);
      const double margin = robot->wedge_margins[static_cast<std::size_t>(j)];
      const Vec2T<T> rel = p - centre;
      for (const WedgeSide& w : robot->wedge) {
        const T nx = c * w.normal.x() - s * w.normal.y();
        const T ny = s * w.normal.x() + c * w.normal.y();
        out[row++] = margin - (nx * rel[0] + ny * rel[1]);
      }
    }
    for (int j = 0; j < num_dynamic_discs(); ++j) {
      const double r = DynamicDisc(arm, z, j, p);
      for (const ObstacleDisc& o : obstacles) {
        const T dx = p[0] - o.centre.x(), dy = p[1] - o.centre.y();
        const double reach = r + o.radius;
        out[row++] = reach * reach - (dx * dx + dy * dy);
      }
    }
  }

  /// min over the dynamic discs of |c - p| - r at z: the largest obstacle
  /// reach about p that every dynamic row would hold.
  double DynamicClearance(const double* z, const Vec2& p) const {
    const int m = robot->num_joints();
    Eigen::Map<const VecXT<double>> q(z + 3, m);
    const robot::ArmPose<double> arm = ArmPoseOf(robot->type, z[0], z[1], z[2], q);
    double clearance = std::numeric_limits<double>::infinity();
    Vec2T<double> c;
    for (int j = 0; j < num_dynamic_discs(); ++j) {
      const double r = DynamicDisc(arm, z, j, c);
      clearance = std::min(clearance, (c - p).norm() - r);
    }
    return clearance;
  }

  /// sum_r w[r] out[r], with the row weights folded into double
  /// coefficients first: the rows are affine in a disc centre (static),
  /// bilinear in it and the object's rotation (wedges) or quadratic in it
  /// (dynamic), so a jet Hessian costs a few products per disc instead of
  /// several per row.
  template <typename T>
  T Weighted(const T* z, const double* w) const {
    using std::cos, std::sin;
    const int m = robot->num_joints();
    Eigen::Map<const VecXT<T>> q(z + 3, m);
    const robot::ArmPose<T> arm = ArmPoseOf(robot->type, z[0], z[1], z[2], q);
    const Vec2T<T> centre(z[3 + m], z[4 + m]);
    const T c = cos(z[5 + m]), s = sin(z[5 + m]);
    T sum(0.0);
    double constant = 0.0;
    int row = 0;
    Vec2T<T> p;
    const int discs = num_static_discs();
    for (int j = 0; j < discs; ++j) {
      const double r = StaticDisc(arm, z, j, p);
      Vec2 a = Vec2::Zero();
      for (const Face& f : faces) {
        a += w[row] * f.a;
        constant += w[row++] * (r + d_safe - f.b);
      }
      if (!a.isZero(0.0)) sum = sum + p[0] * a.x() + p[1] * a.y();
    }
    for (int j = 0; j < discs && with_wedges; ++j) {
      Vec2 n = Vec2::Zero();
      const double margin = robot->wedge_margins[static_cast<std::size_t>(j)];
      for (const WedgeSide& side : robot->wedge) {
        n += w[row] * side.normal;
        constant += w[row++] * margin;
      }
      if (n.isZero(0.0)) continue;
      StaticDisc(arm, z, j, p);
      const Vec2T<T> rel = p - centre;
      sum = sum - ((c * n.x() - s * n.y()) * rel[0] + (s * n.x() + c * n.y()) * rel[1]);
    }
    for (int j = 0; j < num_dynamic_discs(); ++j) {
      double total = 0.0;
      Vec2 b = Vec2::Zero();
      const double r = DynamicDiscRadius(j);
      for (const ObstacleDisc& o : obstacles) {
        const double reach = r + o.radius;
        total += w[row];
        b += w[row] * o.centre;
        constant += w[row++] * (reach * reach - o.centre.squaredNorm());
      }
      if (total == 0.0 && b.isZero(0.0)) continue;
      DynamicDisc(arm, z, j, p);
      sum = sum - total * (p[0] * p[0] + p[1] * p[1]) + 2.0 * (b.x() * p[0] + b.y() * p[1]);
    }
    return sum + constant;
  }

 private:
  template <int M>
  void ClosedFormJacobian(const double* z, double* jac) const;
  template <int M>
  void ClosedFormHessian(const double* z, const double* w, double* hess) const;
  // Disc j of the static list (base, then arm points): centre p, radius.
  template <typename T>
  double StaticDisc(const robot::ArmPose<T>& arm, const T* z, int j, Vec2T<T>& p) const {
    if (j == 0) {
      p = Vec2T<T>(z[0], z[1]);
      return robot->collision.base_radius;
    }
    p = GroundPoint(arm, z[0], z[1], robot->collision.arm_points[static_cast<std::size_t>(j - 1)]);
    return robot->collision.arm_radius;
  }
  // Disc j of the dynamic list (base, then links).
  double DynamicDiscRadius(int j) const {
    return j == 0 ? robot->collision.base_radius : robot->collision.link_discs[static_cast<std::size_t>(j - 1)].radius;
  }
  template <typename T>
  double DynamicDisc(const robot::ArmPose<T>& arm, const T* z, int j, Vec2T<T>& p) const {
    p = j == 0 ? Vec2T<T>(z[0], z[1])
               : DiscCentre(arm, z[0], z[1], robot->collision.link_discs[static_cast<std::size_t>(j - 1)]);
    return DynamicDiscRadius(j);
  }
};

/// The object's inequalities (<= 0) at one step: z = [ox, oy, oyaw];
///  static: each footprint vertex v and face, a.v + d_safe - b;
///  dynamic: each covering disc and obstacle, (r + R)^2 - |c - p|^2.
struct ObjectClearanceRows {
  const FormationModel* model;
  std::vector<Face> faces;
  std::vector<ObstacleDisc> obstacles;
  /// The dynamic rows, which come last (the evasive SlackRelaxedRows rely on it).
  int num_dynamic_rows() const { return static_cast<int>(model->object_discs.size() * obstacles.size()); }
  int num_rows() const { return static_cast<int>(model->object_footprint.size() * faces.size()) + num_dynamic_rows(); }
  template <typename T>
  void operator()(const T* z, T* out) const {
    using std::cos, std::sin;
    const T c = cos(z[2]), s = sin(z[2]);
    auto world = [&](const Vec2& v) { return Vec2T<T>(z[0] + c * v.x() - s * v.y(), z[1] + s * v.x() + c * v.y()); };
    int row = 0;
    for (const Vec2& v : model->object_footprint) {
      const Vec2T<T> p = world(v);
      for (const Face& f : faces) out[row++] = p[0] * f.a.x() + p[1] * f.a.y() + (model->d_safe - f.b);
    }
    for (const ObjectDisc& d : model->object_discs) {
      const Vec2T<T> p = world(d.centre);
      for (const ObstacleDisc& o : obstacles) {
        const T dx = p[0] - o.centre.x(), dy = p[1] - o.centre.y();
        const double reach = d.radius + o.radius;
        out[row++] = reach * reach - (dx * dx + dy * dy);
      }
    }
  }
  /// min over the covering discs of |c - p| - r at z = [ox, oy, oyaw].
  double DynamicClearance(const double* z, const Vec2& p) const {
    const double c = std::cos(z[2]), s = std::sin(z[2]);
    double clearance = std::numeric_limits<double>::infinity();
    for (const ObjectDisc& d : model->object_discs) {
      const Vec2 w(z[0] + c * d.centre.x() - s * d.centre.y(), z[1] + s * d.centre.x() + c * d.centre.y());
      clearance = std::min(clearance, (w - p).norm() - d.radius);
    }
    return clearance;
  }
  /// sum_r w[r] out[r] with the weights folded first (see RobotClearanceRows).
  template <typename T>
  T Weighted(const T* z, const double* w) const {
    using std::cos, std::sin;
    const T c = cos(z[2]), s = sin(z[2]);
    T sum(0.0);
    double constant = 0.0;
    int row = 0;
    // Static rows: sum_f w a_f . (o + R v) over all vertices.
    Vec2 a_total = Vec2::Zero();
    double cc = 0.0, cs = 0.0;  // coefficients of cos and sin
    for (const Vec2& v : model->object_footprint)
      for (const Face& f : faces) {
        const double wr = w[row++];
        a_total += wr * f.a;
        cc += wr * (f.a.x() * v.x() + f.a.y() * v.y());
        cs += wr * (f.a.y() * v.x() - f.a.x() * v.y());
        constant += wr * (model->d_safe - f.b);
      }
    sum = sum + z[0] * a_total.x() + z[1] * a_total.y() + c * cc + s * cs;
    for (const ObjectDisc& d : model->object_discs) {
      double total = 0.0;
      Vec2 b = Vec2::Zero();
      for (const ObstacleDisc& o : obstacles) {
        const double reach = d.radius + o.radius;
        total += w[row];
        b += w[row] * o.centre;
        constant += w[row++] * (reach * reach - o.centre.squaredNorm());
      }
      if (total == 0.0 && b.isZero(0.0)) continue;
      const Vec2T<T> p(z[0] + c * d.centre.x() - s * d.centre.y(), z[1] + s * d.centre.x() + c * d.centre.y());
      sum = sum - total * (p[0] * p[0] + p[1] * p[1]) + 2.0 * (b.x() * p[0] + b.y() * p[1]);
    }
    return sum + constant;
  }
};

/// A clearance function (RobotClearanceRows, ObjectClearanceRows) with its
/// rows from first_soft_row on relaxed by a slack s >= 0 read from
/// z[slack_index] (after the inner function's variables): out_r = inner_r(z)
/// - s there. The evasive program relaxes the dynamic-obstacle rows (the
/// last inner.num_dynamic_rows()); the pull into the next region relaxes all.
template <class F>
struct SlackRelaxedRows {
  F inner;
  int slack_index = 0;
  int first_soft_row = 0;
  int num_rows() const { return inner.num_rows(); }
  int num_vars() const { return slack_index + 1; }
  template <typename T>
  void operator()(const T* z, T* out) const {
    inner(z, out);
    for (int r = first_soft_row; r < num_rows(); ++r) out[r] = out[r] - z[slack_index];
  }
  /// Only for an inner function with a weighted sum of its own (the jets
  /// sum the rows otherwise).
  template <typename T>
  T Weighted(const T* z, const double* w) const
    requires detail::HasWeightedSum<F>
  {
    double total = 0.0;
    for (int r = first_soft_row; r < num_rows(); ++r) total += w[r];
    return inner.Weighted(z, w) - total * z[slack_index];
  }
  /// The slack enters linearly: the inner Jacobian one column wider, -1
  /// there for the relaxed rows; the inner Hessian one row and column wider.
  bool Jacobian(const double* z, double* jac) const
    requires HasClosedFormJacobian<F>
  {
    const int n = slack_index, wide = n + 1, rows = num_rows();
    thread_local std::vector<double> narrow;
    narrow.resize(static_cast<std::size_t>(rows * n));
    if (!inner.Jacobian(z, narrow.data())) return false;
    for (int r = 0; r < rows; ++r) {
      std::copy_n(narrow.data() + r * n, n, jac + r * wide);
      jac[r * wide + n] = r >= first_soft_row ? -1.0 : 0.0;
    }
    return true;
  }
  bool WeightedHessian(const double* z, const double* w, double* hess) const
    requires HasClosedFormHessian<F>
  {
    const int n = slack_index, wide = n + 1;
    thread_local std::vector<double> narrow;
    narrow.resize(static_cast<std::size_t>(n * n));
    if (!inner.WeightedHessian(z, w, narrow.data())) return false;
    std::fill(hess, hess + wide * wide, 0.0);
    for (int c = 0; c < n; ++c) std::copy_n(narrow.data() + c * n, n, hess + c * wide);
    return true;
  }
};

/// Some rows of another stage function: those in `kept` (ascending). The
/// NMPC leaves out inequalities that are far from active at its starting
/// guess and checks them on the solution (see HorizonNlp).
template <class F>
struct SelectedRows {
  F inner;
  std::vector<int> kept;
  int num_rows() const { return static_cast<int>(kept.size()); }
  int num_vars() const { return inner.num_vars(); }
  template <typename T>
  void operator()(const T* z, T* out) const {
    thread_local std::vector<T> all;
    all.resize(static_cast<std::size_t>(inner.num_rows()));
    inner(z, all.data());
    for (std::size_t r = 0; r < kept.size(); ++r) out[r] = all[static_cast<std::size_t>(kept[r])];
  }
  /// Only for an inner function with a weighted sum of its own (the jets
  /// sum the kept rows otherwise).
  template <typename T>
  T Weighted(const T* z, const double* w) const
    requires detail::HasWeightedSum<F>
  {
    thread_local std::vector<double> all;
    all.assign(static_cast<std::size_t>(inner.num_rows()), 0.0);
    for (std::size_t r = 0; r < kept.size(); ++r) all[static_cast<std::size_t>(kept[r])] = w[r];
    return inner.Weighted(z, all.data());
  }
  bool Jacobian(const double* z, double* jac) const
    requires HasClosedFormJacobian<F>
  {
    thread_local std::vector<double> all;
    const int n = inner.num_vars(), rows = inner.num_rows();
    all.resize(static_cast<std::size_t>(rows * n));
    if (!inner.Jacobian(z, all.data())) return false;
    for (std::size_t r = 0; r < kept.size(); ++r)
      std::copy_n(all.data() + kept[r] * n, n, jac + static_cast<int>(r) * n);
    return true;
  }
  bool WeightedHessian(const double* z, const double* w, double* hess) const
    requires HasClosedFormHessian<F>
  {
    thread_local std::vector<double> all;
    all.assign(static_cast<std::size_t>(inner.num_rows()), 0.0);
    for (std::size_t r = 0; r < kept.size(); ++r) all[static_cast<std::size_t>(kept[r])] = w[r];
    return inner.WeightedHessian(z, all.data(), hess);
  }
};

}  // namespace coopmmr::nmpc
