#include "coopmmr/geometry/polygon_union.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "coopmmr/geometry/polygon.hpp"

namespace coopmmr::geometry {
namespace {

// Each boundary as its vertices plus, per edge, the points where the other
// boundary meets it, as positions along the edge.
struct Boundary {
  VertexList v;
  std::vector<std::vector<std::pair<double, Vec2>>> splits;  // per edge (v[i], v[i + 1])
};

Boundary Open(const Polygon& p) {
  Boundary b;
  b.v = OpenVertices(p.outer());
  b.splits.resize(b.v.size());
  return b;
}

double Along(const Vec2& x, const Vec2& p, const Vec2& q) { return (x - p).dot(q - p) / (q - p).squaredNorm(); }

// Whether x lies on [p, q] within tol (and strictly between the ends by
// more than tol: an end is a vertex, split already).
bool Inside(const Vec2& x, const Vec2& p, const Vec2& q, double tol) {
  const double len = (q - p).norm();
  if (len <= 2 * tol) return false;
  const double s = (x - p).dot(q - p) / len;
  return s > tol && s < len - tol && std::abs(Cross(q - p, x - p)) / len <= tol;
}

// Splits edge i of a and edge j of b where they meet.
void SplitPair(Boundary& a, std::size_t i, Boundary& b, std::size_t j, double tol) {
  const Vec2 &p0 = a.v[i], &p1 = a.v[(i + 1) % a.v.size()];
  const Vec2 &q0 = b.v[j], &q1 = b.v[(j + 1) % b.v.size()];
  if (std::max(p0.x(), p1.x()) + tol < std::min(q0.x(), q1.x()) ||
      std::max(q0.x(), q1.x()) + tol < std::min(p0.x(), p1.x()) ||
      std::max(p0.y(), p1.y()) + tol < std::min(q0.y(), q1.y()) ||
      std::max(q0.y(), q1.y()) + tol < std::min(p0.y(), p1.y()))
    return;
  bool touched = false;
  for (const Vec2* q : {&q0, &q1})
    if (Inside(*q, p0, p1, tol)) {
      a.splits[i].emplace_back(Along(*q, p0, p1), *q);
      touched = true;
    }
  for (const Vec2* p : {&p0, &p1})
    if (Inside(*p, q0, q1, tol)) {
      b.splits[j].emplace_back(Along(*p, q0, q1), *p);
      touched = true;
    }
  if (touched) return;  // collinear overlap or a T: the vertices are the meeting points
  const double lp = (p1 - p0).norm(), lq = (q1 - q0).norm();
  if (lp <= tol || lq <= tol) return;
  // Signed distances of each segment's ends from the other's line.
  const double d0 = Cross(p1 - p0, q0 - p0) / lp, d1 = Cross(p1 - p0, q1 - p0) / lp;
  const double e0 = Cross(q1 - q0, p0 - q0) / lq, e1 = Cross(q1 - q0, p1 - q0) / lq;
  const bool crosses = ((d0 > tol && d1 < -tol) || (d0 < -tol && d1 > tol)) &&
                       ((e0 > tol && e1 < -tol) || (e0 < -tol && e1 > tol));
  if (!crosses) return;
  const Vec2 x = p0 + (e0 / (e0 - e1)) * (p1 - p0);
  a.splits[i].emplace_back(e0 / (e0 - e1), x);
  b.splits[j].emplace_back(Along(x, q0, q1), x);
}

// Points within tol of each other get one index. Only points inside `near`
// (the two polygons' common box, widened by tol) can meet a point of the
// other polygon, so only they are searched for, linearly: the unions here
// have tens to a few hundred points near each other, and a grid of cells
// cost paper_sim's cold plan more in allocations than it saved.
class PointIndex {
 public:
  PointIndex(double tol, const Box& near) : tol_(tol), near_(near) {}
  std::size_t Of(const Vec2& x) {
    const bool searched = bg::covered_by(x, near_);
    if (searched)
      for (std::size_t k : searched_)
        if ((points_[k] - x).squaredNorm() <= tol_ * tol_) return k;
    points_.push_back(x);
    if (searched) searched_.push_back(points_.size() - 1);
    return points_.size() - 1;
  }
  const Vec2& operator[](std::size_t k) const { return points_[k]; }
  std::size_t size() const { return points_.size(); }

