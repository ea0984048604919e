#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "coopmmr/geometry/dilation.hpp"
#include "coopmmr/geometry/polygon.hpp"
#include "coopmmr/scenario/random_map.hpp"

namespace coopmmr::geometry {
namespace {

// Points at distance exactly r from an obstacle: around each vertex (the
// round part) and along each edge's outward offset.
std::vector<Vec2> TrueMinkowskiBoundarySamples(const VertexList& o, double r) {
  std::vector<Vec2> out;
  const std::size_t n = o.size();
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 360; ++k) {
      const double a = 2 * std::numbers::pi * k / 360;
      out.push_back(o[i] + r * Vec2(std::cos(a), std::sin(a)));
    }
    const Vec2 e = o[(i + 1) % n] - o[i];
    const Vec2 nrm = Perp(e).normalized();
    for (int k = 0; k <= 20; ++k)
      for (double side : {-1.0, 1.0}) out.push_back(o[i] + (k / 20.0) * e + side * r * nrm);
  }
  return out;
}

TEST(Dilation, ContainsTheTrueMinkowskiSumOfConcaveObstacles) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const auto map = scenario::GenerateRandomMap(seed, {.num_obstacles = 6, .concave_fraction = 0.7});
    std::vector<Polygon> polys;
    for (const auto& o : map.obstacles) polys.push_back(ToPolygon(o));
    const double r = 0.1 + 0.05 * static_cast<double>(seed % 7);
    const MultiPolygon dil = DilateObstacles(polys, r);
    for (const auto& o : map.obstacles) {
      const Polygon poly = ToPolygon(o);
      for (const Vec2& x : TrueMinkowskiBoundarySamples(o, r)) {
        if (bg::distance(x, poly) < r - 1e-9) continue;  // inside the sum already (concave side)
        ASSERT_TRUE(bg::covered_by(x, dil)) << "seed " << seed << ": (" << x.x() << ", " << x.y()
                                            << ") at distance r is outside the dilation";
      }
    }
  }
}

// A large concave obstacle whose buffer is right keeps that buffer: the
// check of its depth at every vertex and edge midpoint (through indexes
// from this size on) must not send it to the capsules' patch.
TEST(Dilation, ALargeConcaveObstacleKeepsItsBuffer) {
  VertexList comb{{0, 0}, {40, 0}};
  for (int k = 39; k >= 0; --k) {
    comb.push_back({k + 1.0, 3.0});
    comb.push_back({k + 0.5, 3.0});
    comb.push_back({k + 0.5, 1.0});
    comb.push_back({k + 0.0, 1.0});
  }
  comb.pop_back();  // (0, 1) then closes to (0, 0)
  comb.push_back({0, 3});
  const Polygon poly = ToPolygon(comb);
  ASSERT_TRUE(bg::is_valid(poly));
  const double r = 0.2;  // the slots (0.5 m) stay open
  namespace sb = bg::strategy::buffer;
  MultiPolygon boost_buffer;
  bg::buffer(poly, boost_buffer, sb::distance_symmetric<double>(CircumscribedBufferDistance(r, 32)),
             sb::side_straight(), sb::join_round(32), sb::end_round(32), sb::point_circle(32));
  const MultiPolygon dil = DilateObstacles({poly}, r);
  ASSERT_EQ(dil.size(), boost_buffer.size());
  EXPECT_EQ(dil.front().outer(), boost_buffer.front().outer());
  for (const Vec2& x : TrueMinkowskiBoundarySamples(comb, r)) {
    if (bg::distance(x, poly) < r - 1e-9) continue;
    ASSERT_TRUE(bg::covered_by(x, dil)) << x.x() << ", " << x.y();
  }
}

