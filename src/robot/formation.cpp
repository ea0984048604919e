#include "coopmmr/robot/formation.hpp"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <fmt/format.h>
#include <random>

#include "coopmmr/geometry/polygon.hpp"
#include "coopmmr/robot/kinematics.hpp"

namespace coopmmr::robot {

namespace bg = boost::geometry;
using geometry::Vec2;

GraspTarget GraspInWorld(const RobotSpec& robot, const Pose4& object) {
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(object.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return {Eigen::Vector3d(object.x, object.y, object.z) + rot * robot.grasp_position, object.yaw + robot.grasp_yaw};
}

namespace {

using Vector = Eigen::VectorXd;

struct BasePin {
  Vec2 axis;     // unit
  double along;  // axis . base position to keep
};

// The arm at z = [x, y, phi, q...], with each joint's axis: one forward
// kinematics serves both the residual and, once the point is kept, its
// Jacobian.
struct ArmAt {
  ArmPose<double> pose;
  std::vector<Eigen::Vector3d> axes;
};

ArmAt Arm(const RobotType& type, const Vector& z) {
  ArmAt a;
  a.pose = ForwardKinematics<double>(type, z[0], z[1], z[2], z.tail(z.size() - 3), &a.axes);
  return a;
}

Eigen::Matrix<double, 6, 1> Residual(const ArmAt& arm, const GraspTarget& g) {
  Eigen::Matrix<double, 6, 1> r;
  r.head<3>() = arm.pose.end_effector - g.position;
  r.tail<3>() = arm.pose.approach - Eigen::Vector3d(std::cos(g.yaw), std::sin(g.yaw), 0.0);
  return r;
}

// The grasp residual, and with a pin a 7th row holding the base's distance
// along pin->axis at pin->along (keeps the base where the caller put it).
Vector Rows(const ArmAt& arm, const Vector& z, const GraspTarget& g, const BasePin* pin) {
  Vector r(pin ? 7 : 6);
  r.head<6>() = Residual(arm, g);
  if (pin) r[6] = pin->axis.x() * z[0] + pin->axis.y() * z[1] - pin->along;
  return r;
}

Eigen::MatrixXd RowsJacobian(const ArmAt& arm, const Vector& z, const BasePin* pin) {
  Eigen::MatrixXd jac = Eigen::MatrixXd::Zero(pin ? 7 : 6, z.size());
  jac(0, 0) = jac(1, 1) = 1.0;  // the base's x, y carry the end effector, not the approach axis
  // An angle about unit axis w through o turns the end effector about it and the approach axis with it.
  auto turn = [&](Eigen::Index column, const Eigen::Vector3d& w, const Eigen::Vector3d& o) {
    jac.block<3, 1>(0, column) = w.cross(arm.pose.end_effector - o);
    jac.block<3, 1>(3, column) = w.cross(arm.pose.approach);
  };
  turn(2, Eigen::Vector3d::UnitZ(), Eigen::Vector3d(z[0], z[1], 0.0));
  for (std::size_t i = 0; i < arm.axes.size(); ++i) turn(static_cast<Eigen::Index>(3 + i), arm.axes[i], arm.pose.points[i]);
  if (pin) {
    jac(6, 0) = pin->axis.x();
    jac(6, 1) = pin->axis.y();
  }
  return jac;
}

Vector Pack(const RobotConfiguration& c) {
  Vector z(3 + c.q.size());
  z << c.x, c.y, c.phi, c.q;
  return z;
}

RobotConfiguration Unpack(const Vector& z) { return {z[0], z[1], z[2], z.tail(z.size() - 3)}; }

void ClampJoints(const RobotType& type, Vector& z) {
  for (std::size_t j = 0; j < type.joint_limits.size(); ++j) {
    auto& qj = z[static_cast<Eigen::Index>(3 + j)];
    qj = std::clamp(qj, type.joint_limits[j].lo, type.joint_limits[j].hi);
  }
}

}  // namespace

Eigen::Matrix<double, 6, 1> GraspResidual(const RobotType& type, const RobotConfiguration& c, const GraspTarget& g) {
  return Residual(Arm(type, Pack(c)), g);
}

Eigen::Matrix<double, 6, Eigen::Dynamic> GraspResidualJacobian(const RobotType& type, const RobotConfiguration& c) {
  const Vector z = Pack(c);
  return RowsJacobian(Arm(type, z), z, nullptr);
}

namespace {

std::optional<RobotConfiguration> SolveIk(const RobotType& type, const GraspTarget& target,
                                          const RobotConfiguration& seed, const BasePin* pin,
                                          const IkOptions& options) {
  Vector z = Pack(seed);
  const Vector z_seed = z;
  const Eigen::Index n = z.size();
  ArmAt arm = Arm(type, z);
  Vector r = Rows(arm, z, target, pin);
  double mu = 1e-2;       // Levenberg-Marquardt damping
  double pull = 1e-2;     // regularisation towards the seed, faded out
  for (int it = 0; it < options.max_iterations; ++it) {
    if (r.norm() < options.tolerance && pull < 1e-12) return Unpack(z);
    const Eigen::MatrixXd jac = RowsJacobian(arm, z, pin);
    // min ||r + J dz||^2 + pull ||z + dz - z_seed||^2 + mu ||dz||^2
    const Eigen::MatrixXd h = jac.transpose() * jac + (mu + pull) * Eigen::MatrixXd::Identity(n, n);
    const Vector grad = jac.transpose() * r + pull * (z - z_seed);
    Vector candidate = z - h.ldlt().solve(grad);
    ClampJoints(type, candidate);
    ArmAt arm_c = Arm(type, candidate);
    const Vector rc = Rows(arm_c, candidate, target, pin);
    const double before = r.squaredNorm() + pull * (z - z_seed).squaredNorm();
    const double after = rc.squaredNorm() + pull * (candidate - z_seed).squaredNorm();
    if (after < before) {
      z = candidate;
      r = rc;
      arm = std::move(arm_c);
      mu = std::max(mu * 0.3, 1e-12);
      pull *= 0.5;
      if (pull < 1e-12) pull = 0.0;
    } else {
      mu = std::min(mu * 10.0, 1e6);
    }
  }
  if (r.norm() < options.tolerance) return Unpack(z);
  return std::nullopt;
}

}  // namespace

std::optional<RobotConfiguration> SolveGraspIk(const RobotType& type, const GraspTarget& target,
                                               const RobotConfiguration& seed, const IkOptions& options) {
  return SolveIk(type, target, seed, nullptr, options);
}

namespace {

geometry::Polygon Footprint(const Scenario& s, const Pose4& object) {
  const Eigen::Rotation2D<double> rot(object.yaw);
  geometry::VertexList v;
  for (const Vec2& p : s.object.footprint) v.push_back(object.xy() + rot * p);
  return geometry::ToPolygon(v);
}

geometry::Polygon BasePolygon(const RobotType& type, const RobotConfiguration& c) {
  return geometry::ToPolygon(BaseCorners(type, c.x, c.y, c.phi));
}

bool WithinMargins(const RobotType& type, const Eigen::VectorXd& q, double margin) {
  for (std::size_t j = 0; j < type.joint_limits.size(); ++j) {
    const auto& lim = type.joint_limits[j];
    const double keep = margin * lim.Width();
    const double qj = q[static_cast<Eigen::Index>(j)];
    if (qj < lim.lo + keep || qj > lim.hi - keep) return false;
  }
  return true;
}

double Reach(const RobotType& type) {
  double reach = type.tool.norm() + Vec2(type.arm_mount.x(), type.arm_mount.y()).norm();
  for (const auto& row : type.dh) reach += std::abs(row.a) + std::abs(row.d);
  return reach;
}

std::vector<Eigen::VectorXd> JointSeeds(const RobotType& type) {
  const Eigen::Index m = type.num_joints();
  std::vector<Eigen::VectorXd> seeds;
  Eigen::VectorXd mid(m);
  for (Eigen::Index j = 0; j < m; ++j) mid[j] = type.joint_limits[static_cast<std::size_t>(j)].Mid();
  seeds.push_back(mid);
  std::mt19937 rng(12345);  // fixed: the formation must be the same on every run
  std::uniform_real_distribution<double> unit(-0.6, 0.6);
  for (int k = 0; k < 12; ++k) {
    Eigen::VectorXd q = mid;
    for (Eigen::Index j = 0; j < m; ++j) q[j] += unit(rng) * 0.5 * type.joint_limits[static_cast<std::size_t>(j)].Width();
    seeds.push_back(q);
  }
  return seeds;
}

}  // namespace

namespace {

struct Placement {
  const RobotType& type;
  GraspTarget target;
  Vec2 dir;       // approach direction (unit, horizontal)
  Vec2 grasp_xy;
  const geometry::Polygon& footprint;
  const std::vector<geometry::Polygon>& placed;
  const FormationOptions& options;

  // Distance of the base behind the grasp along the approach line.
  double Behind(const RobotConfiguration& c) const { return dir.dot(grasp_xy - Vec2(c.x, c.y)); }

  bool Clear(const RobotConfiguration& c) const {
    const geometry::Polygon body = BasePolygon(type, c);
    if (bg::distance(body, footprint) < options.base_clearance) return false;
    for (const auto& other : placed)
      if (bg::distance(body, other) < options.base_clearance) return false;
    return true;
  }

  bool Acceptable(const RobotConfiguration& c) const {
    return WithinMargins(type, c.q, options.joint_margin) && Clear(c);
  }

  // The grasp solved with the base pinned `behind` metres back along the
  // approach line, warm-started from `from`.
  std::optional<RobotConfiguration> PinnedAt(double behind, const RobotConfiguration& from) const {
    const Vec2 base = grasp_xy - behind * dir;
    const BasePin pin{dir, dir.dot(base)};
    RobotConfiguration seed = from;  // the whole configuration moved along the line
    const Vec2 shift = (Behind(from) - behind) * dir;
    seed.x += shift.x();
    seed.y += shift.y();
    return SolveIk(type, target, seed, &pin, {.max_iterations = 60, .tolerance = 1e-10});
  }
};

// From an acceptable configuration, moves the base towards the object in
// 1 cm steps, each warm-started from the last, while it stays acceptable.
RobotConfiguration WalkCloser(const Placement& p, RobotConfiguration c) {
  for (int step = 0; step < 200; ++step) {
    const auto next = p.PinnedAt(p.Behind(c) - 0.01, c);
    if (!next || !p.Acceptable(*next)) break;
    c = *next;
  }
  return c;
}

// From a configuration too close to something, moves the base away until
// it is acceptable.
std::optional<RobotConfiguration> WalkAway(const Placement& p, RobotConfiguration c) {
  for (int step = 0; step < 200; ++step) {
    const auto next = p.PinnedAt(p.Behind(c) + 0.01, c);
    if (!next) return std::nullopt;
    c = *next;
    if (p.Acceptable(c)) return c;
  }
  return std::nullopt;
}

}  // namespace

FormationResult NominalFormation(const Scenario& s, const Pose4& object, const FormationOptions& options) {
  FormationResult result;
  const geometry::Polygon footprint = Footprint(s, object);
  std::vector<geometry::Polygon> placed;
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    const RobotSpec& spec = s.robots[i];
    const RobotType& type = spec.type;
    const GraspTarget target = GraspInWorld(spec, object);
    const Vec2 dir(std::cos(target.yaw), std::sin(target.yaw));
    const Placement place{type, target, dir, target.position.head<2>(), footprint, placed, options};
    // Any posture holding the grasp, base free, from several joint seeds;
    // the most compact one within the joint margins starts the walk.
    std::optional<RobotConfiguration> start;
    bool reached_any = false;
    for (const Eigen::VectorXd& q0 : JointSeeds(type)) {
      const Vec2 base = place.grasp_xy - 0.6 * Reach(type) * dir;
      const auto sol = SolveIk(type, target, {base.x(), base.y(), target.yaw, q0}, nullptr, {.max_iterations = 100});
      if (!sol) continue;
      reached_any = true;
      if (!WithinMargins(type, sol->q, options.joint_margin)) continue;
      if (!start || place.Behind(*sol) < place.Behind(*start)) start = sol;
    }
    std::optional<RobotConfiguration> best;
    if (start) best = place.Clear(*start) ? WalkCloser(place, *start) : WalkAway(place, *start);
    if (!best) {
      result.status = reached_any ? FormationStatus::kBlocked : FormationStatus::kUnreachable;
      result.robot = static_cast<int>(i);
      result.message =
          reached_any
              ? fmt::format("robots[{}]: the arm reaches the grasp only with joints within {:.0f} % of their limits "
                            "or with its base within {} m of the object or another base",
                            i, 100 * options.joint_margin, options.base_clearance)
              : fmt::format("robots[{}]: the arm cannot reach the grasp at height {:.3f} m with a horizontal "
                            "approach axis from any base position",
                            i, target.position.z());
      return result;
    }
    placed.push_back(BasePolygon(type, *best));
    result.robots.push_back(*best);
  }
  result.radius = FormationRadius(s, object, result.robots);
  return result;
}

double FormationRadius(const Scenario& s, const Pose4& object, const std::vector<RobotConfiguration>& robots) {
  const Vec2 c = object.xy();
  double r = 0.0;
  for (const Vec2& v : s.object.footprint) r = std::max(r, v.norm());
  for (std::size_t i = 0; i < robots.size() && i < s.robots.size(); ++i) {
    const RobotType& type = s.robots[i].type;
    const RobotConfiguration& cfg = robots[i];
    for (const Vec2& p : BaseCorners(type, cfg.x, cfg.y, cfg.phi)) r = std::max(r, (p - c).norm());
    const ArmPose<double> arm = ForwardKinematics<double>(type, cfg.x, cfg.y, cfg.phi, cfg.q);
    for (const auto& p : arm.points) r = std::max(r, (p.head<2>() - c).norm());
  }
  return r;
}

}  // namespace coopmmr::robot
