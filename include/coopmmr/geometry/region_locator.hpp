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
/// stage went there.
class RegionLocator {
 public:
  /// @pre region is valid (bg::is_valid); it is copied.
  explicit RegionLocator(const MultiPolygon& region);
  bool Covers(const Vec2& x) const;

 private:
  std::vector<Polygon> rings_;
  std::vector<std::size_t> owner_;  // the polygon each ring belongs to
  std::vector<bool> is_hole_;
  BoxTree boxes_;
};

}  // namespace coopmmr::geometry
