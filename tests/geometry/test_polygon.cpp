#include <gtest/gtest.h>

#include "coopmmr/geometry/hpolygon.hpp"
#include "coopmmr/geometry/polygon.hpp"

namespace coopmmr::geometry {
namespace {

TEST(IsSimplePolygon, AcceptsConvexAndConcaveInEitherOrientation) {
  const VertexList l{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  EXPECT_TRUE(IsSimplePolygon(l));
  EXPECT_TRUE(IsSimplePolygon(VertexList(l.rbegin(), l.rend())));
}

TEST(IsSimplePolygon, RejectsBowtieTooFewAndRepeated) {
  std::string why;
  EXPECT_FALSE(IsSimplePolygon({{0, 0}, {1, 1}, {1, 0}, {0, 1}}, &why));
  EXPECT_NE(why.find("intersect"), std::string::npos) << why;
  EXPECT_FALSE(IsSimplePolygon({{0, 0}, {1, 1}}, &why));
  EXPECT_NE(why.find("at least 3"), std::string::npos);
  EXPECT_FALSE(IsSimplePolygon({{0, 0}, {1, 0}, {1, 0}, {0, 1}}, &why));
  EXPECT_FALSE(IsSimplePolygon({{0, 0}, {1, 0}, {2, 0}}, &why));  // zero area
}

TEST(IsSimplePolygon, RejectsPinchedBoundary) {
  // A vertex touching a non-adjacent edge.
  EXPECT_FALSE(IsSimplePolygon({{0, 0}, {4, 0}, {4, 4}, {2, 0}, {0, 4}}));
}

TEST(ReflexCorners, FindsTheInnerCornerOfAnLAndEveryCornerOfAHole) {
  Polygon l = ToPolygon(VertexList{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}});
  const auto reflex = ReflexCorners(l);
  ASSERT_EQ(reflex.size(), 1u);
  EXPECT_TRUE(reflex[0].p.isApprox(Vec2(1, 1)));

  MultiPolygon with_hole;
  bg::difference(ToPolygon(Box(Vec2(0, 0), Vec2(10, 10))), ToPolygon(Box(Vec2(4, 4), Vec2(5, 5))), with_hole);
  ASSERT_EQ(with_hole.size(), 1u);
  EXPECT_EQ(ReflexCorners(with_hole[0]).size(), 4u);
}

TEST(RemoveCollinear, DropsStraightAndDuplicatePoints) {
  Ring r;
  for (const Vec2& p : VertexList{{0, 0}, {1, 0}, {2, 0}, {2, 0}, {2, 2}, {0, 2}, {0, 0}}) r.push_back(p);
  RemoveCollinear(r);
  EXPECT_EQ(OpenVertices(r).size(), 4u);
}

TEST(HPolygon, RowsAreUnitOutwardNormalsAndContainmentMatches) {
  const HPolygon p = HPolygon::FromConvexVertices({{0, 0}, {2, 0}, {2, 1}, {0, 1}});
  for (int i = 0; i < p.num_faces(); ++i) EXPECT_NEAR(p.A().row(i).norm(), 1.0, 1e-15);
  EXPECT_TRUE(p.Contains({1, 0.5}));
  EXPECT_TRUE(p.Contains({2, 1}));
  EXPECT_FALSE(p.Contains({2.1, 0.5}));
  EXPECT_NEAR(p.Clearance({1, 0.5}), 0.5, 1e-15);
  EXPECT_NEAR(p.MaxViolation({3, 0.5}), 1.0, 1e-15);
  EXPECT_NEAR(p.Area(), 2.0, 1e-15);
}

TEST(HPolygon, RejectsNonConvexAndClockwise) {
  EXPECT_THROW(HPolygon::FromConvexVertices({{0, 0}, {2, 0}, {1, 0.2}, {2, 1}, {0, 1}}), std::invalid_argument);
  EXPECT_THROW(HPolygon::FromConvexVertices({{0, 0}, {0, 1}, {2, 1}, {2, 0}}), std::invalid_argument);
  EXPECT_THROW(HPolygon::FromConvexVertices({{0, 0}, {1, 0}}), std::invalid_argument);
}

}  // namespace
}  // namespace coopmmr::geometry
