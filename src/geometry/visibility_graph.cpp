#include "coopmmr/geometry/visibility_graph.hpp"

#include <algorithm>
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/dijkstra_shortest_paths.hpp>
#include <cmath>

#include "coopmmr/geometry/polygon.hpp"

namespace coopmmr::geometry {

const char* ToString(PathStatus status) {
  switch (status) {
    case PathStatus::kFound: return "found";
    case PathStatus::kStartOutside: return "start_outside";
    case PathStatus::kGoalOutside: return "goal_outside";
    case PathStatus::kDisconnected: return "disconnected";
  }
  return "unknown";
}

namespace {

constexpr double kTouch = 1e-10;  // m: closer than this to a line counts as on it

// The region's rings with their bounding boxes, so a segment test skips
// every ring its own box misses.
struct IndexedRegion {
  const MultiPolygon* region = nullptr;
  std::vector<const Ring*> rings;
  std::vector<Box> boxes;

  explicit IndexedRegion(const MultiPolygon& r) : region(&r) {
    for (const Polygon& poly : r) {
      Add(poly.outer());
      for (const Ring& hole : poly.inners()) Add(hole);
    }
  }
  void Add(const Ring& ring) {
    rings.push_back(&ring);
    Box b;
    bg::envelope(ring, b);
    boxes.push_back(b);
  }
  template <typename F>
  void ForEachEdgeNear(const Box& query, F&& f) const {
    for (std::size_t k = 0; k < rings.size(); ++k) {
      if (bg::disjoint(boxes[k], query)) continue;
      const Ring& ring = *rings[k];
      for (std::size_t i = 0; i + 1 < ring.size(); ++i) f(ring[i], ring[i + 1]);
    }
  }
};

// Sign of the orientation of c relative to a->b, zero within kTouch metres.
int Side(const Vec2& a, const Vec2& b, const Vec2& c) {
  const double len = (b - a).norm();
  const double o = Orient(a, b, c);
  if (std::abs(o) <= kTouch * std::max(len, 1e-300)) return 0;
  return o > 0 ? 1 : -1;
}

}  // namespace

namespace {

bool SegmentInIndexedRegion(const IndexedRegion& index, const Vec2& a, const Vec2& b,
                            std::vector<double>& cuts) {
  const MultiPolygon& region = *index.region;
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double touch_ab = kTouch * std::sqrt(len2);  // |Orient(a, b, c)| below this: c on the line
  const Vec2 lo = a.cwiseMin(b) - Vec2(kTouch, kTouch);
  const Vec2 hi = a.cwiseMax(b) + Vec2(kTouch, kTouch);
  auto side_ab = [&](const Vec2& c) {
    const double o = Orient(a, b, c);
    return std::abs(o) <= touch_ab ? 0 : (o > 0 ? 1 : -1);
  };
  cuts.assign({0.0, 1.0});
  bool blocked = false;
  index.ForEachEdgeNear(Box(lo, hi), [&](const Vec2& p, const Vec2& q) {
    if (blocked) return;
    if (std::max(p.x(), q.x()) < lo.x() || std::min(p.x(), q.x()) > hi.x() || std::max(p.y(), q.y()) < lo.y() ||
        std::min(p.y(), q.y()) > hi.y())
      return;
    const int sp = side_ab(p), sq = side_ab(q);
    if (sp * sq < 0 && Side(p, q, a) * Side(p, q, b) < 0) {
      blocked = true;  // proper crossing
      return;
    }
    // Boundary vertices on the segment split it into stretches to test.
    for (const auto& [v, sv] : {std::pair{&p, sp}, std::pair{&q, sq}}) {
      if (sv == 0 && len2 > 0.0) {
        const double t = (*v - a).dot(ab) / len2;
        if (t > 0.0 && t < 1.0) cuts.push_back(t);
      }
    }
  });
  if (blocked) return false;
  std::sort(cuts.begin(), cuts.end());
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    if (cuts[i + 1] - cuts[i] < 1e-12) continue;
    const Vec2 mid = a + 0.5 * (cuts[i] + cuts[i + 1]) * ab;
    // A stretch along a boundary edge has its midpoint on the boundary,
    // where rounding can put it 1e-17 m outside.
    if (!bg::covered_by(mid, region) && bg::distance(mid, region) > kTouch) return false;
  }
  return true;
}

}  // namespace

