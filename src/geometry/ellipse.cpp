#include "coopmmr/geometry/ellipse.hpp"

#include <cmath>

namespace coopmmr::geometry {

double Ellipse::Metric(const Vec2& x) const {
  const Vec2 l = ToLocal(x);
  return std::hypot(l.x() / a, l.y() / b);
}

Vec2 Ellipse::OutwardNormal(const Vec2& x) const {
  // Gradient of (x/a)^2 + (y/b)^2 in the ellipse frame, rotated back; the
  // direction is the same for every dilation of the ellipse.
  const Vec2 l = ToLocal(x);
  const Vec2 g_local(l.x() / (a * a), l.y() / (b * b));
  const Vec2 g = g_local.x() * major_axis + g_local.y() * Perp(major_axis);
  return g.normalized();
}

}  // namespace coopmmr::geometry
