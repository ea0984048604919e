#pragma once
// The planning problem as plain values, in the units of the contract
// (metres, radians, seconds). Filled by LoadScenario; nothing here knows YAML.

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "coopmmr/geometry/types.hpp"

namespace coopmmr::scenario {

using geometry::Vec2;
using geometry::VertexList;
using Vec3 = Eigen::Vector3d;

/// Closed interval [lo, hi], lo < hi.
struct Interval {
  double lo = 0.0;
  double hi = 0.0;
  bool Contains(double x) const { return x >= lo && x <= hi; }
  double Mid() const { return 0.5 * (lo + hi); }
  double Width() const { return hi - lo; }
};

/// Object pose: centre of mass and yaw; the object stays level.
struct Pose4 {
  double x = 0.0, y = 0.0, z = 0.0, yaw = 0.0;
  Vec2 xy() const { return {x, y}; }
};

struct Waypoint {
  double t = 0.0;
  Vec2 p = Vec2::Zero();
};

/// Ground truth motion, piecewise linear in t, held before the first and
/// after the last waypoint.
struct DynamicObstacle {
  std::string name;
  double radius = 0.0;
  std::vector<Waypoint> waypoints;
  Vec2 PositionAt(double t) const;
  Vec2 VelocityAt(double t) const;
};

enum class BaseModel { kDifferentialDrive, kHolonomic };
const char* ToString(BaseModel model);

/// Classic DH row: transform Rz(q + theta_offset) Tz(d) Tx(a) Rx(alpha).
struct DhRow {
  double d = 0.0, a = 0.0, alpha = 0.0, theta_offset = 0.0;
};

struct RobotType {
  BaseModel base_model = BaseModel::kDifferentialDrive;
  double base_length = 0.0;  ///< along the base x axis
  double base_width = 0.0;
  Vec3 arm_mount = Vec3::Zero();  ///< arm frame origin in the base frame
  std::vector<DhRow> dh;
  Vec3 tool = Vec3::Zero();  ///< fixed translation in the last frame
  std::vector<Interval> joint_limits;
  Interval v, omega, joint_velocity;
  double base_radius = 0.0;  ///< bounding circle of the base, ground plane
  double arm_radius = 0.0;   ///< bounding circle of the arm, ground plane

  int num_joints() const { return static_cast<int>(dh.size()); }
  int num_base_inputs() const { return base_model == BaseModel::kHolonomic ? 3 : 2; }
  int num_inputs() const { return num_base_inputs() + num_joints(); }
};

struct RobotSpec {
  RobotType type;
  Vec3 grasp_position = Vec3::Zero();  ///< in the object frame
  double grasp_yaw = 0.0;              ///< approach direction in the object frame
};

struct PlannerWeights {
  std::vector<double> control;  ///< one per robot input
  Vec2 tracking = Vec2::Zero();
  double terminal = 0.0;
};

struct PlannerSpec {
  double v_op = 0.0;
  double horizon = 0.0;  ///< T_h
  double execute = 0.0;  ///< T_e
  double dt = 0.0;       ///< T_c
  double d_safe = 0.0;
  double d_safe_dyn = 0.0;
  double goal_tolerance = 0.0;
  double max_time = 0.0;
  PlannerWeights weights;
  double formation_radius = -1.0;  ///< < 0: computed from the formation
  std::string solver;              ///< empty: the default backend
  bool has_formation_radius() const { return formation_radius >= 0.0; }
};

struct ObjectSpec {
  VertexList footprint;  ///< in the object frame
  Pose4 start, goal;
};

struct Scenario {
  std::string name;
  std::string source;  ///< file it was read from, for messages
  geometry::Box workspace;
  std::vector<VertexList> static_obstacles;
  std::vector<DynamicObstacle> dynamic_obstacles;
  ObjectSpec object;
  std::vector<RobotSpec> robots;
  PlannerSpec planner;
  /// The occupancy map the static obstacles were imported from (optional
  /// `map: {yaml, unknown}`, written by `coopmmr import-map`), resolved
  /// against the scenario file's folder; empty when none. Only the report
  /// reads it, to draw the cells under the polygons: planning uses
  /// static_obstacles alone.
  std::string map_yaml;
  bool map_unknown_free = false;  ///< `map.unknown: free`
  /// 1-based YAML line of some fields by path (`robots[1].grasp`), for
  /// messages about them found after loading; 0 when not known.
  std::map<std::string, int> field_lines;
  int LineOf(const std::string& field) const {
    const auto it = field_lines.find(field);
    return it == field_lines.end() ? 0 : it->second;
  }
};

}  // namespace coopmmr::scenario
