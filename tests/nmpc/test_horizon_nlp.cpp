// Exact derivatives of the NMPC transcription against central finite
// differences, block by block and for the assembled program.

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "coopmmr/global/from_scenario.hpp"
#include "coopmmr/nmpc/horizon_nlp.hpp"
#include "coopmmr/scenario/load.hpp"
#include "coopmmr/sim/from_scenario.hpp"
#include "support/source_path.hpp"

namespace coopmmr::nmpc {
namespace {

struct Fixture {
  scenario::Scenario s;
  robot::FormationResult formation;
  FormationModel model;
  global::GlobalPlan plan;
};

Fixture Make(const std::string& name) {
  Fixture f;
  f.s = scenario::LoadScenario(coopmmr::testing::ScenarioPath(name));
  f.formation = robot::NominalFormation(f.s, f.s.object.start);
  f.model = sim::MakeFormationModel(f.s, f.formation.robots);
  f.plan = global::PlanGlobal(global::MakeGlobalProblem(f.s, f.formation.radius));
  return f;
}

// A horizon of `steps` with obstacles near the formation and a random point
// near the start state (so trigonometric terms are far from special angles).
// `pruned_threaded`: rows with slack >= 0.3 at x left out (their weighted
// Hessians then go through SelectedRows), and two evaluation threads.
// `evasive`: the evasive program (dynamic rows after step 2 softened by a
// slack, the last variable).
std::unique_ptr<HorizonNlp> MakeNlp(const Fixture& f, int steps, std::vector<double>& x, unsigned seed,
                                    bool pruned_threaded = false, bool evasive = false, double prediction_spread = 0.0,
                                    double standing_safe_seconds = 0.0, double joint_limit_margin = 0.0) {
  HorizonData d;
  d.joint_limit_margin = joint_limit_margin;
  d.prediction_spread = prediction_spread;
  d.standing_safe_seconds = standing_safe_seconds;
  d.standing_safe_step = 2;
  d.steps = steps;
  d.initial = sim::StartState(f.s, f.formation.robots);
  for (int k = 0; k <= steps; ++k) {
    d.reference.push_back(f.plan.reference.samples[static_cast<std::size_t>(k)]);
    d.faces.push_back(FacesOf(f.plan.regions.front().polygon));
  }
  d.obstacles.push_back({d.initial.object.xy() + Vec2(1.0, 0.5), Vec2(-0.1, 0.05), 0.2});
  d.obstacles.push_back({d.initial.object.xy() + Vec2(-0.8, -0.9), Vec2(0.0, 0.1), 0.3});
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.3);
  std::vector<FormationState> states(static_cast<std::size_t>(steps + 1), d.initial);
  std::vector<std::vector<Eigen::VectorXd>> inputs(static_cast<std::size_t>(steps));
  for (auto& u : inputs)
    for (const auto& r : f.model.robots) u.push_back(Eigen::VectorXd::Zero(r.num_inputs()));
  x = HorizonLayout(f.model, steps).Pack(states, inputs);
  for (double& v : x) v += noise(rng);
  if (pruned_threaded) {
    d.prune_at = x;
    d.prune_distance = 0.3;
    d.evaluation_threads = 2;
  }
  if (evasive) {
    d.dynamic_slack_weight = 1e3;
    d.hard_dynamic_steps = 2;
    x.push_back(0.4);
  }
  auto nlp = std::make_unique<HorizonNlp>(f.model, d);
  if (pruned_threaded) {
    EXPECT_GT(nlp->num_pruned_rows(), 0);
  }
  return nlp;
}

double Scale(double a, double b) { return std::max({1.0, std::abs(a), std::abs(b)}); }

void CheckDerivatives(const std::string& scenario_name, bool pruned_threaded = false, bool evasive = false,
                      std::vector<BasePair> base_pairs = {}) {
  Fixture f = Make(scenario_name);
  f.model.base_pairs = std::move(base_pairs);
  ASSERT_TRUE(f.plan.ok());
  std::vector<double> x;
  const auto nlp = MakeNlp(f, 4, x, 7, pruned_threaded, evasive);
  const int n = nlp->num_variables(), m = nlp->num_constraints();
  const solver::SparsityPattern& jp = nlp->JacobianPattern();
  std::vector<double> jac(static_cast<std::size_t>(jp.size()));
  nlp->JacobianValues(x.data(), jac.data());
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(m, n);
  for (int e = 0; e < jp.size(); ++e) J(jp.rows[e], jp.cols[e]) += jac[static_cast<std::size_t>(e)];

  // Jacobian, every column, and the cost gradient.
  const double h = 1e-6;
  std::vector<double> gp(static_cast<std::size_t>(m)), gm(static_cast<std::size_t>(m)), grad(static_cast<std::size_t>(n));
  nlp->CostGradient(x.data(), grad.data());
  double worst_jac = 0.0, worst_grad = 0.0;
  for (int c = 0; c < n; ++c) {
    std::vector<double> xp = x, xm = x;
    xp[c] += h;
    xm[c] -= h;
    nlp->Constraints(xp.data(), gp.data());
    nlp->Constraints(xm.data(), gm.data());
    for (int r = 0; r < m; ++r) {
      const double fd = (gp[r] - gm[r]) / (2 * h);
      worst_jac = std::max(worst_jac, std::abs(fd - J(r, c)) / Scale(fd, J(r, c)));
    }
    const double fd = (nlp->Cost(xp.data()) - nlp->Cost(xm.data())) / (2 * h);
    worst_grad = std::max(worst_grad, std::abs(fd - grad[c]) / Scale(fd, grad[c]));
  }
  EXPECT_LT(worst_jac, 1e-6) << scenario_name;
  EXPECT_LT(worst_grad, 1e-5) << scenario_name;  // W_N = 1e5 makes f large: FD round-off

  // Hessian of the Lagrangian against differences of its exact gradient.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::vector<double> lambda(static_cast<std::size_t>(m));
  for (double& l : lambda) l = uniform(rng);
  const double sigma = 0.7;
  auto lagrangian_gradient = [&](const std::vector<double>& at) {
    std::vector<double> jv(static_cast<std::size_t>(jp.size())), g(static_cast<std::size_t>(n));
    nlp->JacobianValues(at.data(), jv.data());
    nlp->CostGradient(at.data(), g.data());
    Eigen::VectorXd out = sigma * Eigen::Map<Eigen::VectorXd>(g.data(), n);
    for (int e = 0; e < jp.size(); ++e) out[jp.cols[e]] += lambda[static_cast<std::size_t>(jp.rows[e])] * jv[static_cast<std::size_t>(e)];
    return out;
  };
  const solver::SparsityPattern& hp = nlp->HessianPattern();
  std::vector<double> hv(static_cast<std::size_t>(hp.size()));
  nlp->HessianValues(x.data(), sigma, lambda.data(), hv.data());
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  for (int e = 0; e < hp.size(); ++e) {
    ASSERT_GE(hp.rows[e], hp.cols[e]);
    H(hp.rows[e], hp.cols[e]) += hv[static_cast<std::size_t>(e)];
    if (hp.rows[e] != hp.cols[e]) H(hp.cols[e], hp.rows[e]) += hv[static_cast<std::size_t>(e)];
  }
  double worst_hess = 0.0;
  for (int c = 0; c < n; ++c) {
    std::vector<double> xp = x, xm = x;
    xp[c] += h;
    xm[c] -= h;
    const Eigen::VectorXd col = (lagrangian_gradient(xp) - lagrangian_gradient(xm)) / (2 * h);
    for (int r = 0; r < n; ++r) worst_hess = std::max(worst_hess, std::abs(col[r] - H(r, c)) / Scale(col[r], H(r, c)));
  }
  EXPECT_LT(worst_hess, 1e-5) << scenario_name;
}

TEST(HorizonNlp, DerivativesMatchFiniteDifferencesDifferentialDrive) { CheckDerivatives("compare"); }
TEST(HorizonNlp, DerivativesMatchFiniteDifferencesFiveRobots) { CheckDerivatives("paper_sim"); }
TEST(HorizonNlp, DerivativesMatchFiniteDifferencesHolonomic) { CheckDerivatives("concave_clutter"); }
// Pruned blocks fold their weights through SelectedRows; two threads split
// the blocks.
TEST(HorizonNlp, DerivativesMatchFiniteDifferencesPrunedAndThreaded) { CheckDerivatives("paper_sim", true); }
// The slack enters the softened rows through SoftenedDynamicRows, and the cost.
TEST(HorizonNlp, DerivativesMatchFiniteDifferencesEvasive) { CheckDerivatives("paper_sim", false, true); }
// Pruned, the softened rows go through SelectedRows of SlackRelaxedRows.
TEST(HorizonNlp, DerivativesMatchFiniteDifferencesPrunedEvasive) { CheckDerivatives("paper_sim", true, true); }
// Base separation rows couple two robots' states at a step.
TEST(HorizonNlp, DerivativesMatchFiniteDifferencesWithBasePairs) {
  CheckDerivatives("paper_sim", false, false, {{0, 1, 0.4}, {1, 3, 0.5}});
  CheckDerivatives("paper_sim", true, false, {{0, 1, 0.4}, {1, 3, 0.5}});
}

// Raising the evasive program's slack by 1 lowers exactly the dynamic rows
// of steps after hard_dynamic_steps by 1, and raises the cost by its weight.
TEST(HorizonNlp, EvasiveSlackRelaxesOnlyTheLaterDynamicRows) {
  const Fixture f = Make("compare");
  std::vector<double> x, x_plain;
  const auto plain = MakeNlp(f, 4, x_plain, 7);
  const auto nlp = MakeNlp(f, 4, x, 7, false, true);
  ASSERT_EQ(nlp->num_variables(), plain->num_variables() + 1);
  ASSERT_EQ(nlp->slack_index(), plain->num_variables());
  ASSERT_EQ(plain->slack_index(), -1);
  ASSERT_EQ(nlp->num_constraints(), plain->num_constraints());
  const int m = nlp->num_constraints();
  std::vector<double> g0(static_cast<std::size_t>(m)), g1(static_cast<std::size_t>(m)), g_plain(static_cast<std::size_t>(m));
  std::vector<double> x1 = x, x_zero = x;
  x1.back() += 1.0;
  x_zero.back() = 0.0;
  nlp->Constraints(x.data(), g0.data());
  nlp->Constraints(x1.data(), g1.data());
  int relaxed = 0;
  for (int r = 0; r < m; ++r) {
    const double change = g1[static_cast<std::size_t>(r)] - g0[static_cast<std::size_t>(r)];
    ASSERT_TRUE(std::abs(change) < 1e-12 || std::abs(change + 1.0) < 1e-12) << "row " << r << " moved by " << change;
    relaxed += change < -0.5 ? 1 : 0;
  }
  // compare: 1 obstacle pair in the fixture x 2 obstacles; steps 3 and 4 of
  // 4; per step each robot's dynamic discs and the object's discs.
  int per_step = static_cast<int>(f.model.object_discs.size());
  for (const auto& r : f.model.robots) per_step += 1 + static_cast<int>(r.collision.link_discs.size());
  EXPECT_EQ(relaxed, 2 * 2 * per_step);
  // At s = 0 the evasive program's rows are the hard program's.
  nlp->Constraints(x_zero.data(), g0.data());
  plain->Constraints(x_plain.data(), g_plain.data());
  for (int r = 0; r < m; ++r) EXPECT_NEAR(g0[static_cast<std::size_t>(r)], g_plain[static_cast<std::size_t>(r)], 1e-12) << r;
  EXPECT_NEAR(nlp->Cost(x1.data()) - nlp->Cost(x.data()), 1e3, 1e-6);
  std::vector<double> lo(static_cast<std::size_t>(nlp->num_variables())), hi(lo.size());
  std::vector<double> gl(static_cast<std::size_t>(m)), gu(static_cast<std::size_t>(m));
  nlp->Bounds(lo.data(), hi.data(), gl.data(), gu.data());
  EXPECT_EQ(lo.back(), 0.0);
  EXPECT_EQ(hi.back(), solver::kInfinity);
}

// The evasive program pruned at a guess without its slack (the elastic
// program's, since stop 35) leaves rows out, and still checks every one of
// them, softened ones with the slack given: at points far from the guess,
// with the slack at 0 and above, its full violation is the unpruned
// program's.
TEST(HorizonNlp, APrunedEvasiveProgramStillChecksEveryRowWithItsSlack) {
  const Fixture f = Make("paper_sim");
  std::vector<double> x_pruned, x_full;
  const auto pruned = MakeNlp(f, 4, x_pruned, 7, true, true);
  const auto full = MakeNlp(f, 4, x_full, 7, false, true);
  ASSERT_EQ(x_pruned, x_full);
  ASSERT_EQ(pruned->num_variables(), full->num_variables());
  EXPECT_GT(pruned->num_pruned_rows(), 0);
  EXPECT_LT(pruned->num_constraints(), full->num_constraints());
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 0.5);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<double> y = x_full;
    for (double& v : y) v += noise(rng);
    y.back() = trial % 2 == 0 ? 0.0 : std::abs(y.back());
    EXPECT_NEAR(pruned->FullViolation(y), full->FullViolation(y), 1e-12) << trial;
  }
}

