#include <gtest/gtest.h>

#include <random>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <unsupported/Eigen/AutoDiff>

#include "coopmmr/geometry/polygon.hpp"
#include "coopmmr/robot/formation.hpp"
#include "coopmmr/robot/kinematics.hpp"
#include "coopmmr/scenario/load.hpp"
#include "support/source_path.hpp"

namespace coopmmr::robot {
namespace {

namespace bg = boost::geometry;

scenario::Scenario Load(const std::string& name) {
  return scenario::LoadScenario(coopmmr::testing::ScenarioPath(name));
}

TEST(ForwardKinematics, PaperArmAtZeroReachesStraightForward) {
  const auto s = Load("paper_sim");
  const RobotType& t = s.robots[0].type;
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(t.num_joints());
  const auto arm = ForwardKinematics<double>(t, 1.0, 2.0, 0.0, q);
  // mount (0.08, 0, 0.12), joint 1 up 0.070, then 0.100 + 0.125 + 0.120 forward.
  EXPECT_TRUE(arm.end_effector.isApprox(Eigen::Vector3d(1.0 + 0.08 + 0.345, 2.0, 0.19), 1e-12))
      << arm.end_effector.transpose();
  EXPECT_TRUE(arm.approach.isApprox(Eigen::Vector3d::UnitX(), 1e-12)) << arm.approach.transpose();
  EXPECT_EQ(arm.points.size(), static_cast<std::size_t>(t.num_joints() + 2));
}

TEST(ForwardKinematics, BaseYawAndFirstJointRotateTheArm) {
  const auto s = Load("paper_sim");
  const RobotType& t = s.robots[0].type;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(t.num_joints());
  q[0] = 0.5;
  const auto a = ForwardKinematics<double>(t, 0.0, 0.0, 0.3, q);
  EXPECT_NEAR(std::atan2(a.approach.y(), a.approach.x()), 0.8, 1e-12);
  EXPECT_NEAR(a.approach.z(), 0.0, 1e-12);
}

TEST(ForwardKinematics, AutoDiffJacobianMatchesFiniteDifferences) {
  const auto s = Load("paper_hw");
  const RobotType& t = s.robots[0].type;
  using Jet = Eigen::AutoDiffScalar<Eigen::VectorXd>;
  const int n = 3 + t.num_joints();
  Eigen::VectorXd z(n);
  z << 0.3, -0.2, 0.7, 0.1, 0.4, -0.6, 0.9;
  Eigen::Matrix<Jet, Eigen::Dynamic, 1> zj(n);
  for (int i = 0; i < n; ++i) zj[i] = Jet(z[i], n, i);
  const auto aj = ForwardKinematics<Jet>(t, zj[0], zj[1], zj[2], zj.tail(t.num_joints()));
  const double h = 1e-6;
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd zp = z, zm = z;
    zp[i] += h;
    zm[i] -= h;
    const auto ap = ForwardKinematics<double>(t, zp[0], zp[1], zp[2], Eigen::VectorXd(zp.tail(t.num_joints())));
    const auto am = ForwardKinematics<double>(t, zm[0], zm[1], zm[2], Eigen::VectorXd(zm.tail(t.num_joints())));
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(aj.end_effector[k].derivatives()[i], (ap.end_effector[k] - am.end_effector[k]) / (2 * h), 1e-8);
      EXPECT_NEAR(aj.approach[k].derivatives()[i], (ap.approach[k] - am.approach[k]) / (2 * h), 1e-8);
    }
  }
}

