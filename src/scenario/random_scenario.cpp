#include "coopmmr/scenario/random_scenario.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numbers>
#include <vector>

#include "coopmmr/scenario/random_map.hpp"
#include "coopmmr/scenario/scenario.hpp"
#include "rng.hpp"

namespace coopmmr::scenario {

namespace {

using geometry::Vec2;
using geometry::VertexList;
constexpr double kPi = std::numbers::pi;

std::string Points(const VertexList& v) {
  std::string out = "[";
  for (std::size_t i = 0; i < v.size(); ++i) out += fmt::format("{}[{:.4f}, {:.4f}]", i ? ", " : "", v[i].x(), v[i].y());
  return out + "]";
}

// Object footprints centred on the origin, counter-clockwise, convex.
VertexList ObjectShape(Rng& rng, int robots) {
  const int kind = robots == 2 ? rng.Int(0, 2) : rng.Int(1, 3);
  if (kind == 0) {  // a bar, as in the paper's experiments
    const double half = rng.Uniform(0.3, 0.55), w = rng.Uniform(0.05, 0.1);
    return {{-half, -w}, {half, -w}, {half, w}, {-half, w}};
  }
  if (kind == 1) {  // a plate
    const double a = rng.Uniform(0.2, 0.4), b = rng.Uniform(0.2, 0.4);
    return {{-a, -b}, {a, -b}, {a, b}, {-a, b}};
  }
  const int sides = kind == 2 ? 3 : 6;  // a triangle or a hexagon
  const double r = rng.Uniform(0.3, 0.45);
  VertexList v;
  for (int i = 0; i < sides; ++i) v.emplace_back(r * std::cos(2 * kPi * i / sides), r * std::sin(2 * kPi * i / sides));
  return v;
}

// Where the ray from the origin at `angle` leaves a convex polygon about it.
Vec2 Boundary(const VertexList& poly, double angle) {
  const Vec2 d(std::cos(angle), std::sin(angle));
  double best = 0.0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2 a = poly[i], e = poly[(i + 1) % poly.size()] - a;
    const double den = d.x() * e.y() - d.y() * e.x();
    if (std::abs(den) < 1e-12) continue;
    const double t = (a.x() * e.y() - a.y() * e.x()) / den;    // along the ray
    const double s = (a.x() * d.y() - a.y() * d.x()) / den;    // along the edge
    if (t > 0 && s >= -1e-12 && s <= 1 + 1e-12) best = std::max(best, t);
  }
  return best * d;
}

double Radius(const VertexList& poly) {
  double r = 0.0;
  for (const Vec2& p : poly) r = std::max(r, p.norm());
  return r;
}

// How long a mover keeps clear of the start at first: the first plan is made
// from rest and the first T_e executed meanwhile (s).
constexpr double kMoverClearAtStart = 5.0;

// A sweep along x between y0 and y1 at `speed`, `phase` s into its current
// leg (going up or down at t = 0), until a leg past `until`.
std::vector<Waypoint> Sweep(double x, double y0, double y1, double speed, double phase, bool up, double until) {
  const double leg = (y1 - y0) / speed;
  std::vector<Waypoint> w{{0.0, Vec2(x, up ? y0 + phase * speed : y1 - phase * speed)}};
  for (double clock = leg - phase; clock < until + leg; clock += leg, up = !up) w.push_back({clock, Vec2(x, up ? y1 : y0)});
  return w;
}

// A disc crossing the room's middle band up and down at constant speed,
// its phase drawn again until it stays `clearance` + its radius away from
// `start` over the first kMoverClearAtStart seconds (a mover on the team
// at t = 0 leaves no plan anything to do).
std::string MoverYaml(Rng& rng, int index, double side, double max_time, const Vec2& start, double clearance) {
  const double x = rng.Uniform(0.35, 0.65) * side, radius = rng.Uniform(0.15, 0.3);
  const double y0 = 0.1 * side, y1 = 0.9 * side, speed = rng.Uniform(0.08, 0.25);
  const double leg = (y1 - y0) / speed;
  DynamicObstacle mover{"", radius, {}};
  auto clear_at_start = [&] {
    for (double t = 0.0; t <= kMoverClearAtStart; t += 0.1)
      if ((mover.PositionAt(t) - start).norm() < clearance + radius) return false;
    return true;
  };
  for (int attempt = 0; attempt < 100; ++attempt) {
    const double phase = rng.Uniform(0.0, leg);  // how long it has been on its current leg
    const bool up = rng.Uniform(0, 1) < 0.5;
    mover.waypoints = Sweep(x, y0, y1, speed, phase, up, max_time);
    if (clear_at_start()) break;
  }
  std::string w = fmt::format("[[0.0, {:.4f}, {:.4f}]", x, mover.waypoints.front().p.y());
  for (std::size_t k = 1; k < mover.waypoints.size(); ++k)
    w += fmt::format(", [{:.4f}, {:.4f}, {:.4f}]", mover.waypoints[k].t, x, mover.waypoints[k].p.y());
  return fmt::format("  - name: mover{}\n    radius: {:.4f}\n    waypoints: {}]\n", index + 1, radius, w);
}

constexpr const char* kArm = R"(  arm:
    mount: [0.08, 0.0, 0.12]
    dh:
      - [0.070, 0.000, 1.5707963267948966, 0.0]
      - [0.000, 0.100, 0.0, 0.0]
      - [0.000, 0.125, 0.0, 0.0]
      - [0.000, 0.000, 1.5707963267948966, 1.5707963267948966]
      - [0.120, 0.000, 0.0, 0.0]
    joint_limits: [[-2.6, 2.6], [-1.4, 1.4], [-2.2, 2.2], [-2.0, 2.0], [-2.6, 2.6]]
  collision: {base_radius: 0.18, arm_radius: 0.10}
)";

}  // namespace

