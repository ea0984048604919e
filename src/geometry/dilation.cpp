#include "coopmmr/geometry/dilation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <optional>

#include "coopmmr/geometry/box_tree.hpp"
#include "coopmmr/geometry/convex_partition.hpp"
#include "coopmmr/geometry/polygon.hpp"
#include "coopmmr/geometry/polygon_union.hpp"
#include "coopmmr/geometry/region_locator.hpp"

namespace coopmmr::geometry {

double CircumscribedBufferDistance(double radius, int points_per_circle) {
  return radius / std::cos(std::numbers::pi / points_per_circle);
}

namespace {

// The points at distance d from segment ab, as a polygon: two half circles
// of `points_per_circle / 2` chords joined by straight sides, CCW.
Polygon Capsule(const Vec2& a, const Vec2& b, double d, int points_per_circle) {
  const Vec2 along = (b - a).norm() > 0 ? Vec2((b - a).normalized()) : Vec2(1, 0);
  const double heading = std::atan2(along.y(), along.x());
  const int half = std::max(2, points_per_circle / 2);
  VertexList v;
  for (int k = 0; k <= half; ++k) {
    const double t = heading - std::numbers::pi / 2 + std::numbers::pi * k / half;
    v.push_back(b + d * Vec2(std::cos(t), std::sin(t)));
  }
  for (int k = 0; k <= half; ++k) {
    const double t = heading + std::numbers::pi / 2 + std::numbers::pi * k / half;
    v.push_back(a + d * Vec2(std::cos(t), std::sin(t)));
  }
  return ToPolygon(v);
}

// Distance from p, inside `poly`, to its boundary.
double Depth(const Polygon& poly, const Vec2& p) {
  double depth = bg::distance(p, bg::model::linestring<Vec2>(poly.outer().begin(), poly.outer().end()));
  for (const auto& hole : poly.inners())
    depth = std::min(depth, bg::distance(p, bg::model::linestring<Vec2>(hole.begin(), hole.end())));
  return depth;
}

// Whether `dilated` holds the disc of `radius` about every vertex and edge
// midpoint of obstacle `o` (the chords of the round joins lie outside the
// radius, so the true dilation is at least this deep). Each point is judged
// in the first part that covers it.
bool HoldsEdges(const MultiPolygon& dilated, const Polygon& o, double radius) {
  const auto& ring = o.outer();
  const double need = radius * (1 - 1e-9) - 1e-9;
  auto all_held = [&](auto&& held) {
    for (std::size_t i = 0; i + 1 < ring.size(); ++i)
      for (const Vec2& p : {Vec2(ring[i]), Vec2(0.5 * (ring[i] + ring[i + 1]))})
        if (!held(p)) return false;
    return true;
  };
  // Every point against every vertex of the buffer is cheap for a few
  // dozen of each; the drawn warehouse's large concave obstacles spent 9 %
  // of its plan there, so from this size on each part gets its indexes.
  constexpr std::size_t kPointsTimesVertices = 20000;
  if (2 * ring.size() * bg::num_points(dilated) < kPointsTimesVertices)
    return all_held([&](const Vec2& p) {
      const auto part = std::find_if(dilated.begin(), dilated.end(), [&](const Polygon& q) { return bg::covered_by(p, q); });
      return part != dilated.end() && Depth(*part, p) >= need;
    });
  // Each part's point location, with every ring's edges indexed: the same
  // index answers how near the boundary comes.
  std::vector<RegionLocator> parts;
  for (const Polygon& part : dilated) parts.emplace_back(MultiPolygon{part}, 0);
  return all_held([&](const Vec2& p) {
    const auto part = std::find_if(parts.begin(), parts.end(), [&](const RegionLocator& q) { return q.Covers(p); });
    return part != parts.end() && !part->BoundaryNearerThan(p, need);
  });
}

}  // namespace

namespace {

// Union-find over obstacle indices.
std::size_t Root(std::vector<std::size_t>& parent, std::size_t i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

// A group of at most this many obstacles (where a few walls meet), with at
// most this many vertex pairs in each step, is united one obstacle at a time
// through UniteSimplePolygons (O(n m) a step): on paper_sim's two groups of
// walls that is cheaper than Boost's overlay, which larger groups keep (the
// drawn warehouse: 180 -> 197 ms with every pair of single polygons united
// the own way, as many of them turned out apart).
constexpr std::size_t kSmallGroup = 4;
constexpr std::size_t kVertexPairsForOwnUnion = 10000;

// `order` lists the group so that each obstacle touches one before it (a
// spanning tree's breadth-first order), so each step meets the union so far.
// nullopt when a step is too large or UniteSimplePolygons declines it.
std::optional<Polygon> UniteInOrder(const std::vector<Polygon>& obstacles, const std::vector<std::size_t>& order) {
  Polygon united = obstacles[order.front()];
  for (std::size_t k = 1; k < order.size(); ++k) {
    const Polygon& next = obstacles[order[k]];
    if (bg::num_points(united) * bg::num_points(next) > kVertexPairsForOwnUnion) return std::nullopt;
    std::optional<Polygon> u = UniteSimplePolygons(united, next);
    if (!u) return std::nullopt;
    united = std::move(*u);
  }
  return united;
}

// The group's members from `first` along the touching pairs found
// (`touching[i]`: the obstacles whose touching i joined two groups).
std::vector<std::size_t> TouchingOrder(std::size_t first, const std::vector<std::vector<std::size_t>>& touching) {
  std::vector<std::size_t> order{first};
  for (std::size_t k = 0; k < order.size(); ++k)
    for (std::size_t j : touching[order[k]])
      if (std::find(order.begin(), order.end(), j) == order.end()) order.push_back(j);
  return order;
}

// The union of a group, merged in pairs (balanced), so that no overlay
// grows one obstacle at a time against an ever larger blob.
MultiPolygon UnitePairwise(std::vector<MultiPolygon> parts) {
  while (parts.size() > 1) {
    std::vector<MultiPolygon> merged;
    for (std::size_t i = 0; i + 1 < parts.size(); i += 2) {
      MultiPolygon u;
      bg::union_(parts[i], parts[i + 1], u);
      merged.push_back(std::move(u));
    }
    if (parts.size() % 2) merged.push_back(std::move(parts.back()));
    parts = std::move(merged);
  }
  return parts.empty() ? MultiPolygon{} : std::move(parts.front());
}

}  // namespace

MultiPolygon UniteObstacles(const std::vector<Polygon>& obstacles) {
  // Most obstacles touch no other: only groups that touch go through an
  // overlay. Groups are the connected components of "intersects", found
  // through an R-tree of the boxes.
  const std::size_t n = obstacles.size();
  const BoxTree tree = PolygonBoxTree(obstacles);
  std::vector<std::size_t> parent(n);
  for (std::size_t i = 0; i < n; ++i) parent[i] = i;
  std::vector<std::vector<std::size_t>> touching(n);  // the pairs that joined two groups
  for (std::size_t i = 0; i < n; ++i)
    for (auto it = tree.qbegin(bg::index::intersects(bg::return_envelope<Box>(obstacles[i]))); it != tree.qend(); ++it) {
      const std::size_t j = it->second;
      if (j <= i || Root(parent, i) == Root(parent, j)) continue;
      if (bg::intersects(obstacles[i], obstacles[j])) {
        parent[Root(parent, j)] = Root(parent, i);
        touching[i].push_back(j);
        touching[j].push_back(i);
      }
    }
  std::vector<std::vector<std::size_t>> groups(n);
  for (std::size_t i = 0; i < n; ++i) groups[Root(parent, i)].push_back(i);
  MultiPolygon united;
  for (std::size_t i = 0; i < n; ++i) {
    if (groups[i].empty()) continue;
    if (groups[i].size() == 1) {
      united.push_back(obstacles[groups[i].front()]);
      continue;
    }
    if (groups[i].size() <= kSmallGroup)
      if (std::optional<Polygon> u = UniteInOrder(obstacles, TouchingOrder(groups[i].front(), touching))) {
        united.push_back(std::move(*u));
        continue;
      }
    std::vector<MultiPolygon> parts;
    for (std::size_t k : groups[i]) parts.push_back({obstacles[k]});
    for (Polygon& p : UnitePairwise(std::move(parts))) united.push_back(std::move(p));
  }
  return united;
}

namespace {

// Up to this many vertices a concave obstacle is dilated by its convex
// pieces: the partition is O(n^2) and its merging more, and with no bound
// the drawn warehouse's concave obstacles (hundreds of vertices) took the
// plan from 180 to 1031 ms.
constexpr std::size_t kVerticesForConvexPieces = 16;
// ... and on maps of fewer obstacles than this. Warm, the pieces cost about
// twice Boost's buffer (35 against 17 us for the 165 concave obstacles of a
// random 400-obstacle map: clutter_400's plan 60 -> 63 ms); a small map's
// plan is its process's first use of Boost's buffer, which costs more
// (paper_sim's cold plan: median 1.030 -> 0.932 ms over 40 interleaved runs).
constexpr std::size_t kObstaclesForConvexPieces = 64;

// P ⊕ Q for convex P and Q, counter-clockwise without straight vertices:
// their edges merged in angle order from each one's lowest vertex.
VertexList MinkowskiSum(const VertexList& p, const VertexList& q) {
  auto lowest = [](const VertexList& v) {
    return static_cast<std::size_t>(std::min_element(v.begin(), v.end(), [](const Vec2& a, const Vec2& b) {
                                      return a.y() < b.y() || (a.y() == b.y() && a.x() < b.x());
                                    }) - v.begin());
  };
  const std::size_t n = p.size(), m = q.size(), i0 = lowest(p), j0 = lowest(q);
  VertexList out;
  for (std::size_t i = 0, j = 0; i < n || j < m;) {
    out.push_back(p[(i0 + i) % n] + q[(j0 + j) % m]);
    const double turn = Cross(p[(i0 + i + 1) % n] - p[(i0 + i) % n], q[(j0 + j + 1) % m] - q[(j0 + j) % m]);
    const bool step_p = j == m || (i < n && turn >= 0), step_q = i == n || (j < m && turn <= 0);
    i += step_p;
    j += step_q;
  }
  return out;
}

// P ⊕ D_n for a small concave obstacle P without holes, D_n the regular
// n-gon of circumradius d (its inradius is the radius: D_n holds the disc):
// the convex pieces' sums united piece by piece. Minkowski sums distribute
// over unions, so the pieces' sums meet exactly, each with D_n's same
// vertices about a vertex the pieces share (each piece's own round joins,
// as DilateConvex makes them, would zigzag across each other there). On an
// axis-aligned obstacle this is Boost's round-join buffer vertex for
// vertex; on paper_sim it spares the buffer, the cold plan's largest single
// cost. nullopt when the partition or a union declines.
std::optional<Polygon> DilateByConvexPieces(const Polygon& o, double d, int points_per_circle) {
  if (!o.inners().empty() || o.outer().size() > kVerticesForConvexPieces + 1) return std::nullopt;
  const std::optional<std::vector<VertexList>> pieces = ConvexPartition(OpenVertices(o.outer()));
  if (!pieces) return std::nullopt;
  VertexList disc;
  for (int k = 0; k < points_per_circle; ++k) {
    const double t = 2 * std::numbers::pi * k / points_per_circle;
    disc.push_back(d * Vec2(std::cos(t), std::sin(t)));
  }
  std::vector<Polygon> sums;
  for (const VertexList& piece : *pieces) sums.push_back(ToPolygon(MinkowskiSum(piece, disc)));
  std::vector<std::size_t> order(sums.size());  // the partition's: each piece touches one before it
  std::iota(order.begin(), order.end(), 0);
  return UniteInOrder(sums, order);
}

// One obstacle's buffer. Boost 1.74's polygon buffer can lose most of a
// sliver (a triangle 1e-6 m thin kept only one vertex's disc; found by the
// geometry fuzzer), and its line buffer is wrong without the robustness
// policy we turn off. So the result is checked at every vertex and edge
// midpoint, and where it falls short the obstacle itself and its edges'
// capsules are united in instead.
// `small_map`: the convex pieces are tried first (DilateByConvexPieces).
MultiPolygon DilateOne(const Polygon& o, double radius, const DilationOptions& options, bool small_map) {
  const double d = CircumscribedBufferDistance(radius, options.points_per_circle);
  namespace sb = bg::strategy::buffer;
  const sb::distance_symmetric<double> distance(d);
  const sb::side_straight side;
  const sb::join_round join(static_cast<std::size_t>(options.points_per_circle));
  const sb::end_round end(static_cast<std::size_t>(options.points_per_circle));
  const sb::point_circle circle(static_cast<std::size_t>(options.points_per_circle));
  if (std::optional<Polygon> by_pieces = small_map ? DilateByConvexPieces(o, d, options.points_per_circle) : std::nullopt)
    if (MultiPolygon sum{std::move(*by_pieces)}; HoldsEdges(sum, o, radius)) return sum;
  MultiPolygon out;
  bg::buffer(o, out, distance, side, join, end, circle);
  if (HoldsEdges(out, o, radius)) return out;
  MultiPolygon patched;
  bg::union_(out, o, patched);
  const auto& ring = o.outer();
  for (std::size_t i = 0; i + 1 < ring.size(); ++i) {
    MultiPolygon next;
    bg::union_(patched, Capsule(ring[i], ring[i + 1], d, options.points_per_circle), next);
    patched = std::move(next);
  }
  return patched;
}

// A convex obstacle's dilation, built directly: each vertex becomes an arc
// of radius d from its incoming edge's outward normal to its outgoing one's,
// in equal steps of at most 2 pi / n, and the arcs joined in order are the
// offset edges. The result is convex, so nothing needs uniting: this is what
// Boost's round-join buffer gives such a polygon, without its general
// machinery or the check its output needs (HoldsEdges). On paper_sim six of
// eight obstacles are convex: 7.00 M -> 6.57 M instructions in PlanGlobal.
// nullopt when `o` has a reflex vertex.
std::optional<Polygon> DilateConvex(const Polygon& o, double d, int points_per_circle) {
  VertexList v;
  for (const Vec2& p : OpenVertices(o.outer()))
    if (v.empty() || (p - v.back()).norm() > 1e-12) v.push_back(p);
  while (v.size() > 1 && (v.front() - v.back()).norm() <= 1e-12) v.pop_back();
  const std::size_t n = v.size();
  if (n < 3) return std::nullopt;
  for (std::size_t i = 0; i < n; ++i)
    if (Orient(v[(i + n - 1) % n], v[i], v[(i + 1) % n]) < 0) return std::nullopt;
  const double step = 2 * std::numbers::pi / points_per_circle;
  VertexList out;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 in = v[i] - v[(i + n - 1) % n], to = v[(i + 1) % n] - v[i];
    const double from = std::atan2(-in.x(), in.y());            // the incoming edge's outward normal (CCW ring)
    const double turn = std::atan2(Cross(in, to), in.dot(to));  // exterior angle, in [0, pi)
    const int pieces = turn > 1e-12 ? static_cast<int>(std::ceil(turn / step - 1e-12)) : 0;  // 0: straight on
    for (int k = 0; k <= pieces; ++k) {
      const double t = pieces > 0 ? from + turn * k / pieces : from;
      out.push_back(v[i] + d * Vec2(std::cos(t), std::sin(t)));
    }
  }
  return ToPolygon(out);
}

}  // namespace

MultiPolygon DilateObstacles(const std::vector<Polygon>& obstacles, double radius,
                             const DilationOptions& options) {
  if (radius <= 0.0) return UniteObstacles(obstacles);
  // One buffer per obstacle, then the union of those that overlap. Buffering
  // the whole multi-polygon at once unites in the same pass, but Boost 1.74
  // then lost two overlapping obstacles almost entirely at r = 4e-8 m (a
  // 9e-5 m edge beside a vertex 4e-12 m away; found by the fuzzer in CI),
  // while each one's own buffer was right.
  std::vector<Polygon> dilated;
  const double d = CircumscribedBufferDistance(radius, options.points_per_circle);
  for (const Polygon& o : obstacles) {
    if (std::optional<Polygon> convex = DilateConvex(o, d, options.points_per_circle)) {
      dilated.push_back(std::move(*convex));
      continue;
    }
    for (Polygon& part : DilateOne(o, radius, options, obstacles.size() < kObstaclesForConvexPieces))
      dilated.push_back(std::move(part));
  }
  return UniteObstacles(dilated);
}

namespace {

// The obstacles that are islands in the box: no holes of their own and
// strictly inside it. The obstacles are a valid multi-polygon, so an island
// meets another at most at points, lies in the interior of one piece of
// (box \ the others) and is simply a hole of that piece. (Testing each
// against its neighbours with Boost's intersects cost the drawn warehouse's
// views' free space 98 ms, five times the overlay it spared.)
std::vector<bool> Islands(const Box& box, const MultiPolygon& obstacles) {
  std::vector<bool> island(obstacles.size(), false);
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const Box envelope = bg::return_envelope<Box>(obstacles[i]);
    island[i] = obstacles[i].inners().empty() && (envelope.min_corner().array() > box.min_corner().array()).all() &&
                (envelope.max_corner().array() < box.max_corner().array()).all();
  }
  return island;
}

// The piece of `pieces` whose interior holds x, given that exactly one does:
// among the pieces whose boxes hold x, every one but the largest (most
// points) is tested and the largest is what is left (the drawn warehouse's
// outer ring has thousands of vertices). pieces.size() when the boxes hold
// x in none.
std::size_t PieceHolding(const Vec2& x, const MultiPolygon& pieces, const std::vector<Box>& boxes,
                         const std::vector<std::size_t>& points) {
  const std::size_t none = pieces.size();
  std::size_t largest = none;
  for (std::size_t k = 0; k < pieces.size(); ++k)
    if (bg::covered_by(x, boxes[k]) && (largest == none || points[k] > points[largest])) largest = k;
  for (std::size_t k = 0; k < pieces.size(); ++k)
    if (k != largest && bg::covered_by(x, boxes[k]) && bg::within(x, pieces[k])) return k;
  return largest;
}

// The box less every obstacle that is no island, without Boost's overlay:
// each subtracted from the pieces so far (SubtractSimplePolygon). nullopt
// when a step declines; the caller then uses Boost's difference.
std::optional<MultiPolygon> BoxLessNonIslands(const Box& box, const MultiPolygon& obstacles,
                                              const std::vector<bool>& island) {
  MultiPolygon free{ToPolygon(box)};
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    if (island[i]) continue;
    if (!obstacles[i].inners().empty()) return std::nullopt;
    const Box reach = bg::return_envelope<Box>(obstacles[i]);
    MultiPolygon next;
    for (Polygon& piece : free) {
      if (bg::disjoint(reach, bg::return_envelope<Box>(piece))) {
        next.push_back(std::move(piece));
        continue;
      }
      std::optional<MultiPolygon> rest = SubtractSimplePolygon(piece, obstacles[i]);
      if (!rest) return std::nullopt;
      for (Polygon& p : *rest) {
        if (!p.inners().empty()) return std::nullopt;  // no island, so it crossed the piece's border: never
        next.push_back(std::move(p));
      }
    }
    free = std::move(next);
  }
  return free;
}

