#pragma once
// The exact visibility polygon of a point in a polygonal region.

#include <vector>

#include "coopmmr/geometry/box_tree.hpp"
#include "coopmmr/geometry/region_locator.hpp"
#include "coopmmr/geometry/types.hpp"

namespace coopmmr::geometry {

/// How VisibilityPolygon finds each wedge's first edge. The answer is the
/// same either way (the nearest edge the wedge's middle ray meets, ties to
/// the lower edge index); only the cost differs.
enum class RayCasting {
  kAuto,         ///< the sweep: faster than the probes on every map measured (1.6-1.7x on depot and the drawn warehouse)
  kRTreeProbes,  ///< R-tree probes along the ray, the first as far as the edge the previous wedge hit
  kSpanSweep,    ///< the wedges in angle order, trying only the edges whose angular span from o holds the ray
};

/// V(o) = { x : the closed segment [o, x] lies in the closed region }.
///
/// Built by an angular sweep: between two consecutive directions towards
/// boundary vertices the nearest boundary edge does not change, so each such
/// wedge of V(o) is exactly the triangle of o and that edge's stretch between
/// the two rays. Vertices of the region that bound V(o) are reproduced
/// exactly.
///
/// A viewpoint on the boundary (a vertex or an edge, as path points are when
/// the formation radius is 0) sees only into the region's side; V(o) then
/// has o as a vertex.
///
/// @pre o lies in the closed, bounded `region`.
/// @returns V(o), counter-clockwise, simple; empty when o is outside.
Polygon VisibilityPolygon(const MultiPolygon& region, const Vec2& o, RayCasting casting = RayCasting::kAuto);

/// A region's boundary prepared once for the views from many points (the
/// planner's path vertices): its edges in ring order with the vertex before
/// each, their R-tree, and point location. Building it is most of a view's
/// cost on a large map apart from the ray casts.
class VisibilityScene {
 public:
  /// @pre region is valid; the scene keeps copies of what it needs.
  explicit VisibilityScene(const MultiPolygon& region);
  struct Edge {
    Vec2 p, q;         ///< the ring edge p -> q
    Vec2 before;       ///< the ring vertex before p
    std::size_t next;  ///< the edge that starts at q
  };
  const std::vector<Edge>& edges() const { return edges_; }
  /// The edges' boxes, a nanometre wider than the edges.
  const BoxTree& index() const { return index_; }
  bool Covers(const Vec2& x) const { return locator_.Covers(x); }

 private:
  std::vector<Edge> edges_;
  BoxTree index_;
  RegionLocator locator_;
};

/// V(o) in a prepared scene: the same polygon as from the region itself.
Polygon VisibilityPolygon(const VisibilityScene& scene, const Vec2& o, RayCasting casting = RayCasting::kAuto);

}  // namespace coopmmr::geometry
