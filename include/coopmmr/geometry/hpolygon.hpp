#pragma once
// A convex polygon in half-plane form, named for the math as in Drake's
// HPolyhedron.

#include <Eigen/Core>
#include <vector>

#include "coopmmr/geometry/types.hpp"

namespace coopmmr::geometry {

/// P = { x in R^2 : A x <= b }, each row of A a unit outward normal, with
/// its vertices counter-clockwise (vertex i to i+1 is the edge of row i).
class HPolygon {
 public:
  HPolygon() = default;

  /// Builds P from the vertices of a convex polygon.
  /// @pre vertices are counter-clockwise and convex, >= 3 of them, no two equal.
  /// @throws std::invalid_argument when they are not (within 1e-9 m).
  static HPolygon FromConvexVertices(const VertexList& ccw_vertices);

  const Eigen::Matrix<double, Eigen::Dynamic, 2>& A() const { return A_; }
  const Eigen::VectorXd& b() const { return b_; }
  const VertexList& vertices() const { return vertices_; }
  int num_faces() const { return static_cast<int>(b_.size()); }

  /// max_i (a_i x - b_i): <= 0 inside, the distance outside the nearest face
  /// line; the largest violation, so <= tol means x is in P grown by tol.
  double MaxViolation(const Vec2& x) const;
  bool Contains(const Vec2& x, double tolerance = 1e-9) const { return MaxViolation(x) <= tolerance; }

  /// Radius of the largest disc about x inside P (negative outside).
  double Clearance(const Vec2& x) const { return -MaxViolation(x); }

  double Area() const;

  /// Area of (polygon ∩ P) for any simple polygon, by clipping it against
  /// each face of P (Sutherland-Hodgman: exact for a convex clipper).
  double OverlapArea(const VertexList& polygon) const;

 private:
  Eigen::Matrix<double, Eigen::Dynamic, 2> A_;
  Eigen::VectorXd b_;
  VertexList vertices_;
};

}  // namespace coopmmr::geometry
