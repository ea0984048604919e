// Seeded random scenarios on a real occupancy map (the campaign's
// stand-in for the maps users bring): valid, repeatable, with the room the
// header promises for the team's ends and for every mover's whole motion.

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <set>

#include "coopmmr/geometry/polygon.hpp"
#include "coopmmr/scenario/load.hpp"
#include "coopmmr/scenario/random_map_scenario.hpp"
#include "support/scratch.hpp"
#include "support/source_path.hpp"

namespace {

namespace bg = boost::geometry;
using namespace coopmmr;
using geometry::Vec2;

const scenario::OccupancyMap& Depot() {
  static const scenario::OccupancyMap map =
      scenario::LoadOccupancyMap(coopmmr::testing::SourcePath({"scenarios/maps/", "depot.yaml"}));
  return map;
}

// Distance from a point or a segment to the nearest static obstacle or the
// workspace's edge.
template <typename Shape>
double Room(const scenario::Scenario& s, const Shape& shape) {
  double least = 1e9;
  for (const auto& o : s.static_obstacles) least = std::min(least, bg::distance(shape, geometry::ToPolygon(o)));
  const geometry::Box w = s.workspace;
  const Vec2 corners[4] = {w.min_corner(), {w.max_corner().x(), w.min_corner().y()}, w.max_corner(),
                           {w.min_corner().x(), w.max_corner().y()}};
  for (int k = 0; k < 4; ++k)
    least = std::min(least, bg::distance(shape, bg::model::segment<Vec2>(corners[k], corners[(k + 1) % 4])));
  return least;
}

double Reach(const scenario::Scenario& s) {
  double object = 0.0;
  for (const auto& p : s.object.footprint) object = std::max(object, p.norm());
  return object + 0.55;
}

TEST(RandomMapScenario, RepeatableValidScenariosWithRoomAtBothEndsAndAlongEveryMove) {
  std::set<std::size_t> teams, movers;
  bool patrol = false, from_rest = false;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const std::string yaml = scenario::RandomMapScenarioYaml(seed, Depot());
    ASSERT_EQ(yaml, scenario::RandomMapScenarioYaml(seed, Depot())) << "not deterministic";
    const scenario::Scenario s = scenario::ParseScenario(yaml, "random_map.yaml");
    teams.insert(s.robots.size());
    movers.insert(s.dynamic_obstacles.size());
    const Vec2 start(s.object.start.x, s.object.start.y), goal(s.object.goal.x, s.object.goal.y);
    const double trip = (goal - start).norm();
    EXPECT_GE(trip, 4.0 - 1e-4) << "seed " << seed;
    EXPECT_LE(trip, 12.0 + 1e-4) << "seed " << seed;
    // The cover may reach a cell beyond the blocked cells (its tolerance).
    EXPECT_GE(Room(s, start), Reach(s) + 0.15 - 0.05) << "seed " << seed;
    EXPECT_GE(Room(s, goal), Reach(s) + 0.15 - 0.05) << "seed " << seed;
    for (const auto& d : s.dynamic_obstacles) {
      for (std::size_t k = 1; k < d.waypoints.size(); ++k) {
        const auto& a = d.waypoints[k - 1];
        const auto& b = d.waypoints[k];
        // 0.05 m of room beyond its radius, less the cover's one-cell tolerance.
        EXPECT_GE(Room(s, bg::model::segment<Vec2>(a.p, b.p)), d.radius) << "seed " << seed << " " << d.name;
        if ((b.p - a.p).norm() > 0) {
          EXPECT_LE((b.p - a.p).norm() / (b.t - a.t), 0.25 + 1e-3) << "seed " << seed;
        }
      }
      for (double t = 0.0; t <= 5.0; t += 0.25)
        EXPECT_GE((d.PositionAt(t) - start).norm(), Reach(s) + 0.15 + 0.1 + d.radius - 1e-3) << "seed " << seed;
      (d.VelocityAt(0.0).norm() == 0.0 ? from_rest : patrol) = true;
      if (d.waypoints.size() == 3 && d.waypoints[0].p == d.waypoints[1].p) {  // a crossing: it stays where it ends
        for (const Vec2& end : {start, goal})
          EXPECT_GE((d.waypoints.back().p - end).norm(), Reach(s) + 0.15 + 0.1 + d.radius - 1e-3) << "seed " << seed;
      }
    }
  }
  EXPECT_GE(teams.size(), 3u);
  EXPECT_GE(movers.size(), 3u);
  EXPECT_TRUE(patrol);
  EXPECT_TRUE(from_rest) << "no mover waits at first";
}

TEST(RandomMapScenario, AMapWithNoRoomForTheTeamIsAnErrorNamingTheMap) {
  const std::filesystem::path dir = coopmmr::testing::ScratchPath("random_map_small");
  std::filesystem::create_directories(dir);
  {
    std::ofstream pgm(dir / "small.pgm", std::ios::binary);
    pgm << "P5\n20 20\n255\n" << std::string(400, static_cast<char>(254));
  }
  std::ofstream(dir / "small.yaml") << "image: small.pgm\nresolution: 0.1\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
                                       "occupied_thresh: 0.65\nfree_thresh: 0.25\n";
  const auto map = scenario::LoadOccupancyMap((dir / "small.yaml").string());
  try {
    scenario::RandomMapScenarioYaml(1, map);
    FAIL() << "a 2 m map has no start and goal 4 m apart";
  } catch (const scenario::ScenarioError& e) {
    EXPECT_EQ(e.file(), (dir / "small.yaml").string());
    EXPECT_NE(e.message().find("no start and goal"), std::string::npos) << e.message();
  }
}

}  // namespace
