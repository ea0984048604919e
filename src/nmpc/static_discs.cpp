#include "coopmmr/nmpc/static_discs.hpp"

#include <algorithm>

#include "coopmmr/robot/kinematics.hpp"

namespace coopmmr::nmpc {

std::vector<StaticDisc> StaticDiscs(const FormationModel& model, const FormationState& s) {
  std::vector<StaticDisc> discs;
  for (std::size_t i = 0; i < model.robots.size(); ++i) {
    const RobotModel& r = model.robots[i];
    const Eigen::VectorXd& x = s.robots[i];
    const auto arm = robot::ForwardKinematics<double>(r.type, x[0], x[1], x[2], x.tail(r.num_joints()));
    discs.push_back({Vec2(x[0], x[1]), r.collision.base_radius});
    for (int j : r.collision.arm_points) discs.push_back({GroundPoint(arm, x[0], x[1], j), r.collision.arm_radius});
  }
  const double c = std::cos(s.object.yaw), sn = std::sin(s.object.yaw);
  for (const Vec2& v : model.object_footprint)
    discs.push_back({Vec2(s.object.x + c * v.x() - sn * v.y(), s.object.y + sn * v.x() + c * v.y()), 0.0});
  return discs;
}

double StaticViolation(const FormationModel& model, const FormationState& s, const geometry::HPolygon& p) {
  double worst = -solver::kInfinity;
  for (const StaticDisc& d : StaticDiscs(model, s)) worst = std::max(worst, p.MaxViolation(d.centre) + d.radius + model.d_safe);
  return worst;
}

}  // namespace coopmmr::nmpc
