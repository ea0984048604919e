#include "coopmmr/io/scene.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "coopmmr/robot/kinematics.hpp"

namespace coopmmr::io {

using geometry::Vec2;

SceneFrame FrameOf(const scenario::Scenario& s, const sim::TrajectoryRow& row) {
  SceneFrame f;
  f.t = row.t;
  f.object_pose = row.state.object;
  const Eigen::Rotation2Dd turn(row.state.object.yaw);
  for (const Vec2& p : s.object.footprint) f.object.push_back(row.state.object.xy() + turn * p);
  const Eigen::Vector3d centre(row.state.object.x, row.state.object.y, row.state.object.z);
  const Eigen::AngleAxisd turn3(row.state.object.yaw, Eigen::Vector3d::UnitZ());
  for (std::size_t i = 0; i < s.robots.size() && i < row.state.robots.size(); ++i) {
    const auto& type = s.robots[i].type;
    const Eigen::VectorXd& x = row.state.robots[i];
    RobotFrame r;
    r.base = robot::BaseCorners(type, x[0], x[1], x[2]);
    r.heading_tip = Vec2(x[0], x[1]) + 0.5 * type.base_length * Vec2(std::cos(x[2]), std::sin(x[2]));
    const auto arm = robot::ForwardKinematics<double>(type, x[0], x[1], x[2], x.tail(type.num_joints()));
    for (const auto& p : arm.points) r.arm.emplace_back(p.x(), p.y());
    r.end_effector = arm.end_effector;
    const Eigen::Vector3d g = centre + turn3 * s.robots[i].grasp_position;
    r.grasp = Vec2(g.x(), g.y());
    f.robots.push_back(std::move(r));
  }
  for (const auto& d : s.dynamic_obstacles) f.dynamic_obstacles.push_back(d.PositionAt(row.t));
  return f;
}

std::vector<geometry::VertexList> PredictedObstacles(const scenario::Scenario& s, double t0) {
  const int steps = static_cast<int>(std::lround(s.planner.horizon / s.planner.dt));
  std::vector<geometry::VertexList> out;
  for (const nmpc::PredictedObstacle& o : sim::MeasuredObstacles(s, t0)) {
    geometry::VertexList track;
    for (int k = 0; k <= steps; ++k) track.push_back(o.At(k * s.planner.dt));
    out.push_back(std::move(track));
  }
  return out;
}

std::size_t RowAt(const std::vector<sim::TrajectoryRow>& rows, double t) {
  const auto after = std::upper_bound(rows.begin(), rows.end(), t + 1e-9,
                                      [](double value, const sim::TrajectoryRow& r) { return value < r.t; });
  return after == rows.begin() ? 0 : static_cast<std::size_t>(after - rows.begin()) - 1;
}

}  // namespace coopmmr::io
