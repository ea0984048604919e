#pragma once
// The planar ellipse of the paper's Appendix I.

#include "coopmmr/geometry/types.hpp"

namespace coopmmr::geometry {

/// kappa(C, d) = { C xbar + d : ||xbar|| <= 1 }, C = R^T diag(a, b) R, where
/// R maps world directions into the ellipse frame whose x axis is
/// `major_axis`. Semi-axes a (along major_axis) and b may be in any order.
struct Ellipse {
  Vec2 center = Vec2::Zero();
  Vec2 major_axis = Vec2::UnitX();  ///< unit vector
  double a = 1.0;                   ///< semi-axis along major_axis, > 0
  double b = 1.0;                   ///< semi-axis across it, > 0

  /// x in the ellipse frame: R (x - d).
  Vec2 ToLocal(const Vec2& x) const {
    const Vec2 r = x - center;
    return {r.dot(major_axis), Cross(major_axis, r)};
  }

  /// ||C^-1 (x - d)||: 1 on the boundary, the scale by which the ellipse
  /// must be dilated about its centre (aspect ratio kept) to reach x.
  double Metric(const Vec2& x) const;

  /// Outward normal, unit, of the dilated ellipse through x (x != center):
  /// the tangent half-plane there is { y : n.(y - x) <= 0 } and contains it.
  Vec2 OutwardNormal(const Vec2& x) const;

  /// The same ellipse dilated about its centre by `scale` > 0.
  Ellipse Scaled(double scale) const { return {center, major_axis, a * scale, b * scale}; }
};

}  // namespace coopmmr::geometry
