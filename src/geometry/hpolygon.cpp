#include "coopmmr/geometry/hpolygon.hpp"

#include <stdexcept>
#include <fmt/format.h>

#include "coopmmr/geometry/polygon.hpp"

namespace coopmmr::geometry {

HPolygon HPolygon::FromConvexVertices(const VertexList& v) {
  const std::size_t n = v.size();
  if (n < 3) throw std::invalid_argument(fmt::format("HPolygon needs >= 3 vertices, got {}", n));
  HPolygon p;
  p.vertices_ = v;
  p.A_.resize(static_cast<Eigen::Index>(n), 2);
  p.b_.resize(static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 edge = v[(i + 1) % n] - v[i];
    const double len = edge.norm();
    if (len < 1e-12) throw std::invalid_argument(fmt::format("HPolygon: vertices {} and {} coincide", i, (i + 1) % n));
    const Vec2 normal = Vec2(edge.y(), -edge.x()) / len;  // outward for a counter-clockwise ring
    p.A_.row(static_cast<Eigen::Index>(i)) = normal.transpose();
    p.b_[static_cast<Eigen::Index>(i)] = normal.dot(v[i]);
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (p.MaxViolation(v[i]) > 1e-9)
      throw std::invalid_argument(fmt::format("HPolygon: vertex {} breaks convexity or orientation", i));
  }
  if (SignedArea(v) <= 0.0) throw std::invalid_argument("HPolygon: vertices are not counter-clockwise");
  return p;
}

double HPolygon::MaxViolation(const Vec2& x) const { return (A_ * x - b_).maxCoeff(); }

double HPolygon::Area() const { return SignedArea(vertices_); }

double HPolygon::OverlapArea(const VertexList& polygon) const {
  VertexList v = polygon;
  for (Eigen::Index r = 0; r < A_.rows() && !v.empty(); ++r) v = ClipToHalfPlane(v, A_.row(r).transpose(), b_[r]);
  return v.size() < 3 ? 0.0 : std::abs(SignedArea(v));
}

}  // namespace coopmmr::geometry
