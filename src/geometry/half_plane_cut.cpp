#include "coopmmr/geometry/half_plane_cut.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace coopmmr::geometry {
namespace {

struct Crossing {
  double t;          // position along the line
  std::size_t edge;  // ring edge (i, i + 1) it lies on
  Vec2 x;
  bool exit;         // the ring leaves the kept side here
};

// Whether the direction d from ring vertex v points into the polygon: the
// interior of a counter-clockwise ring at v is the turn from its outgoing
// edge counter-clockwise to its incoming one.
bool PointsInside(const Vec2& v, const Vec2& prev, const Vec2& next, const Vec2& d) {
  auto angle = [&](const Vec2& w) { return std::atan2(w.y(), w.x()); };
  auto ccw_from = [](double from, double to) {
    double a = std::fmod(to - from, 2 * std::numbers::pi);
    return a < 0 ? a + 2 * std::numbers::pi : a;
  };
  const double out = angle(next - v);
  const double rel = ccw_from(out, angle(d));
  return rel > 0 && rel < ccw_from(out, angle(prev - v));
}

// The ring's crossings of the line, sorted along it so that they pair up as
// (exit, entry) stretches inside the polygon. Two crossings share a point
// only at a vertex on the line whose neighbours are both kept; their order
// then follows from whether the line beyond that vertex is inside.
std::vector<Crossing> SortedCrossings(const Ring& ring, std::size_t m, const std::vector<double>& s,
                                      const Vec2& d) {
  std::vector<Crossing> out;
  for (std::size_t i = 0; i < m; ++i) {
    const std::size_t j = (i + 1) % m;
    const bool in_i = s[i] < 0, in_j = s[j] < 0;
    if (in_i == in_j) continue;
    Vec2 x;
    if (in_i && s[j] == 0) x = ring[j];
    else if (in_j && s[i] == 0) x = ring[i];
    else x = ring[i] + (s[i] / (s[i] - s[j])) * (ring[j] - ring[i]);
    out.push_back({d.dot(x), i, x, in_i});
  }
  std::sort(out.begin(), out.end(), [](const Crossing& a, const Crossing& b) { return a.t < b.t; });
  for (std::size_t k = 0; k + 1 < out.size(); ++k) {
    if (out[k].x != out[k + 1].x || out[k].exit == out[k + 1].exit) continue;
    const Crossing& exit = out[k].exit ? out[k] : out[k + 1];
    const std::size_t v = (exit.edge + 1) % m;
    const bool line_goes_on_inside = PointsInside(ring[v], ring[exit.edge], ring[(v + 1) % m], d);
    // Inside beyond the vertex: the entry closes the stretch before it and
    // the exit opens the one after; outside: the two bound an empty stretch.
    if (out[k].exit == line_goes_on_inside) std::swap(out[k], out[k + 1]);
  }
  return out;
}

}  // namespace

std::optional<MultiPolygon> CutByHalfPlane(const Polygon& polygon, const Vec2& n, double c) {
  if (!polygon.inners().empty() || polygon.outer().size() < 4) return std::nullopt;
  const Ring& ring = polygon.outer();
  const std::size_t m = ring.size() - 1;  // closed: the last point repeats the first
  std::vector<double> s(m);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < m; ++i) {
    s[i] = n.dot(ring[i]) - c;
    kept += s[i] < 0;
  }
  if (kept == m) return MultiPolygon{polygon};
  if (kept == 0) return MultiPolygon{};
  const Vec2 d(-n.y(), n.x());  // along the line, the kept side on its right
  const std::vector<Crossing> crossings = SortedCrossings(ring, m, s, d);
  if (crossings.size() % 2) return std::nullopt;
  std::vector<std::size_t> at_edge(m, crossings.size());
  for (std::size_t k = 0; k < crossings.size(); ++k) {
    if (crossings[k].exit != (k % 2 == 0)) return std::nullopt;  // not (exit, entry) pairs: not simple
    at_edge[crossings[k].edge] = k;
  }
  MultiPolygon pieces;
  std::vector<bool> traced(crossings.size(), false);
  for (std::size_t first = 1; first < crossings.size(); first += 2) {
    if (traced[first]) continue;
    Ring piece;
    std::size_t entry = first, steps = 0;
    do {
      traced[entry] = true;
      piece.push_back(crossings[entry].x);
      std::size_t v = (crossings[entry].edge + 1) % m;
      while (at_edge[v] == crossings.size()) {  // kept vertices up to the next crossing, an exit
        piece.push_back(ring[v]);
        v = (v + 1) % m;
        if (++steps > m) return std::nullopt;
      }
      piece.push_back(ring[v]);
      const std::size_t exit = at_edge[v];
      if (!crossings[exit].exit) return std::nullopt;
      piece.push_back(crossings[exit].x);
      entry = exit + 1;  // along the line to the exit's partner
      if (++steps > m + crossings.size()) return std::nullopt;
    } while (entry != first);
    piece.push_back(piece.front());
    Polygon p;
    p.outer() = std::move(piece);
    if (bg::area(p) > 0) pieces.push_back(std::move(p));
  }
  return pieces;
}

}  // namespace coopmmr::geometry
