#pragma once
// An object yaw for every reference sample at which the formation, held
// rigid as at the start, fits the route's regions: the heading part of a
// full-formation reference. The paper tracks the object's position only; a
// formation that keeps its start yaw into a turn whose regions are thin
// (the free end of a wall, a corridor mouth) can only fit by rotating, and a
// time-indexed position reference alone leaves it in a local optimum where
// it stands pressed against a face (measured: two hairpin maps stood still
// 6.5 and 7.8 m short of their goals with every solve "solved").

#include <vector>

#include "coopmmr/geometry/hpolygon.hpp"
#include "coopmmr/nmpc/formation_model.hpp"

namespace coopmmr::nmpc {

struct YawReferenceOptions {
  /// Yaw candidates per turn (the grid of the dynamic programme). Default 72
  /// (5 degrees).
  int yaw_bins = 72;
  /// Largest yaw rate the reference asks for, rad/s. The arms' reach and the
  /// bases' speed bound how fast a formation turns about its centre; 0.2
  /// rad/s leaves a 0.7 m formation 0.14 m/s of its 0.3 m/s. Default 0.2.
  double max_yaw_rate = 0.2;
  /// Clearance the reference tries to keep from every face, m. Default 0.03.
  double desired_clearance = 0.03;
  bool IsValid(std::string* error) const;
};

/// The ground discs of a formation in the object's frame (centre, radius):
/// base discs, arm point discs and the footprint's vertices, as StaticDiscs.
struct RigidFormation {
  std::vector<Vec2> centres;  ///< object frame
  std::vector<double> radii;
  double d_safe = 0.0;
  /// max over discs and faces of a . c + r + d_safe - b for the formation at
  /// object position p and yaw: <= 0 when it fits `region`.
  double Violation(const geometry::HPolygon& region, const Vec2& p, double yaw) const;
  /// max over discs of |c| + r: how far the formation reaches from its
  /// object's centre, m (0 for none).
  double Radius() const;
};

/// The formation `nominal` (any state of the team) made rigid about its object.
RigidFormation MakeRigidFormation(const FormationModel& model, const FormationState& nominal);

/// Yaw per sample, starting at `start_yaw` and changing by at most
/// max_yaw_rate * dt per sample: the dynamic programme over a yaw grid that
/// minimises, summed over the samples, the formation's violation of the best
/// fitting region among sample_region[j] and its route neighbours (weighted
/// heavily) plus the rotation. Continuous (unwrapped) angles.
/// @pre samples.size() == sample_region.size(), regions not empty.
/// @throws std::invalid_argument for invalid options or mismatched sizes.
std::vector<double> FittingYaws(const RigidFormation& formation, const std::vector<Vec2>& samples,
                                const std::vector<geometry::HPolygon>& regions,
                                const std::vector<int>& sample_region, double start_yaw, double dt,
                                const YawReferenceOptions& options = {});

}  // namespace coopmmr::nmpc
