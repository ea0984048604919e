#pragma once
// Seeded random maps for tests, fuzzing and benchmarks: a workspace with
// convex and concave obstacles (which may overlap), and a start and a goal.

#include <cstdint>
#include <vector>

#include "coopmmr/geometry/types.hpp"

namespace coopmmr::scenario {

struct RandomMapOptions {
  int num_obstacles = 10;         ///< Default 10.
  double concave_fraction = 0.4;  ///< share of L, U and star shapes. Default 0.4.
  double obstacle_size = 1.0;     ///< typical obstacle diameter, m. Default 1.0.
  /// Side of the square workspace, m; <= 0 scales it so the clutter density
  /// stays that of 10 obstacles in 10 m x 10 m. Default 0.
  double workspace_size = 0.0;
  double start_clearance = 0.0;   ///< start and goal at least this far from obstacles and walls, m. Default 0.
};

struct RandomMap {
  geometry::Box workspace;
  std::vector<geometry::VertexList> obstacles;  ///< simple polygons, mixed orientation
  geometry::Vec2 start, goal;
  /// False when no point of the start or goal band kept start_clearance.
  bool start_and_goal_clear = true;
};

/// The same seed and options give the same map on every platform run.
RandomMap GenerateRandomMap(std::uint64_t seed, const RandomMapOptions& options = {});

}  // namespace coopmmr::scenario