// The joint positions of steps 1..N are bounded the margin inside their
// limits; step 0 stays the measured state and every input keeps its limits.
TEST(HorizonNlp, JointLimitMarginTightensOnlyTheLaterJointPositions) {
  const Fixture f = Make("paper_sim");
  std::vector<double> x;
  const auto exact = MakeNlp(f, 4, x, 7);
  const auto tight = MakeNlp(f, 4, x, 7, false, false, 0.0, 0.0, 1e-4);
  const auto n = static_cast<std::size_t>(exact->num_variables()), m = static_cast<std::size_t>(exact->num_constraints());
  std::vector<double> lo0(n), hi0(n), lo1(n), hi1(n), gl(m), gu(m);
  exact->Bounds(lo0.data(), hi0.data(), gl.data(), gu.data());
  tight->Bounds(lo1.data(), hi1.data(), gl.data(), gu.data());
  std::set<std::size_t> joints;
  const HorizonLayout layout(f.model, 4);
  for (int k = 1; k <= 4; ++k)
    for (int i = 0; i < static_cast<int>(f.model.robots.size()); ++i)
      for (int j = 0; j < f.model.robots[static_cast<std::size_t>(i)].type.num_joints(); ++j)
        joints.insert(static_cast<std::size_t>(layout.StateIndex(i, k) + 3 + j));
  ASSERT_FALSE(joints.empty());
  for (std::size_t v = 0; v < n; ++v) {
    const double inward = joints.count(v) ? 1e-4 : 0.0;
    EXPECT_NEAR(lo1[v] - lo0[v], inward, 1e-12) << v;
    EXPECT_NEAR(hi0[v] - hi1[v], inward, 1e-12) << v;
  }
}

