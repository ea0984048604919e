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

TEST(FreeSpace, ShrinksTheWorkspaceByTheRadius) {
  const MultiPolygon f = FreeSpace(Box(Vec2(0, 0), Vec2(4, 3)), {}, 0.5);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_NEAR(bg::area(f), 3.0 * 2.0, 1e-12);
  EXPECT_TRUE(FreeSpace(Box(Vec2(0, 0), Vec2(4, 3)), {}, 1.6).empty());
}

}  // namespace
}  // namespace coopmmr::geometry
