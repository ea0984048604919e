#pragma once
// The cooperating team as the NMPC sees it: robots (kinematics, grasp,
// collision discs, self-collision wedge, input weights), the object's
// footprint, and the constants of the optimal control problem.

#include <Eigen/Core>
#include <vector>

#include "coopmmr/nmpc/collision_model.hpp"
#include "coopmmr/scenario/scenario.hpp"

namespace coopmmr::nmpc {

using scenario::Pose4;

/// One side of a robot's self-collision wedge (paper Eq. 16-17): a vertical
/// plane through the object's centre; in the object frame the robot keeps
/// normal . p >= margin for every disc (margin = the disc's radius, or less
/// where the nominal formation itself leaves less room).
struct WedgeSide {
  Vec2 normal = Vec2::Zero();  ///< unit, object frame, pointing into the wedge
};

struct RobotModel {
  RobotType type;
  Eigen::Vector3d grasp_position = Eigen::Vector3d::Zero();  ///< object frame
  double grasp_yaw = 0.0;                                    ///< object frame
  RobotCollisionModel collision;
  std::vector<WedgeSide> wedge;
  /// Margin kept from each wedge side by the base disc (index 0) and by each
  /// arm point's disc (1 + j for collision.arm_points[j]).
  std::vector<double> wedge_margins;
  std::vector<double> control_weights;  ///< one per input

  int num_joints() const { return type.num_joints(); }
  int num_states() const { return 3 + num_joints(); }
  int num_inputs() const { return type.num_inputs(); }
};

/// Two robots whose bases the wedges alone do not keep apart: one of them
/// keeps a base margin below its radius (a crowded nominal formation), so
/// the discs may cross their shared side. Every step then also keeps
/// |p_first - p_second| >= separation between the base centres.
struct BasePair {
  int first = 0, second = 0;  ///< robot indices, first < second
  /// The sum of the base radii, or less where the nominal formation itself
  /// has the bases closer (its distance less 0.01 m), m.
  double separation = 0.0;
};

struct FormationModel {
  std::vector<RobotModel> robots;
  std::vector<BasePair> base_pairs;        ///< kept apart by their own rows
  std::vector<Vec2> object_footprint;      ///< object frame
  std::vector<ObjectDisc> object_discs;    ///< cover the footprint, object frame
  Vec2 tracking_weights = Vec2::Zero();    ///< W_e diagonal
  double terminal_weight = 0.0;            ///< W_N (times the identity)
  double d_safe = 0.0;                     ///< static margin, m
  double d_safe_dyn = 0.0;                 ///< dynamic margin, m
  double dt = 0.25;                        ///< T_c, s
};

/// Object pose and every robot's state [x, y, phi, q_1 .. q_m].
struct FormationState {
  Pose4 object;
  std::vector<Eigen::VectorXd> robots;
};

/// `s` moved as one rigid body so that its object stands at (p, yaw):
/// bases turned about the object's centre, arms and the object's height as
/// they are. Grasp and wedge rows hold exactly as they did in `s`.
FormationState MovedRigidly(const FormationState& s, const Vec2& p, double yaw);

/// Wedge sides for robots grasping at these object-frame points: the
/// boundaries bisect the angular gaps between neighbouring grasps about the
/// object's centre (the paper divides the periphery equally; this also works
/// for unequal spacing). Two robots share one plane; one robot has none.
std::vector<std::vector<WedgeSide>> SelfCollisionWedges(const std::vector<Vec2>& grasp_points);

/// The pairs of robots whose base discs the wedges do not keep apart: those
/// where either base keeps a margin below its radius from its wedge sides
/// (robots[i].wedge_margins[0]; a disc inside its own wedge cannot meet one
/// inside another). Separation min(r_i + r_j, |b_i - b_j| - 0.01) for the
/// nominal base positions b, so that the nominal formation keeps it.
/// @throws std::invalid_argument unless one nominal base per robot.
std::vector<BasePair> BasePairsTheWedgesDoNotSeparate(const std::vector<RobotModel>& robots,
                                                      const std::vector<Vec2>& nominal_bases);

}  // namespace coopmmr::nmpc