// A prediction spread only widens the dynamic rows' discs: every other row
// is unchanged, and each dynamic row of a moving obstacle tightens.
TEST(HorizonNlp, PredictionSpreadTightensExactlyTheDynamicRows) {
  const Fixture f = Make("compare");
  std::vector<double> x, x_plain;
  const auto plain = MakeNlp(f, 4, x_plain, 7);
  const auto spread = MakeNlp(f, 4, x, 7, false, false, 0.5);
  ASSERT_EQ(x, x_plain);
  const int m = plain->num_constraints();
  ASSERT_EQ(spread->num_constraints(), m);
  std::vector<double> g(static_cast<std::size_t>(m)), g_plain(g.size());
  spread->Constraints(x.data(), g.data());
  plain->Constraints(x_plain.data(), g_plain.data());
  int tightened = 0;
  for (std::size_t r = 0; r < g.size(); ++r) {
    ASSERT_GE(g[r] - g_plain[r], -1e-12) << "row " << r << " loosened";
    tightened += g[r] > g_plain[r] + 1e-12 ? 1 : 0;
  }
  int per_step = static_cast<int>(f.model.object_discs.size());
  for (const auto& r : f.model.robots) per_step += 1 + static_cast<int>(r.collision.link_discs.size());
  EXPECT_EQ(tightened, 2 * 4 * per_step);  // both fixture obstacles move, steps 1..4
  ControllerOptions bad;
  std::string why;
  EXPECT_TRUE(bad.IsValid(&why)) << why;
  bad.prediction_spread = -0.1;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("prediction_spread"), std::string::npos) << why;
}

