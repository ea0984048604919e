#include "coopmmr/scenario/random_map.hpp"

#include "rng.hpp"

#include <cmath>
#include <numbers>
#include <random>

#include "coopmmr/geometry/polygon.hpp"

namespace coopmmr::scenario {

using geometry::Vec2;
using geometry::VertexList;

namespace {

VertexList Place(const std::vector<Vec2>& local, const Vec2& c, double angle, bool flip) {
  const double co = std::cos(angle), si = std::sin(angle);
  VertexList out;
  for (const Vec2& p : local) out.emplace_back(c.x() + co * p.x() - si * p.y(), c.y() + si * p.x() + co * p.y());
  if (flip) std::reverse(out.begin(), out.end());  // either orientation is valid input
  return out;
}

std::vector<Vec2> ConvexShape(Rng& rng, double size) {
  const int n = rng.Int(3, 8);
  std::vector<Vec2> v;
  const double r = 0.5 * size * rng.Uniform(0.5, 1.0);
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * (i + rng.Uniform(-0.3, 0.3)) / n;
    v.emplace_back(r * std::cos(a), r * std::sin(a) * rng.Uniform(0.5, 1.0));
  }
  return v;
}

std::vector<Vec2> ConcaveShape(Rng& rng, double size) {
  const double s = size * rng.Uniform(0.6, 1.2), t = s * rng.Uniform(0.2, 0.4);
  switch (rng.Int(0, 2)) {
    case 0:  // L
      return {{0, 0}, {s, 0}, {s, t}, {t, t}, {t, s}, {0, s}};
    case 1:  // U
      return {{0, 0}, {s, 0}, {s, s}, {s - t, s}, {s - t, t}, {t, t}, {t, s}, {0, s}};
    default: {  // star
      const int k = rng.Int(4, 7);
      std::vector<Vec2> v;
      for (int i = 0; i < 2 * k; ++i) {
        const double a = std::numbers::pi * i / k;
        const double r = (i % 2 ? 0.2 : 0.5) * s;
        v.emplace_back(r * std::cos(a), r * std::sin(a));
      }
      return v;
    }
  }
}

bool Clear(const Vec2& p, const RandomMap& m, double clearance) {
  namespace bg = boost::geometry;
  const Vec2 lo = m.workspace.min_corner(), hi = m.workspace.max_corner();
  if (p.x() - lo.x() < clearance || hi.x() - p.x() < clearance || p.y() - lo.y() < clearance ||
      hi.y() - p.y() < clearance)
    return false;
  for (const VertexList& o : m.obstacles) {
    const geometry::Polygon poly = geometry::ToPolygon(o);
    if (bg::covered_by(p, poly) || bg::distance(p, poly) < std::max(clearance, 1e-6)) return false;
  }
  return true;
}

Vec2 FreePoint(Rng& rng, const RandomMap& m, double clearance, const Vec2& lo, const Vec2& hi) {
  Vec2 best = 0.5 * (lo + hi);
  for (int attempt = 0; attempt < 2000; ++attempt) {
    const Vec2 p(rng.Uniform(lo.x(), hi.x()), rng.Uniform(lo.y(), hi.y()));
    if (Clear(p, m, clearance)) return p;
    best = p;
  }
  return best;
}

}  // namespace

RandomMap GenerateRandomMap(std::uint64_t seed, const RandomMapOptions& o) {
  Rng rng(seed);
  RandomMap m;
  const double side = o.workspace_size > 0 ? o.workspace_size : 10.0 * std::sqrt(std::max(1, o.num_obstacles) / 10.0);
  m.workspace = geometry::Box(Vec2(0, 0), Vec2(side, side));
  for (int i = 0; i < o.num_obstacles; ++i) {
    const bool concave = rng.Uniform(0, 1) < o.concave_fraction;
    const std::vector<Vec2> local = concave ? ConcaveShape(rng, o.obstacle_size) : ConvexShape(rng, o.obstacle_size);
    const Vec2 c(rng.Uniform(0, side), rng.Uniform(0, side));
    VertexList v = Place(local, c, rng.Uniform(0, 2 * std::numbers::pi), rng.Uniform(0, 1) < 0.5);
    if (geometry::IsSimplePolygon(v)) m.obstacles.push_back(std::move(v));
  }
  // Start in the left fifth, goal in the right fifth, so paths cross the map
  // (bands widened to hold the clearance in a small room).
  const double c = o.start_clearance, band = std::max(0.2 * side, c + 1e-3);
  m.start = FreePoint(rng, m, c, Vec2(0, 0), Vec2(band, side));
  m.goal = FreePoint(rng, m, c, Vec2(side - band, 0), Vec2(side, side));
  m.start_and_goal_clear = Clear(m.start, m, c) && Clear(m.goal, m, c);
  return m;
}

}  // namespace coopmmr::scenario