// Convex obstacles are dilated without Boost's buffer: one convex polygon
// each, which must still hold the true Minkowski sum, stay within the
// circumscribed distance, and have the sum's area up to that slack:
// A + P r + pi r^2 <= area <= A + P d + pi d^2.
TEST(Dilation, DilatesEachConvexObstacleIntoOneConvexPolygonHoldingTheSum) {
  const std::vector<VertexList> convex{
      {{0, 0}, {2, 0}, {2, 1}, {0, 1}},
      {{0, 0}, {1, 0}, {2, 0}, {2, 1}, {0, 1}},                            // a straight vertex
      {{0, 0}, {3, 0.4}, {0.2, 0.41}},                                     // sharp corners
      {{0, 0}, {5, 0}, {2.5, 1e-6}},                                       // a sliver 1e-6 m thin
      {{1, 1}, {0, 1}, {0, 0}, {1, 0}},                                    // clockwise
      {{0, 0}, {1, -0.2}, {1.8, 0.3}, {1.9, 1.2}, {1.1, 1.9}, {0.2, 1.4}},  // irregular hexagon
  };
  for (int points : {8, 32}) {
    for (double r : {1e-3, 0.3, 0.7}) {
      for (const VertexList& o : convex) {
        const Polygon poly = ToPolygon(o);
        const MultiPolygon dil = DilateObstacles({poly}, r, {.points_per_circle = points});
        ASSERT_EQ(dil.size(), 1u);
        const Polygon& d = dil.front();
        EXPECT_TRUE(bg::is_valid(d));
        EXPECT_TRUE(ReflexCorners(d, 1e-12).empty()) << "points " << points << ", r " << r;
        for (const Vec2& x : TrueMinkowskiBoundarySamples(o, r)) {
          if (bg::distance(x, poly) < r - 1e-9) continue;
          ASSERT_TRUE(bg::covered_by(x, d)) << "(" << x.x() << ", " << x.y() << ") outside, r " << r;
        }
        const double bound = CircumscribedBufferDistance(r, points);
        for (const Vec2& v : d.outer()) EXPECT_LE(bg::distance(v, poly), bound + 1e-12);
        const double area = bg::area(poly), perimeter = bg::perimeter(poly);
        EXPECT_GE(bg::area(d), area + perimeter * r + std::numbers::pi * r * r - 1e-12);
        EXPECT_LE(bg::area(d), area + perimeter * bound + std::numbers::pi * bound * bound + 1e-12);
      }
    }
  }
}

TEST(Dilation, StaysWithinTheCircumscribedRadius) {
  const Polygon square = ToPolygon(VertexList{{0, 0}, {1, 0}, {1, 1}, {0, 1}});
  const double r = 0.5;
  const MultiPolygon dil = DilateObstacles({square}, r);
  const double bound = CircumscribedBufferDistance(r, DilationOptions{}.points_per_circle);
  EXPECT_LT(bound, 1.005 * r);
  for (const auto& poly : dil)
    for (const Vec2& v : poly.outer()) EXPECT_LE(bg::distance(v, square), bound + 1e-12);
}

TEST(Dilation, UnitesOverlappingDilations) {
  const Polygon a = ToPolygon(VertexList{{0, 0}, {1, 0}, {1, 1}, {0, 1}});
  const Polygon b = ToPolygon(VertexList{{1.5, 0}, {2.5, 0}, {2.5, 1}, {1.5, 1}});
  EXPECT_EQ(DilateObstacles({a, b}, 0.3).size(), 1u);   // 0.5 m gap closes
  EXPECT_EQ(DilateObstacles({a, b}, 0.2).size(), 2u);   // stays open
  EXPECT_EQ(DilateObstacles({a, b}, 0.0).size(), 2u);
}

// Groups of two to four touching obstacles (walls meeting, as on paper_sim)
// are united one at a time without Boost's overlay: the same region as
// the overlay's union of the whole group, however the group's members are
// listed, including a chain whose first and last members are apart.
TEST(Dilation, UnitesSmallGroupsAsTheOverlayDoes) {
  const std::vector<VertexList> walls{{{0, 0}, {4, 0}, {4, 0.5}, {0, 0.5}},
                                      {{3.5, 0}, {4, 0}, {4, 3}, {3.5, 3}},
                                      {{3.5, 2.5}, {6, 2.5}, {6, 3}, {3.5, 3}},
                                      {{0, 0.5}, {1, 0.5}, {1, 2}, {0.5, 2.5}, {0, 2}}};
  for (int first = 0; first < 4; ++first)
    for (double r : {0.0, 0.1, 0.4}) {
      std::vector<Polygon> group;
      for (int k = 0; k < 4; ++k) group.push_back(ToPolygon(walls[(first + k) % 4]));
      const MultiPolygon united = DilateObstacles(group, r);
      ASSERT_EQ(united.size(), 1u) << "r " << r;
      std::string why;
      EXPECT_TRUE(bg::is_valid(united, why)) << why;
      MultiPolygon overlay, dilated;
      for (const Polygon& o : group) {
        MultiPolygon next;
        bg::union_(overlay, DilateObstacles({o}, r), next);
        overlay = std::move(next);
      }
      bg::sym_difference(united, overlay, dilated);
      EXPECT_LT(bg::area(dilated), 1e-9) << "r " << r << ", first " << first;
    }
}

