// CoverBlockedCells: every blocked cell inside the polygons, the polygons
// simple and close to the cells, on random grids and on the shapes where
// tracing goes wrong (specks, holes, diagonal touches).

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "coopmmr/geometry/cell_cover.hpp"
#include "coopmmr/geometry/dilation.hpp"
#include "coopmmr/geometry/polygon.hpp"

namespace {

using namespace coopmmr::geometry;

MultiPolygon Union(const std::vector<VertexList>& polygons) {
  std::vector<Polygon> all;
  for (const auto& p : polygons) all.push_back(ToPolygon(p));
  return UniteObstacles(all);
}

// The blocked area the union leaves out, summed over the blocked cells
// (exact: each cell intersected with the union).
double UncoveredBlockedArea(const CellGrid& g, const MultiPolygon& u) {
  double missing = 0.0;
  for (int r = 0; r < g.rows; ++r)
    for (int c = 0; c < g.cols; ++c) {
      if (!g.Blocked(c, r)) continue;
      MultiPolygon inside;
      bg::intersection(ToPolygon(g.Cell(c, r)), u, inside);
      missing += g.resolution * g.resolution - bg::area(inside);
    }
  return missing;
}

// How far a vertex or edge midpoint of the polygons lies from the nearest blocked cell.
double FarthestFromBlocked(const CellGrid& g, const std::vector<VertexList>& polygons) {
  double worst = 0.0;
  for (const auto& p : polygons)
    for (std::size_t i = 0; i < p.size(); ++i)
      for (const Vec2& q : {p[i], Vec2(0.5 * (p[i] + p[(i + 1) % p.size()]))}) {
        double best = 1e9;
        for (int r = 0; r < g.rows; ++r)
          for (int c = 0; c < g.cols; ++c)
            if (g.Blocked(c, r)) best = std::min(best, static_cast<double>(bg::distance(q, ToPolygon(g.Cell(c, r)))));
        worst = std::max(worst, best);
      }
  return worst;
}

// Blobs, walls, specks and salt noise.
CellGrid RandomGrid(unsigned seed, int cols, int rows) {
  std::mt19937 rng(seed);
  CellGrid g{cols, rows, 0.05, Vec2(-1.0, 2.0), std::vector<std::uint8_t>(static_cast<std::size_t>(cols) * rows, 0)};
  std::uniform_int_distribution<int> col(0, cols - 1), row(0, rows - 1), size(1, 6);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 6; ++k) {
    const int c0 = col(rng), r0 = row(rng), w = size(rng), h = size(rng);
    const bool hollow = u(rng) < 0.4;
    for (int r = r0; r < std::min(rows, r0 + h + 2); ++r)
      for (int c = c0; c < std::min(cols, c0 + w + 2); ++c) {
        const bool edge = r == r0 || c == c0 || r == r0 + h + 1 || c == c0 + w + 1;
        if (!hollow || edge) g.blocked[static_cast<std::size_t>(r) * cols + c] = 1;
      }
  }
  for (auto& b : g.blocked)
    if (u(rng) < 0.04) b = 1;
  return g;
}

void ExpectValidCover(const CellGrid& g, double tolerance, const std::string& what) {
  CellCoverStats stats;
  const auto polygons = CoverBlockedCells(g, tolerance, &stats);
  for (const auto& p : polygons) {
    std::string why;
    EXPECT_TRUE(IsSimplePolygon(p, &why)) << what << ": " << why;
  }
  EXPECT_LT(UncoveredBlockedArea(g, Union(polygons)), 1e-12) << what;
  EXPECT_LE(FarthestFromBlocked(g, polygons), std::max(tolerance, g.resolution / std::sqrt(2.0)) + 2e-6) << what;
}

TEST(CellCover, EveryBlockedCellIsInsideSimplePolygonsCloseToTheCellsOnRandomGrids) {
  for (unsigned seed = 1; seed <= 40; ++seed) {
    const CellGrid g = RandomGrid(seed, 24, 18);
    for (double tolerance : {0.0, 0.05, 0.12}) ExpectValidCover(g, tolerance, "seed " + std::to_string(seed));
  }
}

