#include "random_team.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numbers>

namespace coopmmr::scenario {

namespace {

using geometry::Vec2;
using geometry::VertexList;
constexpr double kPi = std::numbers::pi;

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

std::string PointsYaml(const VertexList& v) {
  std::string out = "[";
  for (std::size_t i = 0; i < v.size(); ++i) out += fmt::format("{}[{:.4f}, {:.4f}]", i ? ", " : "", v[i].x(), v[i].y());
  return out + "]";
}

double RandomTeam::FormationReach() const {
  double r = 0.0;
  for (const Vec2& p : object) r = std::max(r, p.norm());
  return r + 0.55;
}

RandomTeam DrawTeam(Rng& rng, int min_robots, int max_robots, double holonomic_fraction) {
  RandomTeam team;
  team.robots = rng.Int(min_robots, std::max(min_robots, max_robots));
  team.object = ObjectShape(rng, team.robots);
  team.holonomic = rng.Uniform(0, 1) < holonomic_fraction;
  return team;
}

bool ClearOfStartAtFirst(const DynamicObstacle& mover, const Vec2& start, double clearance) {
  for (double t = 0.0; t <= kMoverClearAtStart; t += 0.1)
    if ((mover.PositionAt(t) - start).norm() < clearance + mover.radius) return false;
  return true;
}

std::string MoverYaml(const DynamicObstacle& mover, int index) {
  const auto& w = mover.waypoints;
  std::string text = fmt::format("[[0.0, {:.4f}, {:.4f}]", w.front().p.x(), w.front().p.y());
  for (std::size_t k = 1; k < w.size(); ++k) text += fmt::format(", [{:.4f}, {:.4f}, {:.4f}]", w[k].t, w[k].p.x(), w[k].p.y());
  return fmt::format("  - name: mover{}\n    radius: {:.4f}\n    waypoints: {}]\n", index + 1, mover.radius, text);
}

std::string TeamYaml(const RandomTeam& team, const Vec2& start, double start_yaw, const Vec2& goal, double goal_yaw,
                     double grasp_offset, double max_time) {
  std::string y = fmt::format(
      "object:\n  footprint: {}\n  start: [{:.4f}, {:.4f}, 0.20, {:.4f}]\n  goal: [{:.4f}, {:.4f}, 0.20, {:.4f}]\n",
      PointsYaml(team.object), start.x(), start.y(), start_yaw, goal.x(), goal.y(), goal_yaw);
  y += fmt::format("robot:\n  base: {{model: {}, length: 0.28, width: 0.22}}\n",
                   team.holonomic ? "holonomic" : "differential_drive");
  y += kArm;
  y += fmt::format("  limits: {{v: [{}], omega: [-0.8, 0.8], joint_velocity: [-0.6, 0.6]}}\n",
                   team.holonomic ? "-0.2, 0.2" : "-0.3, 0.3");
  y += "robots:\n";
  for (int k = 0; k < team.robots; ++k) {
    const double angle = grasp_offset + 2 * kPi * k / team.robots;
    const Vec2 g = Boundary(team.object, angle);
    y += fmt::format("  - grasp: {{position: [{:.4f}, {:.4f}, 0.0], yaw: {:.6f}}}\n", g.x(), g.y(),
                     std::remainder(angle + kPi, 2 * kPi));
  }
  y += fmt::format(R"(planner:
  v_op: 0.15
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
                   max_time, team.holonomic ? "0.05, 0.05, 0.25, " : "0.05, 0.25, ");
  return y;
}

}  // namespace coopmmr::scenario
