#include "coopmmr/geometry/polygon.hpp"

#include <cmath>
#include <fmt/format.h>

namespace coopmmr::geometry {

double SignedArea(const VertexList& v) {
  double twice = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) twice += Cross(v[i], v[(i + 1) % v.size()]);
  return 0.5 * twice;
}

Polygon ToPolygon(const VertexList& vertices) {
  Polygon poly;
  for (const Vec2& p : vertices) poly.outer().push_back(p);
  bg::correct(poly);  // closes the ring and makes it counter-clockwise
  return poly;
}

Polygon ToPolygon(const Box& box) {
  const Vec2& lo = box.min_corner();
  const Vec2& hi = box.max_corner();
  return ToPolygon(VertexList{lo, {hi.x(), lo.y()}, hi, {lo.x(), hi.y()}});
}

VertexList OpenVertices(const Ring& ring) {
  VertexList out(ring.begin(), ring.end());
  if (out.size() > 1 && out.front() == out.back()) out.pop_back();
  return out;
}

namespace {

bool SegmentsTouch(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  return bg::intersects(Segment(a, b), Segment(c, d));
}

}  // namespace

bool IsSimplePolygon(const VertexList& v, std::string* why) {
  auto fail = [why](std::string message) {
    if (why) *why = std::move(message);
    return false;
  };
  const std::size_t n = v.size();
  if (n < 3) return fail(fmt::format("a polygon needs at least 3 vertices, this one has {}", n));
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      if ((v[i] - v[j]).norm() < 1e-12) return fail(fmt::format("vertices {} and {} coincide", i, j));
  // Non-adjacent edges must not touch at all (that would pinch or cross).
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // adjacent across the closing edge
      if (SegmentsTouch(v[i], v[(i + 1) % n], v[j], v[(j + 1) % n]))
        return fail(fmt::format("edges {}-{} and {}-{} intersect (self-intersecting polygon)", i,
                                (i + 1) % n, j, (j + 1) % n));
    }
  }
  // Adjacent edges folding back onto each other overlap along a stretch.
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& p = v[(i + n - 1) % n];
    const Vec2& c = v[i];
    const Vec2& q = v[(i + 1) % n];
    const Vec2 e1 = c - p, e2 = q - c;
    if (std::abs(Cross(e1, e2)) <= 1e-12 * e1.norm() * e2.norm() && e1.dot(e2) < 0)
      return fail(fmt::format("the boundary doubles back on itself at vertex {}", i));
  }
  if (std::abs(SignedArea(v)) < 1e-12) return fail("the polygon has zero area");
  return true;
}

namespace {

void AppendReflex(const Ring& ring, double tolerance, std::vector<Corner>& out) {
  const VertexList v = OpenVertices(ring);
  const std::size_t n = v.size();
  if (n < 3) return;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& prev = v[(i + n - 1) % n];
    const Vec2& next = v[(i + 1) % n];
    const Vec2 e1 = v[i] - prev, e2 = next - v[i];
    const double scale = e1.norm() * e2.norm();
    if (scale > 0.0 && Cross(e1, e2) < -tolerance * scale) out.push_back({v[i], prev, next});
  }
}

}  // namespace

std::vector<Corner> ReflexCorners(const Polygon& polygon, double tolerance) {
  std::vector<Corner> out;
  AppendReflex(polygon.outer(), tolerance, out);
  for (const Ring& hole : polygon.inners()) AppendReflex(hole, tolerance, out);
  return out;
}

std::vector<Corner> ReflexCorners(const MultiPolygon& region, double tolerance) {
  std::vector<Corner> out;
  for (const Polygon& poly : region) {
    std::vector<Corner> part = ReflexCorners(poly, tolerance);
    out.insert(out.end(), part.begin(), part.end());
  }
  return out;
}

void RemoveCollinear(Ring& ring, double tolerance) {
  VertexList v = OpenVertices(ring);
  // Each pass walks the ring once, keeping vertices in `kept` and reading
  // the rest from v[j..]: a vertex is judged against the last kept one and
  // the next unread one (around the ring at either end), the same decisions
  // as erasing in place, without the quadratic shifting of a long ring.
  bool changed = true;
  while (changed && v.size() > 3) {
    changed = false;
    VertexList kept;
    kept.reserve(v.size());
    const std::size_t n = v.size();
    std::size_t j = 0;
    for (; j < n && kept.size() + (n - j) > 3; ++j) {
      const Vec2& p = kept.empty() ? v[n - 1] : kept.back();
      const Vec2& q = j + 1 < n ? v[j + 1] : kept.front();
      const bool duplicate = (v[j] - p).norm() <= tolerance;
      const double chord = (q - p).norm();
      // On the line through its neighbours: going straight on, or doubling
      // back (a spike); either way the triangle it spans has no area.
      const bool straight = chord > 0.0 && std::abs(Orient(p, q, v[j])) <= tolerance * chord;
      if (duplicate || straight) changed = true;
      else kept.push_back(v[j]);
    }
    kept.insert(kept.end(), v.begin() + static_cast<std::ptrdiff_t>(j), v.end());
    v = std::move(kept);
  }
  ring.assign(v.begin(), v.end());
  if (!v.empty()) ring.push_back(v.front());
}

VertexList ClipToHalfPlane(const VertexList& polygon, const Vec2& n, double c) {
  VertexList out;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Vec2& a = polygon[i];
    const Vec2& b = polygon[(i + 1) % polygon.size()];
    const double fa = n.dot(a) - c, fb = n.dot(b) - c;
    if (fa <= 0) out.push_back(a);
    if ((fa < 0 && fb > 0) || (fa > 0 && fb < 0)) out.push_back(a + fa / (fa - fb) * (b - a));
  }
  return out;
}

double DistanceToSegment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

}  // namespace coopmmr::geometry