// Every row's key names a known kind, a step of the horizon and a robot of
// the team; ShiftKey moves the step and nothing else.
TEST(HorizonNlp, RowKeysDecodeToTheirKindStepAndRobot) {
  const Fixture f = Make("compare");
  std::vector<double> x;
  const int steps = 4;
  const auto nlp = MakeNlp(f, steps, x, 7);
  const std::vector<std::uint64_t>& keys = nlp->RowKeys();
  ASSERT_EQ(static_cast<int>(keys.size()), nlp->num_constraints());
  std::set<int> kinds;
  for (std::uint64_t key : keys) {
    const HorizonNlp::RowKeyParts parts = HorizonNlp::DecodeKey(key);
    kinds.insert(parts.kind);
    EXPECT_GE(parts.kind, 1);
    EXPECT_LE(parts.kind, 7);
    EXPECT_GE(parts.step, 0);
    EXPECT_LE(parts.step, steps);
    EXPECT_LT(parts.robot, static_cast<int>(f.model.robots.size()));
    const HorizonNlp::RowKeyParts shifted = HorizonNlp::DecodeKey(HorizonNlp::ShiftKey(key, 3));
    EXPECT_EQ(shifted.step, parts.step + 3);
    EXPECT_EQ(shifted.kind, parts.kind);
    EXPECT_EQ(shifted.robot, parts.robot);
    EXPECT_EQ(shifted.region, parts.region);
    EXPECT_EQ(shifted.row, parts.row);
  }
  EXPECT_TRUE(kinds.count(1) && kinds.count(3) && kinds.count(4) && kinds.count(5)) << "dynamics, grasp and clearance rows";
}

