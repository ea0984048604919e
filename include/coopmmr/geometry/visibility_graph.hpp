#pragma once
// Euclidean shortest paths among polygons by the reduced visibility graph.

#include <string>
#include <vector>

#include "coopmmr/geometry/types.hpp"

namespace coopmmr::geometry {

/// True when the closed segment [a, b] lies in the closed region: it crosses
/// no boundary edge properly and every stretch between boundary vertices it
/// passes through is inside. Touching the boundary is allowed.
bool SegmentInRegion(const MultiPolygon& region, const Vec2& a, const Vec2& b);

enum class PathStatus {
  kFound,
  kStartOutside,  ///< the start is not in the region
  kGoalOutside,   ///< the goal is not in the region
  kDisconnected,  ///< start and goal lie in different components
};

const char* ToString(PathStatus status);

struct ShortestPathResult {
  PathStatus status = PathStatus::kDisconnected;
  std::vector<Vec2> path;  ///< start, bend points, goal (when kFound)
  double length = 0.0;
  int graph_nodes = 0;
  int graph_edges = 0;  ///< edges the search tested and found visible (not the whole graph's)
};

/// Shortest path from start to goal inside the closed region `free_space`.
///
/// Nodes: start, goal and the reflex vertices of the region (interior angle
/// > 180 degrees; no shortest path bends anywhere else). Edges: node pairs
/// that see each other and whose line is tangent to the boundary at each
/// ring vertex end (both neighbours on one side), the only edges a shortest
/// path can use. A* with the straight-line distance to the goal, testing an
/// edge only when it would shorten its far node's path, segment tests on an
/// R-tree of the boundary edges: the same shortest length as Dijkstra's
/// over the whole graph, at a fraction of its O(V^2) segment tests.
ShortestPathResult ShortestPath(const MultiPolygon& free_space, const Vec2& start, const Vec2& goal);

}  // namespace coopmmr::geometry