// Each island added as a hole of the piece of `free` that holds it. Each
// island's piece is found among the pieces as they were given: testing
// against pieces already holding islands cost grid_128_10 40 ms. false, and
// `free` unchanged, when some island's piece is not found (rounding in the
// overlay that made the pieces).
bool AddIslandsAsHoles(MultiPolygon& free, const MultiPolygon& obstacles, const std::vector<bool>& island) {
  std::vector<std::size_t> piece_of(obstacles.size(), 0);
  std::vector<Box> boxes;
  std::vector<std::size_t> points;
  if (free.size() != 1)  // with one piece there is nothing to find
    for (const Polygon& f : free) {
      boxes.push_back(bg::return_envelope<Box>(f));
      points.push_back(bg::num_points(f));
    }
  for (std::size_t i = 0; i < obstacles.size() && free.size() != 1; ++i) {
    if (!island[i]) continue;
    piece_of[i] = PieceHolding(obstacles[i].outer().front(), free, boxes, points);
    if (piece_of[i] == free.size()) return false;
  }
  for (std::size_t i = 0; i < obstacles.size(); ++i)
    if (island[i]) free[piece_of[i]].inners().emplace_back(obstacles[i].outer().rbegin(), obstacles[i].outer().rend());
  return true;
}

}  // namespace