// Standing safety adds, at its step only, one row per body disc for each
// disc along each obstacle's line (both ways, over the step's time plus the
// standing time), the discs at most half their radius apart; a formation
// standing there is clear exactly when those rows hold.
TEST(HorizonNlp, StandingSafetyAddsTheObstaclesLineAtItsStepOnly) {
  const Fixture f = Make("compare");
  std::vector<double> x, x_plain;
  const auto plain = MakeNlp(f, 4, x_plain, 7);
  const double seconds = 4.0, until = 2 * f.model.dt + seconds;  // the step is 2
  const auto safe = MakeNlp(f, 4, x, 7, false, false, 0.0, seconds);
  int per_step = static_cast<int>(f.model.object_discs.size());
  for (const auto& r : f.model.robots) per_step += 1 + static_cast<int>(r.collision.link_discs.size());
  int samples = 0;
  for (const auto& [speed, radius] : {std::pair{Vec2(-0.1, 0.05).norm(), 0.2}, std::pair{0.1, 0.3}})
    samples += 1 + static_cast<int>(std::ceil(2 * speed * until / (0.5 * (radius + f.model.d_safe_dyn))));
  EXPECT_EQ(safe->num_constraints() - plain->num_constraints(), per_step * samples);
  // Every row of the plain program keeps its value: the rows are added.
  std::vector<double> g(static_cast<std::size_t>(safe->num_constraints())), g_plain(static_cast<std::size_t>(plain->num_constraints()));
  safe->Constraints(x.data(), g.data());
  plain->Constraints(x_plain.data(), g_plain.data());
  std::multiset<long long> plain_values, safe_values;
  for (double v : g_plain) plain_values.insert(std::llround(v * 1e9));
  for (double v : g) safe_values.insert(std::llround(v * 1e9));
  EXPECT_TRUE(std::includes(safe_values.begin(), safe_values.end(), plain_values.begin(), plain_values.end()));
}

// A team standing at its start: `steps` steps, its start as every
// reference, no faces.
HorizonData StandingAtTheStart(const Fixture& f, int steps) {
  HorizonData d;
  d.steps = steps;
  d.initial = sim::StartState(f.s, f.formation.robots);
  d.reference.assign(static_cast<std::size_t>(steps + 1), d.initial.object.xy());
  d.faces.assign(static_cast<std::size_t>(steps + 1), {});
  return d;
}

// A team standing at its start, an obstacle 3 m off coming at it at 1 m/s:
// clear of it over a 1 s horizon, run into 2-3 s later. The terminal rows
// see that and only they do; a standing obstacle adds none.
TEST(HorizonNlp, TerminalClearanceSeesAnObstacleArriveAfterTheHorizon) {
  const Fixture f = Make("compare");
  auto program = [&](double seconds, const std::vector<PredictedObstacle>& obstacles, std::vector<double>& x) {
    HorizonData d = StandingAtTheStart(f, 4);
    d.obstacles = obstacles;
    d.terminal_clear_seconds = seconds;
    std::vector<FormationState> states(5, d.initial);
    std::vector<std::vector<Eigen::VectorXd>> inputs(4);
    for (auto& u : inputs)
      for (const auto& r : f.model.robots) u.push_back(Eigen::VectorXd::Zero(r.num_inputs()));
    x = HorizonLayout(f.model, d.steps).Pack(states, inputs);
    return std::make_unique<HorizonNlp>(f.model, d);
  };
  const Vec2 centre = sim::StartState(f.s, f.formation.robots).object.xy();
  const std::vector<PredictedObstacle> coming{{centre + Vec2(3.0, 0.0), Vec2(-1.0, 0.0), 0.2}};
  std::vector<double> x;
  const auto plain = program(0.0, coming, x);
  EXPECT_LE(plain->FullViolation(x), 1e-9) << "clear of it until the horizon's end";
  const auto terminal = program(3.0, coming, x);
  EXPECT_GT(terminal->FullViolation(x), 0.1) << "run into after it";
  int per_step = static_cast<int>(f.model.object_discs.size());
  for (const auto& r : f.model.robots) per_step += 1 + static_cast<int>(r.collision.link_discs.size());
  EXPECT_EQ(terminal->num_constraints() - plain->num_constraints(), per_step * 12);  // 3 s in 0.25 s steps
  const std::vector<PredictedObstacle> parked{{centre + Vec2(3.0, 0.0), Vec2::Zero(), 0.2}};
  EXPECT_EQ(program(3.0, parked, x)->num_constraints(), program(0.0, parked, x)->num_constraints());
}

