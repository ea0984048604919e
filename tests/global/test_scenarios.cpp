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

TEST(ShippedScenarios, IncludeThePapersThreeSettingsAndHarderOnes) {
  const auto files = ScenarioFiles();
  for (const char* name : {"paper_sim", "paper_hw", "compare"})
    EXPECT_NE(std::find(files.begin(), files.end(), name), files.end()) << name;
  EXPECT_GE(files.size(), 6u);
}

}  // namespace
}  // namespace coopmmr::global
