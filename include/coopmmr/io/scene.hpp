#pragma once
// What a picture of a run shows at one instant, in world coordinates: the
// report's animation and the PNG snapshots draw from the same frames.

#include <vector>

#include "coopmmr/geometry/types.hpp"
#include "coopmmr/scenario/scenario.hpp"
#include "coopmmr/sim/closed_loop.hpp"

namespace coopmmr::io {

struct RobotFrame {
  geometry::VertexList base;        ///< footprint corners, counter-clockwise
  geometry::Vec2 heading_tip;       ///< base centre + half a length along the heading
  geometry::VertexList arm;         ///< mount, joint origins, end effector, projected to the ground
  geometry::Vec2 grasp;             ///< the grasp point on the object (ground projection)
  Eigen::Vector3d end_effector;     ///< in 3D, for distance errors
};

struct SceneFrame {
  double t = 0.0;
  geometry::VertexList object;      ///< footprint in the world
  scenario::Pose4 object_pose;
  std::vector<RobotFrame> robots;
  geometry::VertexList dynamic_obstacles;  ///< true centres at t, in scenario order
};

/// The frame of one executed row.
SceneFrame FrameOf(const scenario::Scenario& s, const sim::TrajectoryRow& row);

/// The planner's view of the dynamic obstacles over the horizon starting at
/// t0: constant-velocity predictions from each obstacle's position and
/// velocity at t0, one point per dt up to T_h ([obstacle][step]).
std::vector<geometry::VertexList> PredictedObstacles(const scenario::Scenario& s, double t0);

/// Index of the row at or just before t (0 for t before the first row).
/// @pre rows are sorted by t.
std::size_t RowAt(const std::vector<sim::TrajectoryRow>& rows, double t);

}  // namespace coopmmr::io
