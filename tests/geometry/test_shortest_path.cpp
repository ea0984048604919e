// ShortestPath's A* prunes edges (tangency, bends that hug their corner,
// the goal's bound) and tests the rest lazily: its length must equal a plain
// Dijkstra over every mutually visible pair of nodes, with no pruning.

#include <gtest/gtest.h>

#include <limits>

#include "coopmmr/geometry/dilation.hpp"
#include "coopmmr/geometry/polygon.hpp"
#include "coopmmr/geometry/visibility_graph.hpp"
#include "coopmmr/scenario/random_map.hpp"

namespace {

using namespace coopmmr;
using namespace coopmmr::geometry;

// Dijkstra, O(V^2), over all pairs that SegmentInRegion accepts.
double BruteForceLength(const MultiPolygon& free, const Vec2& start, const Vec2& goal) {
  std::vector<Vec2> nodes{start, goal};
  for (const Corner& c : ReflexCorners(free)) nodes.push_back(c.p);
  const std::size_t n = nodes.size();
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  std::vector<char> done(n, 0);
  dist[0] = 0.0;
  for (std::size_t round = 0; round < n; ++round) {
    std::size_t u = n;
    for (std::size_t i = 0; i < n; ++i)
      if (!done[i] && (u == n || dist[i] < dist[u])) u = i;
    if (u == n || !std::isfinite(dist[u])) break;
    done[u] = 1;
    for (std::size_t v = 0; v < n; ++v) {
      if (done[v]) continue;
      const double d = dist[u] + (nodes[u] - nodes[v]).norm();
      if (d < dist[v] && SegmentInRegion(free, nodes[u], nodes[v])) dist[v] = d;
    }
  }
  return dist[1];
}

TEST(ShortestPath, AStarLengthEqualsDijkstraOverTheWholeVisibilityGraph) {
  int compared = 0;
  for (std::uint64_t seed = 1; seed <= 24; ++seed) {
    scenario::RandomMapOptions o;
    o.num_obstacles = 4 + static_cast<int>(seed % 9);
    o.start_clearance = 0.45;
    const auto m = scenario::GenerateRandomMap(seed, o);
    std::vector<Polygon> obstacles;
    for (const auto& v : m.obstacles) obstacles.push_back(ToPolygon(v));
    const double r = 0.2 + 0.05 * static_cast<double>(seed % 5);
    const MultiPolygon free = FreeSpace(m.workspace, DilateObstacles(obstacles, r), r);
    const ShortestPathResult astar = ShortestPath(free, m.start, m.goal);
    if (astar.status == PathStatus::kStartOutside || astar.status == PathStatus::kGoalOutside) continue;
    const double brute = BruteForceLength(free, m.start, m.goal);
    if (astar.status == PathStatus::kDisconnected) {
      EXPECT_FALSE(std::isfinite(brute)) << "seed " << seed;
      continue;
    }
    ++compared;
    EXPECT_NEAR(astar.length, brute, 1e-9 * brute) << "seed " << seed;
    EXPECT_EQ(astar.path.front(), m.start);
    EXPECT_EQ(astar.path.back(), m.goal);
  }
  EXPECT_GE(compared, 18);
}

}  // namespace
