#pragma once
// Seeded random scenarios on an occupancy map (a ROS map_server map): the
// team of RandomScenarioYaml, a start and a goal in the map's open space,
// and movers that cross the way between them, imported through ImportMap as
// `coopmmr import-map` would. It is how the project measures itself on maps
// like those a user brings (bench/stress campaign --map).

#include <cstdint>
#include <string>

#include "coopmmr/scenario/occupancy_map.hpp"

namespace coopmmr::scenario {

struct RandomMapScenarioOptions {
  int min_robots = 2;               ///< Default 2.
  int max_robots = 6;               ///< Default 6.
  int max_dynamic_obstacles = 3;    ///< 0 to this many. Default 3.
  double holonomic_fraction = 0.3;  ///< share of teams with holonomic bases. Default 0.3.
  double min_trip = 4.0;            ///< m, least straight-line distance from start to goal. Default 4.
  double max_trip = 12.0;           ///< m, the most. Default 12.
  /// Share of movers that patrol their segment back and forth; the others
  /// wait at one end for 0-15 s, cross once and stay at the other end (they
  /// start from rest, which no prediction from position and velocity
  /// foresees). Default 0.6.
  double patrol_fraction = 0.6;
  bool unknown_is_free = false;     ///< as ImportMapOptions. Default false.
};

/// Start and goal lie at least the formation's reach plus 0.15 m from every
/// blocked cell and the map's edge; each mover moves on a straight segment
/// through a point of the start-goal line, with its radius plus 0.05 m of
/// room along the whole segment, at 0.08-0.25 m/s, and keeps clear of the
/// start over its first 5 s; one that crosses once stays clear of the start
/// and the goal where it ends. A route between start and goal is likely but
/// not guaranteed (the planner says when not). The same seed, map and
/// options give the same text on every platform.
/// @throws ScenarioError when the map has no place for a start and a goal
///   that far apart and that clear (file: the map's YAML).
std::string RandomMapScenarioYaml(std::uint64_t seed, const OccupancyMap& map, const RandomMapScenarioOptions& options = {});

}  // namespace coopmmr::scenario
