// The offline stage's guarantees on thousands of generated maps, concave
// obstacles included, with formation radii from 0 (every segment then grazes
// obstacle vertices or runs along edges) upwards.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <regex>

#include "coopmmr/geometry/dilation.hpp"
#include "coopmmr/geometry/polygon.hpp"
#include "coopmmr/geometry/visibility_graph.hpp"
#include "coopmmr/global/planner.hpp"
#include "coopmmr/scenario/random_map.hpp"
#include "support/plan_checks.hpp"

namespace coopmmr::global {
namespace {

GlobalPlannerOptions Quick() {
  GlobalPlannerOptions o;
  o.diagnose_failure = false;
  return o;
}

int MapCount(int fallback) {
  const char* env = std::getenv("COOPMMR_TEST_MAPS");
  return env ? std::atoi(env) : fallback;
}

GlobalProblem ProblemFor(std::uint64_t seed, double r_f, int obstacles) {
  const auto map = scenario::GenerateRandomMap(
      seed, {.num_obstacles = obstacles, .concave_fraction = 0.5, .start_clearance = r_f});
  GlobalProblem p;
  p.workspace = map.workspace;
  p.obstacles = map.obstacles;
  p.start = map.start;
  p.goal = map.goal;
  p.formation_radius = r_f;
  return p;
}

// Shortest path for a fine *inscribed* dilation (256 arc points on the
// circle of radius r_f, Boost's buffer used directly, not the planner's
// dilation): that region lies inside the exact round Minkowski sum, so this
// length is a lower bound of the exact one. Our path is never shorter than
// the exact one (its dilation contains the sum), so
//   ours / bound <= 1.005  implies  ours <= 1.005 x exact.
double LowerBoundPathLength(const GlobalProblem& p, bool* found) {
  namespace bg = boost::geometry;
  namespace sb = bg::strategy::buffer;
  geometry::MultiPolygon input, dil;
  for (const auto& o : p.obstacles) input.push_back(geometry::ToPolygon(o));
  bg::buffer(input, dil, sb::distance_symmetric<double>(p.formation_radius), sb::side_straight(), sb::join_round(256),
             sb::end_round(256), sb::point_circle(256));
  const auto free = geometry::FreeSpace(p.workspace, dil, p.formation_radius);
  const auto r = geometry::ShortestPath(free, p.start, p.goal);
  *found = r.status == geometry::PathStatus::kFound;
  return r.length;
}

TEST(GlobalPlannerProperties, EveryGuaranteeOnThousandsOfMaps) {
  const double radii[] = {0.0, 0.05, 0.15, 0.3, 0.45, 0.6};
  const int maps = MapCount(2400);
  int solved = 0, no_path = 0, blocked = 0;
  for (int i = 0; i < maps; ++i) {
    const double r_f = radii[i % 6];
    const GlobalProblem p = ProblemFor(1000 + static_cast<std::uint64_t>(i), r_f, 4 + i % 12);
    GlobalPlan plan;
    ASSERT_NO_THROW(plan = PlanGlobal(p, Quick())) << "map " << i << " (seed " << 1000 + i << ", r_f " << r_f << ")";
    if (plan.status == GlobalPlanStatus::kNoPath) {
      ++no_path;
      continue;
    }
    if (plan.status == GlobalPlanStatus::kStartBlocked || plan.status == GlobalPlanStatus::kGoalBlocked) {
      ++blocked;
      continue;
    }
    ASSERT_EQ(plan.status, GlobalPlanStatus::kSolved) << "map " << i << ": " << plan.reason;
    ++solved;
    const testing::PlanCheck check = testing::CheckPlan(p, plan);
    ASSERT_TRUE(check.ok()) << "map " << i << " (seed " << 1000 + i << ", r_f " << r_f << "):\n" << check.Summary();
  }
  RecordProperty("solved", solved);
  EXPECT_GT(solved, maps / 2) << "generator makes too few solvable maps to mean much";
  std::cout << "maps " << maps << ": solved " << solved << ", no path " << no_path << ", start/goal blocked "
            << blocked << "\n";
}

TEST(GlobalPlannerProperties, DenseConcaveClutter) {
  // Bigger, mostly concave obstacles, packed: many overlaps, holes in the
  // visibility unions, narrow passages.
  const int maps = MapCount(2400) / 6;
  int solved = 0;
  for (int i = 0; i < maps; ++i) {
    const double r_f = 0.1 * (i % 5);
    const auto map = scenario::GenerateRandomMap(
        9000 + static_cast<std::uint64_t>(i),
        {.num_obstacles = 14 + i % 20, .concave_fraction = 0.8, .obstacle_size = 1.8, .workspace_size = 12.0,
         .start_clearance = r_f});
    const GlobalProblem p{map.workspace, map.obstacles, map.start, map.goal, r_f, 0.15, 0.25};
    GlobalPlan plan;
    ASSERT_NO_THROW(plan = PlanGlobal(p, Quick())) << "map " << i << " (r_f " << r_f << ")";
    ASSERT_NE(plan.status, GlobalPlanStatus::kRegionFailure) << "dense map " << i << ": " << plan.reason;
    if (!plan.ok()) continue;
    ++solved;
    const testing::PlanCheck check = testing::CheckPlan(p, plan);
    ASSERT_TRUE(check.ok()) << "dense map " << i << " (seed " << 9000 + i << ", r_f " << r_f << "):\n"
                            << check.Summary();
  }
  std::cout << "dense maps " << maps << ": solved " << solved << "\n";
  EXPECT_GT(solved, maps / 4);
}

TEST(GlobalPlannerProperties, PathLengthWithinHalfAPercentOfTheRoundDilation) {
  const int maps = MapCount(2400) / 8;
  int compared = 0, disagree = 0;
  double worst = 1.0;
  for (int i = 0; i < maps; ++i) {
    const double r_f = 0.1 + 0.1 * (i % 6);
    const GlobalProblem p = ProblemFor(5000 + static_cast<std::uint64_t>(i), r_f, 6 + i % 10);
    const GlobalPlan plan = PlanGlobal(p, Quick());
    bool oracle_found = false;
    const double oracle = LowerBoundPathLength(p, &oracle_found);
    if (plan.ok() != oracle_found) {
      ++disagree;  // a gap within 0.5 % of 2 r_f: open for one dilation, closed for the other
      continue;
    }
    if (!plan.ok()) continue;
    ++compared;
    const double ratio = plan.path_length / oracle;
    worst = std::max(worst, ratio);
    EXPECT_LE(ratio, 1.005) << "map " << i;
    EXPECT_GE(ratio, 1.0 - 1e-9) << "map " << i << ": shorter than the exact round dilation allows";
  }
  std::cout << "compared " << compared << " paths, worst ratio " << worst << ", connectivity disagreements "
            << disagree << "\n";
  EXPECT_GT(compared, maps / 3);
  EXPECT_LE(disagree, std::max(1, maps / 100));
}

GlobalProblem Room(double width, double height, geometry::Vec2 start, geometry::Vec2 goal, double r_f) {
  GlobalProblem p;
  p.workspace = geometry::Box(geometry::Vec2(0, 0), geometry::Vec2(width, height));
  p.start = start;
  p.goal = goal;
  p.formation_radius = r_f;
  return p;
}

TEST(GlobalPlanner, WalledOffGoalHasNoPathAndSaysSo) {
  GlobalProblem p;
  p.workspace = geometry::Box(geometry::Vec2(0, 0), geometry::Vec2(10, 10));
  // A closed ring of walls around the goal.
  p.obstacles = {{{6, 6}, {9, 6}, {9, 6.3}, {6, 6.3}},
                 {{6, 8.7}, {9, 8.7}, {9, 9}, {6, 9}},
                 {{6, 6}, {6.3, 6}, {6.3, 9}, {6, 9}},
                 {{8.7, 6}, {9, 6}, {9, 9}, {8.7, 9}}};
  p.start = {1, 1};
  p.goal = {7.5, 7.5};
  p.formation_radius = 0.3;
  const GlobalPlan plan = PlanGlobal(p);
  EXPECT_EQ(plan.status, GlobalPlanStatus::kNoPath);
  EXPECT_NE(plan.reason.find("walled off"), std::string::npos) << plan.reason;
  EXPECT_TRUE(plan.path.empty());
  EXPECT_TRUE(plan.regions.empty());
}

TEST(GlobalPlanner, NarrowGapIsNamedWithItsWidthAndPlace) {
  GlobalProblem p = Room(10, 6, {2, 3}, {8, 3}, 0.6);
  // A wall across the room with a 1.0 m door at y in [2.5, 3.5].
  p.obstacles = {{{4.8, 0}, {5.2, 0}, {5.2, 2.5}, {4.8, 2.5}}, {{4.8, 3.5}, {5.2, 3.5}, {5.2, 6}, {4.8, 6}}};
  const GlobalPlan plan = PlanGlobal(p);
  ASSERT_EQ(plan.status, GlobalPlanStatus::kNoPath);
  EXPECT_NE(plan.reason.find("gap of about 1.00"), std::string::npos) << plan.reason;
  const std::smatch at = [&] {
    std::smatch m;
    std::regex_search(plan.reason, m, std::regex(R"(near \(([0-9.]+), ([0-9.]+)\))"));
    return m;
  }();
  ASSERT_EQ(at.size(), 3u) << plan.reason;
  EXPECT_NEAR(std::stod(at[1]), 5.0, 0.25) << plan.reason;  // in the door, which is 0.4 m deep
  EXPECT_NEAR(std::stod(at[2]), 3.0, 0.05) << plan.reason;
  p.formation_radius = 0.45;
  EXPECT_TRUE(PlanGlobal(p).ok());
}

TEST(GlobalPlanner, FormationThatDoesNotFitAtTheStartIsReported) {
  const GlobalProblem p = Room(10, 6, {0.5, 3}, {8, 3}, 0.7);
  const GlobalPlan plan = PlanGlobal(p);
  EXPECT_EQ(plan.status, GlobalPlanStatus::kStartBlocked);
  EXPECT_NE(plan.reason.find("clearance there is only 0.500 m"), std::string::npos) << plan.reason;
}

TEST(GlobalPlanner, StraightShotIsOneSegmentAndOneRegion) {
  const GlobalProblem p = Room(10, 6, {1, 3}, {9, 3}, 0.5);
  const GlobalPlan plan = PlanGlobal(p);
  ASSERT_TRUE(plan.ok());
  EXPECT_EQ(plan.path.size(), 2u);
  ASSERT_EQ(plan.regions.size(), 1u);
  EXPECT_NEAR(plan.regions[0].polygon.Area(), 60.0, 1e-9);
  EXPECT_TRUE(testing::CheckPlan(p, plan).ok());
  EXPECT_NEAR(plan.reference.length, 8.0, 1e-12);
  EXPECT_EQ(plan.reference.samples.size(), static_cast<std::size_t>(std::ceil(8.0 / (0.15 * 0.25))) + 1);
}

// A point formation (r_f = 0) and a wall of two blocks with a crack of
// 1e-14 m between them: the fuzzer's kind of map, on which the overlays gave
// regions that missed the path. The path keeps min_clearance instead, so the
// crack is closed; with a door it goes through the door.
TEST(GlobalPlanner, PointFormationKeepsMinClearanceAndSkipsCracks) {
  GlobalProblem p = Room(10, 6, {2, 3}, {8, 3}, 0.0);
  p.obstacles = {{{4.8, 0}, {5.2, 0}, {5.2, 3}, {4.8, 3}}, {{4.8, 3 + 1e-14}, {5.2, 3 + 1e-14}, {5.2, 6}, {4.8, 6}}};
  const GlobalPlannerOptions o;
  EXPECT_EQ(PlanGlobal(p, o).status, GlobalPlanStatus::kNoPath);
  p.obstacles[1] = {{4.8, 3.5}, {5.2, 3.5}, {5.2, 6}, {4.8, 6}};
  const GlobalPlan plan = PlanGlobal(p, o);
  ASSERT_TRUE(plan.ok()) << plan.reason;
  EXPECT_EQ(plan.dilation_radius, o.min_clearance);
  GlobalProblem with_clearance = p;
  with_clearance.formation_radius = o.min_clearance;
  EXPECT_TRUE(testing::CheckPlan(with_clearance, plan).ok()) << testing::CheckPlan(with_clearance, plan).Summary();
}

TEST(GlobalPlanner, InvalidOptionsAreRefused) {
  GlobalPlannerOptions o;
  o.dilation.points_per_circle = 4;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("points_per_circle"), std::string::npos);
  GlobalPlannerOptions no_clearance;
  no_clearance.min_clearance = 0.0;
  EXPECT_FALSE(no_clearance.IsValid(&why));
  EXPECT_NE(why.find("min_clearance"), std::string::npos);
  GlobalPlannerOptions no_threads;
  no_threads.threads = 0;
  EXPECT_FALSE(no_threads.IsValid(&why));
  EXPECT_NE(why.find("threads"), std::string::npos);
  GlobalProblem p;
  p.workspace = geometry::Box(geometry::Vec2(0, 0), geometry::Vec2(1, 1));
  EXPECT_EQ(PlanGlobal(p, o).status, GlobalPlanStatus::kInvalidProblem);
}

// The second thread only moves work: on maps with many segments (regions
// reused and not, views built ahead by the helper) and on maps without a
// path, one thread and two give the same plan, bit for bit. The maps are
// large enough (>= 500 obstacle vertices) for the planner to start it.
TEST(GlobalPlanner, TwoThreadsPlanExactlyWhatOneDoes) {
  int compared = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const GlobalProblem p = ProblemFor(900 + seed, 0.1 + 0.05 * static_cast<double>(seed % 4), 90);
    std::size_t vertices = 0;
    for (const auto& o : p.obstacles) vertices += o.size();
    ASSERT_GE(vertices, 500u);
    GlobalPlannerOptions one = Quick(), two = Quick();
    one.threads = 1;
    two.threads = 2;
    const GlobalPlan a = PlanGlobal(p, one), b = PlanGlobal(p, two);
    ASSERT_EQ(a.status, b.status) << seed;
    EXPECT_EQ(a.reason, b.reason);
    EXPECT_EQ(a.path, b.path);
    ASSERT_EQ(a.regions.size(), b.regions.size());
    for (std::size_t i = 0; i < a.regions.size(); ++i) {
      EXPECT_EQ(a.regions[i].polygon.vertices(), b.regions[i].polygon.vertices()) << seed << " region " << i;
      EXPECT_EQ(a.regions[i].reused, b.regions[i].reused);
    }
    ASSERT_EQ(a.start_region.has_value(), b.start_region.has_value());
    if (a.start_region) {
      EXPECT_EQ(a.start_region->polygon.vertices(), b.start_region->polygon.vertices());
    }
    ASSERT_EQ(a.goal_region.has_value(), b.goal_region.has_value());
    if (a.goal_region) {
      EXPECT_EQ(a.goal_region->polygon.vertices(), b.goal_region->polygon.vertices());
    }
    EXPECT_EQ(a.reference.samples, b.reference.samples);
    compared += a.ok() && a.regions.size() > 3;
  }
  EXPECT_GE(compared, 6);  // most maps give a plan of several regions to compare
}

}  // namespace
}  // namespace coopmmr::global
