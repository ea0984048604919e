// The NMPC's discs cover what they stand for, and the self-collision
// wedges split the space around the object between the robots.

#include <gtest/gtest.h>

#include <random>

#include "coopmmr/geometry/polygon.hpp"
#include "coopmmr/nmpc/collision_model.hpp"
#include "coopmmr/nmpc/formation_model.hpp"
#include "coopmmr/robot/kinematics.hpp"
#include "coopmmr/scenario/load.hpp"
#include "support/source_path.hpp"

namespace coopmmr::nmpc {
namespace {

scenario::Scenario Load(const std::string& name) {
  return scenario::LoadScenario(coopmmr::testing::ScenarioPath(name));
}

class CoverageTest : public ::testing::TestWithParam<std::string> {};

// Every point of every arm link's ground projection, inflated by r_arm, lies
// in some link disc; the base rectangle lies in the base disc.
TEST_P(CoverageTest, LinkDiscsCoverTheArmAndTheBaseDiscCoversTheBase) {
  const scenario::Scenario s = Load(GetParam());
  std::mt19937 rng(5);
  for (const auto& spec : s.robots) {
    const RobotType& t = spec.type;
    const RobotCollisionModel m = MakeRobotCollisionModel(t);
    EXPECT_GE(m.base_radius, 0.5 * std::hypot(t.base_length, t.base_width) - 1e-12);
    for (int trial = 0; trial < 200; ++trial) {
      Eigen::VectorXd q(t.num_joints());
      for (int j = 0; j < q.size(); ++j)
        q[j] = std::uniform_real_distribution<double>(t.joint_limits[j].lo, t.joint_limits[j].hi)(rng);
      const double x = 1.0, y = -2.0, phi = 0.7;
      const auto arm = robot::ForwardKinematics<double>(t, x, y, phi, q);
      for (std::size_t p = 1; p < arm.points.size(); ++p)
        for (double f = 0.0; f <= 1.0; f += 0.05) {
          const Eigen::Vector3d a = arm.points[p - 1], b = arm.points[p];
          const Vec2 g = (a + f * (b - a)).head<2>();
          double worst = 1e9;  // smallest excess of |g - c| + r_arm over a disc's radius
          worst = std::min(worst, (g - Vec2(x, y)).norm() + m.arm_radius - m.base_radius);
          for (const LinkDisc& d : m.link_discs)
            worst = std::min(worst, (g - DiscCentre(arm, x, y, d)).norm() + m.arm_radius - d.radius);
          EXPECT_LE(worst, 1e-9) << GetParam() << " link " << p << " at " << f;
        }
    }
  }
}
INSTANTIATE_TEST_SUITE_P(Scenarios, CoverageTest,
                         ::testing::Values("paper_sim", "compare", "warehouse_beam", "concave_clutter"));

TEST(ObjectDiscs, CoverEveryFootprintEdge) {
  for (const std::string name : {"paper_sim", "compare", "warehouse_beam", "eight_robots"}) {
    const auto footprint = Load(name).object.footprint;
    const auto discs = CoverFootprint(footprint);
    for (std::size_t i = 0; i < footprint.size(); ++i)
      for (double f = 0.0; f <= 1.0; f += 0.02) {
        const Vec2 p = footprint[i] + f * (footprint[(i + 1) % footprint.size()] - footprint[i]);
        bool covered = false;
        for (const auto& d : discs) covered |= (p - d.centre).norm() <= d.radius + 1e-12;
        EXPECT_TRUE(covered) << name;
      }
  }
}

TEST(ObjectDiscs, ElongatedObjectGetsSeveralSmallDiscs) {
  const auto discs = CoverFootprint({{-1.0, -0.1}, {1.0, -0.1}, {1.0, 0.1}, {-1.0, 0.1}});
  EXPECT_EQ(discs.size(), 10u);
  for (const auto& d : discs) EXPECT_LT(d.radius, 0.15);
}

TEST(Wedges, EachGraspLiesInItsOwnWedgeOnly) {
  const std::vector<std::vector<Vec2>> layouts = {
      {{0.25, 0.0}, {0.0773, 0.2378}, {-0.2023, 0.1469}, {-0.2023, -0.1469}, {0.0773, -0.2378}},
      {{0.35, 0.0}, {-0.35, 0.0}},
      {{1.0, 0.0}, {0.0, 0.3}, {-1.0, 0.0}}};  // unequal spacing
  for (const auto& grasps : layouts) {
    const auto wedges = SelfCollisionWedges(grasps);
    ASSERT_EQ(wedges.size(), grasps.size());
    for (std::size_t i = 0; i < grasps.size(); ++i) {
      EXPECT_EQ(wedges[i].size(), grasps.size() == 2 ? 1u : 2u);
      for (std::size_t j = 0; j < grasps.size(); ++j) {
        bool inside = true;
        for (const auto& w : wedges[i]) inside &= w.normal.dot(grasps[j]) > 0.0;
        EXPECT_EQ(inside, i == j) << "grasp " << j << " in wedge " << i;
      }
    }
  }
}

}  // namespace
}  // namespace coopmmr::nmpc
