#pragma once
// Conversions between user vertex lists and Boost.Geometry polygons, and the
// few polygon predicates the planners need.

#include <string>
#include <vector>

#include "coopmmr/geometry/types.hpp"

namespace coopmmr::geometry {

/// Signed area of a simple polygon given as an open vertex list: > 0 when
/// counter-clockwise.
double SignedArea(const VertexList& vertices);

/// A closed, counter-clockwise Boost polygon with the same vertices.
/// @pre vertices.size() >= 3.
Polygon ToPolygon(const VertexList& vertices);

/// The axis-aligned rectangle [min, max] as a polygon.
Polygon ToPolygon(const Box& box);

/// Open vertex list (closing point dropped) of a ring, in ring order.
VertexList OpenVertices(const Ring& ring);

/// True when the vertex list is a simple polygon: >= 3 vertices, non-zero
/// area, no two non-adjacent edges touching, no repeated vertex. When false
/// and `why` is given, `why` says what is wrong.
bool IsSimplePolygon(const VertexList& vertices, std::string* why = nullptr);

/// A ring vertex with its two neighbours along the ring.
struct Corner {
  Vec2 p, prev, next;
};

/// Vertices where the region's boundary turns clockwise (interior angle above
/// 180 degrees), on every ring, holes included. Turns within `tolerance` (a
/// sine of the turn angle) of straight do not count.
/// @pre the polygons are correctly oriented (bg::correct).
std::vector<Corner> ReflexCorners(const Polygon& polygon, double tolerance = 1e-12);
std::vector<Corner> ReflexCorners(const MultiPolygon& region, double tolerance = 1e-12);

/// Drops consecutive duplicate points and vertices on the line through their
/// neighbours (going straight on, or doubling back as a spike), within
/// `tolerance` metres, keeping the ring closed.
void RemoveCollinear(Ring& ring, double tolerance = 1e-12);

/// The part of `polygon` (open vertex list) in the half-plane { x : n.x <= c },
/// by one Sutherland-Hodgman pass: exact for a convex polygon; for a concave
/// one the result may hold zero-width bridges along the line, which change
/// neither its area nor its intersection with a convex set.
VertexList ClipToHalfPlane(const VertexList& polygon, const Vec2& n, double c);

/// Distance from p to the segment [a, b].
double DistanceToSegment(const Vec2& p, const Vec2& a, const Vec2& b);

}  // namespace coopmmr::geometry
