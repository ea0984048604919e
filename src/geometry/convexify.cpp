#include "coopmmr/geometry/convexify.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <sstream>
#include <fmt/format.h>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include "coopmmr/geometry/half_plane_cut.hpp"
#include "coopmmr/geometry/polygon.hpp"

namespace coopmmr::geometry {
namespace {

constexpr double kCutInset = 1e-9;    // m
constexpr double kSameVertex = 1e-9;  // m
constexpr double kSliver = 1e-9;      // m: edges and bumps below this are rounding
constexpr double kTurn = 1e-9;        // rad

// Removes rounding debris (spikes, near-duplicate points, near-straight vertices)
// that Boost's clipping leaves where a cut passes through a vertex.
void CleanRings(Polygon& poly) {
  bg::remove_spikes(poly);  // zero-width antennas where a ring doubles back
  RemoveCollinear(poly.outer(), kSliver);
  for (Ring& h : poly.inners()) RemoveCollinear(h, kSliver);
}

std::string WktOf(const Polygon& p) {
  std::ostringstream out;
  out.precision(17);
  out << bg::wkt(p);
  return out.str();
}

// The convex polygon { x in box : n.x <= c } (Sutherland-Hodgman on a box).
Polygon HalfPlaneInBox(const Vec2& n, double c, const Box& box) {
  const Vec2& lo = box.min_corner();
  const Vec2& hi = box.max_corner();
  return ToPolygon(ClipToHalfPlane({lo, {hi.x(), lo.y()}, hi, {lo.x(), hi.y()}}, n, c));
}

// The line through a concave corner on the segment: its normal points into
// the corner's blocked cone as squarely as the segment allows.
Vec2 NormalOnSegment(const Corner& c, const Vec2& p0, const Vec2& p1) {
  const Vec2 m = ((c.prev - c.p).normalized() + (c.next - c.p).normalized());
  const Vec2 bisector = m.norm() > 1e-12 ? m.normalized() : Perp(c.next - c.p).normalized();
  std::vector<Vec2> candidates{bisector};
  for (const Vec2* q : {&p0, &p1}) {
    const Vec2 r = *q - c.p;
    if (r.norm() > 1e-12) {
      candidates.push_back(Perp(r).normalized());
      candidates.push_back(-Perp(r).normalized());
    }
  }
  auto keeps_segment = [&](const Vec2& n) {
    return n.dot(p0 - c.p) <= 1e-12 && n.dot(p1 - c.p) <= 1e-12;
  };
  Vec2 best = Perp(p1 - p0).normalized();
  double best_score = -std::numeric_limits<double>::infinity();
  for (const Vec2& n : candidates) {
    if (keeps_segment(n) && n.dot(bisector) > best_score) {
      best_score = n.dot(bisector);
      best = n;
    }
  }
  // A segment lying on the cut line (it runs along an obstacle edge) would
  // make the line overlap that edge, which Boost's overlay mishandles; turn
  // the line about x* by a hair so the segment lies strictly inside.
  // Only where x* ends the segment: a segment passing through x* must stay
  // on the line on both sides.
  const bool at_end = std::min((p0 - c.p).norm(), (p1 - c.p).norm()) <= 1e-12;
  const Vec2& far = (p0 - c.p).norm() > (p1 - c.p).norm() ? p0 : p1;
  const Vec2 r = far - c.p;
  if (at_end && r.norm() > 1e-12 && std::abs(best.dot(r)) <= 1e-12 * r.norm()) {
    for (double turn : {kTurn, -kTurn}) {
      const Vec2 n = Eigen::Rotation2D<double>(turn) * best;
      if (n.dot(r) < 0) return n;
    }
  }
  return best;
}

// Kappa_0 of Algorithm 2: semi-major a along the segment, b from the concave
// vertex touched first. Grows a as Algorithm 2 does while no vertex fits.
std::optional<Ellipse> BaseEllipse(const std::vector<Vec2>& candidates, const Vec2& p0, const Vec2& p1,
                                   double r_f, double eps) {
  if (candidates.empty()) return std::nullopt;
  Ellipse e;
  e.center = 0.5 * (p0 + p1);
  const double len = (p1 - p0).norm();
  e.major_axis = len > 1e-12 ? Vec2((p1 - p0) / len) : Vec2::UnitX();
  if (len <= 1e-12) {
    // A point has no direction: an ellipse along an arbitrary axis, grown
    // until a far corner fits, is thin and gives near-parallel tangents (a
    // band 1.76 m wide about eight_robots' goal, narrower than its
    // formation). The circle through the nearest concave vertex instead.
    double nearest = std::numeric_limits<double>::infinity();
    for (const Vec2& v : candidates) nearest = std::min(nearest, (v - e.center).norm());
    if (!(nearest > 0.0) || !std::isfinite(nearest)) return std::nullopt;
    e.a = e.b = nearest;
    return e;
  }
  e.a = std::max(0.5 * len + r_f, 1e-9);
  for (int grow = 0; grow < 64; ++grow) {
    double best_b = std::numeric_limits<double>::infinity();
    double nearest = std::numeric_limits<double>::infinity();
    for (const Vec2& v : candidates) {
      const Vec2 l = e.ToLocal(v);
      nearest = std::min(nearest, l.norm());
      if (std::abs(l.x()) >= e.a * (1.0 - eps) || std::abs(l.y()) <= 0.0) continue;
      best_b = std::min(best_b, std::abs(l.y()) / std::sqrt(1.0 - (l.x() / e.a) * (l.x() / e.a)));
    }
    if (std::isfinite(best_b)) {
      e.b = best_b;
      return e;
    }
    e.a = std::max(1.5 * nearest, 2.0 * e.a);
  }
  return std::nullopt;
}

Polygon KeepPieceWithSegment(const MultiPolygon& pieces, const Vec2& p0, const Vec2& p1) {
  if (pieces.size() == 1) return pieces.front();  // HoldsSegment judges it
  const Vec2 mid = 0.5 * (p0 + p1);
  const Polygon* best = nullptr;
  double best_d = std::numeric_limits<double>::infinity();
  for (const Polygon& piece : pieces) {
    const double d = bg::distance(mid, piece) + bg::distance(p0, piece) + bg::distance(p1, piece);
    if (d < best_d) {
      best_d = d;
      best = &piece;
    }
  }
  return best ? *best : Polygon{};
}

bool HoldsSegment(const Polygon& poly, const Vec2& p0, const Vec2& p1) {
  if (poly.outer().size() < 4) return false;
  for (const Vec2& x : {p0, p1, Vec2(0.5 * (p0 + p1))})
    if (!bg::covered_by(x, poly) && bg::distance(x, poly) > kSliver) return false;
  return true;
}

// The chosen cut first, then the same line turned both ways about x*, then
// the lines through x* along and across the segment.
std::vector<Vec2> CutCandidates(const Corner& c, const Vec2& chosen, const Vec2& p0, const Vec2& p1) {
  std::vector<Vec2> out{chosen};
  for (double turn : {1e-6, -1e-6}) out.push_back(Eigen::Rotation2D<double>(turn) * chosen);
  const Vec2 along = (p1 - p0).norm() > 1e-12 ? Vec2((p1 - p0).normalized()) : Vec2::UnitX();
  for (const Vec2& n : {Perp(along), Vec2(-Perp(along)), along, Vec2(-along)})
    if (n.dot(chosen) > -1e-12 || (c.p - p0).norm() < 1e-12 || (c.p - p1).norm() < 1e-12) out.push_back(n);
  return out;
}

HPolygon ToHPolygon(Polygon poly) {
  RemoveCollinear(poly.outer(), 1e-10);
  VertexList v = OpenVertices(poly.outer());
  if (SignedArea(v) < 0) std::reverse(v.begin(), v.end());
  return HPolygon::FromConvexVertices(v);
}

// The next cut: a concave vertex on the segment first (its separating line),
// else the vertex nearest in the base ellipse's metric (its tangent). Fixes
// the base ellipse on first use. nullopt when no ellipse fits.
struct Cut {
  const Corner* corner;
  Vec2 normal;
};

std::optional<Cut> ChooseCut(const std::vector<Corner>& corners, const Vec2& p0, const Vec2& p1, double r_f,
                             const ConvexifyOptions& options, std::optional<Ellipse>& base) {
  for (const Corner& c : corners)
    if (DistanceToSegment(c.p, p0, p1) <= options.on_segment_tolerance) return Cut{&c, NormalOnSegment(c, p0, p1)};
  if (!base) {
    std::vector<Vec2> pts;
    for (const Corner& c : corners) pts.push_back(c.p);
    base = BaseEllipse(pts, p0, p1, r_f, options.epsilon);
    if (!base) return std::nullopt;
  }
  const Corner* nearest = nullptr;
  double best = std::numeric_limits<double>::infinity();
  for (const Corner& c : corners) {
    const double m = base->Metric(c.p);
    if (m < best) {
      best = m;
      nearest = &c;
    }
  }
  if (nearest == nullptr) return Cut{&corners.front(), NormalOnSegment(corners.front(), p0, p1)};  // NaN metrics
  return Cut{nearest, base->OutwardNormal(nearest->p)};
}

// The piece of `current` holding the segment on the kept side of a line
// through the cut's vertex. The line sits a hair inside the vertex when the
// segment allows, so rounding cannot leave the vertex (or a sliver beside
// it) on the kept side; should Boost's overlay lose the piece on a
// near-degenerate input, other lines through the vertex are tried. Empty
// when every line fails.
Polygon MakeCut(const Polygon& current, const Cut& cut, const Vec2& p0, const Vec2& p1, const Box& box,
                std::vector<HalfPlane>& made) {
  for (const Vec2& n : CutCandidates(*cut.corner, cut.normal, p0, p1)) {
    double offset = n.dot(cut.corner->p);
    const double segment_reach = std::max(n.dot(p0), n.dot(p1));
    if (offset - segment_reach > 2 * kCutInset) offset -= kCutInset;
    if (segment_reach > offset + 1e-12) continue;  // would cut the segment
    std::optional<MultiPolygon> cut_pieces = CutByHalfPlane(current, n, offset);
    MultiPolygon pieces;
    if (cut_pieces) pieces = std::move(*cut_pieces);
    else bg::intersection(current, HalfPlaneInBox(n, offset, box), pieces);  // holes, or not simple
    Polygon kept = KeepPieceWithSegment(pieces, p0, p1);
    CleanRings(kept);
    if (HoldsSegment(kept, p0, p1)) {
      made.push_back({n, offset, cut.corner->p});
      return kept;
    }
  }
  return {};
}

}  // namespace

ConvexifyResult ConvexifyAroundSegment(const Polygon& polygon, const Vec2& p0, const Vec2& p1, double r_f,
                                       const ConvexifyOptions& options) {
  const Vec2 mid = 0.5 * (p0 + p1);
  if (!bg::covered_by(mid, polygon) && bg::distance(mid, polygon) > kSliver)
    throw std::invalid_argument("ConvexifyAroundSegment: the segment is not inside the polygon");
  Box box;
  bg::envelope(polygon, box);
  bg::expand(box, Box(box.min_corner() - Vec2(1, 1), box.max_corner() + Vec2(1, 1)));

  ConvexifyResult result;
  Polygon current = polygon;
  std::optional<Ellipse> base;
  std::vector<Vec2> used;  // corners already cut at: each is cut once
  std::string failure;
  const std::size_t cap = 4 * (bg::num_points(polygon) + 4);
  for (std::size_t iter = 0; iter < cap; ++iter) {
    std::vector<Corner> corners = ReflexCorners(current, options.straight_tolerance);
    std::erase_if(corners, [&](const Corner& c) {
      return std::any_of(used.begin(), used.end(), [&](const Vec2& u) { return (u - c.p).norm() < kSameVertex; });
    });
    if (corners.empty()) {
      result.converged = true;
      break;
    }
    const std::optional<Cut> cut = ChooseCut(corners, p0, p1, r_f, options, base);
    if (!cut) {
      failure = "no ellipse fits the concave vertices";
      break;
    }
    used.push_back(cut->corner->p);
    current = MakeCut(current, *cut, p0, p1, box, result.cuts);
    if (current.outer().empty()) {
      failure = fmt::format("every cut at ({}, {}) lost the piece holding the segment", cut->corner->p.x(),
                            cut->corner->p.y());
      break;
    }
  }
  if (base) result.base_ellipse = *base;
  if (!result.converged) {
    if (failure.empty()) failure = fmt::format("{} cuts left concave vertices", result.cuts.size());
    throw std::runtime_error(fmt::format("ConvexifyAroundSegment from ({}, {}) to ({}, {}): {}", p0.x(), p0.y(),
                                         p1.x(), p1.y(), failure));
  }
  try {
    result.region = ToHPolygon(current);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(fmt::format("ConvexifyAroundSegment from ({}, {}) to ({}, {}): {} in {}", p0.x(), p0.y(),
                                         p1.x(), p1.y(), e.what(), WktOf(current)));
  }
  return result;
}

}  // namespace coopmmr::geometry
