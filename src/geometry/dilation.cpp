#include "coopmmr/geometry/dilation.hpp"

#include <cmath>
#include <numbers>

#include "coopmmr/geometry/polygon.hpp"

namespace coopmmr::geometry {

double CircumscribedBufferDistance(double radius, int points_per_circle) {
  return radius / std::cos(std::numbers::pi / points_per_circle);
}

MultiPolygon UniteObstacles(const std::vector<Polygon>& obstacles) {
  // Most obstacles touch no other: only those that do go through an overlay.
  MultiPolygon united;
  std::vector<Box> boxes;
  for (const Polygon& o : obstacles) {
    Box box;
    bg::envelope(o, box);
    std::vector<std::size_t> touching;
    for (std::size_t k = 0; k < united.size(); ++k)
      if (!bg::disjoint(box, boxes[k]) && bg::intersects(o, united[k])) touching.push_back(k);
    if (touching.empty()) {
      united.push_back(o);
      boxes.push_back(box);
      continue;
    }
    MultiPolygon merged{o};
    for (std::size_t k : touching) {
      MultiPolygon next;
      bg::union_(merged, united[k], next);
      merged = std::move(next);
    }
    for (auto it = touching.rbegin(); it != touching.rend(); ++it) {
      united.erase(united.begin() + static_cast<std::ptrdiff_t>(*it));
      boxes.erase(boxes.begin() + static_cast<std::ptrdiff_t>(*it));
    }
    for (const Polygon& m : merged) {
      united.push_back(m);
      bg::envelope(m, box);
      boxes.push_back(box);
    }
  }
  return united;
}

MultiPolygon DilateObstacles(const std::vector<Polygon>& obstacles, double radius,
                             const DilationOptions& options) {
  if (radius <= 0.0) return UniteObstacles(obstacles);
  const double d = CircumscribedBufferDistance(radius, options.points_per_circle);
  namespace sb = bg::strategy::buffer;
  const sb::distance_symmetric<double> distance(d);
  const sb::side_straight side;
  const sb::join_round join(static_cast<std::size_t>(options.points_per_circle));
  const sb::end_round end(static_cast<std::size_t>(options.points_per_circle));
  const sb::point_circle circle(static_cast<std::size_t>(options.points_per_circle));
  // Buffering the multi-polygon at once lets Boost unite overlapping
  // dilations in the same pass.
  MultiPolygon input;
  input.assign(obstacles.begin(), obstacles.end());
  MultiPolygon out;
  bg::buffer(input, out, distance, side, join, end, circle);
  return out;
}

MultiPolygon FreeSpace(const Box& workspace, const MultiPolygon& dilated, double radius) {
  const Vec2 lo = workspace.min_corner() + Vec2(radius, radius);
  const Vec2 hi = workspace.max_corner() - Vec2(radius, radius);
  MultiPolygon free;
  if (lo.x() >= hi.x() || lo.y() >= hi.y()) return free;
  bg::difference(ToPolygon(Box(lo, hi)), dilated, free);
  return free;
}

}  // namespace coopmmr::geometry
