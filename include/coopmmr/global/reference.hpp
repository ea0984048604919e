#pragma once
// The smoothed reference p_r: quadratic Bezier blends at the path's bends,
// time-parametrised by arc length at v_op.

#include <vector>

#include "coopmmr/geometry/hpolygon.hpp"
#include "coopmmr/geometry/types.hpp"

namespace coopmmr::global {

using geometry::Vec2;

/// B(s) = (1-s)^2 p0 + 2 s (1-s) p1 + s^2 p2, s in [0, 1]; a straight piece
/// has p1 at the midpoint. B lies in the triangle (p0, p1, p2).
struct QuadraticBezier {
  Vec2 p0, p1, p2;
  Vec2 At(double s) const { return (1 - s) * (1 - s) * p0 + 2 * s * (1 - s) * p1 + s * s * p2; }
};

struct Reference {
  /// w_0, then per bend i: e_i (entry into region i), w_i, x_i (exit from
  /// region i-1), ..., w_K: every quadratic piece is (e_i, w_i, x_i).
  std::vector<Vec2> control_points;
  std::vector<QuadraticBezier> pieces;  ///< in order, straight ones included
  double length = 0.0;                  ///< arc length, m
  double v_op = 0.0;
  double dt = 0.0;
  /// p_r(k dt), k = 0 .. ceil(length / (v_op dt)): arc length v_op k dt
  /// along the curve; the last is the goal.
  std::vector<Vec2> samples;

  double duration() const { return v_op > 0 ? length / v_op : 0.0; }
  /// p_r(t), held at the goal after the end.
  Vec2 PositionAt(double t) const;
};

/// Builds the reference through `path` (>= 2 points) whose segment i lies in
/// regions[i]. At each bend w_i the blend's ends e_i, x_i are on the two
/// segments, inside regions[i-1] and regions[i] both (their overlap is convex
/// and holds w_i, so it holds the blend's triangle), at equal distance from
/// w_i and no further than half of either segment: the curve stays in the
/// union of the regions.
/// @pre regions.size() == path.size() - 1, v_op > 0, dt > 0.
Reference BuildReference(const std::vector<Vec2>& path, const std::vector<geometry::HPolygon>& regions,
                         double v_op, double dt);

}  // namespace coopmmr::global
