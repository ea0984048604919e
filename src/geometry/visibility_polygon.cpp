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

using BoundaryEdge = VisibilityScene::Edge;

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

// What a viewpoint adds to the shared scene: the direction of every edge's
// start from o (the vertices' directions, which the sweep's spans reuse),
// which of them are vertices to look at (not at o), the cones o cannot look
// into, and how far any edge is.
struct Scene {
  const VisibilityScene& shared;
  std::vector<double> angle;    // of edge j's start p, seen from o
  std::vector<bool> looked_at;  // p is not at o
  BoundaryCones cones;
  double farthest = 0.0;
  const std::vector<BoundaryEdge>& edges() const { return shared.edges(); }
};

Scene Collect(const VisibilityScene& shared, const Vec2& o) {
  Scene s{shared, {}, {}, {}, 0.0};
  s.angle.reserve(shared.edges().size());
  s.looked_at.reserve(shared.edges().size());
  for (const BoundaryEdge& e : shared.edges()) {
    const Vec2& a = e.p;
    const Vec2& b = e.q;
    const Vec2 d = a - o;
    s.angle.push_back(std::atan2(d.y(), d.x()));
    s.looked_at.push_back(d.norm() > kOnPoint);
    if (!s.looked_at.back()) {
      s.cones.AddVertex(b - a, e.before - a);
    } else if ((b - o).norm() > kOnPoint && DistanceToSegment(o, a, b) <= kOnPoint) {
      s.cones.AddEdge(b - a);
    }
    s.farthest = std::max({s.farthest, d.norm(), (b - o).norm()});
  }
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

// The nearest edge a ray meets among those offered, ties to the lower edge
// index (as one scan of all edges in order would give).
class NearestHit {
 public:
  NearestHit(const Vec2& o, const Vec2& d, const std::vector<BoundaryEdge>& edges) : o_(o), d_(d), edges_(edges) {}
  void Offer(std::size_t j) {
    if (const auto t = RayHit(o_, d_, edges_[j]); t && (*t < best_ || (*t == best_ && j < hit_))) {
      best_ = *t;
      hit_ = j;
    }
  }
  double distance() const { return best_; }
  const BoundaryEdge* edge() const { return hit_ < edges_.size() ? &edges_[hit_] : nullptr; }

 private:
  const Vec2& o_;
  const Vec2& d_;
  const std::vector<BoundaryEdge>& edges_;
  double best_ = std::numeric_limits<double>::infinity();
  std::size_t hit_ = static_cast<std::size_t>(-1);
};

// The first edge the ray o + t d (|d| = 1) meets: probes of growing length
// (from an eighth of the farthest edge, at least 1 m) query the R-tree, and a hit within a probe's length is the nearest, since
// every edge met that early crosses the probe. Ties go to the lower edge
// index, as a scan of all edges in order would.
//
// `hint`, the edge the previous wedge hit (usually this one's too), bounds
// the first probe: every edge met before it crosses the probe from o to
// where the ray meets it, and that probe is as short as a probe can be.
const BoundaryEdge* FirstHit(const Scene& scene, const Vec2& o, const Vec2& d, const BoundaryEdge* hint) {
  NearestHit nearest(o, d, scene.edges());
  double first_reach = std::max(1.0, scene.farthest / 8.0);
  if (hint != nullptr)
    if (const auto t = RayHit(o, d, *hint)) first_reach = *t;
  for (double reach = first_reach;; reach = std::max(4.0 * reach, 1.0)) {
    const Segment probe(o, Vec2(o + reach * d));
    scene.shared.index().query(bgi::intersects(probe), boost::make_function_output_iterator(
                                                         [&](const auto& value) { nearest.Offer(value.second); }));
    if (nearest.distance() <= reach) return nearest.edge();
    if (reach > scene.farthest + 1.0) return nullptr;
  }
}

// The first edge of each wedge by a sweep over the wedges in angle order:
// an edge can meet a ray only within its angular span seen from o, so only
// the edges whose span (widened by 1e-7 rad) holds the wedge's direction
// are tried, and the nearest of them, ties to the lower index, is the one
// FirstHit finds among all edges. Edges that come within a micrometre of o,
// or whose span is nearly half a turn, are tried for every wedge: their
// span from o is ill-conditioned. On small maps, where each ray meets a
// few dozen spans, this is several times cheaper than the R-tree probes,
// and on the large ones measured still cheaper (the probes query the tree
// once or more per wedge).
class SpanSweep {
 public:
  SpanSweep(const Scene& scene, const Vec2& o) : scene_(scene), o_(o) {
    constexpr double kWiden = 1e-7;  // rad
    constexpr double kNear = 1e-6;   // m
    const double pi = std::numbers::pi;
    for (std::size_t j = 0; j < scene.edges().size(); ++j) {
      const BoundaryEdge& e = scene.edges()[j];
      const Vec2 wp = e.p - o, wq = e.q - o;
      const double len = (e.q - e.p).norm();
      if (DistanceToSegment(o, e.p, e.q) < kNear || std::min(wp.norm(), wq.norm()) < 1e-5 * len) {
        always_.push_back(j);
        continue;
      }
      double from = scene.angle[j], to = scene.angle[e.next];
      if (Cross(wp, wq) < 0) std::swap(from, to);  // counter-clockwise from `from` to `to`
      double span = to - from;
      if (span < 0) span += 2 * pi;
      if (span > pi - 1e-6) {
        always_.push_back(j);
        continue;
      }
      from -= kWiden;
      to = from + span + 2 * kWiden;
      // Angles in [-pi, pi): a span over the cut is entered twice.
      if (from < -pi) from += 2 * pi, to += 2 * pi;
      spans_.push_back({from, std::min(to, pi), j});
      if (to > pi) spans_.push_back({-pi, to - 2 * pi, j});
    }
    starts_.resize(spans_.size());
    ends_.resize(spans_.size());
    for (std::size_t i = 0; i < spans_.size(); ++i) starts_[i] = ends_[i] = i;
    std::sort(starts_.begin(), starts_.end(), [&](std::size_t a, std::size_t b) { return spans_[a].from < spans_[b].from; });
    std::sort(ends_.begin(), ends_.end(), [&](std::size_t a, std::size_t b) { return spans_[a].to < spans_[b].to; });
    slot_.assign(spans_.size(), kNone);
  }

  // The first edge along direction d at angle theta; angles must not
  // decrease between calls.
  const BoundaryEdge* FirstHit(const Vec2& d, double theta) {
    while (next_start_ < starts_.size() && spans_[starts_[next_start_]].from <= theta) Add(starts_[next_start_++]);
    while (next_end_ < ends_.size() && spans_[ends_[next_end_]].to < theta) Remove(ends_[next_end_++]);
    NearestHit nearest(o_, d, scene_.edges());
    for (std::size_t i : active_) nearest.Offer(spans_[i].edge);
    for (std::size_t j : always_) nearest.Offer(j);
    return nearest.edge();
  }

 private:
  struct Span {
    double from, to;
    std::size_t edge;
  };
  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  void Add(std::size_t i) {
    slot_[i] = active_.size();
    active_.push_back(i);
  }
  void Remove(std::size_t i) {
    if (slot_[i] == kNone) return;
    const std::size_t last = active_.back();
    active_[slot_[i]] = last;
    slot_[last] = slot_[i];
    active_.pop_back();
    slot_[i] = kNone;
  }
  const Scene& scene_;
  Vec2 o_;
  std::vector<Span> spans_;
  std::vector<std::size_t> always_, starts_, ends_, active_, slot_;
  std::size_t next_start_ = 0, next_end_ = 0;
};

}  // namespace

