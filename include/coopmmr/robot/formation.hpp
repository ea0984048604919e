#pragma once
// The nominal formation: every robot holding its grasp at an object pose.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "coopmmr/scenario/scenario.hpp"

namespace coopmmr::robot {

using scenario::Pose4;
using scenario::RobotSpec;
using scenario::RobotType;
using scenario::Scenario;

/// One robot's configuration: base pose and joint vector.
struct RobotConfiguration {
  double x = 0.0, y = 0.0, phi = 0.0;
  Eigen::VectorXd q;
};

/// The grasp in the world for an object pose: end-effector position and the
/// approach direction's yaw (the approach axis is horizontal).
struct GraspTarget {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double yaw = 0.0;
};

GraspTarget GraspInWorld(const RobotSpec& robot, const Pose4& object);

/// Residual of the rigid grasp, 6 rows: end effector minus grasp point (3)
/// and approach axis minus grasp direction (3).
Eigen::Matrix<double, 6, 1> GraspResidual(const RobotType& type, const RobotConfiguration& c, const GraspTarget& g);

/// d GraspResidual / d(x, y, phi, q), 6 x (3 + m), in closed form: x and y
/// carry the end effector e; the base yaw (about the world z axis through
/// the base) and each joint i (about its axis w_i through its frame origin
/// o_i) turn e by w_i x (e - o_i) and the approach axis a by w_i x a.
/// It does not depend on the target.
Eigen::Matrix<double, 6, Eigen::Dynamic> GraspResidualJacobian(const RobotType& type, const RobotConfiguration& c);

struct IkOptions {
  int max_iterations = 200;   ///< Levenberg-Marquardt iterations per seed. Default 200.
  double tolerance = 1e-10;   ///< on ||GraspResidual||. Default 1e-10.
};

/// Base pose and joints that hold the grasp exactly, near `seed`, with
/// joints inside their limits (damped least squares, projected onto the
/// joint limits, regularised towards the seed and then refined without).
/// @returns nullopt when no solution within tolerance was found.
std::optional<RobotConfiguration> SolveGraspIk(const RobotType& type, const GraspTarget& target,
                                               const RobotConfiguration& seed, const IkOptions& options = {});

enum class FormationStatus { kOk, kUnreachable, kBlocked };

struct FormationResult {
  FormationStatus status = FormationStatus::kOk;
  int robot = -1;       ///< the robot that failed, when status != kOk
  std::string message;  ///< why, for the user
  std::vector<RobotConfiguration> robots;
  double radius = 0.0;  ///< r_f: see FormationRadius
};

struct FormationOptions {
  double joint_margin = 0.1;   ///< fraction of each joint's range kept free at both ends. Default 0.1.
  double base_clearance = 0.02;  ///< m, base to object footprint and to other bases. Default 0.02.
};

/// For every robot the most compact configuration found (base on the grasp's
/// approach line, facing it, as close as the arm and the clearances allow)
/// that holds its grasp at `object` exactly, joints inside their limits with
/// the margin, its base clear of the object footprint and of the bases
/// placed before it.
FormationResult NominalFormation(const Scenario& scenario, const Pose4& object, const FormationOptions& options = {});

/// r_f: radius of the smallest circle about the object's centre enclosing the
/// object footprint, every base footprint and every arm link's ground
/// projection of the formation.
double FormationRadius(const Scenario& scenario, const Pose4& object, const std::vector<RobotConfiguration>& robots);

}  // namespace coopmmr::robot
