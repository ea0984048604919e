#include "coopmmr/nmpc/obstacle_clearance.hpp"

#include <algorithm>
#include <vector>

#include "coopmmr/nmpc/stage_functions.hpp"

namespace coopmmr::nmpc {

double ClearObstacleRadius(const FormationModel& model, const FormationState& s, const Vec2& centre, double nominal) {
  // The dynamic rows (r + R)^2 - |c - p|^2 <= 0 hold exactly while
  // R <= |c - p| - r for every disc: the NMPC's own discs, in doubles.
  double clear = nominal;
  std::vector<double> z;
  for (std::size_t i = 0; i < model.robots.size(); ++i) {
    z.assign(s.robots[i].data(), s.robots[i].data() + s.robots[i].size());
    z.insert(z.end(), {s.object.x, s.object.y, s.object.yaw});
    clear = std::min(clear, RobotClearanceRows{&model.robots[i], {}, {}, model.d_safe}.DynamicClearance(z.data(), centre));
  }
  z = {s.object.x, s.object.y, s.object.yaw};
  clear = std::min(clear, ObjectClearanceRows{&model, {}, {}}.DynamicClearance(z.data(), centre));
  return std::max(0.0, clear);
}

}  // namespace coopmmr::nmpc