// On a small map a concave obstacle is the union of its convex pieces'
// sums with the regular n-gon; for an axis-aligned one that is Boost's
// round-join buffer, vertex for vertex.
TEST(Dilation, ConvexPiecesOfAnAxisAlignedObstacleGiveBoostsBuffer) {
  const std::vector<VertexList> walls{{{0, 2.3}, {5.5, 2.3}, {5.5, 2.9}, {1, 2.9}, {1, 5.6}, {0, 5.6}},
                                      {{9.8, 3.4}, {9.8, 5.2}, {8.6, 5.2}, {8.6, 4.7}, {9.3, 4.7}, {9.3, 3.9},
                                       {8.6, 3.9}, {8.6, 3.4}}};
  for (const VertexList& wall : walls)
    for (double r : {0.2, 0.7}) {
      const Polygon o = ToPolygon(wall);
      const MultiPolygon pieces = DilateObstacles({o}, r);
      namespace sb = bg::strategy::buffer;
      MultiPolygon buffer;
      bg::buffer(o, buffer, sb::distance_symmetric<double>(CircumscribedBufferDistance(r, 32)), sb::side_straight(),
                 sb::join_round(32), sb::end_round(32), sb::point_circle(32));
      ASSERT_EQ(pieces.size(), 1u);
      EXPECT_EQ(bg::num_points(pieces), bg::num_points(buffer));
      MultiPolygon rest;
      bg::sym_difference(pieces, buffer, rest);
      EXPECT_LT(bg::area(rest), 1e-9) << "r " << r;
    }
}

// Found by the geometry fuzzer in CI: buffering these two at once (a 9e-5 m
// edge beside the other's vertex, 4e-12 m away, at r = 4e-8 m) left 5e-7 m^2
// of their 72 m^2, and the path went through them.
TEST(Dilation, KeepsNearlyTouchingObstaclesAtATinyRadius) {
  const std::vector<Polygon> obstacles{
      ToPolygon(VertexList{{1.0919323581638258, 0.71161915162784306},
                           {16.741498470910532, 4.6740953566643713},
                           {6.4985687410864932, 7.8028683201441869},
                           {-1.6418798054415895, -0.83872740923463041},
                           {-1.6418798054415895, -0.83881860464719937}}),
      ToPolygon(VertexList{{-1.6418798054372497, -0.83881860464719937},
                           {-1.6416981772814343, 6.4069244012878803},
                           {5.814336010792756, -0.83881860464719937}})};
  const double r = 3.771856427192688e-08;
  const MultiPolygon dilated = DilateObstacles(obstacles, r);
  EXPECT_GE(bg::area(dilated), bg::area(UniteObstacles(obstacles)));
  for (const Polygon& o : obstacles)
    for (const Vec2& v : o.outer()) EXPECT_TRUE(bg::covered_by(v, dilated)) << v.x() << ", " << v.y();
  EXPECT_TRUE(bg::covered_by(Vec2(14.40754569138004, 4.2678199732688293), dilated));  // the fuzzer's start
}

TEST(FreeSpace, ShrinksTheWorkspaceByTheRadius) {
  const MultiPolygon f = FreeSpace(Box(Vec2(0, 0), Vec2(4, 3)), {}, 0.5);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_NEAR(bg::area(f), 3.0 * 2.0, 1e-12);
  EXPECT_TRUE(FreeSpace(Box(Vec2(0, 0), Vec2(4, 3)), {}, 1.6).empty());
}

// FreeSpace as the one general overlay gives it: the reference the
// islands' short cut must match.
MultiPolygon BoostFreeSpace(const Box& workspace, const MultiPolygon& dilated, double radius) {
  MultiPolygon free;
  bg::difference(ToPolygon(Box(workspace.min_corner() + Vec2(radius, radius),
                               workspace.max_corner() - Vec2(radius, radius))),
                 dilated, free);
  return free;
}

void ExpectSameRegion(const MultiPolygon& got, const MultiPolygon& want, const Box& box) {
  EXPECT_EQ(bg::is_valid(got), bg::is_valid(want));  // Boost's own answer for corner-touching holes is not
  EXPECT_EQ(got.size(), want.size());
  std::size_t got_holes = 0, want_holes = 0;
  for (const Polygon& p : got) got_holes += p.inners().size();
  for (const Polygon& p : want) want_holes += p.inners().size();
  EXPECT_EQ(got_holes, want_holes);
  EXPECT_NEAR(bg::area(got), bg::area(want), 1e-9 * (1 + bg::area(want)));
  const Vec2 lo = box.min_corner(), span = box.max_corner() - lo;
  for (int i = 0; i <= 60; ++i)
    for (int j = 0; j <= 60; ++j) {
      const Vec2 x = lo + Vec2(span.x() * i / 60.0, span.y() * j / 60.0);
      EXPECT_EQ(bg::covered_by(x, got), bg::covered_by(x, want)) << x.x() << ", " << x.y();
    }
}

