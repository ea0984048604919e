#pragma once
// The union and difference of two small simple polygons without a general
// overlay: what the global planner needs for V(w_i) ∪ V(w_i+1), the two
// views of a path segment's ends, for a few walls that meet, and for the
// free space of a small map.

#include <optional>

#include "coopmmr/geometry/types.hpp"

namespace coopmmr::geometry {

/// A ∪ B for two simple polygons without holes, as one polygon (its holes
/// are what A and B enclose together), built by edge classification:
/// - both boundaries are split at every point where they meet (crossings,
///   a vertex of one on an edge of the other, overlapping collinear edges),
///   and points closer than `tolerance` are taken as one;
/// - a piece of ∂A is kept when it lies outside B, a piece of ∂B when it
///   lies outside A, a piece both share with the same direction once
///   (shared with opposite directions, both sides are in A ∪ B: dropped);
/// - the kept pieces are linked end to start into rings: the
///   counter-clockwise one is the boundary, the clockwise ones the holes.
///
/// O(n m) for n and m vertices at worst, with no sweep; only the edges and
/// points where the two boxes meet are compared, and a run of pieces
/// between meeting points is located once. On the views of paper_sim's
/// path (8-36 vertices) it replaces Boost's union_, 20-50 µs each, which
/// spends most of that on the collinear edges two views of the same room
/// share. Callers bound n m and use Boost's overlay above the bound.
///
/// @pre a's and b's outer rings are counter-clockwise (Boost's ccw model)
///   and simple; tolerance > 0.
/// @return nullopt when it cannot answer exactly, and callers then use a
///   general overlay: an input has holes; A ∪ B is more than one polygon
///   (A and B apart, or meeting only at a point); the linked boundary
///   touches itself (a vertex with two kept pieces leaving it); or a
///   piece's midpoint lies within `tolerance` of the other boundary without
///   being a shared piece (rounding that the splits did not resolve).
std::optional<Polygon> UniteSimplePolygons(const Polygon& a, const Polygon& b, double tolerance = 1e-9);

/// A \ B (the closure of A less B) for two simple polygons without holes, by
/// the same edge classification: the pieces of ∂A outside B, and of ∂A that
/// B shares running the other way (B touches A from outside there), and the
/// pieces of ∂B inside A turned round. The pieces: counter-clockwise rings,
/// with the clockwise ones as holes (B strictly inside A). Empty when B
/// covers A.
///
/// @pre as UniteSimplePolygons.
/// @return nullopt where UniteSimplePolygons declines, and when the result
///   has holes and more than one piece (which holds which hole is left to a
///   general overlay).
std::optional<MultiPolygon> SubtractSimplePolygon(const Polygon& a, const Polygon& b, double tolerance = 1e-9);

}  // namespace coopmmr::geometry
