#pragma once
// The arm's forward kinematics for the stage functions, cheap for jets.
//
// A block differentiates in all of its variables (12 for a grasp block),
// but the arm depends on only 1 + m of them (the base yaw and the joints;
// the base position only translates it). Carrying 12-wide second-order
// jets through the DH chain was most of the NLP's evaluation time, so the
// chain runs in a (1 + m)-wide jet and the result is lifted by the chain
// rule. The grasp and clearance blocks of one robot and step ask for the
// same pose in turn; the last one is kept per thread.

#include <array>
#include <vector>

#include <Eigen/Geometry>

#include "coopmmr/nmpc/jet.hpp"
#include "coopmmr/robot/kinematics.hpp"

namespace coopmmr::nmpc {

namespace detail {

/// u(z) from u(w) (a jet in the M inner variables w) and w(z) (jets in the
/// block's N variables): the chain rule to the jet's order.
template <int N, int O, int M>
Jet<N, O> Lift(const Jet<M, O>& u, const std::array<const Jet<N, O>*, M>& w, bool w_are_seeds,
               const std::array<int, M>& seed) {
  Jet<N, O> r(u.v);
  if (w_are_seeds) {
    for (int a = 0; a < M; ++a) r.g[seed[static_cast<std::size_t>(a)]] = u.g[a];
    if constexpr (O == 2)
      for (int a = 0; a < M; ++a)
        for (int b = 0; b < M; ++b) r.h(seed[static_cast<std::size_t>(a)], seed[static_cast<std::size_t>(b)]) = u.h(a, b);
    return r;
  }
  for (int a = 0; a < M; ++a) r.g += u.g[a] * w[static_cast<std::size_t>(a)]->g;
  if constexpr (O == 2) {
    for (int a = 0; a < M; ++a) {
      r.h += u.g[a] * w[static_cast<std::size_t>(a)]->h;
      Eigen::Matrix<double, N, 1> column = Eigen::Matrix<double, N, 1>::Zero();
      for (int b = 0; b < M; ++b) column += u.h(a, b) * w[static_cast<std::size_t>(b)]->g;
      r.h += w[static_cast<std::size_t>(a)]->g * column.transpose();
    }
  }
  return r;
}

/// Index i when j is the i-th independent variable (g = e_i, h = 0), else -1.
template <int N, int O>
int SeedIndex(const Jet<N, O>& j) {
  int index = -1;
  for (int i = 0; i < N; ++i) {
    if (j.g[i] == 0.0) continue;
    if (j.g[i] != 1.0 || index >= 0) return -1;
    index = i;
  }
  if constexpr (O == 2)
    if (!j.h.isZero(0.0)) return -1;
  return index;
}

/// The numbers the arm's kinematics depend on (mount, tool, DH table).
using KinematicKey = std::array<double, 6 + 4 * 7>;
inline KinematicKey KeyOf(const robot::RobotType& type) {
  KinematicKey k{};
  for (int i = 0; i < 3; ++i) {
    k[static_cast<std::size_t>(i)] = type.arm_mount[i];
    k[static_cast<std::size_t>(3 + i)] = type.tool[i];
  }
  for (std::size_t i = 0; i < type.dh.size() && i < 7; ++i) {
    const auto& r = type.dh[i];
    k[6 + 4 * i] = r.d;
    k[7 + 4 * i] = r.a;
    k[8 + 4 * i] = r.alpha;
    k[9 + 4 * i] = r.theta_offset;
  }
  return k;
}

/// The arm pose at base yaw phi = w[0] and joints q = w[1..] (base at the
/// origin) as jets in w, written into `pose` (its storage reused), from the closed form of a revolute chain: with
/// joint a turning about the unit axis e_a through c_a (the base yaw about
/// the world z axis through the base), a point p moved by joints a <= b has
///   dp/dw_a = e_a x (p - c_a),   d2p/dw_a dw_b = e_a x (e_b x (p - c_b)),
/// and a direction d (the approach axis) likewise with d for p - c.
template <int M, int O>
void ClosedFormArmPose(const robot::RobotType& type, const std::array<double, M>& w, robot::ArmPose<Jet<M, O>>& pose) {
  Eigen::Matrix<double, M - 1, 1> q;
  for (int i = 0; i < M - 1; ++i) q[i] = w[static_cast<std::size_t>(i + 1)];
  thread_local std::vector<Eigen::Vector3d> joint_axes;
  const robot::ArmPose<double> arm = robot::ForwardKinematics<double>(type, 0.0, 0.0, w[0], q, &joint_axes);
  std::array<Eigen::Vector3d, M> axis, centre;
  axis[0] = Eigen::Vector3d::UnitZ();
  centre[0] = Eigen::Vector3d::Zero();
  for (int a = 1; a < M; ++a) {
    axis[static_cast<std::size_t>(a)] = joint_axes[static_cast<std::size_t>(a - 1)];
    centre[static_cast<std::size_t>(a)] = arm.points[static_cast<std::size_t>(a - 1)];
  }
  // Jets of p (or of direction d) moved by the first `count` variables,
  // written in place (the pose's storage is reused from call to call).
  auto jets = [&](const Eigen::Vector3d& p, int count, bool direction, robot::Vec3T<Jet<M, O>>& out) {
    std::array<Eigen::Vector3d, M> arm_of{};  // p - c_b, or d
    for (int b = 0; b < count; ++b)
      arm_of[static_cast<std::size_t>(b)] = direction ? p : Eigen::Vector3d(p - centre[static_cast<std::size_t>(b)]);
    for (int c = 0; c < 3; ++c) {
      out[c].v = p[c];
      out[c].g.setZero();
      if constexpr (O == 2) out[c].h.setZero();
    }
    for (int a = 0; a < count; ++a) {
      const Eigen::Vector3d da = axis[static_cast<std::size_t>(a)].cross(arm_of[static_cast<std::size_t>(a)]);
      for (int c = 0; c < 3; ++c) out[c].g[a] = da[c];
      if constexpr (O == 2)
        for (int b = a; b < count; ++b) {
          const Eigen::Vector3d dab =
              axis[static_cast<std::size_t>(a)].cross(axis[static_cast<std::size_t>(b)].cross(arm_of[static_cast<std::size_t>(b)]));
          for (int c = 0; c < 3; ++c) out[c].h(a, b) = out[c].h(b, a) = dab[c];
        }
    }
  };
  const int n = static_cast<int>(arm.points.size());
  pose.points.resize(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k)
    jets(arm.points[static_cast<std::size_t>(k)], std::min(k + 1, M), false, pose.points[static_cast<std::size_t>(k)]);
  pose.end_effector = pose.points.back();
  jets(arm.approach, M, true, pose.approach);
}

/// ClosedFormArmPose, remembered for the last (kinematics, w) per thread:
/// a robot's grasp and clearance blocks at one step ask for it in turn.
template <int M, int O>
const robot::ArmPose<Jet<M, O>>& LocalArmPose(const robot::RobotType& type, const std::array<double, M>& w) {
  struct Entry {
    KinematicKey key{};
    std::array<double, M> w{};
    robot::ArmPose<Jet<M, O>> pose;
    bool valid = false;
  };
  thread_local Entry last;
  const KinematicKey key = KeyOf(type);
  if (last.valid && last.w == w && last.key == key) return last.pose;
  last.valid = false;
  ClosedFormArmPose<M, O>(type, w, last.pose);
  last.key = key;
  last.w = w;
  last.valid = true;
  return last.pose;
}

template <int M, int N, int O, typename Joints>
robot::ArmPose<Jet<N, O>> LiftedArmPose(const robot::RobotType& type, const Jet<N, O>& x, const Jet<N, O>& y,
                                        const Jet<N, O>& phi, const Joints& q) {
  std::array<double, M> values{};
  std::array<const Jet<N, O>*, M> inner{};
  std::array<int, M> seed{};
  bool seeds = true;
  for (int a = 0; a < M; ++a) {
    const Jet<N, O>& j = a == 0 ? phi : q[a - 1];
    values[static_cast<std::size_t>(a)] = j.v;
    inner[static_cast<std::size_t>(a)] = &j;
    seed[static_cast<std::size_t>(a)] = SeedIndex(j);
    seeds = seeds && seed[static_cast<std::size_t>(a)] >= 0;
  }
  const robot::ArmPose<Jet<M, O>>& local = LocalArmPose<M, O>(type, values);
  auto lift3 = [&](const robot::Vec3T<Jet<M, O>>& p) {
    return robot::Vec3T<Jet<N, O>>(Lift<N, O, M>(p[0], inner, seeds, seed), Lift<N, O, M>(p[1], inner, seeds, seed),
                                   Lift<N, O, M>(p[2], inner, seeds, seed));
  };
  robot::ArmPose<Jet<N, O>> pose;
  pose.points.reserve(local.points.size());
  for (const auto& p : local.points) {
    robot::Vec3T<Jet<N, O>> w = lift3(p);
    w[0] = w[0] + x;
    w[1] = w[1] + y;
    pose.points.push_back(w);
  }
  pose.end_effector = pose.points.back();
  pose.approach = lift3(local.approach);
  return pose;
}

}  // namespace detail

/// robot::ForwardKinematics, evaluated through a narrow jet for jets.
template <typename Joints>
robot::ArmPose<double> ArmPoseOf(const robot::RobotType& type, double x, double y, double phi, const Joints& q) {
  return robot::ForwardKinematics<double>(type, x, y, phi, q);
}

template <int N, int O, typename Joints>
robot::ArmPose<Jet<N, O>> ArmPoseOf(const robot::RobotType& type, const Jet<N, O>& x, const Jet<N, O>& y,
                                    const Jet<N, O>& phi, const Joints& q) {
  switch (type.num_joints()) {
    case 1: return detail::LiftedArmPose<2>(type, x, y, phi, q);
    case 2: return detail::LiftedArmPose<3>(type, x, y, phi, q);
    case 3: return detail::LiftedArmPose<4>(type, x, y, phi, q);
    case 4: return detail::LiftedArmPose<5>(type, x, y, phi, q);
    case 5: return detail::LiftedArmPose<6>(type, x, y, phi, q);
    case 6: return detail::LiftedArmPose<7>(type, x, y, phi, q);
    case 7: return detail::LiftedArmPose<8>(type, x, y, phi, q);
    default: return robot::ForwardKinematics<Jet<N, O>>(type, x, y, phi, q);
  }
}

}  // namespace coopmmr::nmpc
