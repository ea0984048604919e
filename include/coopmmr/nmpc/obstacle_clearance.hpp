#pragma once
// How much room a formation leaves a dynamic obstacle where it stands.

#include <algorithm>
#include <vector>

#include "coopmmr/nmpc/formation_model.hpp"
#include "coopmmr/nmpc/stage_functions.hpp"

namespace coopmmr::nmpc {

/// The largest R in [0, nominal] such that a disc of radius R about `centre`
/// meets no dynamic-obstacle disc of the formation in state `s` (every
/// dynamic row of the NMPC at s holds for an obstacle of reach R there);
/// `nominal` when the formation is that far away, 0 when it already
/// touches the centre: min(nominal, min over discs of |c - p| - r), clamped at 0.
/// @pre nominal >= 0.
double ClearObstacleRadius(const FormationModel& model, const FormationState& s, const Vec2& centre, double nominal);

/// Whether the formation in state s keeps clear of the disc: every dynamic
/// row of the NMPC at s holds for it. With `tolerance` (m) it may reach that
/// far into the disc (a negative one asks for that much room beyond it).
inline bool KeepsClearOf(const FormationModel& model, const FormationState& s, const ObstacleDisc& disc,
                         double tolerance = 0.0) {
  const double radius = disc.radius - tolerance;
  return radius <= 0.0 || ClearObstacleRadius(model, s, disc.centre, radius) >= radius;
}

/// KeepsClearOf every disc of `discs` (true for none).
inline bool KeepsClearOfAll(const FormationModel& model, const FormationState& s, const std::vector<ObstacleDisc>& discs,
                            double tolerance = 0.0) {
  return std::all_of(discs.begin(), discs.end(), [&](const ObstacleDisc& d) { return KeepsClearOf(model, s, d, tolerance); });
}

}  // namespace coopmmr::nmpc
