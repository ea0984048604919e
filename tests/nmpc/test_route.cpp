// The region each reference sample is assigned to.

#include <gtest/gtest.h>

#include "coopmmr/nmpc/controller.hpp"

namespace coopmmr::nmpc {
namespace {

geometry::HPolygon Box(double x0, double y0, double x1, double y1) {
  return geometry::HPolygon::FromConvexVertices({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}});
}

std::vector<Vec2> Line(Vec2 a, Vec2 b, int n) {
  std::vector<Vec2> v;
  for (int i = 0; i <= n; ++i) v.push_back(a + (b - a) * (static_cast<double>(i) / n));
  return v;
}

TEST(Route, EverySampleLiesInItsRegionAndTheIndexNeverGoesBack) {
  const Route r = Route::Build(Line({0.5, 0.5}, {9.5, 0.5}, 90), {Box(0, 0, 4, 1), Box(3, 0, 7, 1), Box(6, 0, 10, 1)});
  ASSERT_EQ(r.sample_region.size(), r.samples.size());
  for (std::size_t j = 0; j < r.samples.size(); ++j) {
    EXPECT_TRUE(r.regions[static_cast<std::size_t>(r.sample_region[j])].Contains(r.samples[j])) << j;
    if (j > 0) {
      EXPECT_GE(r.sample_region[j], r.sample_region[j - 1]);
    }
  }
  EXPECT_EQ(r.sample_region.front(), 0);
  EXPECT_EQ(r.sample_region.back(), 2);
}

TEST(Route, SwitchesInTheMiddleOfAnOverlap) {
  const Route r = Route::Build(Line({0.5, 0.5}, {6.5, 0.5}, 60), {Box(0, 0, 4, 1), Box(3, 0, 7, 1)});
  for (std::size_t j = 0; j < r.samples.size(); ++j) {
    const double x = r.samples[j].x();
    if (x < 3.4) {
      EXPECT_EQ(r.sample_region[j], 0) << x;
    } else if (x > 3.6) {
      EXPECT_EQ(r.sample_region[j], 1) << x;
    }
  }
}

TEST(Route, GoalRegionServesOnlyTheGoal) {
  // The goal region is deeper than the segment's long before the goal.
  const Route r = Route::Build(Line({0.5, 0.5}, {5.5, 0.5}, 50), {Box(0, 0, 6, 1), Box(2, -3, 9, 4)}, true);
  for (std::size_t j = 0; j + 1 < r.samples.size(); ++j) EXPECT_EQ(r.sample_region[j], 0) << j;
  EXPECT_EQ(r.sample_region.back(), 1);
}

}  // namespace
}  // namespace coopmmr::nmpc
