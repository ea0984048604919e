#include "coopmmr/geometry/region_locator.hpp"

#include <algorithm>
#include <boost/container/small_vector.hpp>
#include <boost/function_output_iterator.hpp>

namespace coopmmr::geometry {

RegionLocator::RegionLocator(const MultiPolygon& region, std::size_t edge_index_from) {
  for (std::size_t k = 0; k < region.size(); ++k) {
    rings_.emplace_back().outer() = region[k].outer();
    owner_.push_back(k);
    is_hole_.push_back(false);
    for (const Ring& hole : region[k].inners()) {
      Polygon h;
      h.outer().assign(hole.rbegin(), hole.rend());
      rings_.push_back(std::move(h));
      owner_.push_back(k);
      is_hole_.push_back(true);
    }
  }
  boxes_ = PolygonBoxTree(rings_);
  for (const Polygon& r : rings_) ring_box_.push_back(bg::return_envelope<Box>(r));
  edges_.resize(rings_.size());
  edge_index_.resize(rings_.size());
  for (std::size_t i = 0; i < rings_.size(); ++i) {
    const Ring& r = rings_[i].outer();
    if (r.size() < edge_index_from) continue;
    for (std::size_t j = 0; j + 1 < r.size(); ++j) edges_[i].push_back({r[j], r[j + 1]});
    edge_index_[i] = EdgeBoxTree(edges_[i], 0.0);
  }
}

bool RegionLocator::CoveredBy(std::size_t ring, const Vec2& x) const {
  return edges_[ring].empty() ? bg::covered_by(x, rings_[ring]) : Locate(ring, x) != Where::kOutside;
}

bool RegionLocator::StrictlyInside(std::size_t ring, const Vec2& x) const {
  return edges_[ring].empty() ? bg::within(x, rings_[ring]) : Locate(ring, x) == Where::kInside;
}

RegionLocator::Where RegionLocator::Locate(std::size_t ring, const Vec2& x) const {
  const Segment ray(x, Vec2(std::max(ring_box_[ring].max_corner().x(), x.x()) + 1.0, x.y()));
  bool inside = false, on_edge = false;
  const auto& edges = edges_[ring];
  edge_index_[ring].query(bg::index::intersects(ray), boost::make_function_output_iterator([&](const auto& value) {
                            const auto& [a, b] = edges[value.second];
                            const double side = Orient(a, b, x);
                            if (side == 0.0 && bg::covered_by(x, Box(a.cwiseMin(b), a.cwiseMax(b)))) on_edge = true;
                            // Half-open in y: a vertex on the ray counts for one of its edges.
                            if ((a.y() <= x.y()) != (b.y() <= x.y()) && (b.y() > a.y() ? side > 0.0 : side < 0.0))
                              inside = !inside;
                          }));
  if (on_edge) return Where::kOnBoundary;
  return inside ? Where::kInside : Where::kOutside;
}

bool RegionLocator::Covers(const Vec2& x) const {
  boost::container::small_vector<std::size_t, 16> near;  // no allocation for the usual few rings
  boxes_.query(bg::index::intersects(x),
               boost::make_function_output_iterator([&](const auto& value) { near.push_back(value.second); }));
  for (std::size_t i : near) {
    if (is_hole_[i] || !CoveredBy(i, x)) continue;
    const bool in_a_hole = std::any_of(near.begin(), near.end(), [&](std::size_t j) {
      return is_hole_[j] && owner_[j] == owner_[i] && StrictlyInside(j, x);
    });
    if (!in_a_hole) return true;
  }
  return false;
}

bool RegionLocator::BoundaryNearerThan(const Vec2& x, double d) const {
  if (!(d > 0)) return false;
  const Box near(x - Vec2(d, d), x + Vec2(d, d));
  for (std::size_t i = 0; i < rings_.size(); ++i) {
    if (!bg::intersects(near, ring_box_[i])) continue;
    for (auto it = edge_index_[i].qbegin(bg::index::intersects(near)); it != edge_index_[i].qend(); ++it) {
      const auto& [a, b] = edges_[i][it->second];
      if (bg::distance(x, Segment(a, b)) < d) return true;
    }
  }
  return false;
}

}  // namespace coopmmr::geometry
