#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "coopmmr/robot/dynamics.hpp"

namespace coopmmr::robot {
namespace {

TEST(Rk4Step, DifferentialDriveArcMatchesTheExactCircle) {
  Eigen::VectorXd s(4), u(3);
  s << 1.0, 2.0, 0.3, 0.1;
  u << 0.3, 0.8, -0.2;  // v, omega, dq
  const double dt = 0.25;
  const Eigen::VectorXd next = Rk4Step<double>(BaseModel::kDifferentialDrive, s, u, dt);
  // Exact: a circle of radius v / omega.
  const double r = 0.3 / 0.8, phi1 = 0.3 + 0.8 * dt;
  EXPECT_NEAR(next[0], 1.0 + r * (std::sin(phi1) - std::sin(0.3)), 1e-6);
  EXPECT_NEAR(next[1], 2.0 - r * (std::cos(phi1) - std::cos(0.3)), 1e-6);
  EXPECT_NEAR(next[2], phi1, 1e-14);
  EXPECT_NEAR(next[3], 0.1 - 0.2 * dt, 1e-14);
}

TEST(Rk4Step, HolonomicVelocitiesAreInTheBaseFrame) {
  Eigen::VectorXd s(3), u(3);
  s << 0.0, 0.0, std::numbers::pi / 2;
  u << 0.2, 0.0, 0.0;  // forward in the base frame, which faces +y
  const Eigen::VectorXd next = Rk4Step<double>(BaseModel::kHolonomic, s, u, 1.0);
  EXPECT_NEAR(next[0], 0.0, 1e-14);
  EXPECT_NEAR(next[1], 0.2, 1e-14);
}

TEST(Rk4Step, StraightLineIsExact) {
  Eigen::VectorXd s(3), u(2);
  s << 0.0, 0.0, 0.0;
  u << 0.3, 0.0;
  const Eigen::VectorXd next = Rk4Step<double>(BaseModel::kDifferentialDrive, s, u, 2.0);
  EXPECT_NEAR(next[0], 0.6, 1e-15);
  EXPECT_NEAR(next[1], 0.0, 1e-15);
}

}  // namespace
}  // namespace coopmmr::robot
