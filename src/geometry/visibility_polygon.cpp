#include "coopmmr/geometry/visibility_polygon.hpp"

#include <algorithm>
#include <boost/function_output_iterator.hpp>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include "coopmmr/geometry/box_tree.hpp"
#include "coopmmr/geometry/polygon.hpp"

namespace coopmmr::geometry {
namespace {

namespace bgi = boost::geometry::index;

constexpr double kOnPoint = 1e-10;  // m: a vertex this close to o is at o

struct BoundaryEdge {
  Vec2 p, q;
};

Vec2 Direction(double angle) { return {std::cos(angle), std::sin(angle)}; }

// Directions o cannot look into because o sits on the region's boundary:
// at a ring vertex the region is the cone swept counter-clockwise from the
// next edge to the previous one; on an edge it is the left side.
class BoundaryCones {
 public:
  void AddVertex(const Vec2& to_next, const Vec2& to_prev) { vertex_cones_.push_back({to_next, to_prev}); }
  void AddEdge(const Vec2& direction) { edge_dirs_.push_back(direction); }
  bool Empty() const { return vertex_cones_.empty() && edge_dirs_.empty(); }

  bool Blocked(const Vec2& d) const {
    for (const auto& [from, to] : vertex_cones_)
      if (!InsideCcwCone(from, to, d)) return true;
    for (const Vec2& e : edge_dirs_)
      if (Cross(e, d) <= 0.0) return true;
    return false;
  }
  // The directions where being blocked may change: sweep boundaries.
  void AppendDirections(std::vector<Vec2>& out) const {
    for (const auto& [from, to] : vertex_cones_) {
      out.push_back(from);
      out.push_back(to);
    }
    for (const Vec2& e : edge_dirs_) {
      out.push_back(e);
      out.push_back(-e);
    }
  }

 private:
  static bool InsideCcwCone(const Vec2& from, const Vec2& to, const Vec2& d) {
    const double cone = std::atan2(Cross(from, to), from.dot(to));
    const double span = cone <= 0.0 ? cone + 2.0 * std::numbers::pi : cone;
    double at = std::atan2(Cross(from, d), from.dot(d));
    if (at < 0.0) at += 2.0 * std::numbers::pi;
    return at > 0.0 && at < span;
  }
  std::vector<std::pair<Vec2, Vec2>> vertex_cones_;
  std::vector<Vec2> edge_dirs_;
};

struct Scene {
  std::vector<BoundaryEdge> edges;
  std::vector<Vec2> vertices;
  BoundaryCones cones;
  // The edges' boxes (a nanometre wider than the edges, so every edge the
  // ray test accepts is found) by index, and how far any edge is from o.
  BoxTree index;
  double farthest = 0.0;
};

Scene Collect(const MultiPolygon& region, const Vec2& o) {
  Scene s;
  auto ring = [&](const Ring& r) {
    const VertexList v = OpenVertices(r);
    const std::size_t n = v.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2& a = v[i];
      const Vec2& b = v[(i + 1) % n];
      s.edges.push_back({a, b});
      if ((a - o).norm() <= kOnPoint) {
        s.cones.AddVertex(b - a, v[(i + n - 1) % n] - a);
      } else {
        s.vertices.push_back(a);
        if ((b - o).norm() > kOnPoint && DistanceToSegment(o, a, b) <= kOnPoint) s.cones.AddEdge(b - a);
      }
    }
  };
  for (const Polygon& p : region) {
    ring(p.outer());
    for (const Ring& h : p.inners()) ring(h);
  }
  std::vector<std::pair<Vec2, Vec2>> segments;
  for (const auto& [a, b] : s.edges) {
    segments.push_back({a, b});
    s.farthest = std::max({s.farthest, (a - o).norm(), (b - o).norm()});
  }
  s.index = EdgeBoxTree(segments, 1e-9);
  return s;
}

// Parameter t of o + t d on the line through edge e, if the ray meets it.
std::optional<double> RayHit(const Vec2& o, const Vec2& d, const BoundaryEdge& e) {
  const Vec2 ev = e.q - e.p;
  const double den = Cross(d, ev);
  if (std::abs(den) < 1e-300) return std::nullopt;
  const Vec2 w = e.p - o;
  const double t = Cross(w, ev) / den;
  const double u = Cross(w, d) / den;
  if (u < -1e-12 || u > 1.0 + 1e-12 || t <= kOnPoint) return std::nullopt;
  return t;
}

// Where the ray o + t d meets the line of e, snapped to e's ends.
Vec2 OnEdgeLine(const Vec2& o, const Vec2& d, const BoundaryEdge& e) {
  const Vec2 ev = e.q - e.p;
  const double den = Cross(d, ev);
  if (std::abs(den) < 1e-300) return (e.p - o).norm() < (e.q - o).norm() ? e.p : e.q;
  const double u = std::clamp(Cross(e.p - o, d) / den, 0.0, 1.0);
  if (u <= 1e-12) return e.p;
  if (u >= 1.0 - 1e-12) return e.q;
  Vec2 x = e.p + u * ev;
  // Exactly on axis-aligned edges (walls): Boost's overlays then see the
  // points of two views on one wall as collinear, as they are.
  if (e.p.x() == e.q.x()) x.x() = e.p.x();
  if (e.p.y() == e.q.y()) x.y() = e.p.y();
  return x;
}

// The first edge the ray o + t d (|d| = 1) meets: probes of growing length
// (from an eighth of the farthest edge, at least 1 m) query the R-tree, and a hit within a probe's length is the nearest, since
// every edge met that early crosses the probe. Ties go to the lower edge
// index, as a scan of all edges in order would.
//
// `hint`, the edge the previous wedge hit (usually this one's too), bounds
// the first probe: every edge met before it crosses the probe from o to
// where the ray meets it, and that probe is as short as a probe can be.
const BoundaryEdge* FirstHit(const Scene& scene, const Vec2& o, const Vec2& d, const BoundaryEdge* hint) {
  double best = std::numeric_limits<double>::infinity();
  std::size_t hit = scene.edges.size();
  double first_reach = std::max(1.0, scene.farthest / 8.0);
  if (hint != nullptr)
    if (const auto t = RayHit(o, d, *hint)) first_reach = *t;
  for (double reach = first_reach;; reach = std::max(4.0 * reach, 1.0)) {
    const Segment probe(o, Vec2(o + reach * d));
    scene.index.query(bgi::intersects(probe), boost::make_function_output_iterator([&](const auto& value) {
                        const std::size_t i = value.second;
                        if (const auto t = RayHit(o, d, scene.edges[i]); t && (*t < best || (*t == best && i < hit))) {
                          best = *t;
                          hit = i;
                        }
                      }));
    if (best <= reach) return &scene.edges[hit];
    if (reach > scene.farthest + 1.0) return nullptr;
  }
}

}  // namespace

