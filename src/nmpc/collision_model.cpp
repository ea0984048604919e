#include "coopmmr/nmpc/collision_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace coopmmr::nmpc {

namespace {

// Length of the rigid step from FK point i-1 to point i, and whether its
// ground projection is a single point (the first DH row's Tz(d) is vertical
// because the mount frame is level).
struct Step {
  double length = 0.0;
  bool vertical = false;
};

std::vector<Step> Steps(const RobotType& type) {
  std::vector<Step> steps;
  for (std::size_t i = 0; i < type.dh.size(); ++i) {
    const auto& row = type.dh[i];
    steps.push_back({std::hypot(row.a, row.d), i == 0 && row.a == 0.0});
  }
  steps.push_back({type.tool.norm(), false});
  return steps;
}

}  // namespace

RobotCollisionModel MakeRobotCollisionModel(const RobotType& type) {
  if (type.dh.empty()) throw std::invalid_argument("robot arm has no joints");
  RobotCollisionModel m;
  const double half_diagonal = 0.5 * std::hypot(type.base_length, type.base_width);
  m.base_radius = std::max(type.base_radius, half_diagonal);
  m.arm_radius = type.arm_radius;

  // Walk the chain, merging steps whose projection does not move.
  const std::vector<Step> steps = Steps(type);
  const double mount_offset = std::hypot(type.arm_mount.x(), type.arm_mount.y());
  bool fixed_in_base = true;  // the current point does not move with the joints
  int last = 0;               // FK index of the last distinct point
  double pending = 0.0;       // 3D length walked since `last`
  auto keep_static = [&](int index) {
    const bool inside_base = fixed_in_base && mount_offset + m.arm_radius <= m.base_radius;
    if (!inside_base) m.arm_points.push_back(index);
  };
  keep_static(0);
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const int index = static_cast<int>(i) + 1;
    if (steps[i].length == 0.0 || steps[i].vertical) continue;  // same ground point
    fixed_in_base = false;
    pending += steps[i].length;
    const int pieces = std::max(1, static_cast<int>(std::ceil(pending / (2.0 * m.arm_radius) - 1e-12)));
    for (int p = 0; p < pieces; ++p)
      m.link_discs.push_back({last, index, (p + 0.5) / pieces, 0.5 * pending / pieces + m.arm_radius});
    keep_static(index);
    last = index;
    pending = 0.0;
  }
  return m;
}

std::vector<ObjectDisc> CoverFootprint(const std::vector<Vec2>& footprint) {
  Vec2 lo = footprint.front(), hi = footprint.front();
  for (const Vec2& p : footprint) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Vec2 size = hi - lo;
  const int axis = size.x() >= size.y() ? 0 : 1;
  const double ratio = size[axis] / std::max(size[1 - axis], 1e-9);
  // Capped: a sliver (or a degenerate footprint) gets at most 64 discs.
  const int pieces = std::clamp(static_cast<int>(std::lround(std::min(ratio, 64.0))), 1, 64);
  std::vector<ObjectDisc> discs;
  if (pieces == 1) {
    double r = 0.0;
    for (const Vec2& p : footprint) r = std::max(r, p.norm());
    discs.push_back({Vec2::Zero(), r});
    return discs;
  }
  // Each disc circumscribes one slice of the bounding box.
  Vec2 slice = size;
  slice[axis] /= pieces;
  for (int i = 0; i < pieces; ++i) {
    Vec2 c = lo + 0.5 * slice;
    c[axis] = lo[axis] + (i + 0.5) * slice[axis];
    discs.push_back({c, 0.5 * slice.norm()});
  }
  return discs;
}

}  // namespace coopmmr::nmpc