// The IK's closed-form Jacobian (axis x lever arm) against central
// differences of the residual, on the three shipped arms and on random DH
// arms of 1-7 joints with offset mounts and tools.
TEST(GraspResidualJacobian, MatchesFiniteDifferencesOnShippedAndRandomArms) {
  std::vector<RobotType> types;
  for (const char* name : {"paper_sim", "paper_hw", "compare"}) types.push_back(Load(name).robots[0].type);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int joints = 1; joints <= 7; ++joints) {
    RobotType t = types.front();
    t.dh.clear();
    t.joint_limits.clear();
    for (int j = 0; j < joints; ++j) {
      t.dh.push_back({0.1 * u(rng), 0.15 * u(rng), 1.6 * u(rng), u(rng)});
      t.joint_limits.push_back({-2.0, 2.0});
    }
    t.arm_mount = Eigen::Vector3d(0.1 * u(rng), 0.1 * u(rng), 0.1);
    t.tool = Eigen::Vector3d(0.05 * u(rng), 0.05 * u(rng), 0.1 * u(rng));
    types.push_back(t);
  }
  const GraspTarget target{Eigen::Vector3d(0.4, -0.3, 0.2), 0.9};
  for (const RobotType& t : types) {
    RobotConfiguration c{u(rng), u(rng), 3 * u(rng), Eigen::VectorXd(t.num_joints())};
    for (Eigen::Index j = 0; j < c.q.size(); ++j) c.q[j] = 1.5 * u(rng);
    const Eigen::MatrixXd jac = GraspResidualJacobian(t, c);
    ASSERT_EQ(jac.cols(), 3 + t.num_joints());
    const double h = 1e-6;
    for (Eigen::Index i = 0; i < jac.cols(); ++i) {
      auto moved = [&](double by) {
        RobotConfiguration m = c;
        if (i == 0) m.x += by;
        else if (i == 1) m.y += by;
        else if (i == 2) m.phi += by;
        else m.q[i - 3] += by;
        return GraspResidual(t, m, target);
      };
      const Eigen::Matrix<double, 6, 1> fd = (moved(h) - moved(-h)) / (2 * h);
      for (int k = 0; k < 6; ++k) EXPECT_NEAR(jac(k, i), fd[k], 1e-8) << t.num_joints() << " joints, row " << k << ", column " << i;
    }
  }
}

class Formation : public ::testing::TestWithParam<const char*> {};

TEST_P(Formation, HoldsEveryGraspExactlyWithBasesClear) {
  const auto s = Load(GetParam());
  const FormationResult f = NominalFormation(s, s.object.start);
  ASSERT_EQ(f.status, FormationStatus::kOk) << f.message;
  ASSERT_EQ(f.robots.size(), s.robots.size());
  std::vector<geometry::Polygon> bases;
  const Eigen::Rotation2D<double> rot(s.object.start.yaw);
  geometry::VertexList obj;
  for (const auto& p : s.object.footprint) obj.push_back(s.object.start.xy() + rot * p);
  const geometry::Polygon footprint = geometry::ToPolygon(obj);
  for (std::size_t i = 0; i < f.robots.size(); ++i) {
    const RobotType& t = s.robots[i].type;
    const RobotConfiguration& c = f.robots[i];
    const GraspTarget g = GraspInWorld(s.robots[i], s.object.start);
    EXPECT_LT(GraspResidual(t, c, g).norm(), 1e-9) << "robot " << i;
    for (int j = 0; j < t.num_joints(); ++j) EXPECT_TRUE(t.joint_limits[static_cast<std::size_t>(j)].Contains(c.q[j]));
    const geometry::Polygon base = geometry::ToPolygon(BaseCorners(t, c.x, c.y, c.phi));
    EXPECT_FALSE(bg::intersects(base, footprint)) << "robot " << i << " base overlaps the object";
    for (const auto& other : bases) EXPECT_FALSE(bg::intersects(base, other)) << "robot " << i;
    bases.push_back(base);
    for (const auto& p : BaseCorners(t, c.x, c.y, c.phi)) EXPECT_LE((p - s.object.start.xy()).norm(), f.radius + 1e-12);
  }
  EXPECT_GT(f.radius, 0.25);
  EXPECT_LT(f.radius, 1.2);
}

INSTANTIATE_TEST_SUITE_P(PaperScenarios, Formation, ::testing::Values("paper_sim", "paper_hw", "compare"));

TEST(Formation, UnreachableGraspIsReported) {
  auto s = Load("compare");
  s.robots[1].grasp_position.z() = 1.5;  // 1.7 m up: beyond any posture
  const FormationResult f = NominalFormation(s, s.object.start);
  EXPECT_EQ(f.status, FormationStatus::kUnreachable);
  EXPECT_EQ(f.robot, 1);
  EXPECT_NE(f.message.find("robots[1]"), std::string::npos);
}

}  // namespace
}  // namespace coopmmr::robot