Polygon VisibilityPolygon(const MultiPolygon& region, const Vec2& o) {
  if (!bg::covered_by(o, region)) return {};
  const Scene scene = Collect(region, o);

  std::vector<Vec2> dirs;
  for (const Vec2& v : scene.vertices) dirs.push_back(v - o);
  scene.cones.AppendDirections(dirs);
  std::vector<double> angles;
  angles.reserve(dirs.size());
  for (const Vec2& d : dirs) angles.push_back(std::atan2(d.y(), d.x()));
  std::sort(angles.begin(), angles.end());
  angles.erase(std::unique(angles.begin(), angles.end(), [](double x, double y) { return y - x < 1e-13; }),
               angles.end());
  if (angles.empty()) return {};

  VertexList boundary;
  const BoundaryEdge* previous = nullptr;
  const std::size_t k = angles.size();
  for (std::size_t i = 0; i < k; ++i) {
    const double a0 = angles[i];
    const double a1 = (i + 1 < k) ? angles[i + 1] : angles[0] + 2.0 * std::numbers::pi;
    if (a1 - a0 < 1e-13) continue;
    const Vec2 mid = Direction(0.5 * (a0 + a1));
    if (scene.cones.Blocked(mid)) {
      boundary.push_back(o);
      continue;
    }
    const BoundaryEdge* hit = FirstHit(scene, o, mid, previous);
    if (hit == nullptr) continue;  // unbounded wedge: o is not inside a bounded region
    previous = hit;
    boundary.push_back(OnEdgeLine(o, Direction(a0), *hit));
    boundary.push_back(OnEdgeLine(o, Direction(a1), *hit));
  }
  Polygon poly;
  for (const Vec2& p : boundary) poly.outer().push_back(p);
  if (!poly.outer().empty()) poly.outer().push_back(poly.outer().front());
  RemoveCollinear(poly.outer(), 1e-12);
  bg::correct(poly);
  return poly;
}

}  // namespace coopmmr::geometry
