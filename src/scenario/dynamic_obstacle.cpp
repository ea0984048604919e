#include <algorithm>

#include "coopmmr/scenario/scenario.hpp"

namespace coopmmr::scenario {

const char* ToString(BaseModel model) {
  return model == BaseModel::kHolonomic ? "holonomic" : "differential_drive";
}

Vec2 DynamicObstacle::PositionAt(double t) const {
  if (waypoints.empty()) return Vec2::Zero();
  if (t <= waypoints.front().t) return waypoints.front().p;
  if (t >= waypoints.back().t) return waypoints.back().p;
  const auto hi = std::upper_bound(waypoints.begin(), waypoints.end(), t,
                                   [](double x, const Waypoint& w) { return x < w.t; });
  const auto lo = hi - 1;
  const double s = (t - lo->t) / (hi->t - lo->t);
  return lo->p + s * (hi->p - lo->p);
}

Vec2 DynamicObstacle::VelocityAt(double t) const {
  if (waypoints.size() < 2 || t < waypoints.front().t || t >= waypoints.back().t) return Vec2::Zero();
  const auto hi = std::upper_bound(waypoints.begin(), waypoints.end(), t,
                                   [](double x, const Waypoint& w) { return x < w.t; });
  const auto lo = hi - 1;
  return (hi->p - lo->p) / (hi->t - lo->t);
}

}  // namespace coopmmr::scenario
