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

std::optional<double> EarliestClearRouteTiming(const scenario::Scenario& s, const sim::PlannedScenario& planned,
                                               double margin, double speed) {
  if (!planned.plan.ok()) throw std::invalid_argument("EarliestClearRouteTiming: the scenario has no global plan");
  if (!(speed > 0.0)) throw std::invalid_argument("EarliestClearRouteTiming: speed must be > 0");
  const nmpc::FormationModel model = sim::MakeFormationModel(s, planned.formation.robots);
  const nmpc::FormationState start = sim::StartState(s, planned.formation.robots);
  const nmpc::Route route = sim::MakeRoute(planned.plan);
  const std::vector<double> yaws =
      nmpc::FittingYaws(nmpc::MakeRigidFormation(model, start), route.samples, route.regions, route.sample_region,
                        start.object.yaw, model.dt, sim::MakeControllerOptions(s).yaw_reference);
  std::vector<nmpc::FormationState> at;
  at.reserve(route.samples.size());
  for (std::size_t j = 0; j < route.samples.size(); ++j) at.push_back(nmpc::MovedRigidly(start, route.samples[j], yaws[j]));

  const double dt = s.planner.dt;
  const int reach = std::max(1, static_cast<int>(std::ceil(speed / s.planner.v_op - 1e-9)));
  const int last = static_cast<int>(at.size()) - 1;
  std::vector<nmpc::ObstacleDisc> discs;
  auto movers_at = [&](double t) {
    discs.clear();
    for (const auto& o : s.dynamic_obstacles) discs.push_back({o.PositionAt(t), o.radius + margin});
  };
  auto clear = [&](int j) { return nmpc::KeepsClearOfAll(model, at[static_cast<std::size_t>(j)], discs); };
  // Per sample: reachable at the current step, and at the next.
  std::vector<char> now(at.size(), 0), next(at.size(), 0);
  movers_at(0.0);
  now[0] = clear(0);
  if (last == 0 && now[0]) return 0.0;
  const int steps = static_cast<int>(std::floor(s.planner.max_time / dt + 1e-9));
  for (int k = 1; k <= steps; ++k) {
    std::fill(next.begin(), next.end(), 0);
    movers_at(k * dt);
    bool any = false;
    std::vector<char> blocked(at.size(), 0);
    for (int j = 0; j <= last; ++j) {
      if (!now[static_cast<std::size_t>(j)]) continue;
      for (int i = std::max(0, j - reach); i <= std::min(last, j + reach); ++i) {
        const auto u = static_cast<std::size_t>(i);
        if (next[u] || blocked[u]) continue;
        if (clear(i)) next[u] = any = 1;
        else blocked[u] = 1;
      }
    }
    if (next[static_cast<std::size_t>(last)]) return k * dt;
    if (!any) return std::nullopt;
    now.swap(next);
  }
  return std::nullopt;
}

}  // namespace coopmmr::testing
