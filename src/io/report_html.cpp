#include "coopmmr/io/report_html.hpp"

#include <cmath>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "coopmmr/geometry/polygon.hpp"
#include "coopmmr/io/map_underlay.hpp"
#include "coopmmr/io/run_outputs.hpp"
#include "coopmmr/io/scene.hpp"
#include "embedded_report.hpp"

namespace coopmmr::io {

namespace {

using nlohmann::json;
using geometry::Vec2;

// Four decimals (0.1 mm) are plenty for a picture and keep the page small.
double Round(double v) { return std::isfinite(v) ? std::round(v * 1e4) / 1e4 : 0.0; }
json Finite(double v) { return std::isfinite(v) ? json(Round(v)) : json(nullptr); }
json Point(const Vec2& p) { return json::array({Round(p.x()), Round(p.y())}); }
json Points(const geometry::VertexList& v) {
  json out = json::array();
  for (const Vec2& p : v) out.push_back(Point(p));
  return out;
}

json SceneJson(const scenario::Scenario& s, const global::GlobalPlan& plan) {
  json j;
  j["name"] = s.name;
  j["workspace"] = {Point(s.workspace.min_corner()), Point(s.workspace.max_corner())};
  j["obstacles"] = json::array();
  for (const auto& o : s.static_obstacles) j["obstacles"].push_back(Points(o));
  j["dilated"] = json::array();  // rings, holes included (drawn even-odd)
  for (const auto& poly : plan.dilated_obstacles) {
    j["dilated"].push_back(Points(geometry::OpenVertices(poly.outer())));
    for (const auto& hole : poly.inners()) j["dilated"].push_back(Points(geometry::OpenVertices(hole)));
  }
  j["dilation_radius"] = Round(plan.dilation_radius);
  if (const auto underlay = LoadMapUnderlay(s))
    j["map"] = {{"png", "data:image/png;base64," + underlay->png_base64},
                {"extent", {Point(underlay->extent.min_corner()), Point(underlay->extent.max_corner())}}};
  j["regions"] = json::array();
  for (const auto& r : plan.regions) j["regions"].push_back(Points(r.polygon.vertices()));
  j["path"] = Points(plan.path);
  j["reference"] = Points(plan.reference.samples);
  j["control_points"] = Points(plan.reference.control_points);
  j["dynamic"] = json::array();
  for (const auto& d : s.dynamic_obstacles) j["dynamic"].push_back({{"name", d.name}, {"radius", Round(d.radius)}});
  j["planner"] = {{"dt", s.planner.dt},           {"horizon", s.planner.horizon},   {"execute", s.planner.execute},
                  {"d_safe", s.planner.d_safe},   {"d_safe_dyn", s.planner.d_safe_dyn},
                  {"goal", Point(s.object.goal.xy())}, {"goal_tolerance", s.planner.goal_tolerance}};
  return j;
}

std::vector<std::string> InputNames(const scenario::RobotType& t) {
  std::vector<std::string> names = t.base_model == scenario::BaseModel::kHolonomic
                                       ? std::vector<std::string>{"vx", "vy", "omega"}
                                       : std::vector<std::string>{"v", "omega"};
  for (int j = 0; j < t.num_joints(); ++j) names.push_back(fmt::format("dq{}", j + 1));
  return names;
}

json FramesJson(const scenario::Scenario& s, const sim::RunResult& run, const verify::VerifyReport& measured) {
  json t = json::array(), object = json::array(), robots = json::array(), dynamic = json::array();
  json static_margin = json::array(), dynamic_margin = json::array(), height = json::array();
  const std::size_t n = s.robots.size();
  json inputs = json::array();
  for (std::size_t i = 0; i < n; ++i) inputs.push_back(json::array());
  // The fixed end-effector-to-end-effector distances (the paper's Fig. 12).
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) pairs.emplace_back(i, j);
  json pair_errors = json::array();
  for (std::size_t p = 0; p < pairs.size(); ++p) pair_errors.push_back(json::array());
  for (std::size_t k = 0; k < run.rows.size(); ++k) {
    const auto& row = run.rows[k];
    const SceneFrame f = FrameOf(s, row);
    t.push_back(Round(row.t));
    object.push_back(Points(f.object));
    height.push_back(Round(row.state.object.z));
    json team = json::array();
    for (const auto& r : f.robots)
      team.push_back({{"base", Points(r.base)}, {"tip", Point(r.heading_tip)}, {"arm", Points(r.arm)}, {"grasp", Point(r.grasp)}});
    robots.push_back(team);
    dynamic.push_back(Points(f.dynamic_obstacles));
    for (std::size_t i = 0; i < n && i < row.inputs.size(); ++i) {
      json u = json::array();
      for (double v : row.inputs[i]) u.push_back(Round(v));
      inputs[i].push_back(u);
    }
    for (std::size_t p = 0; p < pairs.size(); ++p) {
      const auto [a, b] = pairs[p];
      const double nominal = (s.robots[a].grasp_position - s.robots[b].grasp_position).norm();
      const double actual = (f.robots[a].end_effector - f.robots[b].end_effector).norm();
      pair_errors[p].push_back((actual - nominal) * 1e3);  // mm, unrounded: errors are ~1e-6 mm
    }
    const verify::RowMeasure m = k < measured.rows.size() ? measured.rows[k] : verify::RowMeasure{};
    static_margin.push_back(Finite(m.static_margin));
    dynamic_margin.push_back(Finite(m.dynamic_margin));
  }
  json pair_names = json::array();
  for (const auto& [a, b] : pairs) pair_names.push_back(fmt::format("{}-{}", a + 1, b + 1));
  json input_names = json::array();
  for (const auto& r : s.robots) input_names.push_back(InputNames(r.type));
  return {{"t", t},
          {"object", object},
          {"robots", robots},
          {"dynamic", dynamic},
          {"static_margin", static_margin},
          {"dynamic_margin", dynamic_margin},
          {"object_z", height},
          {"inputs", inputs},
          {"input_names", input_names},
          {"ee_pairs", pair_names},
          {"ee_distance_error_mm", pair_errors}};
}

json HorizonsJson(const scenario::Scenario& s, const sim::RunResult& run) {
  json out = json::array();
  for (const auto& h : run.horizons) {
    json predicted = json::array();
    for (const auto& track : PredictedObstacles(s, h.t0)) predicted.push_back(Points(track));
    out.push_back({{"t0", h.t0},
                   {"solve_time_s", h.solve_time},
                   {"preparation_time_s", h.preparation_time},
                   {"prepared", h.prepared},
                   {"iterations", h.iterations},
                   {"status", h.status()},
                   {"executed", h.executed},
                   {"progress_m", h.progress},
                   {"standing_s", HorizonStanding(run, h)},
                   {"pulled", h.pulled},
                   {"predicted", predicted}});
  }
  return out;
}

// The data goes inside a <script> element: "</" would end it early.
std::string ScriptSafe(std::string text) {
  for (std::size_t at = text.find("</"); at != std::string::npos; at = text.find("</", at + 3)) text.replace(at, 2, "<\\/");
  return text;
}

std::string HtmlEscaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace

std::string ReportDataJson(const scenario::Scenario& s, const global::GlobalPlan& plan, const sim::RunResult& run,
                           const verify::VerifyReport& measured, const std::string& summary_json) {
  json j;
  j["scene"] = SceneJson(s, plan);
  j["frames"] = FramesJson(s, run, measured);
  j["horizons"] = HorizonsJson(s, run);
  j["summary"] = json::parse(summary_json);
  return j.dump();
}

std::string RunReportHtml(const scenario::Scenario& s, const global::GlobalPlan& plan, const sim::RunResult& run,
                          const verify::VerifyReport& measured, const std::string& summary_json) {
  std::string page = ReportTemplate();
  const std::string marker = "__COOPMMR_REPORT_DATA__";
  const std::size_t at = page.find(marker);
  if (at == std::string::npos) throw std::logic_error("report template has no data marker");
  page.replace(at, marker.size(), ScriptSafe(ReportDataJson(s, plan, run, measured, summary_json)));
  const std::string title = "__COOPMMR_REPORT_TITLE__";
  for (std::size_t t = page.find(title); t != std::string::npos; t = page.find(title))
    page.replace(t, title.size(), HtmlEscaped(fmt::format("coopmmr run: {}", s.name)));
  return page;
}

}  // namespace coopmmr::io
