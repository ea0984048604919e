// Where the self-collision wedges alone do not keep two bases apart (a
// crowded formation whose margins were lowered), the program keeps them
// apart by rows of their own; everywhere else the wedges do.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "coopmmr/nmpc/horizon_nlp.hpp"
#include "coopmmr/robot/formation.hpp"
#include "coopmmr/scenario/load.hpp"
#include "coopmmr/scenario/random_scenario.hpp"
#include "coopmmr/sim/from_scenario.hpp"
#include "support/source_path.hpp"

namespace coopmmr::sim {
namespace {

using nmpc::BasePair;
using nmpc::FormationModel;
using nmpc::Vec2;

// Six differential-drive robots round a small triangle: campaign seed
// 200159, whose bases 4 and 5 met while every wedge row held.
scenario::Scenario Crowded() {
  scenario::RandomScenarioOptions options;
  options.workspace_size = 5.5;
  return scenario::ParseScenario(scenario::RandomScenarioYaml(200159, options), "random_200159.yaml");
}

struct Team {
  scenario::Scenario s;
  robot::FormationResult formation;
  FormationModel model;
};

Team MakeTeam(scenario::Scenario s) {
  Team t{std::move(s), {}, {}};
  t.formation = robot::NominalFormation(t.s, t.s.object.start);
  t.model = MakeFormationModel(t.s, t.formation.robots);
  return t;
}

bool Listed(const FormationModel& m, int i, int j) {
  for (const BasePair& p : m.base_pairs)
    if (p.first == i && p.second == j) return true;
  return false;
}

TEST(BaseSeparation, ACrowdedFormationGetsRowsItsNominalPoseKeeps) {
  const Team t = MakeTeam(Crowded());
  ASSERT_EQ(t.model.robots.size(), 6u);
  EXPECT_TRUE(Listed(t.model, 3, 4)) << "bases 4 and 5 of seed 200159";
  for (const BasePair& p : t.model.base_pairs) {
    ASSERT_LT(p.first, p.second);
    const auto& a = t.formation.robots[static_cast<std::size_t>(p.first)];
    const auto& b = t.formation.robots[static_cast<std::size_t>(p.second)];
    const double nominal = std::hypot(a.x - b.x, a.y - b.y);
    const double reach = t.model.robots[static_cast<std::size_t>(p.first)].collision.base_radius +
                         t.model.robots[static_cast<std::size_t>(p.second)].collision.base_radius;
    EXPECT_LE(p.separation, reach);
    EXPECT_LT(p.separation, nominal);
    EXPECT_GT(p.separation, 0.0);
  }
}

TEST(BaseSeparation, ShippedFormationsWithFullMarginsNeedNoRows) {
  const Team t = MakeTeam(scenario::LoadScenario(coopmmr::testing::ScenarioPath("compare")));
  for (const auto& r : t.model.robots) ASSERT_GE(r.wedge_margins.front(), r.collision.base_radius);
  EXPECT_TRUE(t.model.base_pairs.empty());
}

// The guarantee the unlisted pairs rely on: bases each at least their
// margin inside their own wedge, the margins at least their radii, never
// overlap. Random object-frame centres, each kept to its own wedge.
TEST(BaseSeparation, UnlistedPairsAreKeptApartByTheirWedges) {
  const Team t = MakeTeam(Crowded());
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> coordinate(-1.5, 1.5);
  auto sample_in_wedge = [&](const nmpc::RobotModel& r) {
    for (;;) {
      const Vec2 p(coordinate(rng), coordinate(rng));
      bool inside = true;
      for (const auto& side : r.wedge) inside &= side.normal.dot(p) >= r.wedge_margins.front();
      if (inside) return p;
    }
  };
  int checked = 0;
  const int n = static_cast<int>(t.model.robots.size());
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      if (Listed(t.model, i, j)) continue;
      const auto& a = t.model.robots[static_cast<std::size_t>(i)];
      const auto& b = t.model.robots[static_cast<std::size_t>(j)];
      for (int trial = 0; trial < 2000; ++trial, ++checked)
        ASSERT_GE((sample_in_wedge(a) - sample_in_wedge(b)).norm(),
                  a.collision.base_radius + b.collision.base_radius - 1e-12)
            << "robots " << i << " and " << j;
    }
  EXPECT_GT(checked, 0);
}

// The program's separation rows: one per pair and step, violated exactly
// when two bases come closer than their separation.
TEST(BaseSeparation, TheProgramsRowsCatchBasesThatMeet) {
  const Team t = MakeTeam(Crowded());
  ASSERT_FALSE(t.model.base_pairs.empty());
  const int steps = 3;
  nmpc::HorizonData d;
  d.steps = steps;
  d.initial = StartState(t.s, t.formation.robots);
  d.reference.assign(steps + 1, d.initial.object.xy());
  d.faces.assign(steps + 1, {});
  const nmpc::HorizonNlp nlp(t.model, d);
  std::vector<int> rows;
  for (std::size_t r = 0; r < nlp.RowKeys().size(); ++r)
    if (nmpc::HorizonNlp::DecodeKey(nlp.RowKeys()[r]).kind == 7) rows.push_back(static_cast<int>(r));
  EXPECT_EQ(rows.size(), t.model.base_pairs.size() * steps);

  std::vector<nmpc::FormationState> states(steps + 1, d.initial);
  std::vector<std::vector<Eigen::VectorXd>> inputs(steps);
  for (auto& u : inputs)
    for (const auto& r : t.model.robots) u.push_back(Eigen::VectorXd::Zero(r.num_inputs()));
  auto worst_separation_row = [&](const std::vector<nmpc::FormationState>& at) {
    const std::vector<double> x = nlp.Pack(at, inputs);
    std::vector<double> g(static_cast<std::size_t>(nlp.num_constraints()));
    nlp.Constraints(x.data(), g.data());
    double worst = -1e9;
    for (int r : rows) worst = std::max(worst, g[static_cast<std::size_t>(r)]);
    return worst;
  };
  EXPECT_LT(worst_separation_row(states), 0.0) << "the nominal formation keeps every separation";
  const BasePair& p = t.model.base_pairs.front();
  Eigen::VectorXd& moved = states[2].robots[static_cast<std::size_t>(p.first)];
  const Eigen::VectorXd& other = states[2].robots[static_cast<std::size_t>(p.second)];
  const Vec2 towards = Vec2(other[0] - moved[0], other[1] - moved[1]);
  const double gap = towards.norm() - 0.5 * p.separation;  // leave them half the separation apart
  moved[0] += towards.normalized().x() * gap;
  moved[1] += towards.normalized().y() * gap;
  EXPECT_NEAR(worst_separation_row(states), 0.75 * p.separation * p.separation, 1e-9);
}

}  // namespace
}  // namespace coopmmr::sim