MultiPolygon FreeSpace(const Box& workspace, const MultiPolygon& dilated, double radius) {
  const Vec2 lo = workspace.min_corner() + Vec2(radius, radius);
  const Vec2 hi = workspace.max_corner() - Vec2(radius, radius);
  MultiPolygon free;
  if (lo.x() >= hi.x() || lo.y() >= hi.y()) return free;
  // Boost's difference only copies islands in as holes, but its cost grows
  // with them (grid_128_10's 790 holes: 42 ms); it gets the others alone.
  const Box box(lo, hi);
  // Either way the islands become holes afterwards. Below this many
  // obstacles the others are subtracted by edge classification, with no
  // general overlay at all: a small map's plan is its process's first use
  // of Boost's difference, which costs more than the work (paper_sim's cold
  // plan 1.339 -> 1.234 ms); from it on, by one Boost difference.
  constexpr std::size_t kObstaclesForIslands = 64;
  const std::vector<bool> island = Islands(box, dilated);
  if (dilated.size() < kObstaclesForIslands) {
    if (std::optional<MultiPolygon> pieces = BoxLessNonIslands(box, dilated, island))
      if (AddIslandsAsHoles(*pieces, dilated, island)) return std::move(*pieces);
  } else {
    MultiPolygon others;
    for (std::size_t i = 0; i < dilated.size(); ++i)
      if (!island[i]) others.push_back(dilated[i]);
    if (others.empty()) free.push_back(ToPolygon(box));
    else bg::difference(ToPolygon(box), others, free);
    if (AddIslandsAsHoles(free, dilated, island)) return free;
  }
  free.clear();  // the general way
  bg::difference(ToPolygon(box), dilated, free);
  return free;
}

}  // namespace coopmmr::geometry
