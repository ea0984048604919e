#pragma once
// What the seeded scenarios share, whatever their map: the team (object,
// robot type, grasps), the planner block, and the movers' YAML. Internal to
// src/scenario.

#include <string>
#include <vector>

#include "coopmmr/geometry/types.hpp"
#include "coopmmr/scenario/scenario.hpp"
#include "rng.hpp"

namespace coopmmr::scenario {

struct RandomTeam {
  int robots = 0;
  geometry::VertexList object;  ///< centred on the origin, counter-clockwise, convex
  bool holonomic = false;
  /// About how far the formation reaches from the object's centre (arm and
  /// base beyond the object), m.
  double FormationReach() const;
};

/// Draws the team size, then the object, then the base model (in that
/// order: seeded scenarios stay the same text).
RandomTeam DrawTeam(Rng& rng, int min_robots, int max_robots, double holonomic_fraction);

/// How long a mover keeps clear of the start at first: the first plan is
/// made from rest and the first T_e executed meanwhile (s).
inline constexpr double kMoverClearAtStart = 5.0;

/// Whether `mover` stays `clearance` + its radius from `start` over the
/// first kMoverClearAtStart seconds.
bool ClearOfStartAtFirst(const DynamicObstacle& mover, const geometry::Vec2& start, double clearance);

/// `v` as a YAML flow list of [x, y] pairs, 4 decimals.
std::string PointsYaml(const geometry::VertexList& v);

/// One `dynamic_obstacles` entry, named mover<index + 1>.
std::string MoverYaml(const DynamicObstacle& mover, int index);

/// `object`, `robot`, `robots` and `planner`: grasps spread evenly around
/// the object from `grasp_offset` (rad), the paper's arm, v_op 0.15 m/s,
/// T_h 6 s, T_e 2 s.
std::string TeamYaml(const RandomTeam& team, const geometry::Vec2& start, double start_yaw, const geometry::Vec2& goal,
                     double goal_yaw, double grasp_offset, double max_time);

}  // namespace coopmmr::scenario
