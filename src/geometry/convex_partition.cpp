#include "coopmmr/geometry/convex_partition.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "coopmmr/geometry/polygon.hpp"

namespace coopmmr::geometry {
namespace {

constexpr double kSame = 1e-12;      // m: coincident points, and a vertex this near the line through its neighbours
constexpr double kStraight = 1e-12;  // sine of a turn that counts as going straight on

double Turn(const Vec2& prev, const Vec2& at, const Vec2& next) {
  const Vec2 a = at - prev, b = next - at;
  return Cross(a, b) / std::max(a.norm() * b.norm(), 1e-300);
}

// Counter-clockwise, without repeated points or vertices on a straight stretch.
VertexList Prepared(const VertexList& in) {
  if (in.size() < 3) return {};
  Polygon p = ToPolygon(in);  // closed and counter-clockwise
  RemoveCollinear(p.outer(), kSame);
  return OpenVertices(p.outer());
}

bool InClosedTriangle(const Vec2& x, const Vec2& a, const Vec2& b, const Vec2& c) {
  return Orient(a, b, x) >= 0 && Orient(b, c, x) >= 0 && Orient(c, a, x) >= 0;
}

using Piece = std::vector<std::size_t>;  // indices into the prepared vertices, counter-clockwise

// Ear clipping: an ear is a strictly convex corner whose triangle holds no
// other remaining vertex, not even on its boundary.
std::optional<std::vector<Piece>> Triangulate(const VertexList& v) {
  std::vector<std::size_t> left(v.size());
  std::iota(left.begin(), left.end(), 0);
  std::vector<Piece> triangles;
  while (left.size() > 3) {
    const std::size_t m = left.size();
    bool clipped = false;
    for (std::size_t k = 0; k < m && !clipped; ++k) {
      const std::size_t a = left[(k + m - 1) % m], b = left[k], c = left[(k + 1) % m];
      if (Turn(v[a], v[b], v[c]) <= kStraight) continue;
      const bool empty = std::none_of(left.begin(), left.end(), [&](std::size_t j) {
        return j != a && j != b && j != c && InClosedTriangle(v[j], v[a], v[b], v[c]);
      });
      if (!empty) continue;
      triangles.push_back({a, b, c});
      left.erase(left.begin() + static_cast<std::ptrdiff_t>(k));
      clipped = true;
    }
    if (!clipped) return std::nullopt;
  }
  if (Turn(v[left[0]], v[left[1]], v[left[2]]) <= kStraight) return std::nullopt;
  triangles.push_back(left);
  return triangles;
}

// Where piece p has the edge (a, b): the index of a, or p.size().
std::size_t EdgeAt(const Piece& p, std::size_t a, std::size_t b) {
  for (std::size_t k = 0; k < p.size(); ++k)
    if (p[k] == a && p[(k + 1) % p.size()] == b) return k;
  return p.size();
}

bool IsConvex(const Piece& p, const VertexList& v) {
  const std::size_t n = p.size();
  for (std::size_t k = 0; k < n; ++k)
    if (Turn(v[p[(k + n - 1) % n]], v[p[k]], v[p[(k + 1) % n]]) < -kStraight) return false;
  return true;
}

// p and q joined along their shared edge: p's edge (a, b) is q's (b, a).
// p from b round to a, then q from a round to b without its ends.
Piece Joined(const Piece& p, std::size_t at_p, const Piece& q, std::size_t at_q) {
  Piece out;
  for (std::size_t k = 1; k <= p.size(); ++k) out.push_back(p[(at_p + k) % p.size()]);
  for (std::size_t k = 2; k < q.size(); ++k) out.push_back(q[(at_q + k) % q.size()]);
  return out;
}

// Removes the diagonals whose two sides together are convex, until none is.
void MergeConvex(std::vector<Piece>& pieces, const VertexList& v) {
  for (bool merged = true; merged;) {
    merged = false;
    for (std::size_t i = 0; i < pieces.size() && !merged; ++i)
      for (std::size_t j = i + 1; j < pieces.size() && !merged; ++j)
        for (std::size_t k = 0; k < pieces[i].size() && !merged; ++k) {
          const std::size_t a = pieces[i][k], b = pieces[i][(k + 1) % pieces[i].size()];
          const std::size_t at_j = EdgeAt(pieces[j], b, a);
          if (at_j == pieces[j].size()) continue;
          Piece joined = Joined(pieces[i], k, pieces[j], at_j);
          if (!IsConvex(joined, v)) continue;
          pieces[i] = std::move(joined);
          pieces.erase(pieces.begin() + static_cast<std::ptrdiff_t>(j));
          merged = true;
        }
  }
}

bool Adjacent(const Piece& p, const Piece& q) {
  for (std::size_t k = 0; k < p.size(); ++k)
    if (EdgeAt(q, p[(k + 1) % p.size()], p[k]) != q.size()) return true;
  return false;
}

// The pieces reordered so that each shares an edge with one before it.
std::vector<Piece> InTouchingOrder(std::vector<Piece> pieces) {
  std::vector<Piece> out;
  out.push_back(std::move(pieces.front()));
  pieces.erase(pieces.begin());
  for (std::size_t k = 0; k < out.size(); ++k)
    for (std::size_t j = 0; j < pieces.size();) {
      if (Adjacent(out[k], pieces[j])) {
        out.push_back(std::move(pieces[j]));
        pieces.erase(pieces.begin() + static_cast<std::ptrdiff_t>(j));
      } else {
        ++j;
      }
    }
  return out;
}

}  // namespace

std::optional<std::vector<VertexList>> ConvexPartition(const VertexList& vertices) {
  const VertexList v = Prepared(vertices);
  if (v.size() < 3) return std::nullopt;
  std::optional<std::vector<Piece>> pieces = Triangulate(v);
  if (!pieces) return std::nullopt;
  MergeConvex(*pieces, v);
  std::vector<VertexList> out;
  for (const Piece& p : InTouchingOrder(std::move(*pieces))) {
    VertexList piece;
    for (std::size_t k : p) piece.push_back(v[k]);
    out.push_back(std::move(piece));
  }
  return out;
}

}  // namespace coopmmr::geometry
