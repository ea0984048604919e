// The closed-form Jacobians and weighted Hessians of the grasp and clearance
// rows against the jets of the same rows, on random arms of 1 to 7 joints,
// random poses, faces, obstacles and weights, alone and through the
// wrappers the NMPC puts around them (pruned rows, slack).
#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "coopmmr/nmpc/collision_model.hpp"
#include "coopmmr/nmpc/stage_block.hpp"
#include "coopmmr/nmpc/stage_functions.hpp"

namespace coopmmr::nmpc {
namespace {

// Pruned and relaxed clearance rows keep their cheap weighted-sum Hessian;
// a function without one (the base separation rows) is summed by the jets
// in either wrapper.
static_assert(detail::HasWeightedSum<SelectedRows<RobotClearanceRows>>);
static_assert(detail::HasWeightedSum<SlackRelaxedRows<ObjectClearanceRows>>);
static_assert(!detail::HasWeightedSum<SelectedRows<BaseSeparationRows>>);
static_assert(!detail::HasWeightedSum<SlackRelaxedRows<BaseSeparationRows>>);

RobotModel RandomRobot(int joints, std::mt19937& rng) {
  std::uniform_real_distribution<double> length(0.05, 0.3), angle(-std::numbers::pi, std::numbers::pi);
  RobotModel r;
  r.type.arm_mount = {0.1, 0.02, 0.15};
  r.type.tool = {0.0, 0.0, 0.1};
  r.type.base_length = 0.4;
  r.type.base_width = 0.3;
  r.type.base_radius = 0.25;
  r.type.arm_radius = 0.08;
  for (int j = 0; j < joints; ++j) {
    const double alpha = j % 2 == 0 ? std::numbers::pi / 2 : 0.0;
    r.type.dh.push_back({0.02 * j, length(rng), alpha, 0.1 * angle(rng)});
    r.type.joint_limits.push_back({-2.0, 2.0});
  }
  r.grasp_position = {0.3, -0.2, 0.1};
  r.grasp_yaw = 0.7;
  r.collision = MakeRobotCollisionModel(r.type);
  r.wedge = {{Vec2(0.6, 0.8)}, {Vec2(0.6, -0.8)}};
  r.wedge_margins.assign(1 + r.collision.arm_points.size(), 0.05);
  return r;
}

std::vector<double> Uniform(int n, double lo, double hi, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(lo, hi);
  std::vector<double> v(static_cast<std::size_t>(n));
  for (double& x : v) x = u(rng);
  return v;
}

// Largest entry-wise difference, relative to max(1, |entries|).
double Difference(const std::vector<double>& a, const std::vector<double>& b) {
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i)
    worst = std::max(worst, std::abs(a[i] - b[i]) / std::max({1.0, std::abs(a[i]), std::abs(b[i])}));
  return worst;
}

// The larger of the Jacobians' and the Hessians' differences, closed form
// against jets, at a random point with random weights.
template <class F>
double ClosedFormAgainstJets(const F& f, int n, std::mt19937& rng) {
  EXPECT_EQ(f.num_vars(), n);
  const int rows = f.num_rows();
  const std::vector<double> z = Uniform(n, -1.5, 1.5, rng), w = Uniform(rows, -2.0, 2.0, rng);
  std::vector<int> all(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) all[static_cast<std::size_t>(i)] = i;
  std::vector<double> closed(static_cast<std::size_t>(n * n), 7.0), jets(static_cast<std::size_t>(n * n));
  EXPECT_TRUE(f.WeightedHessian(z.data(), w.data(), closed.data()));
  detail::HessianN<kMaxBlockVariables>(f, all, n, rows, z.data(), w.data(), jets.data());
  std::vector<double> closed_jac(static_cast<std::size_t>(rows * n), 7.0), jets_jac(static_cast<std::size_t>(rows * n));
  EXPECT_TRUE(f.Jacobian(z.data(), closed_jac.data()));
  detail::JacobianN<kMaxBlockVariables>(f, n, rows, z.data(), jets_jac.data());
  return std::max(Difference(closed, jets), Difference(closed_jac, jets_jac));
}

TEST(StageDerivatives, ClosedFormEqualsTheJetsForArmsOfOneToSevenJoints) {
  std::mt19937 rng(29);
  for (int joints = 1; joints <= 7; ++joints)
    for (int trial = 0; trial < 4; ++trial) {
      const RobotModel robot = RandomRobot(joints, rng);
      const int m = robot.num_joints();
      std::vector<Face> faces;
      for (int f = 0; f < 3; ++f) {
        const double t = 2.0 * f + 0.3 * trial;
        faces.push_back({Vec2(std::cos(t), std::sin(t)), 2.0});
      }
      const std::vector<ObstacleDisc> obstacles{{Vec2(0.8, -0.3), 0.4}, {Vec2(-1.1, 0.6), 0.25}};
      const GraspRows grasp{&robot};
      EXPECT_LT(ClosedFormAgainstJets(grasp, 7 + m, rng), 1e-12) << joints << " joints";
      RobotClearanceRows clearance{&robot, faces, obstacles, 0.1};
      EXPECT_LT(ClosedFormAgainstJets(clearance, 6 + m, rng), 1e-12) << joints << " joints";
      clearance.with_wedges = trial % 2 == 0;
      const SelectedRows<RobotClearanceRows> pruned{clearance, {0, 2, clearance.num_rows() - 1}};
      EXPECT_LT(ClosedFormAgainstJets(pruned, 6 + m, rng), 1e-12) << joints << " joints, pruned";
      const SlackRelaxedRows<RobotClearanceRows> relaxed{clearance, 6 + m, clearance.num_rows() - 4};
      EXPECT_LT(ClosedFormAgainstJets(relaxed, 7 + m, rng), 1e-12) << joints << " joints, slack";
    }
}

TEST(StageDerivatives, AnArmOfEightJointsFallsBackToTheJets) {
  std::mt19937 rng(5);
  const RobotModel robot = RandomRobot(8, rng);
  const GraspRows grasp{&robot};
  std::vector<double> z(15, 0.2), w(5, 1.0), hess(225, 0.0), jac(75, 0.0);
  EXPECT_FALSE(grasp.WeightedHessian(z.data(), w.data(), hess.data()));
  EXPECT_FALSE(grasp.Jacobian(z.data(), jac.data()));
  const auto block = MakeBlock(std::vector<int>(15, 0), 0, grasp);
  block->WeightedHessian(z.data(), w.data(), hess.data());
  EXPECT_GT(Eigen::Map<Eigen::VectorXd>(hess.data(), 225).cwiseAbs().maxCoeff(), 0.0);
  block->Jacobian(z.data(), jac.data());
  EXPECT_GT(Eigen::Map<Eigen::VectorXd>(jac.data(), 75).cwiseAbs().maxCoeff(), 0.0);
}

}  // namespace
}  // namespace coopmmr::nmpc