TEST(CellCover, ASingleCellIsKeptAsItsOwnSquare) {
  CellGrid g{5, 5, 0.1, Vec2(0, 0), std::vector<std::uint8_t>(25, 0)};
  g.blocked[2 * 5 + 3] = 1;  // column 3, row 2
  const auto polygons = CoverBlockedCells(g, 0.1);
  ASSERT_EQ(polygons.size(), 1u);
  EXPECT_EQ(polygons[0].size(), 4u);
  EXPECT_NEAR(std::abs(SignedArea(polygons[0])), 0.01, 1e-5);
  EXPECT_TRUE(bg::within(Vec2(0.35, 0.25), ToPolygon(polygons[0])));
}

TEST(CellCover, ARingOfCellsIsCutIntoSimplePiecesThatLeaveItsHoleFree) {
  CellGrid g{12, 12, 0.1, Vec2(0, 0), std::vector<std::uint8_t>(144, 0)};
  for (int r = 2; r <= 9; ++r)
    for (int c = 2; c <= 9; ++c)
      if (r == 2 || r == 9 || c == 2 || c == 9) g.blocked[static_cast<std::size_t>(r) * 12 + c] = 1;
  CellCoverStats stats;
  const auto polygons = CoverBlockedCells(g, 0.0, &stats);
  EXPECT_GE(polygons.size(), 2u);
  EXPECT_GE(stats.hole_cuts, 1);
  const MultiPolygon u = Union(polygons);
  EXPECT_FALSE(bg::within(Vec2(0.6, 0.6), u));  // the middle of the hole
  // 28 cells and the half cells at the hole's four corners, where its
  // traced boundary steps diagonally.
  EXPECT_NEAR(bg::area(u), 0.30, 1e-4);
  ExpectValidCover(g, 0.1, "ring");
}

TEST(CellCover, CellsTouchingOnlyAtCornersAreCoveredWhole) {
  // A checkerboard: every blocked cell meets the next at a corner only.
  CellGrid g{8, 8, 0.05, Vec2(0, 0), std::vector<std::uint8_t>(64, 0)};
  for (int r = 0; r < 8; ++r)
    for (int c = 0; c < 8; ++c) g.blocked[static_cast<std::size_t>(r) * 8 + c] = (r + c) % 2;
  ExpectValidCover(g, 0.05, "checkerboard");
}

TEST(CellCover, AWideToleranceSavesVerticesOnANoisyWall) {
  // A wall 3 cells thick whose top edge wobbles by a cell.
  CellGrid g{60, 10, 0.05, Vec2(0, 0), std::vector<std::uint8_t>(600, 0)};
  for (int c = 0; c < 60; ++c)
    for (int r = 2; r < 5 + (c * 7 % 3 == 0 ? 1 : 0); ++r) g.blocked[static_cast<std::size_t>(r) * 60 + c] = 1;
  int exact = 0, coarse = 0;
  for (const auto& p : CoverBlockedCells(g, 0.0)) exact += static_cast<int>(p.size());
  for (const auto& p : CoverBlockedCells(g, 0.05)) coarse += static_cast<int>(p.size());
  EXPECT_LT(coarse, exact / 4);
  ExpectValidCover(g, 0.05, "noisy wall");
}

TEST(CellCover, RejectsAGridWhoseFlagsDoNotMatchItsSize) {
  const CellGrid g{4, 4, 0.1, Vec2(0, 0), std::vector<std::uint8_t>(15, 0)};
  EXPECT_THROW(CoverBlockedCells(g, 0.1), std::invalid_argument);
  const CellGrid ok{4, 4, 0.1, Vec2(0, 0), std::vector<std::uint8_t>(16, 0)};
  EXPECT_THROW(CoverBlockedCells(ok, -1.0), std::invalid_argument);
  EXPECT_TRUE(CoverBlockedCells(ok, 0.1).empty());
}

}  // namespace
