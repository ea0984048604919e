#pragma once
// The pieces of a simple polygon on one side of a line: the cut the ellipse
// convexification makes at every concave corner, without a general overlay.

#include <optional>

#include "coopmmr/geometry/types.hpp"

namespace coopmmr::geometry {

/// P ∩ { x : n.x <= c } for a polygon P without holes: the closed pieces,
/// each a simple counter-clockwise polygon whose boundary is stretches of
/// ∂P joined by stretches of the line n.x = c.
///
/// The boundary's crossings of the line are sorted along it; for a simple
/// ring they come as (exit, entry) pairs bounding the stretches of the line
/// inside P, and each piece is traced by following ∂P from an entry to the
/// next exit, then the line to that exit's partner. A vertex on the line
/// counts as outside (the pieces are the closure of the open side), so a
/// vertex that only touches the line adds no zero-area piece. O(m log m)
/// for m vertices: on the convexification's views this is 10-20 times
/// cheaper than Boost's intersection with a half-plane box, which is what
/// every region paid for each cut.
///
/// @pre polygon's outer ring is simple and counter-clockwise; |n| > 0.
/// @return nullopt when it cannot answer exactly: the polygon has holes, or
///   its crossings do not pair up (a ring that is not simple, or rounding on
///   a near-tangent edge); callers then use a general overlay. An empty
///   multi-polygon when no part of P is on the kept side.
std::optional<MultiPolygon> CutByHalfPlane(const Polygon& polygon, const Vec2& n, double c);

}  // namespace coopmmr::geometry
