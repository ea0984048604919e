#include <gtest/gtest.h>

#include <random>

#include "coopmmr/geometry/dilation.hpp"
#include "coopmmr/geometry/polygon.hpp"
#include "coopmmr/geometry/polygon_union.hpp"
#include "coopmmr/geometry/visibility_polygon.hpp"

namespace coopmmr::geometry {
namespace {

Polygon Square(double x0, double y0, double x1, double y1) { return ToPolygon(Box(Vec2(x0, y0), Vec2(x1, y1))); }

// At sample points in `box` away from both boundaries (where rounding
// decides), `result` holds exactly the points `expected(in_a, in_b)` keeps.
template <typename Geometry, typename Expected>
void ExpectSameAtSamples(const Polygon& a, const Polygon& b, const Geometry& result, const Box& box, Expected expected) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(box.min_corner().x(), box.max_corner().x());
  std::uniform_real_distribution<double> uy(box.min_corner().y(), box.max_corner().y());
  const bg::model::linestring<Vec2> ba(a.outer().begin(), a.outer().end()), bb(b.outer().begin(), b.outer().end());
  for (int k = 0; k < 200; ++k) {
    const Vec2 x(ux(rng), uy(rng));
    if (bg::distance(x, ba) < 1e-6 || bg::distance(x, bb) < 1e-6) continue;
    EXPECT_EQ(bg::within(x, result), expected(bg::within(x, a), bg::within(x, b))) << "at " << x.transpose();
  }
}

// The union as Boost's overlay has it: a valid polygon of the same area,
// the same at sample points, and its vertices on A's or B's boundary.
void ExpectSameAsOverlay(const Polygon& a, const Polygon& b, const Polygon& u) {
  std::string why;
  EXPECT_TRUE(bg::is_valid(u, why)) << why << "\n" << bg::wkt(u);
  MultiPolygon overlay;
  bg::union_(a, b, overlay);
  EXPECT_NEAR(bg::area(u), bg::area(overlay), 1e-9 * (1 + bg::area(overlay))) << bg::wkt(a) << "\n" << bg::wkt(b);
  ExpectSameAtSamples(a, b, u, bg::return_envelope<Box>(overlay), [](bool in_a, bool in_b) { return in_a || in_b; });
  const bg::model::linestring<Vec2> ba(a.outer().begin(), a.outer().end()), bb(b.outer().begin(), b.outer().end());
  for (const Vec2& v : u.outer()) EXPECT_LT(std::min(bg::distance(v, ba), bg::distance(v, bb)), 1e-9);
}

TEST(UniteSimplePolygons, OverlappingSquares) {
  const Polygon a = Square(0, 0, 2, 2), b = Square(1, 1, 3, 3);
  const auto u = UniteSimplePolygons(a, b);
  ASSERT_TRUE(u.has_value());
  EXPECT_NEAR(bg::area(*u), 7.0, 1e-12);
  EXPECT_EQ(bg::num_points(*u), 9u);  // eight corners, closed
  ExpectSameAsOverlay(a, b, *u);
}

TEST(UniteSimplePolygons, SharedEdgesOnceOrNotAtAll) {
  // Side by side: the shared edge runs both ways and is dropped.
  const auto side = UniteSimplePolygons(Square(0, 0, 1, 1), Square(1, 0, 2, 1));
  ASSERT_TRUE(side.has_value());
  EXPECT_NEAR(bg::area(*side), 2.0, 1e-12);
  ExpectSameAsOverlay(Square(0, 0, 1, 1), Square(1, 0, 2, 1), *side);
  // Overlapping with part of the bottom edge in common, running the same
  // way: kept once. A T where one's corner lies on the other's edge.
  for (const Polygon& b : {Square(1, 0, 3, 1), Square(0.5, 0, 1.5, 3), Square(2, 0.5, 3, 1.5)}) {
    const Polygon a = Square(0, 0, 2, 2);
    const auto u = UniteSimplePolygons(a, b);
    ASSERT_TRUE(u.has_value()) << bg::wkt(b);
    ExpectSameAsOverlay(a, b, *u);
  }
}

TEST(UniteSimplePolygons, OneInsideTheOtherIsTheOuter) {
  const Polygon a = Square(0, 0, 4, 4), b = Square(1, 1, 2, 2);
  for (const auto& [x, y] : {std::pair{a, b}, std::pair{b, a}}) {
    const auto u = UniteSimplePolygons(x, y);
    ASSERT_TRUE(u.has_value());
    EXPECT_NEAR(bg::area(*u), 16.0, 1e-12);
    EXPECT_TRUE(u->inners().empty());
  }
}

TEST(UniteSimplePolygons, TwoHooksEncloseAHole) {
  // Two U shapes facing each other, overlapping at their arms' ends: a
  // square ring with the 2 x 2 hole between them.
  const Polygon left = ToPolygon(VertexList{{0, 0}, {3, 0}, {3, 1}, {1, 1}, {1, 3}, {3, 3}, {3, 4}, {0, 4}});
  const Polygon right = ToPolygon(VertexList{{2, 0}, {4, 0}, {4, 4}, {2, 4}, {2, 3}, {3, 3}, {3, 1}, {2, 1}});
  const auto u = UniteSimplePolygons(left, right);
  ASSERT_TRUE(u.has_value());
  ASSERT_EQ(u->inners().size(), 1u);
  EXPECT_NEAR(bg::area(*u), 16.0 - 4.0, 1e-12);
  ExpectSameAsOverlay(left, right, *u);
}

TEST(UniteSimplePolygons, LeavesApartOrPinchedToTheOverlay) {
  EXPECT_FALSE(UniteSimplePolygons(Square(0, 0, 1, 1), Square(2, 0, 3, 1)).has_value());  // apart
  EXPECT_FALSE(UniteSimplePolygons(Square(0, 0, 1, 1), Square(1, 1, 2, 2)).has_value());  // a corner in common
  Polygon holed = Square(0, 0, 4, 4);
  holed.inners().push_back(Ring{{1, 1}, {1, 3}, {3, 3}, {3, 1}, {1, 1}});
  EXPECT_FALSE(UniteSimplePolygons(holed, Square(3, 3, 5, 5)).has_value());
}

// A \ B against Boost's difference: area, sample points, and each piece a
// valid polygon.
void ExpectSameDifference(const Polygon& a, const Polygon& b, const MultiPolygon& d) {
  std::string why;
  EXPECT_TRUE(bg::is_valid(d, why)) << why << "\n" << bg::wkt(d);
  MultiPolygon overlay;
  bg::difference(a, b, overlay);
  EXPECT_NEAR(bg::area(d), bg::area(overlay), 1e-9 * (1 + bg::area(a))) << bg::wkt(a) << "\n" << bg::wkt(b);
  ExpectSameAtSamples(a, b, d, bg::return_envelope<Box>(a), [](bool in_a, bool in_b) { return in_a && !in_b; });
}

TEST(SubtractSimplePolygon, NotchesHolesPiecesAndNothing) {
  const Polygon box = Square(0, 0, 4, 4);
  for (const Polygon& b : {Square(-1, 1, 1, 2), Square(1, 1, 2, 2), Square(-1, 1, 5, 2), Square(0, 0, 4, 1),
                           Square(4, 0, 5, 4), Square(-1, -1, 5, 5)}) {
    const auto d = SubtractSimplePolygon(box, b);
    ASSERT_TRUE(d.has_value()) << bg::wkt(b);
    ExpectSameDifference(box, b, *d);
  }
  EXPECT_EQ(SubtractSimplePolygon(box, Square(-1, 1, 5, 2))->size(), 2u);          // cut in two
  EXPECT_EQ(SubtractSimplePolygon(box, Square(1, 1, 2, 2))->front().inners().size(), 1u);  // a hole
  EXPECT_TRUE(SubtractSimplePolygon(box, Square(-1, -1, 5, 5))->empty());           // covered
  EXPECT_NEAR(bg::area(*SubtractSimplePolygon(box, Square(4, 0, 5, 4))), 16.0, 1e-12);  // touching outside
}

TEST(SubtractSimplePolygon, SameAsTheOverlayOnWallsAcrossARoom) {
  std::mt19937 rng(20261223);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int pieces_seen = 0;
  for (int trial = 0; trial < 300; ++trial) {
    // A wall on a half-metre grid, often through the room's border, and
    // every other trial an L: the walls paper_sim's free space subtracts.
    const double x0 = std::round(12 * u(rng)) / 2 - 1, y0 = std::round(12 * u(rng)) / 2 - 1;
    const double h = 0.5 + std::round(3 * u(rng)) / 2, w = h + 0.5 + std::round(8 * u(rng)) / 2;  // the L simple
    const Polygon wall = trial % 2 ? Square(x0, y0, x0 + w, y0 + h)
                                   : ToPolygon(VertexList{{x0, y0}, {x0 + w, y0}, {x0 + w, y0 + h}, {x0 + h, y0 + h},
                                                          {x0 + h, y0 + w}, {x0, y0 + w}});
    const Polygon room = Square(0, 0, 5, 5);
    const auto d = SubtractSimplePolygon(room, wall);
    ASSERT_TRUE(d.has_value()) << bg::wkt(wall);
    ExpectSameDifference(room, wall, *d);
    pieces_seen += d->size() > 1;
  }
  EXPECT_GT(pieces_seen, 10);  // walls that cut the room in two
}

// Two views of a room of axis-aligned crates on a grid (the shared
// collinear edges the planner's views have), from mutually visible points.
TEST(UniteSimplePolygons, SameAsTheOverlayOnViewsOfRandomRooms) {
  std::mt19937 rng(20261222);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int united = 0, declined = 0, with_holes = 0;
  for (int room = 0; room < 60; ++room) {
    std::vector<Polygon> crates;
    for (int k = 0; k < 6 + room % 10; ++k) {
      const double x = std::round(16 * u(rng)) / 2, y = std::round(16 * u(rng)) / 2;
      crates.push_back(Square(x, y, x + 0.5 + std::round(3 * u(rng)) / 2, y + 0.5 + std::round(3 * u(rng)) / 2));
    }
    const MultiPolygon free = FreeSpace(Box(Vec2(0, 0), Vec2(10, 10)), UniteObstacles(crates), 0.0);
    for (int pair = 0; pair < 10; ++pair) {
      const Vec2 p(10 * u(rng), 10 * u(rng)), q(10 * u(rng), 10 * u(rng));
      if (!bg::within(p, free) || !bg::within(q, free) || !bg::covered_by(bg::model::linestring<Vec2>{p, q}, free)) continue;
      const Polygon a = VisibilityPolygon(free, p), b = VisibilityPolygon(free, q);
      const auto v = UniteSimplePolygons(a, b);
      if (!v) {
        ++declined;
        continue;
      }
      ++united;
      with_holes += !v->inners().empty();
      ExpectSameAsOverlay(a, b, *v);
      EXPECT_TRUE(bg::covered_by(bg::model::linestring<Vec2>{p, q}, *v));
    }
  }
  EXPECT_GT(united, 100);
  EXPECT_LE(declined, united / 20) << united << " united, " << declined << " left to the overlay";
  EXPECT_GT(with_holes, 10);  // the rooms do make unions with holes
}

}  // namespace
}  // namespace coopmmr::geometry
