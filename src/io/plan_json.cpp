#include "coopmmr/io/plan_json.hpp"

#include <nlohmann/json.hpp>

#include "coopmmr/geometry/polygon.hpp"

namespace coopmmr::io {

using nlohmann::json;
using geometry::Vec2;

namespace {

json Point(const Vec2& p) { return json::array({p.x(), p.y()}); }

json Points(const std::vector<Vec2>& v) {
  json a = json::array();
  for (const Vec2& p : v) a.push_back(Point(p));
  return a;
}

json Region(const global::ConvexRegion& r) {
  json A = json::array();
  json b = json::array();
  for (Eigen::Index i = 0; i < r.polygon.A().rows(); ++i) {
    A.push_back(json::array({r.polygon.A()(i, 0), r.polygon.A()(i, 1)}));
    b.push_back(r.polygon.b()[i]);
  }
  const auto& e = r.base_ellipse;
  return {{"segment", r.segment},
          {"A", A},
          {"b", b},
          {"vertices", Points(r.polygon.vertices())},
          {"ellipse", {{"center", Point(e.center)}, {"major_axis", Point(e.major_axis)}, {"a", e.a}, {"b", e.b}}},
          {"cuts", r.cuts},
          {"reused", r.reused}};
}

json Dilated(const geometry::MultiPolygon& mp) {
  json out = json::array();
  for (const auto& poly : mp) {
    json rings = json::array();
    rings.push_back(Points(geometry::OpenVertices(poly.outer())));
    for (const auto& h : poly.inners()) rings.push_back(Points(geometry::OpenVertices(h)));
    out.push_back(rings);
  }
  return out;
}

}  // namespace

std::string PlanToJson(const global::GlobalPlan& plan, const std::vector<robot::RobotConfiguration>& formation) {
  json j;
  j["status"] = ToString(plan.status);
  if (!plan.reason.empty()) j["reason"] = plan.reason;
  j["dilation_radius"] = plan.dilation_radius;
  j["path"] = Points(plan.path);
  j["path_length"] = plan.path_length;
  json regions = json::array();
  for (const auto& r : plan.regions) regions.push_back(Region(r));
  j["regions"] = regions;
  if (plan.start_region) j["start_region"] = Region(*plan.start_region);
  if (plan.goal_region) j["goal_region"] = Region(*plan.goal_region);
  const auto& ref = plan.reference;
  j["reference"] = {{"control_points", Points(ref.control_points)},
                    {"length", ref.length},
                    {"v_op", ref.v_op},
                    {"dt", ref.dt},
                    {"samples", Points(ref.samples)}};
  j["timing_s"] = {{"path", plan.timing.path}, {"regions", plan.timing.regions}, {"reference", plan.timing.reference},
                   {"total", plan.timing.total()}};
  j["visibility_graph"] = {{"nodes", plan.graph_nodes}, {"edges", plan.graph_edges}};
  j["dilated_obstacles"] = Dilated(plan.dilated_obstacles);
  json robots = json::array();
  for (const auto& c : formation) {
    json q = json::array();
    for (Eigen::Index k = 0; k < c.q.size(); ++k) q.push_back(c.q[k]);
    robots.push_back({{"x", c.x}, {"y", c.y}, {"phi", c.phi}, {"q", q}});
  }
  j["formation"] = robots;
  return j.dump(1) + "\n";
}

}  // namespace coopmmr::io
