#include "coopmmr/nmpc/formation_model.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace coopmmr::nmpc {

std::vector<std::vector<WedgeSide>> SelfCollisionWedges(const std::vector<Vec2>& grasp_points) {
  const std::size_t n = grasp_points.size();
  std::vector<std::vector<WedgeSide>> wedges(n);
  if (n < 2) return wedges;
  std::vector<double> angle(n);
  for (std::size_t i = 0; i < n; ++i) angle[i] = std::atan2(grasp_points[i].y(), grasp_points[i].x());
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return angle[a] < angle[b]; });
  // Boundary between consecutive grasps (counter-clockwise): the bisector of their gap.
  auto boundary = [&](std::size_t pos) {
    const double a = angle[order[pos]];
    double b = angle[order[(pos + 1) % n]];
    if (b <= a) b += 2.0 * M_PI;
    return 0.5 * (a + b);
  };
  for (std::size_t pos = 0; pos < n; ++pos) {
    const std::size_t robot = order[pos];
    const double before = boundary((pos + n - 1) % n);  // clockwise side: wedge is to its left
    const double after = boundary(pos);                 // counter-clockwise side: wedge is to its right
    wedges[robot].push_back({Vec2(-std::sin(before), std::cos(before))});
    const Vec2 right(std::sin(after), -std::cos(after));
    if ((right - wedges[robot].front().normal).norm() > 1e-9) wedges[robot].push_back({right});
  }
  return wedges;
}

FormationState MovedRigidly(const FormationState& s, const Vec2& p, double yaw) {
  const double turn = yaw - s.object.yaw, c = std::cos(turn), sn = std::sin(turn);
  FormationState moved = s;
  moved.object.x = p.x();
  moved.object.y = p.y();
  moved.object.yaw = yaw;
  for (Eigen::VectorXd& r : moved.robots) {
    const Vec2 rel = Vec2(r[0], r[1]) - s.object.xy();
    r[0] = p.x() + c * rel.x() - sn * rel.y();
    r[1] = p.y() + sn * rel.x() + c * rel.y();
    r[2] += turn;
  }
  return moved;
}

std::vector<BasePair> BasePairsTheWedgesDoNotSeparate(const std::vector<RobotModel>& robots,
                                                      const std::vector<Vec2>& nominal_bases) {
  if (nominal_bases.size() != robots.size())
    throw std::invalid_argument("BasePairsTheWedgesDoNotSeparate: one nominal base per robot");
  auto lowered = [&](std::size_t i) {
    const RobotModel& r = robots[i];
    return !r.wedge.empty() && !r.wedge_margins.empty() && r.wedge_margins.front() < r.collision.base_radius;
  };
  std::vector<BasePair> pairs;
  for (std::size_t i = 0; i < robots.size(); ++i)
    for (std::size_t j = i + 1; j < robots.size(); ++j) {
      if (!lowered(i) && !lowered(j)) continue;
      const double reach = robots[i].collision.base_radius + robots[j].collision.base_radius;
      const double nominal = (nominal_bases[i] - nominal_bases[j]).norm();
      pairs.push_back({static_cast<int>(i), static_cast<int>(j), std::min(reach, nominal - 0.01)});
    }
  return pairs;
}

}  // namespace coopmmr::nmpc
