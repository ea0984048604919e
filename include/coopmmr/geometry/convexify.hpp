#pragma once
// The paper's ellipse-tangent convexification (Algorithms 1-3, Appendix I).

#include <vector>

#include "coopmmr/geometry/ellipse.hpp"
#include "coopmmr/geometry/hpolygon.hpp"
#include "coopmmr/geometry/types.hpp"

namespace coopmmr::geometry {

struct ConvexifyOptions {
  /// Algorithm 2's epsilon, relative: a concave vertex at |x| >= a (1 - eps)
  /// along the major axis cannot fix the first ellipse. Default 1e-3.
  double epsilon = 1e-3;
  /// Concave vertices closer than this to the segment (m) are cut by a
  /// line through them that keeps the segment (the ellipse through such a
  /// vertex is degenerate). Default 1e-9.
  double on_segment_tolerance = 1e-9;
  /// A turn whose sine is below this is straight, not concave. Default 1e-12.
  double straight_tolerance = 1e-12;
};

/// One cut: the half-plane { x : normal . x <= offset } kept.
struct HalfPlane {
  Vec2 normal;
  double offset;
  Vec2 touch;  ///< the concave vertex the cut passes through
};

struct ConvexifyResult {
  HPolygon region;                 ///< A x <= b from every remaining edge, vertices CCW
  Ellipse base_ellipse;            ///< kappa_0 (Algorithm 2)
  std::vector<HalfPlane> cuts;     ///< in the order made
  bool converged = false;          ///< false only if the iteration cap was hit
};

/// Convex subset of `polygon` around the segment [p0, p1].
///
/// kappa_0 is centred at the segment's midpoint with its major axis along it,
/// a = |p1 - p0| / 2 + r_f, and b set by the concave vertex it touches first
/// (the smallest b over vertices with |x| < a). For a point (p0 == p1) it is
/// the circle through the nearest concave vertex. Each step takes the concave
/// vertex x* nearest in the ellipse's own metric ||C^-1 (x - d)|| (Algorithm 3:
/// the base ellipse dilated about its centre, aspect ratio kept, so no concave
/// vertex lies inside it), cuts with the tangent there and keeps the piece
/// holding the segment. A vertex on the segment itself gets the line through
/// it that keeps the segment and is closest to cutting its obstacle corner
/// square. Each cut removes x*'s concavity and adds only convex vertices, so
/// the loop ends after at most as many cuts as there were concave vertices.
///
/// Guarantees (tests assert them): the result is convex, contains the closed
/// segment, and lies in `polygon`.
///
/// @pre polygon is a valid (bg::correct) polygon, possibly with holes, that
///      covers the segment; r_f >= 0.
/// @throws std::invalid_argument if the segment is not covered by polygon.
ConvexifyResult ConvexifyAroundSegment(const Polygon& polygon, const Vec2& p0, const Vec2& p1,
                                       double r_f, const ConvexifyOptions& options = {});

}  // namespace coopmmr::geometry
