#include "coopmmr/nmpc/obstacle_clearance.hpp"

#include <algorithm>
#include <vector>

#include "coopmmr/nmpc/stage_functions.hpp"

namespace coopmmr::nmpc {

namespace {

// Whether an obstacle of reach r at `centre` keeps clear of every dynamic
// disc of the formation: the NMPC's own rows, evaluated in doubles.
bool Clear(const FormationModel& model, const FormationState& s, const Vec2& centre, double r) {
  const std::vector<ObstacleDisc> obstacle{{centre, r}};
  std::vector<double> z, g;
  for (std::size_t i = 0; i < model.robots.size(); ++i) {
    const RobotModel& robot = model.robots[i];
    RobotClearanceRows rows{&robot, {}, obstacle, model.d_safe};
    rows.with_wedges = false;
    z.assign(s.robots[i].data(), s.robots[i].data() + s.robots[i].size());
    z.insert(z.end(), {s.object.x, s.object.y, s.object.yaw});
    g.resize(static_cast<std::size_t>(rows.num_rows()));
    rows(z.data(), g.data());
    if (std::any_of(g.begin(), g.end(), [](double v) { return v > 0.0; })) return false;
  }
  const ObjectClearanceRows object{&model, {}, obstacle};
  z = {s.object.x, s.object.y, s.object.yaw};
  g.resize(static_cast<std::size_t>(object.num_rows()));
  object(z.data(), g.data());
  return std::none_of(g.begin(), g.end(), [](double v) { return v > 0.0; });
}

}  // namespace

double ClearObstacleRadius(const FormationModel& model, const FormationState& s, const Vec2& centre, double nominal) {
  if (Clear(model, s, centre, nominal)) return nominal;
  double lo = 0.0, hi = nominal;
  if (!Clear(model, s, centre, lo)) return 0.0;
  while (hi - lo > 1e-6) {
    const double mid = 0.5 * (lo + hi);
    (Clear(model, s, centre, mid) ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace coopmmr::nmpc
