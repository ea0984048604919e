#pragma once
// Forward kinematics of a mobile manipulator, templated on the scalar so the
// NMPC can differentiate it (double, Eigen::AutoDiffScalar, dual numbers).

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "coopmmr/scenario/scenario.hpp"

namespace coopmmr::robot {

using scenario::RobotType;

template <typename T>
using Vec3T = Eigen::Matrix<T, 3, 1>;
template <typename T>
using Mat3T = Eigen::Matrix<T, 3, 3>;

/// Where the arm is, in the world frame.
template <typename T>
struct ArmPose {
  /// Arm base (mount), then the origin of every DH frame, then the end
  /// effector (last frame + tool): consecutive points bound the links.
  std::vector<Vec3T<T>> points;
  Vec3T<T> end_effector;
  Vec3T<T> approach;  ///< the last frame's z axis (unit)
};

namespace detail {
template <typename T>
Mat3T<T> RotZ(const T& t) {
  using std::cos, std::sin;
  Mat3T<T> r;
  r << cos(t), -sin(t), T(0), sin(t), cos(t), T(0), T(0), T(0), T(1);
  return r;
}
template <typename T>
Mat3T<T> RotX(const T& t) {
  using std::cos, std::sin;
  Mat3T<T> r;
  r << T(1), T(0), T(0), T(0), cos(t), -sin(t), T(0), sin(t), cos(t);
  return r;
}
/// rot * Rz(t) without multiplying by Rz's constant zeros and ones (for a
/// differentiating scalar these are most of the work).
template <typename T>
void TurnAboutZ(Mat3T<T>& rot, const T& t) {
  using std::cos, std::sin;
  const T c = cos(t), s = sin(t);
  const Vec3T<T> x = rot.col(0), y = rot.col(1);
  rot.col(0) = x * c + y * s;
  rot.col(1) = y * c - x * s;
}
}  // namespace detail

/// World pose of the arm of a robot whose base frame is at (x, y, 0) with
/// yaw phi and whose joints are q (q.size() == type.num_joints()):
///   T = Tr(x, y, 0) Rz(phi) Tr(mount) prod_i [Rz(q_i + off_i) Tz(d_i) Tx(a_i) Rx(alpha_i)] Tr(tool).
/// `axes`, when given, receives each joint's unit axis: joint i turns about
/// axes[i] through pose.points[i].
template <typename T, typename Joints>
ArmPose<T> ForwardKinematics(const RobotType& type, const T& x, const T& y, const T& phi, const Joints& q,
                             std::vector<Vec3T<T>>* axes = nullptr) {
  ArmPose<T> pose;
  Mat3T<T> rot = detail::RotZ<T>(phi);
  Vec3T<T> pos(x, y, T(0));
  pos += rot * type.arm_mount;
  pose.points.reserve(type.dh.size() + 2);
  pose.points.push_back(pos);
  if (axes) axes->clear();
  for (std::size_t i = 0; i < type.dh.size(); ++i) {
    const auto& row = type.dh[i];
    if (axes) axes->push_back(rot.col(2));
    const T theta = q[static_cast<Eigen::Index>(i)] + T(row.theta_offset);
    detail::TurnAboutZ<T>(rot, theta);
    // Constant factors stay doubles: differentiating scalars then skip them.
    pos += rot * Eigen::Vector3d(row.a, 0.0, row.d);
    rot = rot * detail::RotX<double>(row.alpha);
    pose.points.push_back(pos);
  }
  pos += rot * type.tool;
  pose.points.push_back(pos);
  pose.end_effector = pos;
  pose.approach = rot.col(2);
  return pose;
}

/// The base footprint rectangle's corners in the world, counter-clockwise.
std::vector<Eigen::Vector2d> BaseCorners(const RobotType& type, double x, double y, double phi);

}  // namespace coopmmr::robot
