#include "coopmmr/geometry/region_locator.hpp"

#include <algorithm>
#include <boost/container/small_vector.hpp>
#include <boost/function_output_iterator.hpp>

namespace coopmmr::geometry {

RegionLocator::RegionLocator(const MultiPolygon& region) {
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
}

bool RegionLocator::Covers(const Vec2& x) const {
  boost::container::small_vector<std::size_t, 16> near;  // no allocation for the usual few rings
  boxes_.query(bg::index::intersects(x),
               boost::make_function_output_iterator([&](const auto& value) { near.push_back(value.second); }));
  for (std::size_t i : near) {
    if (is_hole_[i] || !bg::covered_by(x, rings_[i])) continue;
    const bool in_a_hole = std::any_of(near.begin(), near.end(), [&](std::size_t j) {
      return is_hole_[j] && owner_[j] == owner_[i] && bg::within(x, rings_[j]);
    });
    if (!in_a_hole) return true;
  }
  return false;
}

}  // namespace coopmmr::geometry