// HorizonData::way_steps: an obstacle planned at its prediction over the
// first steps (an escape's) also gets, at each of them, the discs of its way
// there (OnItsWay); one kept at its reach gets none, nor do later steps.
TEST(HorizonNlp, AnEscapesFirstStepsKeepClearOfTheWayToThePrediction) {
  const Fixture f = Make("compare");
  auto program = [&](int way_steps, bool reach_guarded) {
    HorizonData d = StandingAtTheStart(f, 4);
    PredictedObstacle o{d.initial.object.xy() + Vec2(3.0, 0.0), Vec2(-0.5, 0.0), 0.2};
    o.reach_guarded = reach_guarded;
    d.obstacles = {o};
    d.reachable_set_steps = 2;
    d.way_steps = way_steps;
    return std::make_unique<HorizonNlp>(f.model, d);
  };
  int per_disc = static_cast<int>(f.model.object_discs.size());
  for (const auto& r : f.model.robots) per_disc += 1 + static_cast<int>(r.collision.link_discs.size());
  const PredictedObstacle o{Vec2::Zero(), Vec2(-0.5, 0.0), 0.2};
  const double dt = f.model.dt;
  const int discs = static_cast<int>(o.OnItsWay(dt, f.model.d_safe_dyn).size() + o.OnItsWay(2 * dt, f.model.d_safe_dyn).size());
  const int plain = program(0, false)->num_constraints();
  EXPECT_EQ(program(2, false)->num_constraints() - plain, per_disc * discs);
  EXPECT_EQ(program(2, true)->num_constraints(), program(0, true)->num_constraints()) << "its reach covers its way";
}

// The discs along an obstacle's line cover the segment p +- v t (every point
// of it within a quarter radius of some centre, so their union holds a band
// 0.97 radius wide either side), reach both ends and nothing beyond; a standing
// obstacle has none (its own disc is every step's row already).
TEST(PredictedObstacle, AlongItsLineCoversTheSegmentBothWaysAndNoMore) {
  const PredictedObstacle o{Vec2(1.0, 2.0), Vec2(0.3, -0.4), 0.25};
  for (double t : {0.5, 3.0, 7.0, 40.0}) {
    const std::vector<ObstacleDisc> discs = o.AlongItsLine(t, 0.1);
    ASSERT_GE(discs.size(), 2u);
    EXPECT_LE(discs.size(), 65u);
    for (const ObstacleDisc& d : discs) {
      EXPECT_DOUBLE_EQ(d.radius, 0.35);
      EXPECT_LE((d.centre - o.position).norm(), o.velocity.norm() * t + 1e-12);
      EXPECT_NEAR(std::abs((d.centre - o.position).dot(Vec2(0.8, 0.6))), 0.0, 1e-12);  // on the line
    }
    EXPECT_NEAR((discs.front().centre - o.At(-t)).norm(), 0.0, 1e-12);
    EXPECT_NEAR((discs.back().centre - o.At(t)).norm(), 0.0, 1e-12);
    if (discs.size() < 65u)
      for (int j = 0; j <= 200; ++j) {
        const Vec2 p = o.At(t * (2.0 * j / 200 - 1.0));
        double nearest = 1e9;
        for (const ObstacleDisc& d : discs) nearest = std::min(nearest, (d.centre - p).norm());
        EXPECT_LE(nearest, 0.25 * 0.35 + 1e-12) << "t " << t << " point " << j;
      }
  }
  EXPECT_TRUE((PredictedObstacle{Vec2(1.0, 2.0), Vec2::Zero(), 0.25}.AlongItsLine(5.0, 0.1).empty()));
}

}  // namespace
}  // namespace coopmmr::nmpc