std::string RandomScenarioYaml(std::uint64_t seed, const RandomScenarioOptions& o) {
  Rng rng(seed * 0x9E3779B97F4A7C15ULL + 1);
  const int robots = rng.Int(o.min_robots, std::max(o.min_robots, o.max_robots));
  const VertexList object = ObjectShape(rng, robots);
  const bool holonomic = rng.Uniform(0, 1) < o.holonomic_fraction;
  // The formation reaches about arm + base beyond the object.
  const double formation = Radius(object) + 0.55;
  RandomMapOptions map_options;
  map_options.num_obstacles = rng.Int(o.min_obstacles, std::max(o.min_obstacles, o.max_obstacles));
  map_options.workspace_size = o.workspace_size;
  map_options.start_clearance = formation + 0.15;
  map_options.obstacle_size = rng.Uniform(0.6, 1.2);
  // Another map of the same seed until the start and goal are clear.
  RandomMap map = GenerateRandomMap(seed, map_options);
  for (std::uint64_t retry = 1; !map.start_and_goal_clear && retry < 100; ++retry)
    map = GenerateRandomMap(seed + (retry << 32), map_options);
  const double side = map.workspace.max_corner().x();
  const double v_op = 0.15, start_yaw = rng.Uniform(-kPi, kPi), goal_yaw = rng.Uniform(-kPi, kPi);
  const double max_time = 60.0 + 3.0 * (map.goal - map.start).norm() / v_op;

  std::string y = fmt::format("# Generated by RandomScenarioYaml(seed {}).\nname: random_{}\n", seed, seed);
  y += fmt::format("workspace: [[0.0, 0.0], [{:.4f}, {:.4f}]]\n", side, map.workspace.max_corner().y());
  y += map.obstacles.empty() ? "static_obstacles: []\n" : "static_obstacles:\n";
  for (const auto& poly : map.obstacles) y += "  - " + Points(poly) + "\n";
  const int dynamic = rng.Int(0, std::max(0, o.max_dynamic_obstacles));
  y += dynamic == 0 ? "dynamic_obstacles: []\n" : "dynamic_obstacles:\n";
  // d_safe_dyn (below) and the start's own margin.
  for (int i = 0; i < dynamic; ++i) y += MoverYaml(rng, i, side, max_time, map.start, map_options.start_clearance + 0.1);
  y += fmt::format("object:\n  footprint: {}\n  start: [{:.4f}, {:.4f}, 0.20, {:.4f}]\n  goal: [{:.4f}, {:.4f}, 0.20, {:.4f}]\n",
                   Points(object), map.start.x(), map.start.y(), start_yaw, map.goal.x(), map.goal.y(), goal_yaw);
  y += fmt::format("robot:\n  base: {{model: {}, length: 0.28, width: 0.22}}\n", holonomic ? "holonomic" : "differential_drive");
  y += kArm;
  y += fmt::format("  limits: {{v: [{}], omega: [-0.8, 0.8], joint_velocity: [-0.6, 0.6]}}\n",
                   holonomic ? "-0.2, 0.2" : "-0.3, 0.3");
  y += "robots:\n";
  const double offset = rng.Uniform(0, 2 * kPi);
  for (int k = 0; k < robots; ++k) {
    const double angle = offset + 2 * kPi * k / robots;
    const Vec2 g = Boundary(object, angle);
    y += fmt::format("  - grasp: {{position: [{:.4f}, {:.4f}, 0.0], yaw: {:.6f}}}\n", g.x(), g.y(), std::remainder(angle + kPi, 2 * kPi));
  }
  y += fmt::format(R"(planner:
  v_op: {}
  horizon: 6.0
  execute: 2.0
  dt: 0.25
  d_safe: 0.05
  d_safe_dyn: 0.10
  goal_tolerance: 0.05
  max_time: {:.1f}
  weights:
    control: [{}2.5, 2.5, 2.5, 5.0, 2.5]
    tracking: [0.01, 0.01]
    terminal: 1.0e5
)",
                   v_op, max_time, holonomic ? "0.05, 0.05, 0.25, " : "0.05, 0.25, ");
  return y;
}

}  // namespace coopmmr::scenario
