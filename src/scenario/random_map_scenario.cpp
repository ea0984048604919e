#include "coopmmr/scenario/random_map_scenario.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numbers>
#include <opencv2/imgproc.hpp>

#include "coopmmr/scenario/import_map.hpp"
#include "coopmmr/scenario/load.hpp"
#include "random_team.hpp"

namespace coopmmr::scenario {

namespace {

using geometry::Vec2;
constexpr double kPi = std::numbers::pi;

// How far each point of the map is from the nearest blocked cell or the
// map's edge (m), from OpenCV's exact Euclidean distance transform; one cell
// less than the transform's centre-to-centre distance, so that it holds for
// every point of the cell.
class Clearance {
 public:
  Clearance(const OccupancyMap& map, bool unknown_is_free) : map_(map) {
    const geometry::CellGrid blocked = map.Blocked(unknown_is_free);
    cv::Mat free(map.rows + 2, map.cols + 2, CV_8U, cv::Scalar(0));  // a blocked frame: the edge is a wall
    for (int r = 0; r < map.rows; ++r)
      for (int c = 0; c < map.cols; ++c) free.at<std::uint8_t>(r + 1, c + 1) = blocked.Blocked(c, r) ? 0 : 1;
    cv::distanceTransform(free, distance_, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  }

  double At(const Vec2& p) const {
    const Vec2 q = (p - map_.origin) / map_.resolution;
    if (!(q.x() >= 0.0 && q.y() >= 0.0 && q.x() < map_.cols && q.y() < map_.rows)) return -1.0;
    const float cells = distance_.at<float>(static_cast<int>(q.y()) + 1, static_cast<int>(q.x()) + 1);
    return (static_cast<double>(cells) - 1.0) * map_.resolution;
  }

  // The least clearance along the segment a-b, sampled every half cell.
  double Along(const Vec2& a, const Vec2& b) const {
    const int n = 1 + static_cast<int>((b - a).norm() / (0.5 * map_.resolution));
    double least = At(a);
    for (int k = 1; k <= n; ++k) least = std::min(least, At(a + (b - a) * (static_cast<double>(k) / n)));
    return least;
  }

  Vec2 RandomPoint(Rng& rng) const {
    const geometry::Box box = map_.Extent();
    return {rng.Uniform(box.min_corner().x(), box.max_corner().x()), rng.Uniform(box.min_corner().y(), box.max_corner().y())};
  }

 private:
  const OccupancyMap& map_;
  cv::Mat distance_;
};

// A start and a goal `clearance` from everything, between min and max trip
// apart; false when 20000 draws found none.
bool DrawEnds(Rng& rng, const Clearance& room, double clearance, const RandomMapScenarioOptions& o, Vec2& start, Vec2& goal) {
  for (int attempt = 0; attempt < 20000; ++attempt) {
    start = room.RandomPoint(rng);
    if (room.At(start) < clearance) continue;
    const double angle = rng.Uniform(-kPi, kPi), trip = rng.Uniform(o.min_trip, o.max_trip);
    goal = start + trip * Vec2(std::cos(angle), std::sin(angle));
    if (room.At(goal) >= clearance) return true;
  }
  return false;
}

// Walks from p along d in steps of 5 cm while the disc keeps `room` free,
// at most `reach` far.
Vec2 Extend(const Clearance& room, const Vec2& p, const Vec2& d, double needed, double reach) {
  Vec2 end = p;
  for (double s = 0.05; s <= reach; s += 0.05) {
    const Vec2 next = p + s * d;
    if (room.Along(end, next) < needed) break;
    end = next;
  }
  return end;
}

// A patrol goes back and forth between a and b from `phase` s into its
// first leg; a crossing waits at a for `phase` s, goes to b once and stays.
std::vector<Waypoint> Motion(const Vec2& a, const Vec2& b, double speed, double phase, bool patrol, double until) {
  const double leg = (b - a).norm() / speed;
  if (!patrol) return {{0.0, a}, {phase, a}, {phase + leg, b}};
  std::vector<Waypoint> w{{0.0, a + (b - a) * (phase / leg)}};
  bool forward = true;
  for (double clock = leg - phase; clock < until + leg; clock += leg, forward = !forward) w.push_back({clock, forward ? b : a});
  return w;
}

// A mover on a segment through a point of the start-goal line, drawn again
// until it has room along the segment (2 m at least) and keeps clear of the
// start at first; false when 200 draws found none.
bool DrawMover(Rng& rng, const Clearance& room, const Vec2& start, const Vec2& goal, double start_clearance,
               double max_time, const RandomMapScenarioOptions& o, DynamicObstacle& mover) {
  for (int attempt = 0; attempt < 200; ++attempt) {
    mover.radius = rng.Uniform(0.15, 0.3);
    const double speed = rng.Uniform(0.08, 0.25), along = rng.Uniform(0.25, 0.75), angle = rng.Uniform(-kPi, kPi);
    const bool patrol = rng.Uniform(0, 1) < o.patrol_fraction;
    const Vec2 centre = start + along * (goal - start), d(std::cos(angle), std::sin(angle));
    const double needed = mover.radius + 0.05;
    if (room.At(centre) < needed) continue;
    const Vec2 a = Extend(room, centre, -d, needed, rng.Uniform(1.5, 4.0));
    const Vec2 b = Extend(room, centre, d, needed, rng.Uniform(1.5, 4.0));
    if ((b - a).norm() < 2.0) continue;
    const double phase = patrol ? rng.Uniform(0.0, (b - a).norm() / speed) : rng.Uniform(0.0, 15.0);
    // One that stays where it ends must not stay on the goal or the start
    // (campaign seed 500095: a mover parked 0.37 m from the goal).
    const double stay_clear = start_clearance + mover.radius;
    if (!patrol && ((b - goal).norm() < stay_clear || (b - start).norm() < stay_clear)) continue;
    mover.waypoints = Motion(a, b, speed, phase, patrol, max_time);
    if (ClearOfStartAtFirst(mover, start, start_clearance)) return true;
  }
  return false;
}

}  // namespace

std::string RandomMapScenarioYaml(std::uint64_t seed, const OccupancyMap& map, const RandomMapScenarioOptions& o) {
  Rng rng(seed * 0x9E3779B97F4A7C15ULL + 7);
  const RandomTeam team = DrawTeam(rng, o.min_robots, o.max_robots, o.holonomic_fraction);
  const Clearance room(map, o.unknown_is_free);
  const double clearance = team.FormationReach() + 0.15;
  Vec2 start, goal;
  if (!DrawEnds(rng, room, clearance, o, start, goal))
    throw ScenarioError(map.yaml_path, "", 0,
                        fmt::format("no start and goal {}-{} m apart with {:.2f} m of room about each", o.min_trip,
                                    o.max_trip, clearance));
  const double start_yaw = rng.Uniform(-kPi, kPi), goal_yaw = rng.Uniform(-kPi, kPi);
  const double max_time = 60.0 + 3.0 * (goal - start).norm() / 0.15;
  const geometry::Box box = map.Extent();
  std::string y = fmt::format("name: random_map_{}\nworkspace: [[{}, {}], [{}, {}]]\nstatic_obstacles: []\n", seed,
                              box.min_corner().x(), box.min_corner().y(), box.max_corner().x(), box.max_corner().y());
  const int wanted = rng.Int(0, std::max(0, o.max_dynamic_obstacles));
  std::string movers;
  int drawn = 0;
  for (int i = 0; i < wanted; ++i) {
    DynamicObstacle mover;
    if (DrawMover(rng, room, start, goal, clearance + 0.1, max_time, o, mover)) movers += MoverYaml(mover, drawn++);
  }
  y += drawn == 0 ? "dynamic_obstacles: []\n" : "dynamic_obstacles:\n" + movers;
  y += TeamYaml(team, start, start_yaw, goal, goal_yaw, rng.Uniform(0, 2 * kPi), max_time);
  ImportMapOptions import;
  import.start = start;
  import.goal = goal;
  import.unknown_is_free = o.unknown_is_free;
  const std::string source = fmt::format("RandomMapScenarioYaml(seed {})", seed);
  return fmt::format("# Generated by {} on {}.\n", source, map.yaml_path) + ImportMap(map, y, source, import).yaml;
}

}  // namespace coopmmr::scenario
