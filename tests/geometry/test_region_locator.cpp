// RegionLocator must give Boost's covered_by for the whole region, both on
// rings it tests with Boost and on the large ones it tests by their edges'
// R-tree (1000 vertices or more).

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "coopmmr/geometry/polygon.hpp"
#include "coopmmr/geometry/region_locator.hpp"

namespace coopmmr::geometry {
namespace {

// A star-shaped ring of n vertices about c whose radius alternates between
// r_in and r_out: many reflex corners, and horizontal rays from inside meet
// many of its edges.
VertexList Star(const Vec2& c, double r_in, double r_out, int n) {
  VertexList v;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * std::numbers::pi * k / n;
    v.push_back(c + (k % 2 ? r_in : r_out) * Vec2(std::cos(a), std::sin(a)));
  }
  return v;
}

// Two polygons: a large star (2400 vertices) with a large star hole (1200)
// and a small square hole, and a small polygon beside it.
MultiPolygon Region() {
  Polygon big = ToPolygon(Star({0, 0}, 8, 10, 2400));
  big.inners().push_back(ToPolygon(Star({0, 0}, 3, 4, 1200)).outer());
  big.inners().push_back(ToPolygon(VertexList{{5, -1}, {6, -1}, {6, 1}, {5, 1}}).outer());
  bg::correct(big);
  Polygon small = ToPolygon(VertexList{{12, -2}, {14, -2}, {14, 2}, {12, 2}});
  MultiPolygon region{big, small};
  EXPECT_TRUE(bg::is_valid(region));
  return region;
}

TEST(RegionLocator, CoversWhereBoostsCoveredByDoes) {
  const MultiPolygon region = Region();
  const RegionLocator locator(region);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> x(-11, 15), y(-11, 11);
  int inside = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vec2 p(x(rng), y(rng));
    const bool want = bg::covered_by(p, region);
    inside += want;
    ASSERT_EQ(locator.Covers(p), want) << p.x() << ", " << p.y();
  }
  EXPECT_GT(inside, 2000);   // both answers were asked for
  EXPECT_LT(inside, 18000);
}

TEST(RegionLocator, CoversTheBoundaryItself) {
  const MultiPolygon region = Region();
  const RegionLocator locator(region);
  for (const Polygon& poly : region) {
    std::vector<const Ring*> rings{&poly.outer()};
    for (const Ring& h : poly.inners()) rings.push_back(&h);
    for (const Ring* r : rings) {
      for (std::size_t i = 0; i + 1 < r->size(); ++i) {
        const Vec2 a = (*r)[i], b = (*r)[i + 1];
        EXPECT_TRUE(locator.Covers(a)) << a.x() << ", " << a.y();
        // Midpoints of axis-aligned edges lie on them exactly.
        if (a.x() == b.x() || a.y() == b.y()) {
          EXPECT_TRUE(locator.Covers(0.5 * (a + b)));
        }
      }
    }
  }
  // On the square hole's edges, and just inside the hole.
  EXPECT_TRUE(locator.Covers({5.5, -1}));
  EXPECT_FALSE(locator.Covers({5.5, 0}));
}

TEST(RegionLocator, FindsTheBoundaryNearerThanADistanceWhereBoostsDistanceDoes) {
  const MultiPolygon region = Region();
  const RegionLocator locator(region, 0);
  // The boundary as linestrings, every ring of every polygon.
  bg::model::multi_linestring<bg::model::linestring<Vec2>> boundary;
  for (const Polygon& poly : region) {
    boundary.emplace_back(poly.outer().begin(), poly.outer().end());
    for (const Ring& h : poly.inners()) boundary.emplace_back(h.begin(), h.end());
  }
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> x(-11, 15), y(-11, 11), d(0.0, 1.0);
  int near = 0;
  for (int i = 0; i < 5000; ++i) {
    const Vec2 p(x(rng), y(rng));
    const double within = d(rng), distance = bg::distance(p, boundary);
    if (std::abs(distance - within) < 1e-9) continue;  // too close to call either way
    near += distance < within;
    ASSERT_EQ(locator.BoundaryNearerThan(p, within), distance < within) << p.x() << ", " << p.y() << " within " << within;
  }
  EXPECT_GT(near, 500);  // both answers were asked for
  EXPECT_LT(near, 4500);
  EXPECT_FALSE(locator.BoundaryNearerThan(region.front().outer().front(), 0.0));
}

}  // namespace
}  // namespace coopmmr::geometry
