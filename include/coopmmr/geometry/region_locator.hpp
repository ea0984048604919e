#pragma once
// Point location in a large region: which rings are near a point, by an
// R-tree of their boxes, so a test meets a few rings instead of every
// vertex of the map.

#include <vector>

#include "coopmmr/geometry/box_tree.hpp"
#include "coopmmr/geometry/types.hpp"

namespace coopmmr::geometry {

/// bg::covered_by(x, region) for many points x of one region. Each ring is
/// kept as a polygon of its own (holes reversed) with its box in an R-tree;
/// x is covered when some outer ring covers it and no hole of the same
/// polygon holds it strictly inside, which is Boost's answer for the whole
/// multi-polygon. Boost's own test visits every vertex of the region: on the
/// drawn warehouse's free space (9152 vertices) a tenth of the offline
/// stage went there. A ring of many vertices is tested by its own R-tree of
/// edges instead: the edges that cross the horizontal ray from x (crossing
/// number, half-open in y, sides by Orient) and any edge x lies on exactly.
/// Away from the boundary that is the answer Boost's winding test gives; at
/// rounding distance from it (1e-17 m) either answer may come.
class RegionLocator {
 public:
  /// Rings of `edge_index_from` vertices or more get the edge index.
  /// @pre region is valid (bg::is_valid); it is copied.
  explicit RegionLocator(const MultiPolygon& region, std::size_t edge_index_from = 1000);
  bool Covers(const Vec2& x) const;
  /// Whether a point of the region's boundary lies nearer to x than d
  /// (false for d <= 0), through the rings' edge indexes.
  /// @pre every ring has its edge index: built with edge_index_from = 0.
  bool BoundaryNearerThan(const Vec2& x, double d) const;

 private:
  enum class Where { kOutside, kOnBoundary, kInside };
  bool CoveredBy(std::size_t ring, const Vec2& x) const;
  bool StrictlyInside(std::size_t ring, const Vec2& x) const;
  Where Locate(std::size_t ring, const Vec2& x) const;  // a ring with an edge index
  std::vector<Polygon> rings_;
  std::vector<std::size_t> owner_;  // the polygon each ring belongs to
  std::vector<bool> is_hole_;
  std::vector<Box> ring_box_;                              // each ring's envelope
  std::vector<std::vector<std::pair<Vec2, Vec2>>> edges_;  // of the rings of many vertices, else empty
  std::vector<BoxTree> edge_index_;                        // likewise
  BoxTree boxes_;
};

}  // namespace coopmmr::geometry
