#pragma once
// What the NMPC keeps away from obstacles and neighbours: ground-plane discs
// that cover a robot's base and arm, and the object's footprint.
//
// Static obstacles (convex region A x <= b): a disc (c, r) is inside when
// A c <= b - r. A convex region holding the discs at a link's two end points
// holds the whole capsule between them, so the arm is covered exactly by the
// discs at its (distinct) joint points; the object by its footprint vertices.
// Dynamic obstacles (a moving disc) need each body inside a disc: the base
// disc, one disc per arm link about its midpoint with radius L/2 + r_arm (a
// rigid link of 3D length L projects to at most L), and discs covering the
// object.

#include <Eigen/Core>
#include <vector>

#include "coopmmr/robot/kinematics.hpp"
#include "coopmmr/scenario/scenario.hpp"

namespace coopmmr::nmpc {

using scenario::RobotType;
using Vec2 = Eigen::Vector2d;

template <typename T>
using Vec2T = Eigen::Matrix<T, 2, 1>;

/// A disc between two forward-kinematics points (indices into
/// robot::ArmPose::points; -1 is the base centre), at fraction `at` from the
/// first to the second.
struct LinkDisc {
  int from = -1, to = -1;
  double at = 0.0;
  double radius = 0.0;
};

struct RobotCollisionModel {
  /// r of the base disc about the base centre: max(collision.base_radius,
  /// half the footprint's diagonal), so it always covers the rectangle.
  double base_radius = 0.0;
  /// FK points whose discs of radius arm_radius cover the arm for static
  /// obstacles (duplicates and points inside the base disc left out).
  std::vector<int> arm_points;
  double arm_radius = 0.0;
  /// Discs covering base-to-end-effector links, for dynamic obstacles.
  std::vector<LinkDisc> link_discs;
};

/// @throws std::invalid_argument for a type without arm joints.
RobotCollisionModel MakeRobotCollisionModel(const RobotType& type);

/// Discs (in the object frame) that cover a footprint: one about the centre
/// for a compact object, a row along the long axis of its bounding box for an
/// elongated one.
struct ObjectDisc {
  Vec2 centre = Vec2::Zero();
  double radius = 0.0;
};
std::vector<ObjectDisc> CoverFootprint(const std::vector<Vec2>& footprint);

/// Ground projection of a FK point (-1: the base centre).
template <typename T>
Vec2T<T> GroundPoint(const robot::ArmPose<T>& arm, const T& x, const T& y, int index) {
  if (index < 0) return Vec2T<T>(x, y);
  const auto& p = arm.points[static_cast<std::size_t>(index)];
  return Vec2T<T>(p[0], p[1]);
}

template <typename T>
Vec2T<T> DiscCentre(const robot::ArmPose<T>& arm, const T& x, const T& y, const LinkDisc& d) {
  const Vec2T<T> a = GroundPoint(arm, x, y, d.from), b = GroundPoint(arm, x, y, d.to);
  return a + (b - a) * T(d.at);
}

}  // namespace coopmmr::nmpc
