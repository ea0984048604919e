#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "coopmmr/geometry/half_plane_cut.hpp"
#include "coopmmr/geometry/polygon.hpp"
#include "support/random_polygons.hpp"

namespace coopmmr::geometry {
namespace {

// Boost's answer: the polygon intersected with the half-plane inside a box
// around it.
MultiPolygon OverlayCut(const Polygon& p, const Vec2& n, double c) {
  Box box;
  bg::envelope(p, box);
  const Vec2 pad(1, 1);
  const Vec2 lo = box.min_corner() - pad, hi = box.max_corner() + pad;
  MultiPolygon out;
  bg::intersection(p, ToPolygon(ClipToHalfPlane({lo, {hi.x(), lo.y()}, hi, {lo.x(), hi.y()}}, n, c)), out);
  return out;
}

// Every piece simple and counter-clockwise, on the kept side; together the
// overlay's area, and at sample points (away from the boundary and the line,
// where rounding decides) inside exactly where P and the half-plane are.
// Boost's own difference of the two answers is no judge: it fails on pieces
// that touch at a vertex the overlay moved by 1e-16.
void ExpectSameAsOverlay(const Polygon& p, const Vec2& n, double c) {
  const std::optional<MultiPolygon> cut = CutByHalfPlane(p, n, c);
  ASSERT_TRUE(cut.has_value()) << bg::wkt(p);
  for (const Polygon& piece : *cut) {
    std::string why;
    EXPECT_TRUE(bg::is_valid(piece, why)) << why << " in " << bg::wkt(piece);
    EXPECT_GT(bg::area(piece), 0.0);
    for (const Vec2& v : piece.outer()) EXPECT_LE(n.dot(v) - c, 1e-9 * (1 + std::abs(c)));
  }
  const double scale = 1e-9 * (1.0 + bg::area(p));
  EXPECT_NEAR(bg::area(*cut), bg::area(OverlayCut(p, n, c)), scale) << bg::wkt(p);
  Box box;
  bg::envelope(p, box);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(box.min_corner().x(), box.max_corner().x());
  std::uniform_real_distribution<double> uy(box.min_corner().y(), box.max_corner().y());
  const bg::model::linestring<Vec2> boundary(p.outer().begin(), p.outer().end());
  for (int k = 0; k < 300; ++k) {
    const Vec2 x(ux(rng), uy(rng));
    if (bg::distance(x, boundary) < 1e-6 || std::abs(n.dot(x) - c) < 1e-6) continue;
    const bool expected = bg::within(x, p) && n.dot(x) < c;
    EXPECT_EQ(bg::within(x, *cut), expected) << "at " << x.transpose() << " of " << bg::wkt(p) << " n " << n.transpose()
                                              << " c " << c << "\ncut " << bg::wkt(*cut);
  }
}

Vec2 Unit(double angle) { return {std::cos(angle), std::sin(angle)}; }

TEST(CutByHalfPlane, ConvexPolygonIsClippedToOnePiece) {
  const Polygon square = ToPolygon(Box(Vec2(0, 0), Vec2(2, 2)));
  const auto cut = CutByHalfPlane(square, Vec2(1, 0), 1.0);
  ASSERT_TRUE(cut.has_value());
  ASSERT_EQ(cut->size(), 1u);
  EXPECT_NEAR(bg::area(*cut), 2.0, 1e-12);
  EXPECT_EQ(CutByHalfPlane(square, Vec2(1, 0), 5.0)->size(), 1u);  // all kept
  EXPECT_TRUE(CutByHalfPlane(square, Vec2(1, 0), -1.0)->empty());  // none kept
  EXPECT_TRUE(CutByHalfPlane(square, Vec2(1, 0), 0.0)->empty());   // only an edge on the line
}

TEST(CutByHalfPlane, CombSplitsIntoItsTeeth) {
  // A comb with three teeth pointing up, cut below the teeth's tops but
  // above their roots: the teeth come back as three pieces, the back stays off.
  const Polygon comb = ToPolygon(VertexList{{0, 0}, {5, 0}, {5, 3}, {4, 3}, {4, 1}, {3, 1}, {3, 3}, {2, 3},
                                            {2, 1}, {1, 1}, {1, 3}, {0, 3}});
  const auto teeth = CutByHalfPlane(comb, Vec2(0, -1), -2.0);  // keep y >= 2
  ASSERT_TRUE(teeth.has_value());
  EXPECT_EQ(teeth->size(), 3u);
  EXPECT_NEAR(bg::area(*teeth), 3.0, 1e-12);
  ExpectSameAsOverlay(comb, Vec2(0, -1), -2.0);
  ExpectSameAsOverlay(comb, Vec2(0, 1), 2.0);
}

TEST(CutByHalfPlane, VerticesOnTheLineTouchingOrPassing) {
  // The line y = 1 through the comb's tooth roots (reflex vertices with both
  // neighbours on one side), and y = 3 through the teeth's tops (an edge on
  // the line): each way, the same as the overlay.
  const Polygon comb = ToPolygon(VertexList{{0, 0}, {5, 0}, {5, 3}, {4, 3}, {4, 1}, {3, 1}, {3, 3}, {2, 3},
                                            {2, 1}, {1, 1}, {1, 3}, {0, 3}});
  for (double c : {1.0, 3.0, 0.0})
    for (const Vec2& n : {Vec2(0, 1), Vec2(0, -1)}) ExpectSameAsOverlay(comb, n, n.y() * c);
  // A diamond's side vertex on the line, its neighbours both below or both
  // above: touching from inside and from outside.
  const Polygon diamond = ToPolygon(VertexList{{0, -1}, {1, 0}, {0, 1}, {-1, 0}});
  ExpectSameAsOverlay(diamond, Vec2(1, 0), 1.0);
  ExpectSameAsOverlay(diamond, Vec2(-1, 0), -1.0);
  // A star's reflex vertices exactly on the line.
  VertexList star;
  for (int k = 0; k < 10; ++k) star.push_back((k % 2 ? 1.0 : 2.0) * Unit(std::numbers::pi * k / 5));
  const Polygon star_polygon = ToPolygon(star);
  const Vec2 reflex = star[1];
  ExpectSameAsOverlay(star_polygon, Vec2(0, 1), reflex.y());
  ExpectSameAsOverlay(star_polygon, Vec2(0, -1), -reflex.y());
}

TEST(CutByHalfPlane, HolesAreLeftToTheOverlay) {
  Polygon ring_with_hole = ToPolygon(Box(Vec2(0, 0), Vec2(4, 4)));
  Ring hole{{1, 1}, {1, 3}, {3, 3}, {3, 1}, {1, 1}};
  ring_with_hole.inners().push_back(hole);
  bg::correct(ring_with_hole);
  EXPECT_FALSE(CutByHalfPlane(ring_with_hole, Vec2(1, 0), 2.0).has_value());
}

TEST(CutByHalfPlane, SameAsTheOverlayOnRandomStarPolygons) {
  std::mt19937 rng(20261216);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int pieces_seen = 0;
  for (int trial = 0; trial < 400; ++trial) {
    // On a grid every other trial, so vertices fall exactly on axis-aligned lines.
    const bool grid = trial % 2 == 1;
    const VertexList v = testing::RandomStarPolygon(rng, 5, 40, grid);
    if (v.size() < 3 || !IsSimplePolygon(v) || SignedArea(v) <= 0) continue;
    const Polygon polygon = ToPolygon(v);
    for (int cut = 0; cut < 4; ++cut) {
      Vec2 n = grid ? Vec2(cut % 2 ? 1.0 : 0.0, cut % 2 ? 0.0 : 1.0) * (cut < 2 ? 1.0 : -1.0)
                    : Unit(2 * std::numbers::pi * u(rng));
      double c = grid ? std::round(8.0 * (u(rng) - 0.5)) / 4.0 : 2.0 * (u(rng) - 0.5);
      ExpectSameAsOverlay(polygon, n, c);
      pieces_seen += static_cast<int>(CutByHalfPlane(polygon, n, c).value_or(MultiPolygon{}).size()) > 1;
    }
  }
  EXPECT_GT(pieces_seen, 20);  // the trials do split polygons into several pieces
}

}  // namespace
}  // namespace coopmmr::geometry
