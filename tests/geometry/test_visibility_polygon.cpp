#include <gtest/gtest.h>

#include <random>

#include "coopmmr/geometry/polygon.hpp"
#include "coopmmr/geometry/visibility_polygon.hpp"
#include "coopmmr/scenario/random_map.hpp"

namespace coopmmr::geometry {
namespace {

MultiPolygon FreeRegion(const scenario::RandomMap& m) {
  MultiPolygon obstacles;
  for (const auto& o : m.obstacles) {
    MultiPolygon next;
    bg::union_(obstacles, ToPolygon(o), next);
    obstacles = next;
  }
  MultiPolygon free;
  bg::difference(ToPolygon(m.workspace), obstacles, free);
  return free;
}

// Independent truth: [o, x] meets no obstacle (Boost's exact segment test
// on the original polygons) and x is in the room.
bool SeenExactly(const scenario::RandomMap& m, const Vec2& o, const Vec2& x) {
  const Segment seg(o, x);
  for (const auto& ob : m.obstacles)
    if (bg::intersects(seg, ToPolygon(ob))) return false;
  return bg::covered_by(x, m.workspace);
}

TEST(VisibilityPolygon, MatchesSegmentTestsOnRandomConcaveMaps) {
  std::mt19937 rng(7);
  int checked = 0;
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    const auto map = scenario::GenerateRandomMap(seed, {.num_obstacles = 8, .concave_fraction = 0.6});
    const MultiPolygon free = FreeRegion(map);
    const Polygon vis = VisibilityPolygon(free, map.start);
    ASSERT_FALSE(vis.outer().empty());
    std::string why;
    ASSERT_TRUE(bg::is_valid(vis, why)) << "seed " << seed << ": " << why;
    // Its boundary as a line (Boost measures a ring as an area: 0 inside).
    const bg::model::linestring<Vec2> boundary(vis.outer().begin(), vis.outer().end());
    std::uniform_real_distribution<double> u(0, map.workspace.max_corner().x());
    for (int i = 0; i < 200; ++i) {
      const Vec2 x(u(rng), u(rng));
      if (bg::distance(x, boundary) < 1e-6) continue;  // on V's boundary: either answer is right
      EXPECT_EQ(bg::within(x, vis), SeenExactly(map, map.start, x))
          << "seed " << seed << ", point (" << x.x() << ", " << x.y() << ")";
      ++checked;
    }
  }
  EXPECT_GT(checked, 5000);
}

// The span sweep and the R-tree probes are two ways to the same first edge
// of every wedge: the same polygon, point for point, from free points, from
// boundary vertices and from edge midpoints (the viewpoints of r_f = 0), on
// maps from sparse to dense, and on a grid map where many vertices line up.
TEST(VisibilityPolygon, SpanSweepAndRTreeProbesGiveTheSamePolygon) {
  std::mt19937 rng(11);
  int compared = 0;
  auto compare = [&](const MultiPolygon& free, const Vec2& o, const std::string& where) {
    const Polygon a = VisibilityPolygon(free, o, RayCasting::kRTreeProbes);
    const Polygon b = VisibilityPolygon(free, o, RayCasting::kSpanSweep);
    ASSERT_EQ(a.outer().size(), b.outer().size()) << where;
    for (std::size_t i = 0; i < a.outer().size(); ++i)
      ASSERT_EQ(a.outer()[i], b.outer()[i]) << where << " vertex " << i;
    compared += !a.outer().empty();
  };
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const auto map = scenario::GenerateRandomMap(
        seed, {.num_obstacles = 2 + static_cast<int>(seed % 5) * 4, .concave_fraction = 0.6});
    const MultiPolygon free = FreeRegion(map);
    const std::string at = "seed " + std::to_string(seed);
    compare(free, map.start, at + " start");
    compare(free, map.goal, at + " goal");
    std::uniform_real_distribution<double> u(0, map.workspace.max_corner().x());
    for (int i = 0; i < 10; ++i) {
      const Vec2 x(u(rng), u(rng));
      if (bg::covered_by(x, free)) compare(free, x, at + " free point");
    }
    const Ring& ring = free.front().inners().empty() ? free.front().outer() : free.front().inners().front();
    for (std::size_t i = 0; i + 1 < ring.size(); i += 3) {
      compare(free, ring[i], at + " vertex");
      compare(free, Vec2(0.5 * (ring[i] + ring[i + 1])), at + " edge midpoint");
    }
  }
  // A grid of unit blocks: vertices on common lines through many viewpoints.
  MultiPolygon blocks;
  for (int i = 1; i < 9; i += 2)
    for (int j = 1; j < 9; j += 2) blocks.push_back(ToPolygon(Box(Vec2(i, j), Vec2(i + 1, j + 1))));
  MultiPolygon grid;
  bg::difference(ToPolygon(Box(Vec2(0, 0), Vec2(10, 10))), blocks, grid);
  for (double x = 0.0; x <= 10.0; x += 0.5)
    for (double y = 0.0; y <= 10.0; y += 0.5)
      if (bg::covered_by(Vec2(x, y), grid)) compare(grid, Vec2(x, y), "grid");
  EXPECT_GT(compared, 600);
}

TEST(VisibilityPolygon, InAnEmptyRoomIsTheRoom) {
  MultiPolygon room{ToPolygon(Box(Vec2(0, 0), Vec2(3, 2)))};
  const Polygon v = VisibilityPolygon(room, Vec2(1, 1));
  EXPECT_NEAR(bg::area(v), 6.0, 1e-12);
  EXPECT_EQ(OpenVertices(v.outer()).size(), 4u);
}

TEST(VisibilityPolygon, ShadowBehindABoxIsExact) {
  MultiPolygon free;
  bg::difference(ToPolygon(Box(Vec2(0, 0), Vec2(10, 10))), ToPolygon(Box(Vec2(4, 4), Vec2(6, 6))), free);
  const Polygon v = VisibilityPolygon(free, Vec2(1, 5));
  // Hidden: the wedge between the rays through the near corners (4, 4) and
  // (4, 6), from x = 4 to the wall: a trapezoid of widths 2 and 6 over 6 m,
  // 24 m^2, of which 4 m^2 is the box. Visible: 100 - 24 = 76 m^2.
  EXPECT_FALSE(bg::within(Vec2(8, 5), v));
  EXPECT_TRUE(bg::within(Vec2(8, 8.5), v));
  EXPECT_TRUE(bg::within(Vec2(8, 1.5), v));
  EXPECT_NEAR(bg::area(v), 76.0, 1e-9);
}

TEST(VisibilityPolygon, ViewpointOnAnObstacleCornerSeesOnlyTheFreeSide) {
  MultiPolygon free;
  bg::difference(ToPolygon(Box(Vec2(0, 0), Vec2(10, 10))), ToPolygon(Box(Vec2(4, 4), Vec2(6, 6))), free);
  const Polygon v = VisibilityPolygon(free, Vec2(4, 4));
  std::string why;
  EXPECT_TRUE(bg::is_valid(v, why)) << why;
  EXPECT_FALSE(bg::within(Vec2(5, 5), v));
  EXPECT_TRUE(bg::within(Vec2(2, 2), v));
  EXPECT_TRUE(bg::within(Vec2(8, 2), v));
  EXPECT_FALSE(bg::within(Vec2(8, 8), v));
}

}  // namespace
}  // namespace coopmmr::geometry
