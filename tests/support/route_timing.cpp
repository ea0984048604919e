#include "support/route_timing.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "coopmmr/nmpc/obstacle_clearance.hpp"
#include "coopmmr/nmpc/yaw_reference.hpp"
#include "coopmmr/sim/from_scenario.hpp"

namespace coopmmr::testing {

double TopBaseSpeed(const scenario::Scenario& s) {
  double v = 0.0;
  for (const auto& r : s.robots) {
    const double axis = std::max(std::abs(r.type.v.lo), std::abs(r.type.v.hi));
    v = std::max(v, r.type.base_model == scenario::BaseModel::kHolonomic ? std::sqrt(2.0) * axis : axis);
  }
  return v;
}

RouteTimingSearch::RouteTimingSearch(const scenario::Scenario& s, const sim::PlannedScenario& planned) : s_(s) {
  if (!planned.plan.ok()) throw std::invalid_argument("RouteTimingSearch: the scenario has no global plan");
  model_ = sim::MakeFormationModel(s, planned.formation.robots);
  const nmpc::FormationState start = sim::StartState(s, planned.formation.robots);
  const nmpc::Route route = sim::MakeRoute(planned.plan);
  const std::vector<double> yaws =
      nmpc::FittingYaws(nmpc::MakeRigidFormation(model_, start), route.samples, route.regions, route.sample_region,
                        start.object.yaw, model_.dt, sim::MakeControllerOptions(s).yaw_reference);
  at_.reserve(route.samples.size());
  for (std::size_t j = 0; j < route.samples.size(); ++j) at_.push_back(nmpc::MovedRigidly(start, route.samples[j], yaws[j]));
}

std::optional<double> RouteTimingSearch::Earliest(double margin, double speed) const {
  if (!(speed > 0.0)) throw std::invalid_argument("RouteTimingSearch: speed must be > 0");
  const double dt = s_.planner.dt;
  const int reach = std::max(1, static_cast<int>(std::ceil(speed / s_.planner.v_op - 1e-9)));
  const int last = static_cast<int>(at_.size()) - 1;
  std::vector<nmpc::ObstacleDisc> discs;
  auto clear_at = [&](int j, double t) {
    discs.clear();
    for (const auto& o : s_.dynamic_obstacles) discs.push_back({o.PositionAt(t), o.radius + margin});
    return nmpc::KeepsClearOfAll(model_, at_[static_cast<std::size_t>(j)], discs);
  };
  // Per sample and step: not looked at, reachable, or blocked.
  enum Cell : char { kUnknown, kReachable, kBlocked };
  std::vector<Cell> now(at_.size(), kUnknown), next(at_.size(), kUnknown);
  now[0] = clear_at(0, 0.0) ? kReachable : kBlocked;
  if (last == 0 && now[0] == kReachable) return 0.0;
  const int steps = static_cast<int>(std::floor(s_.planner.max_time / dt + 1e-9));
  for (int k = 1; k <= steps; ++k) {
    std::fill(next.begin(), next.end(), kUnknown);
    bool any = false;
    for (int j = 0; j <= last; ++j) {
      if (now[static_cast<std::size_t>(j)] != kReachable) continue;
      for (int i = std::max(0, j - reach); i <= std::min(last, j + reach); ++i) {
        Cell& c = next[static_cast<std::size_t>(i)];
        if (c != kUnknown) continue;
        c = clear_at(i, k * dt) ? kReachable : kBlocked;
        any = any || c == kReachable;
      }
    }
    if (next[static_cast<std::size_t>(last)] == kReachable) return k * dt;
    if (!any) return std::nullopt;
    now.swap(next);
  }
  return std::nullopt;
}

std::optional<double> EarliestClearRouteTiming(const scenario::Scenario& s, const sim::PlannedScenario& planned,
                                               double margin, double speed) {
  return RouteTimingSearch(s, planned).Earliest(margin, speed);
}

}  // namespace coopmmr::testing