TEST(FreeSpace, IslandsBecomeHolesOfThePieceAroundThem) {
  // A wall across the room (two pieces), a ring-shaped obstacle whose
  // courtyard is a piece of its own with an island inside, a free-standing
  // island in each half, one touching the border and one crossing it.
  const Box room(Vec2(0, 0), Vec2(20, 10));
  Polygon ring = ToPolygon(VertexList{{12, 2}, {18, 2}, {18, 8}, {12, 8}});
  ring.inners().push_back(ToPolygon(VertexList{{13, 3}, {13, 7}, {17, 7}, {17, 3}}).outer());
  bg::correct(ring);
  const MultiPolygon obstacles{
      ToPolygon(VertexList{{9, 0}, {10, 0}, {10, 10}, {9, 10}}),        // wall: two pieces
      ring,                                                            // courtyard
      ToPolygon(VertexList{{14.5, 4.5}, {15.5, 4.5}, {15, 5.5}}),       // island in the courtyard
      ToPolygon(VertexList{{2, 2}, {4, 2}, {4, 4}, {3, 5}, {2, 4}}),    // island, left half
      ToPolygon(VertexList{{5, 6}, {7, 6}, {7, 8}}),                    // island, left half
      ToPolygon(VertexList{{10.5, 8.5}, {11.5, 8.5}, {11.5, 9.5}}),     // island, right half
      ToPolygon(VertexList{{0, 8}, {1, 8}, {1, 9}}),                    // on the border
      ToPolygon(VertexList{{19.5, 0.5}, {21, 0.5}, {21, 1.5}})};         // across the border
  // Enough obstacles for FreeSpace to take the islands' way (below 64 it
  // leaves all to the overlay): small free-standing squares in the left half.
  MultiPolygon many = obstacles;
  for (int i = 0; i < 11; ++i)
    for (int j = 0; j < 12; ++j) {
      const Vec2 c(0.5 + 0.75 * i, 0.5 + 0.75 * j);
      if ((c - Vec2(3, 3.5)).norm() < 2.0 || (c - Vec2(6.3, 7)).norm() < 1.5 || (c - Vec2(0.5, 8.5)).norm() < 1.0 ||
          c.x() > 8.5 || c.y() > 9.5)
        continue;
      many.push_back(ToPolygon(VertexList{c, c + Vec2(0.2, 0), c + Vec2(0.2, 0.2), c + Vec2(0, 0.2)}));
    }
  ASSERT_GE(many.size(), 64u);
  for (double radius : {0.0, 0.25}) {
    const MultiPolygon got = FreeSpace(room, many, radius);
    ExpectSameRegion(got, BoostFreeSpace(room, many, radius), room);
    EXPECT_EQ(got.size(), 3u);  // left, right, courtyard
  }
}

TEST(FreeSpace, ObstaclesTouchingAtAPointKeepTheirRegion) {
  // A chain of squares each sharing a corner with the next (a valid
  // multi-polygon, as a union can leave it), beside islands.
  const Box room(Vec2(0, 0), Vec2(10, 10));
  MultiPolygon obstacles{ToPolygon(VertexList{{2, 2}, {4, 2}, {4, 4}, {2, 4}}),
                         ToPolygon(VertexList{{4, 4}, {6, 4}, {6, 6}, {4, 6}}),
                         ToPolygon(VertexList{{6, 6}, {7, 6}, {7, 7}, {6, 7}})};
  for (int i = 0; i < 70; ++i) {  // islands enough for FreeSpace to look for them
    const Vec2 c(0.5 + 0.12 * i, 8.5);
    obstacles.push_back(ToPolygon(VertexList{c, c + Vec2(0.05, 0), c + Vec2(0.05, 0.05)}));
  }
  ExpectSameRegion(FreeSpace(room, obstacles, 0.0), BoostFreeSpace(room, obstacles, 0.0), room);
}

// 80 obstacles take the islands' way, 5 to 30 the edge classification's
// (SubtractSimplePolygon piece by piece, then islands as holes).
TEST(FreeSpace, MatchesTheGeneralOverlayOnRandomDilatedMaps) {
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const int obstacles_in_map = seed <= 6 ? 80 : 5 + 5 * static_cast<int>(seed - 7);
    const auto m = scenario::GenerateRandomMap(seed, {.num_obstacles = obstacles_in_map});
    std::vector<Polygon> obstacles;
    for (const auto& o : m.obstacles) obstacles.push_back(ToPolygon(o));
    for (double r : {0.0, 0.2}) {
      const MultiPolygon dilated = DilateObstacles(obstacles, r);
      SCOPED_TRACE(::testing::Message() << "seed " << seed << ", r " << r);
      ExpectSameRegion(FreeSpace(m.workspace, dilated, r), BoostFreeSpace(m.workspace, dilated, r), m.workspace);
    }
  }
}

}  // namespace
}  // namespace coopmmr::geometry
