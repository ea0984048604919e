#pragma once
// The 2-D value types every geometric algorithm here works on.
//
// Points are Eigen::Vector2d so that the linear algebra reads as math; they
// are registered with Boost.Geometry so that the same points feed its
// buffer, union, intersection and predicates without conversion.

#include <Eigen/Core>
// Boost 1.74's rescale policy trips a GCC 12 false positive (a factor set on
// every path that reaches its use); it is Boost's code, not ours.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <boost/geometry.hpp>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#include <vector>

namespace coopmmr::geometry {

using Vec2 = Eigen::Vector2d;

}  // namespace coopmmr::geometry

namespace boost::geometry::traits {
template <>
struct tag<Eigen::Vector2d> {
  using type = point_tag;
};
template <>
struct coordinate_type<Eigen::Vector2d> {
  using type = double;
};
template <>
struct coordinate_system<Eigen::Vector2d> {
  using type = cs::cartesian;
};
template <>
struct dimension<Eigen::Vector2d> : boost::mpl::int_<2> {};
template <std::size_t D>
struct access<Eigen::Vector2d, D> {
  static double get(const Eigen::Vector2d& p) { return p[D]; }
  static void set(Eigen::Vector2d& p, double v) { p[D] = v; }
};
}  // namespace boost::geometry::traits

namespace coopmmr::geometry {

namespace bg = boost::geometry;

/// Counter-clockwise, closed (first point repeated last) polygon with holes.
using Polygon = bg::model::polygon<Vec2, /*ClockWise=*/false, /*Closed=*/true>;
using Ring = Polygon::ring_type;
using MultiPolygon = bg::model::multi_polygon<Polygon>;
using Segment = bg::model::segment<Vec2>;
using Box = bg::model::box<Vec2>;

/// A simple polygon as the user writes it: vertices in order, not closed,
/// either orientation.
using VertexList = std::vector<Vec2>;

/// 2-D cross product (z of the 3-D one): > 0 when b is counter-clockwise of a.
inline double Cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

/// Orientation of c relative to the directed line a -> b: > 0 left, < 0 right.
inline double Orient(const Vec2& a, const Vec2& b, const Vec2& c) { return Cross(b - a, c - a); }

/// Perpendicular rotated +90 degrees.
inline Vec2 Perp(const Vec2& v) { return {-v.y(), v.x()}; }

}  // namespace coopmmr::geometry