VisibilityScene::VisibilityScene(const MultiPolygon& region) : locator_(region) {
  auto ring = [&](const Ring& r) {
    const VertexList v = OpenVertices(r);
    const std::size_t n = v.size();
    const std::size_t base = edges_.size();
    for (std::size_t i = 0; i < n; ++i) edges_.push_back({v[i], v[(i + 1) % n], v[(i + n - 1) % n], base + (i + 1) % n});
  };
  for (const Polygon& p : region) {
    ring(p.outer());
    for (const Ring& h : p.inners()) ring(h);
  }
  std::vector<std::pair<Vec2, Vec2>> segments;
  for (const Edge& e : edges_) segments.push_back({e.p, e.q});
  index_ = EdgeBoxTree(segments, 1e-9);
}

Polygon VisibilityPolygon(const MultiPolygon& region, const Vec2& o, RayCasting casting) {
  return VisibilityPolygon(VisibilityScene(region), o, casting);
}

Polygon VisibilityPolygon(const VisibilityScene& shared, const Vec2& o, RayCasting casting) {
  if (!shared.Covers(o)) return {};
  const Scene scene = Collect(shared, o);

  std::vector<double> angles;
  for (std::size_t j = 0; j < scene.angle.size(); ++j)
    if (scene.looked_at[j]) angles.push_back(scene.angle[j]);
  std::vector<Vec2> cone_sides;
  scene.cones.AppendDirections(cone_sides);
  for (const Vec2& d : cone_sides) angles.push_back(std::atan2(d.y(), d.x()));
  std::sort(angles.begin(), angles.end());
  angles.erase(std::unique(angles.begin(), angles.end(), [](double x, double y) { return y - x < 1e-13; }),
               angles.end());
  if (angles.empty()) return {};

  // The sweep on every map: above 1000 edges, where kAuto used to take the
  // probes, it was faster too (the drawn warehouse's views 2.34 -> 1.40 s,
  // depot's 0.42 -> 0.27 s over ~500 views each), with the same polygons.
  if (casting == RayCasting::kAuto) casting = RayCasting::kSpanSweep;
  std::optional<SpanSweep> sweep;
  if (casting == RayCasting::kSpanSweep) sweep.emplace(scene, o);

  VertexList boundary;
  const BoundaryEdge* previous = nullptr;
  const std::size_t k = angles.size();
  for (std::size_t i = 0; i < k; ++i) {
    const double a0 = angles[i];
    const double a1 = (i + 1 < k) ? angles[i + 1] : angles[0] + 2.0 * std::numbers::pi;
    if (a1 - a0 < 1e-13) continue;
    const double mid_angle = 0.5 * (a0 + a1);
    const Vec2 mid = Direction(mid_angle);
    if (scene.cones.Blocked(mid)) {
      boundary.push_back(o);
      continue;
    }
    // The wedge across the angle cut (the last) comes after every other,
    // at an angle below theirs once wrapped: the probes take it.
    const bool wraps = mid_angle >= std::numbers::pi;
    const BoundaryEdge* hit =
        sweep && !wraps ? sweep->FirstHit(mid, mid_angle) : FirstHit(scene, o, mid, previous);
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
