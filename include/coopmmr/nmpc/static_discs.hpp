#pragma once
// The ground discs a formation keeps inside its step's convex region (the
// static rows of the NMPC, evaluated in doubles).

#include <vector>

#include "coopmmr/geometry/hpolygon.hpp"
#include "coopmmr/nmpc/formation_model.hpp"
#include "coopmmr/solver/nlp.hpp"

namespace coopmmr::nmpc {

/// A ground disc that must stay in the static region: base discs, arm
/// point discs, and the object's vertices (radius 0).
struct StaticDisc {
  Vec2 centre = Vec2::Zero();
  double radius = 0.0;
};
std::vector<StaticDisc> StaticDiscs(const FormationModel& model, const FormationState& s);

/// max over the StaticDiscs of the violation of region `p` shrunk by d_safe
/// (<= 0: all inside).
double StaticViolation(const FormationModel& model, const FormationState& s, const geometry::HPolygon& p);

}  // namespace coopmmr::nmpc
