#include "coopmmr/global/from_scenario.hpp"

namespace coopmmr::global {

GlobalProblem MakeGlobalProblem(const scenario::Scenario& s, double formation_radius) {
  GlobalProblem p;
  p.workspace = s.workspace;
  p.obstacles = s.static_obstacles;
  p.start = s.object.start.xy();
  p.goal = s.object.goal.xy();
  p.formation_radius = formation_radius;
  p.v_op = s.planner.v_op;
  p.dt = s.planner.dt;
  return p;
}

}  // namespace coopmmr::global
