#include "coopmmr/io/plan_svg.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <fmt/format.h>

#include "coopmmr/geometry/polygon.hpp"
#include "coopmmr/io/map_underlay.hpp"
#include "coopmmr/robot/kinematics.hpp"

namespace coopmmr::io {

using geometry::Vec2;

namespace {

// World metres to SVG pixels, y up.
class Canvas {
 public:
  Canvas(const geometry::Box& ws, double width_px) : ws_(ws) {
    const Vec2 size = ws.max_corner() - ws.min_corner();
    scale_ = width_px / size.x();
    width_ = width_px + 2 * kMargin;
    height_ = size.y() * scale_ + 2 * kMargin + kLegend;
  }
  double X(double x) const { return kMargin + (x - ws_.min_corner().x()) * scale_; }
  double Y(double y) const { return kMargin + (ws_.max_corner().y() - y) * scale_; }
  double S(double d) const { return d * scale_; }
  double width() const { return width_; }
  double height() const { return height_; }
  double bottom() const { return height_ - kLegend; }

  std::string PathData(const geometry::VertexList& v, bool closed) const {
    std::string d;
    for (std::size_t i = 0; i < v.size(); ++i) d += fmt::format("{}{:.2f},{:.2f} ", i ? "L" : "M", X(v[i].x()), Y(v[i].y()));
    if (closed) d += "Z";
    return d;
  }
  std::string Shape(const geometry::VertexList& v, const std::string& style) const {
    return fmt::format("<path d=\"{}\" {}/>\n", PathData(v, true), style);
  }
  std::string Line(const std::vector<Vec2>& v, const std::string& style) const {
    return fmt::format("<path d=\"{}\" fill=\"none\" {}/>\n", PathData(v, false), style);
  }
  std::string Dot(const Vec2& p, double r_px, const std::string& style) const {
    return fmt::format("<circle cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"{:.1f}\" {}/>\n", X(p.x()), Y(p.y()), r_px, style);
  }

  static constexpr double kMargin = 30;
  static constexpr double kLegend = 70;

 private:
  geometry::Box ws_;
  double scale_ = 1, width_ = 0, height_ = 0;
};

std::string MultiPolygonPath(const Canvas& c, const geometry::MultiPolygon& mp, const std::string& style) {
  std::string d;
  for (const auto& poly : mp) {
    d += c.PathData(geometry::OpenVertices(poly.outer()), true);
    for (const auto& h : poly.inners()) d += c.PathData(geometry::OpenVertices(h), true);
  }
  return fmt::format("<path d=\"{}\" fill-rule=\"evenodd\" {}/>\n", d, style);
}

std::string Formation(const Canvas& c, const scenario::Scenario& s,
                      const std::vector<robot::RobotConfiguration>& formation) {
  std::string out;
  const Eigen::Rotation2D<double> rot(s.object.start.yaw);
  geometry::VertexList obj;
  for (const Vec2& p : s.object.footprint) obj.push_back(s.object.start.xy() + rot * p);
  out += c.Shape(obj, "fill=\"#c9a227\" stroke=\"#7a5f00\" stroke-width=\"1\"");
  for (std::size_t i = 0; i < formation.size() && i < s.robots.size(); ++i) {
    const auto& cfg = formation[i];
    const auto& type = s.robots[i].type;
    out += c.Shape(robot::BaseCorners(type, cfg.x, cfg.y, cfg.phi),
                   "fill=\"#2e7d32\" fill-opacity=\"0.85\" stroke=\"#1b5e20\" stroke-width=\"1\"");
    const auto arm = robot::ForwardKinematics<double>(type, cfg.x, cfg.y, cfg.phi, cfg.q);
    std::vector<Vec2> links;
    for (const auto& p : arm.points) links.emplace_back(p.x(), p.y());
    out += c.Line(links, "stroke=\"#c62828\" stroke-width=\"2\"");
  }
  return out;
}

std::string Legend(const Canvas& c) {
  struct Item {
    const char* label;
    const char* swatch;
  };
  const Item items[] = {
      {"obstacle", "fill=\"#555\""},
      {"dilated by r_f", "fill=\"#ef6c00\" fill-opacity=\"0.25\""},
      {"convex region", "fill=\"#66bb6a\" fill-opacity=\"0.25\" stroke=\"#2e7d32\""},
      {"path", "fill=\"#000\""},
      {"reference", "fill=\"#1565c0\""},
      {"control point", "fill=\"#d32f2f\""},
  };
  std::string out;
  double x = Canvas::kMargin;
  const double y = c.bottom() + 12;
  for (const Item& it : items) {
    out += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"14\" height=\"14\" {}/>\n", x, y, it.swatch);
    out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"13\">{}</text>\n", x + 19, y + 12, it.label);
    x += 30 + 7.5 * static_cast<double>(std::string(it.label).size());
  }
  return out;
}

std::string ScaleBar(const Canvas& c, double world_width) {
  const double nice[] = {0.1, 0.2, 0.5, 1, 2, 5, 10, 20, 50, 100};
  double len = nice[0];
  for (double n : nice)
    if (n <= world_width / 5) len = n;
  const double x0 = Canvas::kMargin, y = c.bottom() + 50;
  return fmt::format(
      "<path d=\"M{:.1f},{:.1f} h{:.1f}\" stroke=\"#000\" stroke-width=\"3\"/>\n"
      "<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"13\">{} m</text>\n",
      x0, y, c.S(len), x0 + c.S(len) + 8, y + 5, len);
}

