#pragma once
// A simple polygon cut into convex pieces: what lets a concave obstacle be
// dilated piece by piece, (P1 ∪ ... ∪ Pk) ⊕ D = (P1 ⊕ D) ∪ ... ∪ (Pk ⊕ D),
// without Boost's general buffer.

#include <optional>
#include <vector>

#include "coopmmr/geometry/types.hpp"

namespace coopmmr::geometry {

/// Convex polygons P1..Pk, counter-clockwise open vertex lists, whose union
/// is the simple polygon P and whose interiors are disjoint; each P(j > 1)
/// shares an edge (a diagonal of P) with some P(i < j), so uniting them in
/// order never meets a piece that is apart from the union so far.
///
/// Hertel and Mehlhorn's method: P is triangulated by ear clipping (O(n^2)
/// for n vertices), then a diagonal is removed wherever the two pieces it
/// separates form a convex polygon. At most 4 times the fewest convex
/// pieces possible; one piece when P is convex.
///
/// @pre vertices is a simple polygon (either orientation); vertices on a
///   straight stretch are dropped first.
/// @return nullopt when P has fewer than 3 vertices after that, or ear
///   clipping finds no ear (a polygon that is not simple, or rounding on a
///   near-degenerate one); callers then dilate P another way.
std::optional<std::vector<VertexList>> ConvexPartition(const VertexList& vertices);

}  // namespace coopmmr::geometry
