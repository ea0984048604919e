#include "coopmmr/geometry/cell_cover.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

#include "coopmmr/geometry/dilation.hpp"
#include "coopmmr/geometry/polygon.hpp"

namespace coopmmr::geometry {

Box CellGrid::Cell(int col, int row) const {
  const Vec2 lo = origin + resolution * Vec2(col, row);
  return {lo, lo + Vec2(resolution, resolution)};
}

Box CellGrid::Extent() const { return {origin, origin + resolution * Vec2(cols, rows)}; }

long CellGrid::CountBlocked() const {
  return static_cast<long>(std::count_if(blocked.begin(), blocked.end(), [](std::uint8_t b) { return b != 0; }));
}

namespace {

// Until the end, everything is in corner units: the point (i, j) is the cell
// corner origin + h (i, j), so traced boundaries have integer coordinates.
using Contour = std::vector<cv::Point>;

// Pixel (x, y) stands for corner (x - 1, y - 1) and is set when one of the
// up to four cells meeting there is blocked. An 8-connected boundary through
// set corners encloses each blocked cell whole; where it steps diagonally it
// cuts off half of a cell whose four neighbours of that corner are all free,
// so only free area is gained or lost. The frame of unset pixels lets
// findContours see every component's border.
cv::Mat CornerLattice(const CellGrid& g) {
  const cv::Mat flags(g.rows, g.cols, CV_8U, const_cast<std::uint8_t*>(g.blocked.data()));
  cv::Mat cells, padded, lattice;
  cv::compare(flags, 0, cells, cv::CMP_GT);
  cv::copyMakeBorder(cells, padded, 2, 2, 2, 2, cv::BORDER_CONSTANT, cv::Scalar(0));
  // dst(y, x) = max of src(y..y+1, x..x+1): cells (x-2..x-1, y-2..y-1) meet at corner (x-1, y-1).
  cv::dilate(padded, lattice, cv::Mat::ones(2, 2, CV_8U), cv::Point(0, 0));
  return lattice;
}

Ring ToRing(const Contour& c) {
  Ring r;
  for (const cv::Point& p : c) r.push_back(Vec2(p.x, p.y));
  if (!r.empty()) r.push_back(r.front());
  return r;
}

Polygon OneRing(const Ring& ring) {
  Polygon p;
  p.outer() = ring;
  bg::correct(p);
  return p;
}

// The exact union of the blocked cells in [x0, x1) x [y0, y1) (corner
// units), from their rows' runs: for a component whose traced boundary
// touches itself, which Boost would not take as a polygon.
MultiPolygon CellsIn(const CellGrid& g, int x0, int y0, int x1, int y1) {
  std::vector<Polygon> runs;
  for (int row = std::max(0, y0); row < std::min(g.rows, y1); ++row) {
    for (int col = std::max(0, x0); col < std::min(g.cols, x1);) {
      if (!g.Blocked(col, row)) {
        ++col;
        continue;
      }
      const int start = col;
      while (col < std::min(g.cols, x1) && g.Blocked(col, row)) ++col;
      runs.push_back(ToPolygon(Box(Vec2(start, row), Vec2(col, row + 1))));
    }
  }
  return UniteObstacles(runs);
}

// Douglas-Peucker that only ever moves the boundary onto free cells. The
// ring runs with the blocked side on its left (Boost's outer rings
// counter-clockwise, holes clockwise). A chord may replace the chain between
// two kept vertices when no vertex of the chain lies to its right (the chord
// would cut into blocked cells) and none lies farther than eps from it;
// otherwise the chain splits at its worst vertex: the one most to the right,
// else the farthest. approxPolyDP moves the boundary to either side, which
// would leave blocked cells outside.
class OneSidedSimplifier {
 public:
  OneSidedSimplifier(const std::vector<Vec2>& points, double eps) : p_(points), eps_(eps), keep_(points.size(), 0) {}

  std::vector<Vec2> Run() {
    const std::size_t n = p_.size();
    std::size_t far = 0;  // the anchors: vertex 0 and the vertex farthest from it
    for (std::size_t i = 1; i < n; ++i)
      if ((p_[i] - p_[0]).squaredNorm() > (p_[far] - p_[0]).squaredNorm()) far = i;
    keep_[0] = keep_[far] = 1;
    Split(0, far);
    Split(far, n);
    std::vector<Vec2> out;
    for (std::size_t i = 0; i < n; ++i)
      if (keep_[i]) out.push_back(p_[i]);
    return out;
  }