// One pixel per cell, not smoothed: the user compares cells with polygons.
std::string MapImage(const Canvas& c, const MapUnderlay& u) {
  const Vec2 lo = u.extent.min_corner(), hi = u.extent.max_corner();
  return fmt::format("<image href=\"data:image/png;base64,{}\" x=\"{:.2f}\" y=\"{:.2f}\" width=\"{:.2f}\" "
                     "height=\"{:.2f}\" preserveAspectRatio=\"none\" style=\"image-rendering:pixelated\"/>\n",
                     u.png_base64, c.X(lo.x()), c.Y(hi.y()), c.S(hi.x() - lo.x()), c.S(hi.y() - lo.y()));
}

}  // namespace

std::string PlanToSvg(const scenario::Scenario& s, const global::GlobalPlan& plan,
                      const std::vector<robot::RobotConfiguration>& formation) {
  const Canvas c(s.workspace, 800);
  std::string out = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0:.0f}\" height=\"{1:.0f}\" viewBox=\"0 0 {0:.0f} {1:.0f}\" "
      "font-family=\"sans-serif\">\n<rect width=\"100%\" height=\"100%\" fill=\"#fff\"/>\n",
      c.width(), c.height());
  out += fmt::format("<title>coopmmr plan: {}</title>\n", s.name);
  const auto& ws = s.workspace;
  const geometry::VertexList border{ws.min_corner(), {ws.max_corner().x(), ws.min_corner().y()}, ws.max_corner(),
                                    {ws.min_corner().x(), ws.max_corner().y()}};
  out += fmt::format("<defs><clipPath id=\"room\"><path d=\"{}\"/></clipPath></defs>\n", c.PathData(border, true));
  out += c.Shape(border, "fill=\"#fafafa\" stroke=\"#222\" stroke-width=\"3\"");
  out += "<g clip-path=\"url(#room)\">\n";
  const auto underlay = LoadMapUnderlay(s);
  if (underlay) out += MapImage(c, *underlay);
  // The border dilated by r_f: the band a formation centre cannot enter.
  const double band = plan.dilation_radius;
  out += fmt::format("<path d=\"{}{}\" fill-rule=\"evenodd\" fill=\"#ef6c00\" fill-opacity=\"0.18\"/>\n",
                     c.PathData(border, true),
                     c.PathData({ws.min_corner() + Vec2(band, band), {ws.max_corner().x() - band, ws.min_corner().y() + band},
                                 ws.max_corner() - Vec2(band, band), {ws.min_corner().x() + band, ws.max_corner().y() - band}},
                                true));
  for (const auto& r : plan.regions)
    out += c.Shape(r.polygon.vertices(), "fill=\"#66bb6a\" fill-opacity=\"0.18\" stroke=\"#2e7d32\" stroke-width=\"1\"");
  out += MultiPolygonPath(c, plan.dilated_obstacles, "fill=\"#ef6c00\" fill-opacity=\"0.18\" stroke=\"#ef6c00\" "
                                                     "stroke-opacity=\"0.5\" stroke-width=\"0.8\"");
  out += "</g>\n";
  // Over a map's cells the polygons are translucent, so the cells show through.
  const std::string obstacle_style = underlay ? "fill=\"#555\" fill-opacity=\"0.45\" stroke=\"#222\" stroke-width=\"0.6\""
                                              : "fill=\"#555\" stroke=\"#222\" stroke-width=\"1\"";
  for (const auto& o : s.static_obstacles) out += c.Shape(o, obstacle_style);
  for (const auto& d : s.dynamic_obstacles) {
    out += c.Dot(d.PositionAt(0.0), c.S(d.radius), "fill=\"#e53935\" fill-opacity=\"0.5\" stroke=\"#b71c1c\"");
    std::vector<Vec2> trace;
    for (const auto& w : d.waypoints) trace.push_back(w.p);
    out += c.Line(trace, "stroke=\"#e53935\" stroke-dasharray=\"4 3\" stroke-width=\"1\"");
  }
  if (!plan.path.empty()) out += c.Line(plan.path, "stroke=\"#000\" stroke-width=\"1.5\"");
  if (!plan.reference.samples.empty())
    out += c.Line(plan.reference.samples, "stroke=\"#1565c0\" stroke-width=\"2.5\" stroke-opacity=\"0.8\"");
  for (const Vec2& p : plan.reference.control_points) out += c.Dot(p, 3.5, "fill=\"#d32f2f\"");
  out += Formation(c, s, formation);
  out += c.Dot(s.object.start.xy(), 5, "fill=\"none\" stroke=\"#000\" stroke-width=\"2\"");
  out += c.Dot(s.object.goal.xy(), 6, "fill=\"#fdd835\" stroke=\"#000\" stroke-width=\"2\"");
  out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"13\">goal</text>\n", c.X(s.object.goal.x) + 9,
                     c.Y(s.object.goal.y) + 4);
  out += Legend(c);
  out += ScaleBar(c, (ws.max_corner() - ws.min_corner()).x());
  const std::string status = plan.ok() ? fmt::format("path {:.2f} m, r_f {:.3f} m, {} regions", plan.path_length,
                                                     plan.dilation_radius, plan.regions.size())
                                       : fmt::format("no plan: {}", ToString(plan.status));
  out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"14\" font-weight=\"bold\">{} — {}</text>\n",
                     Canvas::kMargin, 20.0, s.name, status);
  out += "</svg>\n";
  return out;
}

}  // namespace coopmmr::io
