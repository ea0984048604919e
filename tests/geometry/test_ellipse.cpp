#include <gtest/gtest.h>

#include <cmath>

#include "coopmmr/geometry/ellipse.hpp"

namespace coopmmr::geometry {
namespace {

Ellipse Tilted() { return {Vec2(1, 2), Vec2(std::cos(0.3), std::sin(0.3)), 2.0, 0.5}; }

TEST(Ellipse, MetricIsOneOnTheBoundary) {
  const Ellipse e = Tilted();
  for (double t = 0; t < 6.28; t += 0.1) {
    const Vec2 x = e.center + e.a * std::cos(t) * e.major_axis + e.b * std::sin(t) * Perp(e.major_axis);
    EXPECT_NEAR(e.Metric(x), 1.0, 1e-12);
    EXPECT_NEAR(e.Scaled(2.0).Metric(x), 0.5, 1e-12);
  }
}

TEST(Ellipse, NormalIsTheMetricGradientDirection) {
  const Ellipse e = Tilted();
  const Vec2 x(2.3, 2.9);
  const double h = 1e-6;
  const Vec2 g((e.Metric(x + Vec2(h, 0)) - e.Metric(x - Vec2(h, 0))) / (2 * h),
               (e.Metric(x + Vec2(0, h)) - e.Metric(x - Vec2(0, h))) / (2 * h));
  EXPECT_LT((e.OutwardNormal(x) - g.normalized()).norm(), 1e-8);
}

TEST(Ellipse, TangentHalfPlaneContainsTheWholeEllipse) {
  const Ellipse e = Tilted();
  const Vec2 x = e.center + 0.7 * e.a * e.major_axis + 0.71 * e.b * Perp(e.major_axis);
  const Ellipse through = e.Scaled(e.Metric(x));
  const Vec2 n = e.OutwardNormal(x);
  for (double t = 0; t < 6.28; t += 0.01) {
    const Vec2 y = through.center + through.a * std::cos(t) * through.major_axis +
                   through.b * std::sin(t) * Perp(through.major_axis);
    EXPECT_LE(n.dot(y - x), 1e-12);
  }
}

}  // namespace
}  // namespace coopmmr::geometry