 private:
  const Vec2& At(std::size_t i) const { return p_[i % p_.size()]; }

  // Keeps what the chain from vertex i to vertex j (indices mod n) needs.
  void Split(std::size_t i, std::size_t j) {
    if (j <= i + 1) return;
    const Vec2 a = At(i), b = At(j);
    const Vec2 dir = b - a;
    std::size_t worst = i + 1;
    double worst_right = 0.0, worst_far = -1.0;
    bool right = false;
    for (std::size_t k = i + 1; k < j; ++k) {
      const Vec2 v = At(k) - a;
      const double side = dir.x() * v.y() - dir.y() * v.x();  // > 0: left (blocked side)
      const double dist = DistanceToSegment(At(k), a, b);
      if (side < -1e-9 * dir.norm() && (!right || side < worst_right)) {
        right = true;
        worst_right = side;
        worst = k;
      } else if (!right && dist > worst_far) {
        worst_far = dist;
        worst = k;
      }
    }
    if (!right && worst_far <= eps_) return;
    keep_[worst % p_.size()] = 1;
    Split(i, worst);
    Split(worst, j);
  }

  const std::vector<Vec2>& p_;
  double eps_;
  std::vector<char> keep_;
};

// The one-sided simplification of the ring, unless it crosses itself,
// collapses or leaves a blocked point out (a chord across a narrow part);
// then the exact ring.
Ring Simplified(const Ring& ring, bool hole, double eps, CellCoverStats& stats) {
  if (eps <= 0.0 || ring.size() < 5) return ring;
  const std::vector<Vec2> open(ring.begin(), ring.end() - 1);
  Ring simple;
  for (const Vec2& v : OneSidedSimplifier(open, eps).Run()) simple.push_back(v);
  if (simple.size() >= 3) {
    simple.push_back(simple.front());
    const Polygon exact = OneRing(ring), coarse = OneRing(simple);
    if (bg::is_valid(coarse) && bg::area(coarse) > 0.0 &&
        (hole ? bg::covered_by(coarse, exact) : bg::covered_by(exact, coarse)))
      return simple;
  }
  ++stats.kept_unsimplified;
  return ring;
}

// Every point within d of the ring's region, and more (mitred corners hold
// the round offset).
MultiPolygon Grown(const Ring& ring, double d) {
  namespace sb = bg::strategy::buffer;
  MultiPolygon out;
  bg::buffer(OneRing(ring), out, sb::distance_symmetric<double>(d), sb::side_straight(), sb::join_miter(2.0),
             sb::end_flat(), sb::point_square());
  return out;
}

// Points at least d inside the ring's region. Round joins are polygons with
// vertices on the circle, whose chords come closer than the radius: the
// radius is enlarged so the chords keep d.
MultiPolygon Shrunk(const Ring& ring, double d) {
  namespace sb = bg::strategy::buffer;
  constexpr int kPointsPerCircle = 36;
  const double radius = d / std::cos(M_PI / kPointsPerCircle);
  MultiPolygon out;
  bg::buffer(OneRing(ring), out, sb::distance_symmetric<double>(-radius), sb::side_straight(),
             sb::join_round(kPointsPerCircle), sb::end_flat(), sb::point_circle(kPointsPerCircle));
  return out;
}

// Where to cut across the first hole: the middle of the widest gap between
// the polygon's vertex abscissae within the hole's span, so that the line
// runs through the hole and through no vertex.
double CutAbscissa(const Polygon& p) {
  const Box hole = bg::return_envelope<Box>(p.inners().front());
  const double lo = hole.min_corner().x(), hi = hole.max_corner().x();
  std::vector<double> xs{lo, hi};
  const auto collect = [&](const Ring& r) {
    for (const Vec2& v : r)
      if (v.x() > lo && v.x() < hi) xs.push_back(v.x());
  };
  collect(p.outer());
  for (const Ring& h : p.inners()) collect(h);
  std::sort(xs.begin(), xs.end());
  std::size_t best = 0;
  for (std::size_t i = 1; i + 1 < xs.size(); ++i)
    if (xs[i + 1] - xs[i] > xs[best + 1] - xs[best]) best = i;
  return 0.5 * (xs[best] + xs[best + 1]);
}

// The polygon as simple pieces: each cut opens (at least) its first hole on
// both sides, so the recursion ends.
void CutHoles(const Polygon& p, std::vector<Polygon>& out, CellCoverStats& stats) {
  if (p.inners().empty()) {
    out.push_back(p);
    return;
  }
  ++stats.hole_cuts;
  const double x = CutAbscissa(p);
  const Box env = bg::return_envelope<Box>(p);
  const Box sides[] = {Box(env.min_corner(), Vec2(x, env.max_corner().y())),
                       Box(Vec2(x, env.min_corner().y()), env.max_corner())};
  for (const Box& side : sides) {
    MultiPolygon parts;
    bg::intersection(p, side, parts);
    for (const Polygon& q : parts) CutHoles(q, out, stats);
  }
}

// One traced group (outer ring and its holes) as covering regions in
// corner units, clipped to the map: rings simplified onto free cells, then
// pushed by the writing margin (outer rings out, holes in).
MultiPolygon CoverGroup(const Polygon& exact, double eps, double margin, const Box& extent, CellCoverStats& stats) {
  const MultiPolygon grown = Grown(Simplified(exact.outer(), false, eps, stats), margin);
  MultiPolygon holes;
  for (const Ring& h : exact.inners()) {
    MultiPolygon merged;
    bg::union_(holes, Shrunk(Simplified(h, true, eps, stats), margin), merged);
    holes = std::move(merged);
  }
  MultiPolygon covered, clipped;
  bg::difference(grown, holes, covered);
  bg::intersection(covered, extent, clipped);
  return clipped;
}

// World coordinates as they will be written (six decimals), so that the
// simplicity check below sees exactly what a loader will read.
VertexList ToWorld(const CellGrid& g, const Ring& ring) {
  Ring world;
  for (const Vec2& p : ring) {
    const Vec2 w = g.origin + g.resolution * p;
    world.push_back(Vec2(std::round(w.x() * 1e6) / 1e6, std::round(w.y() * 1e6) / 1e6));
  }
  RemoveCollinear(world, 1e-9);
  return OpenVertices(world);
}

}  // namespace

std::vector<VertexList> CoverBlockedCells(const CellGrid& g, double tolerance, CellCoverStats* stats_out) {
  if (g.cols <= 0 || g.rows <= 0 || g.blocked.size() != static_cast<std::size_t>(g.cols) * g.rows)
    throw std::invalid_argument("CoverBlockedCells: blocked must hold cols * rows flags");
  if (!(g.resolution > 0.0) || !(tolerance >= 0.0))
    throw std::invalid_argument("CoverBlockedCells: needs resolution > 0 and tolerance >= 0");
  CellCoverStats stats;
  const double eps = tolerance / g.resolution;
  const double margin = 1e-6 / g.resolution;  // for writing with six decimals
  // The margin past the border too: a cell on the map's edge stays covered after rounding.
  const Box extent(Vec2(-margin, -margin), Vec2(g.cols + margin, g.rows + margin));

  std::vector<Contour> contours;
  std::vector<cv::Vec4i> hierarchy;  // next, previous, first child, parent
  cv::findContours(CornerLattice(g), contours, hierarchy, cv::RETR_CCOMP, cv::CHAIN_APPROX_SIMPLE, cv::Point(-1, -1));

  std::vector<VertexList> out;
  for (std::size_t k = 0; k < contours.size(); ++k) {
    if (hierarchy[k][3] >= 0) continue;  // a hole; handled with its outer ring
    ++stats.components;
    Polygon exact;
    exact.outer() = ToRing(contours[k]);
    for (int h = hierarchy[k][2]; h >= 0; h = hierarchy[h][0]) exact.inners().push_back(ToRing(contours[h]));
    bg::correct(exact);
    MultiPolygon groups{exact};
    if (!bg::is_valid(exact)) {
      ++stats.exact_fallbacks;
      const cv::Rect r = cv::boundingRect(contours[k]);
      groups = CellsIn(g, r.x, r.y, r.x + r.width - 1, r.y + r.height - 1);
    }
    for (const Polygon& group : groups) {
      for (const Polygon& region : CoverGroup(group, eps, margin, extent, stats)) {
        std::vector<Polygon> pieces;
        CutHoles(region, pieces, stats);
        for (const Polygon& piece : pieces) {
          VertexList v = ToWorld(g, piece.outer());
          std::string why;
          if (!IsSimplePolygon(v, &why))
            throw std::logic_error("CoverBlockedCells: a covering piece is not simple: " + why);
          out.push_back(std::move(v));
        }
      }
    }
  }
  if (stats_out) *stats_out = stats;
  return out;
}

}  // namespace coopmmr::geometry
