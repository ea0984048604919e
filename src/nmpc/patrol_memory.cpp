#include "coopmmr/nmpc/patrol_memory.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "coopmmr/geometry/types.hpp"

namespace coopmmr::nmpc {

namespace {

using geometry::Cross;

// At most this many turning points kept per obstacle: a patrol has two, one
// that changes lines a few (the oldest are dropped first).
constexpr std::size_t kTurnsKept = 4;

}  // namespace

bool PatrolMemory::Options::IsValid(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error) *error = m;
    return false;
  };
  if (!(line_tolerance > 0)) return fail("line_tolerance must be > 0");
  if (!(speed_tolerance >= 0)) return fail("speed_tolerance must be >= 0");
  if (!(longest_gap > 0)) return fail("longest_gap must be > 0");
  if (!(parked_speed >= 0)) return fail("parked_speed must be >= 0");
  return true;
}

PatrolMemory::PatrolMemory(const Options& options) : options_(options) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument("PatrolMemory: " + error);
}

void PatrolMemory::Learn(Track& track, const PredictedObstacle& now) const {
  const PredictedObstacle& before = track.last;
  const double s1 = before.velocity.norm(), s2 = now.velocity.norm();
  if (s1 <= options_.parked_speed || s2 <= options_.parked_speed) return;
  if (now.time - before.time > options_.longest_gap) return;
  if (std::abs(s1 - s2) > options_.speed_tolerance * std::max(s1, s2)) return;
  const Vec2 u = before.velocity / s1;
  if (now.velocity.dot(u) > -(1 - 1e-3) * s2) return;  // not back along its line
  const Vec2 off = now.position - before.position;
  if (std::abs(Cross(off, u)) > options_.line_tolerance) return;
  const double along = off.dot(u), covered = 0.5 * (s1 + s2) * (now.time - before.time);
  const double e = 0.5 * (along + covered);
  // Both legs must be walked forwards: out to e, then back to `along`.
  if (e < -options_.line_tolerance || e < along - options_.line_tolerance) return;
  const Vec2 turn = before.position + u * e;
  for (Vec2& known : track.turns)
    if ((known - turn).norm() <= options_.line_tolerance) {
      known = turn;  // the newest estimate
      return;
    }
  if (track.turns.size() == kTurnsKept) track.turns.erase(track.turns.begin());
  track.turns.push_back(turn);
}

void PatrolMemory::Observe(const std::vector<PredictedObstacle>& measured) {
  if (tracks_.size() < measured.size()) tracks_.resize(measured.size());
  for (std::size_t i = 0; i < measured.size(); ++i) {
    Track& track = tracks_[i];
    if (track.seen && !(measured[i].time > track.last.time)) continue;
    if (track.seen) Learn(track, measured[i]);
    track.last = measured[i];
    track.seen = true;
  }
}

std::vector<PredictedObstacle> PatrolMemory::Foresee(const std::vector<PredictedObstacle>& measured) const {
  std::vector<PredictedObstacle> foreseen = measured;
  for (std::size_t i = 0; i < foreseen.size() && i < tracks_.size(); ++i) {
    PredictedObstacle& o = foreseen[i];
    const double speed = o.velocity.norm();
    if (speed <= options_.parked_speed) continue;
    const Vec2 u = o.velocity / speed;
    double ahead = std::numeric_limits<double>::infinity(), behind = ahead;
    for (const Vec2& turn : tracks_[i].turns) {
      const Vec2 off = turn - o.position;
      if (std::abs(Cross(off, u)) > options_.line_tolerance) continue;
      const double along = off.dot(u);
      if (along > 0) ahead = std::min(ahead, along);
      else behind = std::min(behind, -along);
    }
    if (!std::isfinite(ahead)) continue;  // going where it was not seen to turn: on
    o.turn_in = ahead / speed;
    o.leg = (ahead + behind) / speed;
  }
  return foreseen;
}

std::vector<Vec2> PatrolMemory::TurningPoints(std::size_t index) const {
  return index < tracks_.size() ? tracks_[index].turns : std::vector<Vec2>{};
}

}  // namespace coopmmr::nmpc
