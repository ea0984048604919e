#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "coopmmr/geometry/convex_partition.hpp"
#include "coopmmr/geometry/polygon.hpp"
#include "support/random_polygons.hpp"

namespace coopmmr::geometry {
namespace {

bool SharesAnEdge(const VertexList& p, const VertexList& q) {
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = 0; j < q.size(); ++j)
      if ((p[i] - q[(j + 1) % q.size()]).norm() < 1e-12 && (p[(i + 1) % p.size()] - q[j]).norm() < 1e-12) return true;
  return false;
}

// Convex counter-clockwise pieces, interiors apart, together the polygon,
// each after the first sharing an edge with one before it. "Together" by
// area and at sample points away from every boundary, where each point of
// the polygon is in exactly one piece (Boost's overlays of the pieces are
// no judge: without rescaling they lose pieces along the shared diagonals).
void ExpectPartition(const VertexList& polygon, const std::vector<VertexList>& pieces) {
  double area = 0;
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    const VertexList& p = pieces[k];
    ASSERT_GE(p.size(), 3u);
    EXPECT_GT(SignedArea(p), 0.0);
    for (std::size_t i = 0; i < p.size(); ++i)
      EXPECT_GE(Orient(p[(i + p.size() - 1) % p.size()], p[i], p[(i + 1) % p.size()]), -1e-12) << "piece " << k;
    area += SignedArea(p);
    if (k > 0) {
      bool touches_earlier = false;
      for (std::size_t j = 0; j < k; ++j) touches_earlier = touches_earlier || SharesAnEdge(p, pieces[j]);
      EXPECT_TRUE(touches_earlier) << "piece " << k;
    }
  }
  const double expected = std::abs(SignedArea(polygon));
  EXPECT_NEAR(area, expected, 1e-9 * (1 + expected));
  const Polygon whole = ToPolygon(polygon);
  std::vector<Polygon> parts;
  for (const VertexList& p : pieces) parts.push_back(ToPolygon(p));
  Box box;
  bg::envelope(whole, box);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(box.min_corner().x(), box.max_corner().x());
  std::uniform_real_distribution<double> uy(box.min_corner().y(), box.max_corner().y());
  for (int k = 0; k < 300; ++k) {
    const Vec2 x(ux(rng), uy(rng));
    bool near_a_boundary = bg::distance(x, bg::model::linestring<Vec2>(whole.outer().begin(), whole.outer().end())) < 1e-6;
    int holding = 0;
    for (const Polygon& part : parts) {
      near_a_boundary = near_a_boundary ||
                        bg::distance(x, bg::model::linestring<Vec2>(part.outer().begin(), part.outer().end())) < 1e-6;
      holding += bg::within(x, part);
    }
    if (near_a_boundary) continue;
    EXPECT_EQ(holding, bg::within(x, whole) ? 1 : 0) << "at " << x.transpose();
  }
}

TEST(ConvexPartition, ConvexIsOnePieceAndAnLTwo) {
  const VertexList square{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  ASSERT_EQ(ConvexPartition(square)->size(), 1u);
  const VertexList l{{0, 0}, {5.5, 0}, {5.5, 0.6}, {1, 0.6}, {1, 3.3}, {0, 3.3}};
  const auto pieces = ConvexPartition(l);
  ASSERT_TRUE(pieces.has_value());
  EXPECT_EQ(pieces->size(), 2u);
  ExpectPartition(l, *pieces);
  // Clockwise input, and a vertex on a straight stretch: the same L.
  VertexList cw{{0, 3.3}, {1, 3.3}, {1, 0.6}, {3, 0.6}, {5.5, 0.6}, {5.5, 0}, {0, 0}};
  const auto again = ConvexPartition(cw);
  ASSERT_TRUE(again.has_value());
  EXPECT_EQ(again->size(), 2u);
  ExpectPartition(cw, *again);
}

TEST(ConvexPartition, DegenerateInputIsDeclined) {
  EXPECT_FALSE(ConvexPartition({{0, 0}, {1, 0}}).has_value());
  EXPECT_FALSE(ConvexPartition({{0, 0}, {1, 0}, {2, 0}}).has_value());  // all on a line
}

TEST(ConvexPartition, RandomStarsAndCombs) {
  std::mt19937 rng(20261222);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int tried = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const VertexList v = testing::RandomStarPolygon(rng, 4, 30, trial % 2 == 1);
    if (v.size() < 3 || !IsSimplePolygon(v) || SignedArea(v) <= 0) continue;
    ++tried;
    const auto pieces = ConvexPartition(v);
    ASSERT_TRUE(pieces.has_value()) << "trial " << trial;
    ExpectPartition(v, *pieces);
  }
  const VertexList comb{{0, 0}, {5, 0}, {5, 3}, {4, 3}, {4, 1}, {3, 1}, {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}};
  const auto teeth = ConvexPartition(comb);
  ASSERT_TRUE(teeth.has_value());
  ExpectPartition(comb, *teeth);
  EXPECT_GT(tried, 100);
}

}  // namespace
}  // namespace coopmmr::geometry
