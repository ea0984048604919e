#pragma once
// Random test polygons shared by the geometry tests.

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "coopmmr/geometry/types.hpp"

namespace coopmmr::testing {

/// A polygon star-shaped about the origin: min_vertices + floor(extra * u)
/// sorted random angles, each at a radius in [0.3, 2.3); on a 0.25 m grid
/// when `on_grid`, so that vertices fall exactly on axis-aligned lines
/// (straight stretches and ties). Near-repeated points are dropped; the
/// result may still not be simple, which callers check.
inline geometry::VertexList RandomStarPolygon(std::mt19937& rng, int min_vertices, int extra, bool on_grid) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int m = min_vertices + static_cast<int>(u(rng) * extra);
  std::vector<double> angles(m);
  for (double& a : angles) a = 2 * std::numbers::pi * u(rng);
  std::sort(angles.begin(), angles.end());
  geometry::VertexList v;
  for (double a : angles) {
    geometry::Vec2 p = (0.3 + 2.0 * u(rng)) * geometry::Vec2(std::cos(a), std::sin(a));
    if (on_grid) p = (4.0 * p).array().round() / 4.0;
    if (v.empty() || (p - v.back()).norm() > 1e-9) v.push_back(p);
  }
  return v;
}

}  // namespace coopmmr::testing
