#include "coopmmr/geometry/box_tree.hpp"

#include "coopmmr/geometry/polygon.hpp"

namespace coopmmr::geometry {

BoxTree EdgeBoxTree(const std::vector<std::pair<Vec2, Vec2>>& edges, double widen) {
  std::vector<std::pair<Box, std::size_t>> boxes;
  boxes.reserve(edges.size());
  const Vec2 w(widen, widen);
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const auto& [a, b] = edges[i];
    boxes.push_back({Box(a.cwiseMin(b) - w, a.cwiseMax(b) + w), i});
  }
  return BoxTree(boxes.begin(), boxes.end());
}

BoxTree PolygonBoxTree(const std::vector<VertexList>& polygons) {
  std::vector<std::pair<Box, std::size_t>> boxes;
  boxes.reserve(polygons.size());
  for (std::size_t i = 0; i < polygons.size(); ++i) {
    Vec2 lo = polygons[i].front(), hi = lo;
    for (const Vec2& v : polygons[i]) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    boxes.push_back({Box(lo, hi), i});
  }
  return BoxTree(boxes.begin(), boxes.end());
}

BoxTree PolygonBoxTree(const std::vector<Polygon>& polygons) {
  std::vector<std::pair<Box, std::size_t>> boxes;
  boxes.reserve(polygons.size());
  for (std::size_t i = 0; i < polygons.size(); ++i) boxes.push_back({bg::return_envelope<Box>(polygons[i]), i});
  return BoxTree(boxes.begin(), boxes.end());
}

}  // namespace coopmmr::geometry
