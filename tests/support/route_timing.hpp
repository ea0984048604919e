#pragma once
// Could any timing along the offline route have kept the team clear of the
// movers? A diagnostic of the campaign's misses, not a planner: it knows
// the movers' true futures, which the controller never does.
//
// The formation is held rigid as at the start and turned to the route's yaw
// reference (FittingYaws), so it is the same body at every route sample
// p_j. It may wait, go on or go back along the route, at most
// ceil(speed / v_op) samples per step dt (the samples are v_op dt apart).
// At speed v_op that is the reference's own pace with waits: a timing the
// controller could track. At the bases' top speed (TopBaseSpeed) it is
// lenient: a rigid team of differential-drive bases cannot translate
// sideways to its bases at all. A cell (j, k) is clear when the NMPC's own
// dynamic-obstacle discs of that body keep `margin` from every mover disc
// at t = k dt (KeepsClearOfAll), checked at the grid times only.
//
// So "no timing" is a strong statement about the route: even with
// foresight, waiting, hurrying and backing up, the body the controller
// plans with meets a mover somewhere between start and goal. Leaving the
// route sideways or bending the arms could still escape it.

#include <optional>
#include <vector>

#include "coopmmr/nmpc/formation_model.hpp"
#include "coopmmr/scenario/scenario.hpp"
#include "coopmmr/sim/pipeline.hpp"

namespace coopmmr::testing {

/// The rigid formation at every route sample of a planned scenario, made
/// once for several searches (margins, speeds).
class RouteTimingSearch {
 public:
  /// @pre planned.plan.ok(); `s` outlives the search.
  /// @throws std::invalid_argument when the scenario has no plan.
  RouteTimingSearch(const scenario::Scenario& s, const sim::PlannedScenario& planned);

  /// The earliest t <= s.planner.max_time at which the rigid formation,
  /// never faster than `speed` (m/s) along the route, can stand at its last
  /// sample with every cell on its way clear by `margin` (m) of the true
  /// movers, or nullopt when no timing does.
  /// @pre speed > 0. @throws std::invalid_argument when not.
  std::optional<double> Earliest(double margin, double speed) const;

 private:
  const scenario::Scenario& s_;
  nmpc::FormationModel model_;
  std::vector<nmpc::FormationState> at_;  ///< per route sample
};

/// RouteTimingSearch(s, planned).Earliest(margin, speed).
std::optional<double> EarliestClearRouteTiming(const scenario::Scenario& s, const sim::PlannedScenario& planned,
                                               double margin, double speed);

/// The fastest any base of `s` moves over the ground, m/s (a holonomic
/// base on both axes at once).
double TopBaseSpeed(const scenario::Scenario& s);

}  // namespace coopmmr::testing
