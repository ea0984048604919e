// Every scenario shipped in scenarios/ plans, and its plan keeps every
// guarantee (the same checks as the generated maps).

#include <gtest/gtest.h>

#include <filesystem>

#include "coopmmr/global/from_scenario.hpp"
#include "coopmmr/robot/formation.hpp"
#include "coopmmr/scenario/load.hpp"
#include "support/plan_checks.hpp"
#include "support/source_path.hpp"

namespace coopmmr::global {
namespace {

std::vector<std::string> ScenarioFiles() {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(coopmmr::testing::SourcePath({"scenarios"})))
    if (e.path().extension() == ".yaml") out.push_back(e.path().stem().string());
  std::sort(out.begin(), out.end());
  return out;
}

class ShippedScenario : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedScenario, PlansWithEveryGuarantee) {
  const auto s = scenario::LoadScenario(coopmmr::testing::ScenarioPath(GetParam()));
  const auto formation = robot::NominalFormation(s, s.object.start);
  ASSERT_EQ(formation.status, robot::FormationStatus::kOk) << formation.message;
  const GlobalProblem p = MakeGlobalProblem(s, formation.radius);
  const GlobalPlan plan = PlanGlobal(p);
  ASSERT_TRUE(plan.ok()) << plan.reason;
  const auto check = testing::CheckPlan(p, plan);
  EXPECT_TRUE(check.ok()) << check.Summary();
  EXPECT_NEAR(plan.reference.samples.back().x(), s.object.goal.x, 1e-12);
}

TEST_P(ShippedScenario, PlansWithEveryGuaranteeAtFormationRadiusZero) {
  // Every path segment then grazes obstacle vertices or runs along edges.
  const auto s = scenario::LoadScenario(coopmmr::testing::ScenarioPath(GetParam()));
  const GlobalProblem p = MakeGlobalProblem(s, 0.0);
  const GlobalPlan plan = PlanGlobal(p);
  ASSERT_TRUE(plan.ok()) << plan.reason;
  const auto check = testing::CheckPlan(p, plan);
  EXPECT_TRUE(check.ok()) << check.Summary();
}

INSTANTIATE_TEST_SUITE_P(All, ShippedScenario, ::testing::ValuesIn(ScenarioFiles()),
                         [](const ::testing::TestParamInfo<std::string>& param) { return param.param; });

// On the depot map, a 6-robot team's path (r_f = 0.718 m) turns into a
// vertical corridor at (16.93, 6.1). The region built about the 0.12 m
// segment before the turn reaches down the corridor, narrowing to 0.19 m
// about the path 3 m on; it used to serve the corridor segment too, and the
// team stood at the corridor's mouth for good (campaign seed 500002). Every
// segment's region must leave the formation room about both its ends.
TEST(ShippedScenarios, OnTheDepotMapEverySegmentsRegionLeavesTheFormationRoomAtItsEnds) {
  const auto s = scenario::LoadScenario(coopmmr::testing::ScenarioPath("depot"));
  GlobalProblem p = MakeGlobalProblem(s, 0.7180323912690998);
  p.start = Vec2(18.938129, 8.705312);
  p.goal = Vec2(19.759054, 1.497591);
  const GlobalPlan plan = PlanGlobal(p);
  ASSERT_TRUE(plan.ok()) << plan.reason;
  bool corridor = false;
  for (std::size_t i = 0; i + 1 < plan.path.size(); ++i) {
    const auto& region = plan.regions[i].polygon;
    corridor |= (plan.path[i] - plan.path[i + 1]).norm() > 3.0 && std::abs(plan.path[i].x() - 16.93) < 0.01;
    for (const Vec2& end : {plan.path[i], plan.path[i + 1]})
      EXPECT_GE(region.Clearance(end), 0.5 * p.formation_radius) << "segment " << i << " at " << end.transpose();
  }
  EXPECT_TRUE(corridor) << "the path no longer takes the corridor this test is about";
}

TEST(ShippedScenarios, IncludeThePapersThreeSettingsAndHarderOnes) {
  const auto files = ScenarioFiles();
  for (const char* name : {"paper_sim", "paper_hw", "compare"})
    EXPECT_NE(std::find(files.begin(), files.end(), name), files.end()) << name;
  EXPECT_GE(files.size(), 6u);
}

}  // namespace
}  // namespace coopmmr::global
