#include "coopmmr/geometry/visibility_graph.hpp"

#include <algorithm>
#include <boost/function_output_iterator.hpp>
#include <queue>
#include <span>
#include <cmath>

#include "coopmmr/geometry/box_tree.hpp"
#include "coopmmr/geometry/polygon.hpp"
#include "coopmmr/geometry/region_locator.hpp"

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

namespace bgi = boost::geometry::index;

constexpr double kTouch = 1e-10;  // m: closer than this to a line counts as on it

// The region's boundary edges in an R-tree (Boost.Geometry), so a segment
// test meets only the edges near the segment, not every edge of each large
// ring whose box it crosses.
struct IndexedRegion {
  const MultiPolygon* region = nullptr;
  std::vector<std::pair<Vec2, Vec2>> edges;
  BoxTree tree;
  RegionLocator locator;

  explicit IndexedRegion(const MultiPolygon& r) : region(&r), locator(r) {
    const auto add = [&](const Ring& ring) {
      for (std::size_t i = 0; i + 1 < ring.size(); ++i) edges.push_back({ring[i], ring[i + 1]});
    };
    for (const Polygon& poly : r) {
      add(poly.outer());
      for (const Ring& hole : poly.inners()) add(hole);
    }
    tree = EdgeBoxTree(edges, kTouch);
  }
  // Every edge within kTouch of the segment [a, b] (and a few more), until
  // f returns false. On large maps a blocked segment, most of those A*
  // tests, then stops at its first crossing instead of visiting every edge
  // along it (an R-tree query iterator); on small ones Boost's visitor
  // query, which cannot stop, is cheaper (paper_sim's segment tests: 365 k
  // instructions by the visitor, 614 k by the iterator; the MovingAI-style
  // grid's, 8688 edges: 372 M against 262 M).
  template <typename F>
  void ForEachEdgeNear(const Vec2& a, const Vec2& b, F&& f) const {
    constexpr std::size_t kEdgesForEarlyExit = 2000;
    if (edges.size() >= kEdgesForEarlyExit) {
      for (auto it = tree.qbegin(bgi::intersects(Segment(a, b))); it != tree.qend(); ++it)
        if (!f(edges[it->second].first, edges[it->second].second)) return;
      return;
    }
    bool go_on = true;
    tree.query(bgi::intersects(Segment(a, b)), boost::make_function_output_iterator([&](const auto& value) {
                 if (go_on) go_on = f(edges[value.second].first, edges[value.second].second);
               }));
  }
};

// Sign of an orientation o = Orient(a, b, c), zero within kTouch metres of
// the line, given len = |b - a|.
int SideOf(double o, double len) {
  if (std::abs(o) <= kTouch * std::max(len, 1e-300)) return 0;
  return o > 0 ? 1 : -1;
}

// Sign of the orientation of c relative to a->b, zero within kTouch metres.
int Side(const Vec2& a, const Vec2& b, const Vec2& c) { return SideOf(Orient(a, b, c), (b - a).norm()); }

}  // namespace

