#pragma once
// An R-tree (Boost.Geometry) of axis-aligned boxes by index: the one spatial
// index the planner's geometry and the map import share, so each query
// meets the few edges or obstacles near it instead of all of them.

#include <boost/geometry/index/rtree.hpp>
#include <utility>
#include <vector>

#include "coopmmr/geometry/types.hpp"

namespace coopmmr::geometry {

/// Values are (box, index into the caller's own list).
using BoxTree = bg::index::rtree<std::pair<Box, std::size_t>, bg::index::rstar<16>>;

/// The segments' boxes as a packed (bulk-loaded) tree, each
/// box widened by `widen` on every side, so a query within `widen` of a
/// segment finds it.
BoxTree EdgeBoxTree(const std::vector<std::pair<Vec2, Vec2>>& edges, double widen);

/// The polygons' bounding boxes as a packed tree.
BoxTree PolygonBoxTree(const std::vector<VertexList>& polygons);
BoxTree PolygonBoxTree(const std::vector<Polygon>& polygons);

}  // namespace coopmmr::geometry