 private:
  double tol_;
  Box near_;
  VertexList points_;
  std::vector<std::size_t> searched_;
};

// The boundary as a closed sequence of point indices: vertices and splits
// in order, repeats dropped.
// `owners` marks which polygons (bit 1 for a, 2 for b) have the point as a
// vertex of their own.
std::vector<std::size_t> Chain(Boundary& b, PointIndex& index, unsigned owner, std::vector<unsigned>& owners) {
  std::vector<std::size_t> chain;
  auto add = [&](const Vec2& x, bool is_vertex) {
    const std::size_t k = index.Of(x);
    if (k >= owners.size()) owners.resize(k + 1, 0);
    if (is_vertex) owners[k] |= owner;
    if (chain.empty() || chain.back() != k) chain.push_back(k);
  };
  for (std::size_t i = 0; i < b.v.size(); ++i) {
    add(b.v[i], true);
    std::sort(b.splits[i].begin(), b.splits[i].end(), [](const auto& l, const auto& r) { return l.first < r.first; });
    for (const auto& [t, x] : b.splits[i]) add(x, false);
  }
  while (chain.size() > 1 && chain.back() == chain.front()) chain.pop_back();
  return chain;
}

// Where x lies against the ring v: inside (crossing number odd), outside,
// or within tol of its boundary (kNear).
enum class Side { kInside, kOutside, kNear };

Side Locate(const VertexList& v, const Box& box, const Vec2& x, double tol) {
  if (!bg::covered_by(x, box)) return Side::kOutside;  // box: v's, widened by tol
  bool in = false;
  for (std::size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) {
    const Vec2 &p = v[j], &q = v[i];
    if (std::min(p.x(), q.x()) - tol <= x.x() && x.x() <= std::max(p.x(), q.x()) + tol &&
        std::min(p.y(), q.y()) - tol <= x.y() && x.y() <= std::max(p.y(), q.y()) + tol &&
        DistanceToSegment(x, p, q) <= tol)
      return Side::kNear;
    if ((q.y() > x.y()) != (p.y() > x.y()) && x.x() < p.x() + (x.y() - p.y()) / (q.y() - p.y()) * (q.x() - p.x()))
      in = !in;
  }
  return in ? Side::kInside : Side::kOutside;
}

struct Edge {
  std::size_t from, to;
};

constexpr std::size_t kNone = static_cast<std::size_t>(-1);

// Each point's successor along the chain; empty when the chain passes a
// point twice (a boundary pinched by the merging of near points).
std::vector<std::size_t> Successors(const std::vector<std::size_t>& chain, std::size_t points) {
  std::vector<std::size_t> next(points, kNone);
  for (std::size_t k = 0; k < chain.size(); ++k) {
    if (next[chain[k]] != kNone) return {};
    next[chain[k]] = chain[(k + 1) % chain.size()];
  }
  return next;
}

// Which pieces of one boundary bound the result, by where they lie against
// the other polygon; `reverse` turns the kept ones round.
struct Keep {
  bool outside, inside, shared_same, shared_opposite, reverse;
};
constexpr Keep kUnionOfA{true, false, true, false, false};
constexpr Keep kUnionOfB{true, false, false, false, false};  // shared pieces come from A
constexpr Keep kDifferenceOfA{true, false, false, true, false};
constexpr Keep kDifferenceOfB{false, true, false, false, true};

// The pieces of `own` (its chain) that `keep` keeps; false when a piece
// cannot be classified.
bool KeepPieces(const std::vector<std::size_t>& own, const std::vector<std::size_t>& other_next,
                const VertexList& other, const Box& other_box, const PointIndex& index, const Keep& keep, double tol,
                std::vector<Edge>& kept) {
  // The side changes only where the boundary meets the other's, at a point
  // of the other's chain (every crossing, touch and vertex within tol of it
  // is one); from any other point the next piece is on the previous side.
  std::optional<Side> side;
  for (std::size_t k = 0; k < own.size(); ++k) {
    const std::size_t from = own[k], to = own[(k + 1) % own.size()];
    if (other_next[from] != kNone) side.reset();
    bool take = false;
    if (other_next[from] == to) {
      take = keep.shared_same;
    } else if (other_next[to] == from) {
      take = keep.shared_opposite;
    } else {
      if (!side) side = Locate(other, other_box, 0.5 * (index[from] + index[to]), tol);
      if (*side == Side::kNear) return false;
      take = *side == Side::kOutside ? keep.outside : keep.inside;
    }
    if (take) kept.push_back(keep.reverse ? Edge{to, from} : Edge{from, to});
  }
  return true;
}

// The kept pieces linked into rings; empty when a point has two leaving it.
std::vector<std::vector<std::size_t>> Link(const std::vector<Edge>& edges, std::size_t points) {
  std::vector<std::size_t> next(points, kNone);
  for (const Edge& e : edges) {
    if (next[e.from] != kNone) return {};
    next[e.from] = e.to;
  }
  std::vector<std::vector<std::size_t>> rings;
  std::vector<bool> used(points, false);
  for (const Edge& e : edges) {
    if (used[e.from]) continue;
    std::vector<std::size_t> ring;
    for (std::size_t k = e.from; !used[k]; k = next[k]) {
      if (next[k] == kNone) return {};  // a piece that leads nowhere
      used[k] = true;
      ring.push_back(k);
    }
    if (next[ring.back()] != ring.front()) return {};  // joined another ring midway
    rings.push_back(std::move(ring));
  }
  return rings;
}

// The ring through the linked points, less those where it goes straight on
// that are not one polygon's own vertex: splits (a vertex of one polygon on
// an edge of the other, inside the union) and vertices both share on a
// straight stretch. They bound nothing, and Boost's overlay leaves them out.
Ring ToRing(const std::vector<std::size_t>& ids, const PointIndex& index, const std::vector<unsigned>& owners,
            double tol) {
  Ring r;
  const std::size_t n = ids.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2 &prev = r.empty() ? index[ids[(k + n - 1) % n]] : r.back(), &x = index[ids[k]];
    const Vec2& next = index[ids[(k + 1) % n]];
    const double span = (next - prev).norm();
    const bool own_vertex = owners[ids[k]] == 1 || owners[ids[k]] == 2;
    if (!own_vertex && span > tol && std::abs(Cross(next - prev, x - prev)) <= tol * span) continue;
    r.push_back(x);
  }
  if (!r.empty()) r.push_back(r.front());
  return r;
}

// The rings of a's and b's kept pieces, or nullopt where UniteSimplePolygons
// says.
std::optional<std::vector<Ring>> OverlayRings(const Polygon& a, const Polygon& b, const Keep& keep_a,
                                              const Keep& keep_b, double tolerance) {
  if (!a.inners().empty() || !b.inners().empty() || a.outer().size() < 4 || b.outer().size() < 4) return std::nullopt;
  Boundary ba = Open(a), bb = Open(b);
  const Vec2 pad(tolerance, tolerance);
  auto widened = [&](const Polygon& p) {
    const Box box = bg::return_envelope<Box>(p);
    return Box(box.min_corner() - pad, box.max_corner() + pad);
  };
  const Box box_a = widened(a), box_b = widened(b);
  // Only the edges of a that reach b's box can meet b (a large free-space
  // piece less one small obstacle: most of its edges are far away).
  for (std::size_t i = 0; i < ba.v.size(); ++i) {
    const Vec2 &p = ba.v[i], &q = ba.v[(i + 1) % ba.v.size()];
    if (bg::disjoint(Box(p.cwiseMin(q), p.cwiseMax(q)), box_b)) continue;
    for (std::size_t j = 0; j < bb.v.size(); ++j) SplitPair(ba, i, bb, j, tolerance);
  }
  Box common;
  if (!bg::intersection(box_a, box_b, common)) common = Box(Vec2(1, 1), Vec2(0, 0));  // empty: nothing searched
  PointIndex index(tolerance, common);
  std::vector<unsigned> owners;
  const std::vector<std::size_t> ca = Chain(ba, index, 1, owners), cb = Chain(bb, index, 2, owners);
  if (ca.size() < 3 || cb.size() < 3) return std::nullopt;
  const std::vector<std::size_t> next_a = Successors(ca, index.size()), next_b = Successors(cb, index.size());
  if (next_a.empty() || next_b.empty()) return std::nullopt;
  std::vector<Edge> kept;
  if (!KeepPieces(ca, next_b, bb.v, box_b, index, keep_a, tolerance, kept)) return std::nullopt;
  if (!KeepPieces(cb, next_a, ba.v, box_a, index, keep_b, tolerance, kept)) return std::nullopt;
  if (kept.empty()) return std::vector<Ring>{};
  const std::vector<std::vector<std::size_t>> linked = Link(kept, index.size());
  if (linked.empty()) return std::nullopt;
  std::vector<Ring> rings;
  for (const auto& ids : linked) {
    rings.push_back(ToRing(ids, index, owners, tolerance));
    if (rings.back().size() < 4) return std::nullopt;
  }
  return rings;
}

bool IsOuter(const Ring& r) { return SignedArea(OpenVertices(r)) > 0; }

}  // namespace

