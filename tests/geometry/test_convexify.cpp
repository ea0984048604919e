#include <gtest/gtest.h>

#include "coopmmr/geometry/convexify.hpp"
#include "coopmmr/geometry/polygon.hpp"

namespace coopmmr::geometry {
namespace {

void ExpectGuarantees(const Polygon& poly, const Vec2& p0, const Vec2& p1, const ConvexifyResult& r) {
  const HPolygon& h = r.region;
  ASSERT_GE(h.num_faces(), 3);
  EXPECT_LE(h.MaxViolation(p0), 1e-9);
  EXPECT_LE(h.MaxViolation(p1), 1e-9);
  const auto& v = h.vertices();
  for (std::size_t i = 0; i < v.size(); ++i)
    EXPECT_GE(Orient(v[i], v[(i + 1) % v.size()], v[(i + 2) % v.size()]), -1e-12) << "not convex at " << i;
  MultiPolygon outside;
  bg::difference(ToPolygon(v), poly, outside);
  EXPECT_LE(bg::area(outside), 1e-9) << "region leaves the polygon";
}

TEST(Convexify, ConvexInputComesBackWhole) {
  const Polygon square = ToPolygon(Box(Vec2(0, 0), Vec2(4, 2)));
  const auto r = ConvexifyAroundSegment(square, {1, 1}, {3, 1}, 0.2);
  EXPECT_TRUE(r.cuts.empty());
  EXPECT_NEAR(r.region.Area(), 8.0, 1e-12);
  EXPECT_EQ(r.region.num_faces(), 4);
}

TEST(Convexify, CollinearVerticesAreNotFaces) {
  const Polygon p = ToPolygon(VertexList{{0, 0}, {1, 0}, {2, 0}, {4, 0}, {4, 2}, {2, 2}, {0, 2}});
  const auto r = ConvexifyAroundSegment(p, {1, 1}, {3, 1}, 0.2);
  EXPECT_EQ(r.region.num_faces(), 4);
}

TEST(Convexify, LShapeCutAtItsInnerCornerKeepsTheSegmentSide) {
  // Corridor along x with a side room going up: the inner corner (3, 1) is
  // concave; the segment runs along the corridor.
  const Polygon l = ToPolygon(VertexList{{0, 0}, {5, 0}, {5, 4}, {3, 4}, {3, 1}, {0, 1}});
  const auto r = ConvexifyAroundSegment(l, {0.5, 0.5}, {4, 0.5}, 0.3);
  ExpectGuarantees(l, {0.5, 0.5}, {4, 0.5}, r);
  EXPECT_EQ(r.cuts.size(), 1u);
  EXPECT_TRUE(r.cuts[0].touch.isApprox(Vec2(3, 1)));
  EXPECT_GT(r.base_ellipse.b, 0.0);
}

TEST(Convexify, UShapeNeedsSeveralCuts) {
  const Polygon u = ToPolygon(VertexList{{0, 0}, {6, 0}, {6, 5}, {4, 5}, {4, 2}, {2, 2}, {2, 5}, {0, 5}});
  const auto r = ConvexifyAroundSegment(u, {1, 1}, {5, 1}, 0.4);
  ExpectGuarantees(u, {1, 1}, {5, 1}, r);
  EXPECT_GE(r.cuts.size(), 2u);
}

TEST(Convexify, SegmentGrazingAConcaveVertex) {
  // The segment touches the notch's tip (3, 1) exactly (formation radius 0).
  const Polygon p = ToPolygon(VertexList{{0, 0}, {6, 0}, {6, 3}, {3.5, 3}, {3, 1}, {2.5, 3}, {0, 3}});
  const Vec2 p0(0.5, 1), p1(5.5, 1);
  const auto r = ConvexifyAroundSegment(p, p0, p1, 0.0);
  ExpectGuarantees(p, p0, p1, r);
}

TEST(Convexify, SegmentAlongAnObstacleEdge) {
  // Segment lies on the lower edge of the notch [2, 4] x [1, 3] cut into the room.
  const Polygon p = ToPolygon(VertexList{{0, 0}, {6, 0}, {6, 3}, {4, 3}, {4, 1}, {2, 1}, {2, 3}, {0, 3}});
  const Vec2 p0(2, 1), p1(4, 1);
  const auto r = ConvexifyAroundSegment(p, p0, p1, 0.0);
  ExpectGuarantees(p, p0, p1, r);
  EXPECT_GT(r.region.Area(), 1.0);
}

TEST(Convexify, SegmentEndsAtConcaveVertices) {
  const Polygon p = ToPolygon(VertexList{{0, 0}, {6, 0}, {6, 3}, {4, 3}, {4, 1}, {2, 1}, {2, 3}, {0, 3}});
  const Vec2 p0(1, 0.5), p1(4, 1);  // ends on the notch corner
  const auto r = ConvexifyAroundSegment(p, p0, p1, 0.0);
  ExpectGuarantees(p, p0, p1, r);
}

TEST(Convexify, VeryShortSegment) {
  const Polygon u = ToPolygon(VertexList{{0, 0}, {6, 0}, {6, 5}, {4, 5}, {4, 2}, {2, 2}, {2, 5}, {0, 5}});
  const Vec2 p0(3, 1), p1(3 + 1e-7, 1);
  const auto r = ConvexifyAroundSegment(u, p0, p1, 0.2);
  ExpectGuarantees(u, p0, p1, r);
}

TEST(Convexify, HoleNextToTheSegment) {
  MultiPolygon free;
  bg::difference(ToPolygon(Box(Vec2(0, 0), Vec2(10, 6))), ToPolygon(Box(Vec2(4, 3), Vec2(5, 4))), free);
  ASSERT_EQ(free.size(), 1u);
  const auto r = ConvexifyAroundSegment(free[0], {1, 2}, {9, 2}, 0.5);
  ExpectGuarantees(free[0], {1, 2}, {9, 2}, r);
}

TEST(Convexify, AroundAPointTheRegionHoldsTheDiscToTheNearestCornerOrWall) {
  // eight_robots' goal: a pillar 2.9 m to its left, the wall 1.8 m to its
  // right. An ellipse along x (the old rule for a point) touched the pillar's
  // corners with a thin ellipse whose tangents left a band of +-0.87 m.
  MultiPolygon free;
  bg::difference(ToPolygon(Box(Vec2(0, 0), Vec2(14, 10))), ToPolygon(Box(Vec2(8.5, 4.5), Vec2(9.3, 5.5))), free);
  ASSERT_EQ(free.size(), 1u);
  const Vec2 goal(12.2, 5.0);
  const auto r = ConvexifyAroundSegment(free[0], goal, goal, 0.9);
  ExpectGuarantees(free[0], goal, goal, r);
  EXPECT_NEAR(r.base_ellipse.a, r.base_ellipse.b, 1e-12);
  EXPECT_GE(r.region.Clearance(goal), 1.8 - 1e-9);
}

TEST(Convexify, RejectsASegmentOutsideThePolygon) {
  EXPECT_THROW(ConvexifyAroundSegment(ToPolygon(Box(Vec2(0, 0), Vec2(1, 1))), {2, 2}, {3, 3}, 0.1),
               std::invalid_argument);
}

}  // namespace
}  // namespace coopmmr::geometry
