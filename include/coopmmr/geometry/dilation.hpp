#pragma once
// Minkowski dilation of obstacles by a disc, as a polygon that contains it.

#include <vector>

#include "coopmmr/geometry/types.hpp"

namespace coopmmr::geometry {

struct DilationOptions {
  /// Vertices a full circle's arc is divided into at a convex corner.
  /// Default 32: the polygonal arc then lies within 0.5 % of r outside the
  /// true circle (r / cos(pi / 32) = 1.0048 r). Must be >= 8.
  int points_per_circle = 32;
};

/// Buffer distance d such that Boost's round join at distance d (arc points
/// on the circle of radius d, at most 2 pi / points_per_circle apart) has
/// every chord at least `radius` from the corner: d = radius / cos(pi / n).
double CircumscribedBufferDistance(double radius, int points_per_circle);

/// Union of every obstacle dilated by the disc of `radius`:
///   O_dil = union_j (O_j (+) D(radius)),
/// as a polygon set that contains the exact Minkowski sum (circumscribed
/// round corners) and lies within radius / cos(pi / n) of the obstacles.
/// Overlapping dilations are united. radius == 0 gives the plain union.
/// @pre radius >= 0; obstacles are valid simple polygons.
MultiPolygon DilateObstacles(const std::vector<Polygon>& obstacles, double radius,
                             const DilationOptions& options = {});

/// The plain union of the obstacles.
MultiPolygon UniteObstacles(const std::vector<Polygon>& obstacles);

/// Where a disc of `radius` centred at a point stays clear of the obstacles
/// and inside the workspace (the border is a wall):
///   F = shrink(workspace, radius) \ O_dil.
/// Possibly several components, with holes. On maps of 64 obstacles or
/// more, those strictly inside the shrunk workspace and without holes are
/// copied in as holes of the piece around them; only the rest go through
/// Boost's difference, whose cost grows with the holes (the same region
/// either way).
/// @pre the obstacles are a valid multi-polygon (none overlaps another;
///      they may touch at points), as DilateObstacles and UniteObstacles
///      return them.
MultiPolygon FreeSpace(const Box& workspace, const MultiPolygon& dilated_obstacles, double radius);

}  // namespace coopmmr::geometry
