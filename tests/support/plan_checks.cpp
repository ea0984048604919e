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

// Area of (polygon ∩ convex region) by clipping the polygon against each of
// the region's half-planes (Sutherland-Hodgman): exact for a convex clipper
// whatever the polygon, and independent of the planner's Boost overlays.
double OverlapArea(const geometry::VertexList& polygon, const geometry::HPolygon& region) {
  geometry::VertexList v = polygon;
  for (Eigen::Index r = 0; r < region.A().rows() && !v.empty(); ++r) {
    const Vec2 n = region.A().row(r).transpose();
    const double b = region.b()[r];
    geometry::VertexList out;
    for (std::size_t i = 0; i < v.size(); ++i) {
      const Vec2& a = v[i];
      const Vec2& c = v[(i + 1) % v.size()];
      const double fa = n.dot(a) - b, fc = n.dot(c) - b;
      if (fa <= 0) out.push_back(a);
      if ((fa < 0 && fc > 0) || (fa > 0 && fc < 0)) out.push_back(a + fa / (fa - fc) * (c - a));
    }
    v = std::move(out);
  }
  return v.size() < 3 ? 0.0 : std::abs(geometry::SignedArea(v));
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
  const Polygon ws = geometry::ToPolygon(p.workspace);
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
      if (WallDistance(x, p.workspace) < -tol) fail(fmt::format("region {} leaves the workspace", i));
    for (std::size_t k = 0; k < obstacles.size(); ++k) {
      const double area = OverlapArea(p.obstacles[k], hp);
      if (area > tol) fail(fmt::format("region {} overlaps obstacle {} by {:.3g} m^2", i, k, area));
    }
    if (i + 1 < plan.regions.size()) {
      const auto& next = plan.regions[i + 1].polygon;
      const bool share = hp.MaxViolation(path[i + 1]) <= tol && next.MaxViolation(path[i + 1]) <= tol;
      if (!share) fail(fmt::format("regions {} and {} do not share path vertex {}", i, i + 1, i + 1));
      if (p.formation_radius > 1e-6 && OverlapArea(next.vertices(), hp) <= 0)
        fail(fmt::format("regions {} and {} overlap with zero area", i, i + 1));
    }
  }
  (void)ws;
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
    bool inside = false;
    for (const auto& r : plan.regions) inside = inside || r.polygon.MaxViolation(x) <= tol;
    if (!inside) fail(fmt::format("reference sample {} ({}, {}) is outside every region", k, x.x(), x.y()));
  }
  return c;
}

}  // namespace coopmmr::testing