bool SegmentInRegion(const MultiPolygon& region, const Vec2& a, const Vec2& b) {
  std::vector<double> scratch;
  return SegmentInIndexedRegion(IndexedRegion(region), a, b, scratch);
}

namespace {

struct Node {
  Vec2 p;
  Vec2 prev, next;  // ring neighbours; unused for start and goal
  bool on_ring = false;
};

// A line through a ring vertex can be part of a shortest path only if both
// of the vertex's neighbours lie on one side of it (or on it).
bool TangentAt(const Node& n, const Vec2& other) {
  if (!n.on_ring) return true;
  const int s1 = Side(n.p, other, n.prev);
  const int s2 = Side(n.p, other, n.next);
  return s1 * s2 >= 0;
}

std::vector<Node> CollectNodes(const MultiPolygon& region) {
  std::vector<Node> nodes;
  for (const Corner& c : ReflexCorners(region)) nodes.push_back({c.p, c.prev, c.next, true});
  return nodes;
}

}  // namespace

ShortestPathResult ShortestPath(const MultiPolygon& free_space, const Vec2& start, const Vec2& goal) {
  ShortestPathResult result;
  if (!bg::covered_by(start, free_space)) {
    result.status = PathStatus::kStartOutside;
    return result;
  }
  if (!bg::covered_by(goal, free_space)) {
    result.status = PathStatus::kGoalOutside;
    return result;
  }
  const IndexedRegion index(free_space);
  std::vector<double> scratch;
  if (SegmentInIndexedRegion(index, start, goal, scratch)) {
    result.status = PathStatus::kFound;
    result.path = {start, goal};
    result.length = (goal - start).norm();
    result.graph_nodes = 2;
    result.graph_edges = 1;
    return result;
  }
  std::vector<Node> nodes = CollectNodes(free_space);
  const int s = static_cast<int>(nodes.size());
  nodes.push_back({start, {}, {}, false});
  nodes.push_back({goal, {}, {}, false});
  const int g = s + 1;

  using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS, boost::no_property,
                                      boost::property<boost::edge_weight_t, double>>;
  Graph graph(nodes.size());
  int edges = 0;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    for (std::size_t j = i + 1; j < nodes.size(); ++j) {
      if (!TangentAt(nodes[i], nodes[j].p) || !TangentAt(nodes[j], nodes[i].p)) continue;
      if (!SegmentInIndexedRegion(index, nodes[i].p, nodes[j].p, scratch)) continue;
      boost::add_edge(i, j, (nodes[i].p - nodes[j].p).norm(), graph);
      ++edges;
    }
  }
  std::vector<double> dist(nodes.size());
  std::vector<std::size_t> pred(nodes.size());
  boost::dijkstra_shortest_paths(graph, static_cast<std::size_t>(s),
                                 boost::predecessor_map(pred.data()).distance_map(dist.data()));
  result.graph_nodes = static_cast<int>(nodes.size());
  result.graph_edges = edges;
  if (!std::isfinite(dist[static_cast<std::size_t>(g)]) ||
      dist[static_cast<std::size_t>(g)] == std::numeric_limits<double>::max()) {
    result.status = PathStatus::kDisconnected;
    return result;
  }
  for (std::size_t v = static_cast<std::size_t>(g);; v = pred[v]) {
    result.path.push_back(nodes[v].p);
    if (v == static_cast<std::size_t>(s)) break;
  }
  std::reverse(result.path.begin(), result.path.end());
  result.length = dist[static_cast<std::size_t>(g)];
  result.status = PathStatus::kFound;
  return result;
}

}  // namespace coopmmr::geometry