std::optional<Polygon> UniteSimplePolygons(const Polygon& a, const Polygon& b, double tolerance) {
  std::optional<std::vector<Ring>> rings = OverlayRings(a, b, kUnionOfA, kUnionOfB, tolerance);
  if (!rings || rings->empty()) return std::nullopt;
  Polygon out;
  bool have_outer = false;
  for (Ring& r : *rings) {
    if (IsOuter(r)) {
      if (have_outer) return std::nullopt;  // A and B apart
      out.outer() = std::move(r);
      have_outer = true;
    } else {
      out.inners().push_back(std::move(r));
    }
  }
  if (!have_outer) return std::nullopt;
  return out;
}

std::optional<MultiPolygon> SubtractSimplePolygon(const Polygon& a, const Polygon& b, double tolerance) {
  std::optional<std::vector<Ring>> rings = OverlayRings(a, b, kDifferenceOfA, kDifferenceOfB, tolerance);
  if (!rings) return std::nullopt;
  MultiPolygon out;
  std::vector<Ring> holes;
  for (Ring& r : *rings) {
    if (IsOuter(r)) out.emplace_back().outer() = std::move(r);
    else holes.push_back(std::move(r));
  }
  if (holes.empty()) return out;
  if (out.size() != 1) return std::nullopt;  // which piece holds which hole: left to the overlay
  out.front().inners() = std::move(holes);
  return out;
}

}  // namespace coopmmr::geometry
