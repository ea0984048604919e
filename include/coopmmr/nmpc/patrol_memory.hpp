#pragma once
// The turning points of movers that patrol, learnt from what the planner
// may use of them: each obstacle's position and velocity at the start of
// every horizon (CONTRACT.md). A constant-velocity prediction has a patrol
// that left the team's crossing go away for good; the patrol comes back
// (campaign rooms, stops 44 and 47: teams that entered a lane behind a
// patrol were struck standing when it returned).

#include <cstddef>
#include <string>
#include <vector>

#include "coopmmr/nmpc/horizon_nlp.hpp"

namespace coopmmr::nmpc {

/// Turning points by obstacle index. A mover measured at p1 with velocity v1
/// at t1, and at p2 with v2 pointing back along the same line at t2, turned
/// once in between, at the point e along u = v1 / |v1| where its speed
/// covers both legs: e = (s2 + |v| (t2 - t1)) / 2 with s2 = (p2 - p1) . u and
/// |v| the mean of the two speeds. Exact for a patrol at constant speed that
/// turns at most once between two measurements.
class PatrolMemory {
 public:
  struct Options {
    /// m: how far off its first line a measurement may lie and still be on
    /// it, and how near two turning points are to be one. Default 0.05.
    double line_tolerance = 0.05;
    /// Relative: how much the two speeds of a turn may differ. Default 0.1.
    double speed_tolerance = 0.1;
    /// s: two measurements further apart than this teach nothing (the
    /// mover may have turned more than once between). Default 6.
    double longest_gap = 6.0;
    /// m/s: a mover slower than this turns nothing (its velocity's
    /// direction is noise). Default 0.02 (ControllerOptions::parked_speed).
    double parked_speed = 0.02;
    bool IsValid(std::string* error) const;
  };

  PatrolMemory() = default;
  /// @throws std::invalid_argument if !options.IsValid().
  explicit PatrolMemory(const Options& options);

  /// Takes in one horizon's measurements (by index, their `time` fields);
  /// those not later than the last taken are ignored.
  void Observe(const std::vector<PredictedObstacle>& measured);
  /// `measured` with turn_in and leg of each mover set from the turning
  /// points seen on its line: the nearest ahead of it, and behind it.
  std::vector<PredictedObstacle> Foresee(const std::vector<PredictedObstacle>& measured) const;
  /// The turning points learnt of obstacle `index` (empty if none).
  std::vector<Vec2> TurningPoints(std::size_t index) const;

 private:
  struct Track {
    PredictedObstacle last;
    bool seen = false;
    std::vector<Vec2> turns;
  };
  void Learn(Track& track, const PredictedObstacle& now) const;

  Options options_;
  std::vector<Track> tracks_;
};

}  // namespace coopmmr::nmpc