namespace {

bool SegmentInIndexedRegion(const IndexedRegion& index, const Vec2& a, const Vec2& b,
                            std::vector<double>& cuts) {
  const MultiPolygon& region = *index.region;
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm(), len = std::sqrt(len2);
  auto side_ab = [&](const Vec2& c) { return SideOf(Orient(a, b, c), len); };
  cuts.assign({0.0, 1.0});
  bool blocked = false;
  index.ForEachEdgeNear(a, b, [&](const Vec2& p, const Vec2& q) {
    const int sp = side_ab(p), sq = side_ab(q);
    if (sp * sq < 0 && Side(p, q, a) * Side(p, q, b) < 0) {
      blocked = true;  // proper crossing
      return false;
    }
    // Boundary vertices on the segment split it into stretches to test.
    for (const auto& [v, sv] : {std::pair{&p, sp}, std::pair{&q, sq}}) {
      if (sv == 0 && len2 > 0.0) {
        const double t = (*v - a).dot(ab) / len2;
        if (t > 0.0 && t < 1.0) cuts.push_back(t);
      }
    }
    return true;
  });
  if (blocked) return false;
  std::sort(cuts.begin(), cuts.end());
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    if (cuts[i + 1] - cuts[i] < 1e-12) continue;
    const Vec2 mid = a + 0.5 * (cuts[i] + cuts[i + 1]) * ab;
    // A stretch along a boundary edge has its midpoint on the boundary,
    // where rounding can put it 1e-17 m outside.
    if (!index.locator.Covers(mid) && bg::distance(mid, region) > kTouch) return false;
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

// A cell of nodes: its members' bounding box as centre and half extents.
struct NodeBox {
  Vec2 center, half;
};

// Relative slack for rounding in the box tests (far above double's, far
// below anything that decides a cell).
constexpr double kRounding = 1e-12;

// [lo, hi] of a . (v - o) over the box.
std::pair<double, double> Range(const Vec2& a, const Vec2& o, const NodeBox& box) {
  const double mid = a.dot(box.center - o), spread = std::abs(a.x()) * box.half.x() + std::abs(a.y()) * box.half.y();
  return {mid - spread, mid + spread};
}

// The sign the whole range has beyond +-tolerance, else 0.
int Sure(const std::pair<double, double>& range, double tolerance) {
  if (range.first > tolerance) return 1;
  if (range.second < -tolerance) return -1;
  return 0;
}

// The side SideOf(Orient(u, v, u + e), |v - u|) gives every v in the box, or
// 0 where it may differ: Orient(u, v, u + e) = (e.y, -e.x) . (v - u), and
// `reach` bounds |v - u| there.
int SureSide(const Vec2& u, const Vec2& e, const NodeBox& box, double reach) {
  return Sure(Range(Vec2(e.y(), -e.x()), u, box), kTouch * reach + kRounding * reach * e.norm());
}

// The two geometric filters on an edge u -> v out of a popped node u, with
// what depends only on u (its incoming line) computed once per pop and the
// sides of u's and v's ring neighbours against the line uv once per edge:
// - a line through a ring vertex can be part of a shortest path only if
//   both of the vertex's neighbours lie on one side of it (or on it);
// - a shortest path bends at a vertex only around it: turning left at u
//   (from its predecessor to v), the corner's ring neighbours lie left of
//   (or on) both lines, so the bend hugs the obstacle; otherwise cutting the
//   corner is shorter and free. Going straight on passes.
class EdgeFilter {
 public:
  EdgeFilter(const Node& u, const Node* from) : u_(u), from_(u.on_ring ? from : nullptr) {
    if (from_ == nullptr) return;
    in_len_ = (u.p - from_->p).norm();
    in_prev_ = SideOf(Orient(from_->p, u.p, u.prev), in_len_);
    in_next_ = SideOf(Orient(from_->p, u.p, u.next), in_len_);
  }
  // The tests at u, which need only v's position; `len` is |v - u.p|.
  bool PassesAtU(const Vec2& v, double len) const {
    int prev = 0, next = 0;  // sides of u's neighbours against u -> v
    if (u_.on_ring) {
      prev = SideOf(Orient(u_.p, v, u_.prev), len);
      next = SideOf(Orient(u_.p, v, u_.next), len);
    }
    if (from_ != nullptr) {
      const int turn = SideOf(Orient(from_->p, u_.p, v), in_len_);
      if (turn != 0 && (in_prev_ * turn < 0 || prev * turn < 0 || in_next_ * turn < 0 || next * turn < 0))
        return false;
    }
    return prev * next >= 0;
  }
  // The tangent test at v.
  bool PassesAtV(const Node& v, double len) const {
    if (!v.on_ring) return true;
    return SideOf(Orient(v.p, u_.p, v.prev), len) * SideOf(Orient(v.p, u_.p, v.next), len) >= 0;
  }
  // False only where PassesAtU fails for every v in the box: each of its
  // sides is the sign of a function linear in v, so a box wholly beyond a
  // line (by more than SideOf's tolerance and any rounding) has one sign.
  bool MayPassIn(const NodeBox& box) const {
    const double reach = (box.center - u_.p).norm() + box.half.norm();  // >= |v - u| in the box
    int prev = 0, next = 0;
    if (u_.on_ring) {
      prev = SureSide(u_.p, u_.prev - u_.p, box, reach);
      next = SureSide(u_.p, u_.next - u_.p, box, reach);
      if (prev * next < 0) return false;
    }
    if (from_ == nullptr) return true;
    const Vec2 in = u_.p - from_->p;
    const double from_reach = (box.center - from_->p).norm() + box.half.norm();
    const int turn = Sure(Range(Perp(in), from_->p, box), kTouch * in_len_ + kRounding * in_len_ * from_reach);
    return turn == 0 || (in_prev_ * turn >= 0 && prev * turn >= 0 && in_next_ * turn >= 0 && next * turn >= 0);
  }

 private:
  const Node& u_;
  const Node* from_;
  double in_len_ = 0.0;
  int in_prev_ = 0, in_next_ = 0;
};

// The nodes bucketed in a uniform grid of about kNodesPerCell each (empty
// cells dropped), each cell's members in index order with their bounding
// box, so a pop can pass over whole cells (EdgeFilter::MayPassIn).
class NodeGrid {
 public:
  explicit NodeGrid(const std::vector<Vec2>& position) {
    const std::vector<std::size_t> cell = CellOfEach(position);
    const std::size_t cells = *std::max_element(cell.begin(), cell.end()) + 1;
    // Counting sort by cell; v ascending keeps each cell's members in index order.
    std::vector<std::size_t> begin(cells + 1, 0);
    for (std::size_t c : cell) ++begin[c + 1];
    for (std::size_t k = 0; k < cells; ++k) begin[k + 1] += begin[k];
    std::vector<std::size_t> fill(begin.begin(), begin.end() - 1);
    order_.resize(position.size());
    for (std::size_t v = 0; v < position.size(); ++v) order_[fill[cell[v]]++] = v;
    for (std::size_t k = 0; k < cells; ++k)
      if (begin[k] < begin[k + 1]) AddCell(position, begin[k], begin[k + 1]);
    begin_.push_back(position.size());  // the kept cells' ranges are consecutive: each ends where the next begins
  }
  std::size_t cells() const { return boxes_.size(); }
  const NodeBox& box(std::size_t k) const { return boxes_[k]; }
  std::span<const std::size_t> members(std::size_t k) const {
    return {order_.data() + begin_[k], begin_[k + 1] - begin_[k]};
  }

 private:
  // Each node's cell in a grid of square cells over the nodes' box.
  static std::vector<std::size_t> CellOfEach(const std::vector<Vec2>& position) {
    constexpr std::size_t kNodesPerCell = 32;  // grid_128_10's A*: 8 356 ms, 16 328, 32 306, 64 304
    Vec2 lo = position.front(), hi = lo;
    for (const Vec2& p : position) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const Vec2 span = hi - lo;
    const double wanted = std::max<double>(1.0, static_cast<double>(position.size() / kNodesPerCell));
    const double side = std::sqrt(std::max(span.x(), 1e-12) * std::max(span.y(), 1e-12) / wanted);
    auto count = [&](double extent) { return static_cast<std::size_t>(std::clamp(std::ceil(extent / side), 1.0, 1e6)); };
    const std::size_t nx = count(span.x()), ny = count(span.y());
    auto index = [&](double offset, std::size_t size) {
      return std::min(size - 1, static_cast<std::size_t>(std::max(0.0, offset / side)));
    };
    std::vector<std::size_t> cell;
    for (const Vec2& p : position) cell.push_back(index(p.x() - lo.x(), nx) + nx * index(p.y() - lo.y(), ny));
    return cell;
  }
  void AddCell(const std::vector<Vec2>& position, std::size_t first, std::size_t last) {
    Vec2 a = position[order_[first]], b = a;
    for (std::size_t i = first; i < last; ++i) {
      a = a.cwiseMin(position[order_[i]]);
      b = b.cwiseMax(position[order_[i]]);
    }
    boxes_.push_back({0.5 * (a + b), 0.5 * (b - a)});
    begin_.push_back(first);
  }
  std::vector<std::size_t> order_, begin_;
  std::vector<NodeBox> boxes_;
};

// Distance from p to the box (0 inside).
double DistanceToBox(const Vec2& p, const NodeBox& box) {
  return ((p - box.center).cwiseAbs() - box.half).cwiseMax(0.0).norm();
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

  // A* on the visibility graph, its edges tested only when they would
  // shorten a node's path: the Euclidean distance to the goal is a
  // consistent heuristic, so the first time the goal is popped its distance
  // is the graph's shortest, as Dijkstra's over every edge would give.
  const std::size_t n = nodes.size();
  const auto start_node = static_cast<std::size_t>(s), goal_node = static_cast<std::size_t>(g);
  std::vector<Vec2> position(n);
  for (std::size_t v = 0; v < n; ++v) position[v] = nodes[v].p;
  std::vector<double> to_goal(n);
  for (std::size_t v = 0; v < n; ++v) to_goal[v] = (goal - nodes[v].p).norm();
  const NodeGrid grid(position);
  std::vector<double> cell_to_goal;  // the same for every pop
  for (std::size_t k = 0; k < grid.cells(); ++k) cell_to_goal.push_back(DistanceToBox(goal, grid.box(k)));
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  std::vector<std::size_t> pred(n, n);
  std::vector<char> closed(n, 0);
  using Entry = std::pair<double, std::size_t>;  // f = g + h, node
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  dist[start_node] = 0.0;
  open.push({(goal - start).norm(), start_node});
  int edges = 0;
  while (!open.empty()) {
    const std::size_t u = open.top().second;
    open.pop();
    if (closed[u]) continue;
    closed[u] = 1;
    if (u == goal_node) break;
    const EdgeFilter filter(nodes[u], pred[u] != n ? &nodes[pred[u]] : nullptr);
    const Vec2 at_u = nodes[u].p;
    const double dist_u = dist[u], dist_goal = dist[goal_node];
    // Cells no edge out of u can use are passed over whole: those beyond
    // the tangent and bend lines at u, and those no path through which can
    // beat the goal's current one (grid_128_10: 33653 nodes per pop before).
    // The order of the nodes within a pop does not change the search.
    for (std::size_t k = 0; k < grid.cells(); ++k) {
      const NodeBox& box = grid.box(k);
      if (!filter.MayPassIn(box)) continue;
      if (dist_u + DistanceToBox(at_u, box) + cell_to_goal[k] >= dist_goal * (1 + kRounding)) continue;
      for (const std::size_t v : grid.members(k)) {
        // The first filters read only the node's position and the search's
        // arrays; the ring neighbours only for the few that pass.
        if (closed[v]) continue;
        const double len = (position[v] - at_u).norm();
        const double through_u = dist_u + len;
        if (through_u >= dist[v]) continue;
        // No path through v can beat the goal's current one.
        if (through_u + to_goal[v] >= dist_goal) continue;
        if (!filter.PassesAtU(position[v], len) || !filter.PassesAtV(nodes[v], len)) continue;
        if (!SegmentInIndexedRegion(index, nodes[u].p, nodes[v].p, scratch)) continue;
        ++edges;
        dist[v] = through_u;
        pred[v] = u;
        open.push({through_u + to_goal[v], v});
      }
    }
  }
  result.graph_nodes = static_cast<int>(n);
  result.graph_edges = edges;
  if (!closed[goal_node]) {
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
