#include "support/plan_checks.hpp"

#include <fmt/format.h>

#include "coopmmr/geometry/polygon.hpp"

namespace coopmmr::testing {

namespace bg = boost::geometry;
using geometry::Polygon;
using geometry::Vec2;

std::string PlanCheck::Summary() const {
  std::string s;
  for (std::size_t i = 0; i < failures.size() && i < 8; ++i) s += failures[i] + "\n";
  if (failures.size() > 8) s += fmt::format("... and {} more\n", failures.size() - 8);
  return s;
}

namespace {

double WallDistance(const Vec2& p, const geometry::Box& ws) {
  return std::min({p.x() - ws.min_corner().x(), ws.max_corner().x() - p.x(), p.y() - ws.min_corner().y(),
                   ws.max_corner().y() - p.y()});
}

bool Convex(const geometry::VertexList& v, double tol) {
  const std::size_t n = v.size();
  for (std::size_t i = 0; i < n; ++i)
    if (geometry::Orient(v[i], v[(i + 1) % n], v[(i + 2) % n]) < -tol) return false;
  return n >= 3 && geometry::SignedArea(v) > 0;
}

// Points well inside an obstacle (an 8 x 8 grid over its box, kept when
// Boost puts them inside and more than 1e-6 m from its boundary): none may
// be strictly inside a free region. Independent of the exact overlap area,
// which the planner itself also computes.
std::vector<Vec2> InteriorSamples(const geometry::VertexList& obstacle) {
  const Polygon poly = geometry::ToPolygon(obstacle);
  geometry::Box box;
  bg::envelope(poly, box);
  const bg::model::linestring<Vec2> boundary(poly.outer().begin(), poly.outer().end());
  std::vector<Vec2> out;
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j) {
      const Vec2 x = box.min_corner() + Vec2((i + 0.5) / 8, (j + 0.5) / 8).cwiseProduct(box.max_corner() - box.min_corner());
      if (bg::within(x, poly) && bg::distance(x, boundary) > 1e-6) out.push_back(x);
    }
  return out;
}

}  // namespace

PlanCheck CheckPlan(const global::GlobalProblem& p, const global::GlobalPlan& plan, double tol) {
  PlanCheck c;
  auto fail = [&c](std::string m) { c.failures.push_back(std::move(m)); };
  std::vector<Polygon> obstacles;
  for (const auto& o : p.obstacles) obstacles.push_back(geometry::ToPolygon(o));
  const auto& path = plan.path;
  if (path.size() < 2) {
    fail("path has fewer than 2 points");
    return c;
  }
  if ((path.front() - p.start).norm() > 1e-12 || (path.back() - p.goal).norm() > 1e-12)
    fail("path does not run from start to goal");
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const geometry::Segment seg(path[i], path[i + 1]);
    for (std::size_t k = 0; k < obstacles.size(); ++k) {
      const double d = bg::distance(seg, obstacles[k]);
      if (d < p.formation_radius - tol)
        fail(fmt::format("path segment {} is {:.9f} m from obstacle {}, below r_f = {}", i, d, k, p.formation_radius));
    }
    if (WallDistance(path[i], p.workspace) < p.formation_radius - tol)
      fail(fmt::format("path vertex {} is closer than r_f to the border", i));
  }
  if (plan.regions.size() != path.size() - 1) {
    fail(fmt::format("{} regions for {} segments", plan.regions.size(), path.size() - 1));
    return c;
  }
  std::vector<std::vector<Vec2>> inside;
  for (const auto& o : p.obstacles) inside.push_back(InteriorSamples(o));
  for (std::size_t i = 0; i < plan.regions.size(); ++i) {
    const auto& hp = plan.regions[i].polygon;
    const auto& v = hp.vertices();
    if (!Convex(v, 1e-12)) fail(fmt::format("region {} is not convex and counter-clockwise", i));
    for (const Vec2& x : v)
      if (hp.MaxViolation(x) > tol) fail(fmt::format("region {}: a vertex violates its own A x <= b", i));
    for (const Vec2& x : {path[i], path[i + 1]})
      if (hp.MaxViolation(x) > tol)
        fail(fmt::format("region {} misses its segment's end ({}, {}) by {:.3g} m", i, x.x(), x.y(),
                         hp.MaxViolation(x)));
    const Polygon poly = geometry::ToPolygon(v);
    for (const Vec2& x : v)
      if (WallDistance(x, p.workspace) < -tol)
        fail(fmt::format("region {} leaves the workspace: vertex ({}, {}) is {:.3g} m outside", i, x.x(), x.y(),
                         -WallDistance(x, p.workspace)));
    for (std::size_t k = 0; k < obstacles.size(); ++k) {
      const double area = hp.OverlapArea(p.obstacles[k]);
      if (area > tol) fail(fmt::format("region {} overlaps obstacle {} by {:.3g} m^2", i, k, area));
      for (const Vec2& x : inside[k])
        if (hp.MaxViolation(x) < -1e-9)
          fail(fmt::format("region {} holds ({}, {}), inside obstacle {}", i, x.x(), x.y(), k));
    }
    if (i + 1 < plan.regions.size()) {
      const auto& next = plan.regions[i + 1].polygon;
      const bool share = hp.MaxViolation(path[i + 1]) <= tol && next.MaxViolation(path[i + 1]) <= tol;
      if (!share) fail(fmt::format("regions {} and {} do not share path vertex {}", i, i + 1, i + 1));
      if (p.formation_radius > 1e-6 && hp.OverlapArea(next.vertices()) <= 0)
        fail(fmt::format("regions {} and {} overlap with zero area", i, i + 1));
    }
  }
  // The reference: each piece's control triangle (which holds the piece)
  // inside one region, and every sample inside some region.
  for (std::size_t k = 0; k < plan.reference.pieces.size(); ++k) {
    const auto& q = plan.reference.pieces[k];
    bool held = false;
    for (const auto& r : plan.regions)
      held = held || (r.polygon.MaxViolation(q.p0) <= tol && r.polygon.MaxViolation(q.p1) <= tol &&
                      r.polygon.MaxViolation(q.p2) <= tol);
    if (!held) fail(fmt::format("reference piece {} is not inside any one region", k));
  }
  for (std::size_t k = 0; k < plan.reference.samples.size(); ++k) {
    const Vec2& x = plan.reference.samples[k];
    bool in_some_region = false;
    for (const auto& r : plan.regions) in_some_region = in_some_region || r.polygon.MaxViolation(x) <= tol;
    if (!in_some_region) fail(fmt::format("reference sample {} ({}, {}) is outside every region", k, x.x(), x.y()));
  }
  return c;
}

}  // namespace coopmmr::testing
