#include "coopmmr/sim/from_scenario.hpp"

#include <algorithm>
#include <Eigen/Geometry>
#include <cmath>

namespace coopmmr::sim {

namespace {

// Smallest distance of a disc's centre from the wedge's sides, object frame.
double WedgeSlack(const std::vector<nmpc::WedgeSide>& wedge, const nmpc::Vec2& p) {
  double slack = solver::kInfinity;
  for (const auto& w : wedge) slack = std::min(slack, w.normal.dot(p));
  return slack;
}

}  // namespace

nmpc::FormationModel MakeFormationModel(const scenario::Scenario& s,
                                        const std::vector<robot::RobotConfiguration>& nominal) {
  nmpc::FormationModel m;
  m.object_footprint = s.object.footprint;
  m.object_discs = nmpc::CoverFootprint(s.object.footprint);
  m.tracking_weights = s.planner.weights.tracking;
  m.terminal_weight = s.planner.weights.terminal;
  m.d_safe = s.planner.d_safe;
  m.d_safe_dyn = s.planner.d_safe_dyn;
  m.dt = s.planner.dt;
  std::vector<nmpc::Vec2> grasps;
  for (const auto& r : s.robots) grasps.push_back(r.grasp_position.head<2>());
  const auto wedges = nmpc::SelfCollisionWedges(grasps);
  const Eigen::Rotation2Dd to_object(-s.object.start.yaw);
  const nmpc::Vec2 centre = s.object.start.xy();
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    nmpc::RobotModel r;
    r.type = s.robots[i].type;
    r.grasp_position = s.robots[i].grasp_position;
    r.grasp_yaw = s.robots[i].grasp_yaw;
    r.collision = nmpc::MakeRobotCollisionModel(r.type);
    r.wedge = wedges[i];
    r.control_weights = s.planner.weights.control;
    const robot::RobotConfiguration& c = nominal[i];
    const auto arm = robot::ForwardKinematics<double>(r.type, c.x, c.y, c.phi, c.q);
    auto margin = [&](const nmpc::Vec2& world, double radius) {
      const double slack = WedgeSlack(r.wedge, to_object * (world - centre));
      return std::min(radius, slack - 0.01);
    };
    r.wedge_margins.push_back(margin(nmpc::Vec2(c.x, c.y), r.collision.base_radius));
    for (int j : r.collision.arm_points)
      r.wedge_margins.push_back(margin(nmpc::GroundPoint(arm, c.x, c.y, j), r.collision.arm_radius));
    m.robots.push_back(std::move(r));
  }
  std::vector<nmpc::Vec2> bases;
  for (const auto& c : nominal) bases.emplace_back(c.x, c.y);
  m.base_pairs = nmpc::BasePairsTheWedgesDoNotSeparate(m.robots, bases);
  return m;
}

nmpc::FormationState StartState(const scenario::Scenario& s, const std::vector<robot::RobotConfiguration>& nominal) {
  nmpc::FormationState x;
  x.object = s.object.start;
  for (const auto& c : nominal) {
    Eigen::VectorXd r(3 + c.q.size());
    r << c.x, c.y, c.phi, c.q;
    x.robots.push_back(r);
  }
  return x;
}

nmpc::Route MakeRoute(const global::GlobalPlan& plan) {
  std::vector<geometry::HPolygon> regions;
  if (plan.start_region) regions.push_back(plan.start_region->polygon);
  for (const auto& r : plan.regions) regions.push_back(r.polygon);
  if (plan.goal_region) regions.push_back(plan.goal_region->polygon);
  return nmpc::Route::Build(plan.reference.samples, std::move(regions), plan.goal_region.has_value());
}

nmpc::ControllerOptions MakeControllerOptions(const scenario::Scenario& s) {
  nmpc::ControllerOptions o;
  o.horizon_steps = static_cast<int>(std::lround(s.planner.horizon / s.planner.dt));
  o.execute_steps = static_cast<int>(std::lround(s.planner.execute / s.planner.dt));
  // The next plan must be ready when this one's executed part ends.
  o.solver.max_cpu_time = std::max(0.1, 0.9 * s.planner.execute);
  // Re-planning every control period, a plan from rest keeps to the period
  // too: one out of time goes on next period while the team stands
  // (ControllerOptions::resume_unfinished_solves), with the obstacles as
  // measured then. With longer T_e the team would stand a whole T_e per
  // try, so the plan from rest keeps its own cap there.
  if (o.execute_steps == 1) o.cold_start_max_cpu_time = o.solver.max_cpu_time;
  return o;
}

}  // namespace coopmmr::sim
