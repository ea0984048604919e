#include "coopmmr/robot/kinematics.hpp"

namespace coopmmr::robot {

std::vector<Eigen::Vector2d> BaseCorners(const RobotType& type, double x, double y, double phi) {
  const double hl = 0.5 * type.base_length, hw = 0.5 * type.base_width;
  const double c = std::cos(phi), s = std::sin(phi);
  std::vector<Eigen::Vector2d> out;
  for (const auto& [lx, ly] : {std::pair{hl, -hw}, {hl, hw}, {-hl, hw}, {-hl, -hw}})
    out.emplace_back(x + c * lx - s * ly, y + s * lx + c * ly);
  return out;
}

}  // namespace coopmmr::robot
