#include "coopmmr/io/snapshot_png.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <memory>
#include <stdexcept>

#include "coopmmr/geometry/polygon.hpp"
#include "coopmmr/io/scene.hpp"

namespace coopmmr::io {

namespace {

using geometry::Vec2;

struct Rgba {
  double r, g, b, a = 1.0;
};

// World metres to image pixels (y up), with the drawing verbs the view uses.
class Painter {
 public:
  Painter(cairo_t* cr, const geometry::Box& ws, double scale, double pad, double height)
      : cr_(cr), ws_(ws), scale_(scale), pad_(pad), height_(height) {}

  double S(double metres) const { return metres * scale_; }
  void MoveOrLine(const Vec2& p, bool first) {
    const double x = pad_ + (p.x() - ws_.min_corner().x()) * scale_;
    const double y = height_ - pad_ - (p.y() - ws_.min_corner().y()) * scale_;
    first ? cairo_move_to(cr_, x, y) : cairo_line_to(cr_, x, y);
  }
  void Path(const geometry::VertexList& pts, bool closed) {
    for (std::size_t i = 0; i < pts.size(); ++i) MoveOrLine(pts[i], i == 0);
    if (closed && !pts.empty()) cairo_close_path(cr_);
  }
  void Fill(const geometry::VertexList& pts, Rgba fill, Rgba stroke, double width = 1.0) {
    cairo_new_path(cr_);
    Path(pts, true);
    Set(fill);
    cairo_fill_preserve(cr_);
    Stroke(stroke, width);
  }
  void Line(const geometry::VertexList& pts, Rgba color, double width, double dash = 0.0) {
    cairo_new_path(cr_);
    Path(pts, false);
    if (dash > 0) cairo_set_dash(cr_, &dash, 1, 0);
    Stroke(color, width);
    cairo_set_dash(cr_, nullptr, 0, 0);
  }
  void Circle(const Vec2& c, double r_m, Rgba fill, Rgba stroke) {
    cairo_new_path(cr_);
    const double x = pad_ + (c.x() - ws_.min_corner().x()) * scale_;
    const double y = height_ - pad_ - (c.y() - ws_.min_corner().y()) * scale_;
    cairo_arc(cr_, x, y, std::max(S(r_m), 1.5), 0, 2 * M_PI);
    Set(fill);
    cairo_fill_preserve(cr_);
    Stroke(stroke, 1.0);
  }
  void Text(double x, double y, const std::string& text, double size) {
    cairo_select_font_face(cr_, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr_, size);
    Set({0.13, 0.13, 0.13});
    cairo_move_to(cr_, x, y);
    cairo_show_text(cr_, text.c_str());
  }
  cairo_t* cr() { return cr_; }

 private:
  void Set(Rgba c) { cairo_set_source_rgba(cr_, c.r, c.g, c.b, c.a); }
  void Stroke(Rgba c, double width) {
    Set(c);
    cairo_set_line_width(cr_, width);
    cairo_stroke(cr_);
  }
  cairo_t* cr_;
  geometry::Box ws_;
  double scale_, pad_, height_;
};

constexpr Rgba kNone{0, 0, 0, 0};
constexpr Rgba kRobotColors[] = {{0.08, 0.40, 0.75}, {0.78, 0.16, 0.16}, {0.18, 0.49, 0.20}, {0.42, 0.11, 0.60},
                                 {0.94, 0.42, 0.0},  {0.0, 0.51, 0.56},  {0.68, 0.08, 0.34}, {0.31, 0.20, 0.18}};

void DrawPlan(Painter& p, const scenario::Scenario& s, const global::GlobalPlan& plan) {
  const auto& ws = s.workspace;
  const geometry::VertexList room{ws.min_corner(), {ws.max_corner().x(), ws.min_corner().y()}, ws.max_corner(),
                                  {ws.min_corner().x(), ws.max_corner().y()}};
  p.Fill(room, {0.98, 0.98, 0.98}, {0.13, 0.13, 0.13}, 3.0);
  cairo_save(p.cr());
  cairo_new_path(p.cr());
  p.Path(room, true);
  cairo_clip(p.cr());  // the dilated band stops at the walls
  for (const auto& r : plan.regions) p.Fill(r.polygon.vertices(), {0.40, 0.73, 0.42, 0.12}, {0.18, 0.49, 0.20, 0.6});
  cairo_new_path(p.cr());
  for (const auto& poly : plan.dilated_obstacles) {
    p.Path(geometry::OpenVertices(poly.outer()), true);
    for (const auto& hole : poly.inners()) p.Path(geometry::OpenVertices(hole), true);
  }
  cairo_set_fill_rule(p.cr(), CAIRO_FILL_RULE_EVEN_ODD);
  cairo_set_source_rgba(p.cr(), 0.94, 0.42, 0.0, 0.13);
  cairo_fill(p.cr());
  cairo_restore(p.cr());
  for (const auto& o : s.static_obstacles) p.Fill(o, {0.33, 0.33, 0.33}, {0.13, 0.13, 0.13});
  p.Line(plan.path, {0, 0, 0}, 1.5);
  p.Line(plan.reference.samples, {0.08, 0.40, 0.75}, 1.5, 6.0);
}

void DrawFrame(Painter& p, const scenario::Scenario& s, const sim::RunResult& run, std::size_t k) {
  geometry::VertexList trace;
  for (std::size_t i = 0; i <= k; ++i) trace.push_back(run.rows[i].state.object.xy());
  p.Line(trace, {0.79, 0.64, 0.15}, 2.5);
  const SceneFrame f = FrameOf(s, run.rows[k]);
  const sim::HorizonRecord* current = nullptr;
  for (const auto& h : run.horizons)
    if (h.t0 <= f.t + 1e-9) current = &h;
  if (current) {
    const auto tracks = PredictedObstacles(s, current->t0);
    for (std::size_t j = 0; j < tracks.size(); ++j) {
      for (std::size_t i = 0; i < tracks[j].size(); i += 4) p.Circle(tracks[j][i], s.dynamic_obstacles[j].radius, kNone, {0.68, 0.08, 0.34, 0.25});
      p.Line(tracks[j], {0.68, 0.08, 0.34, 0.6}, 1.0, 3.0);
    }
  }
  for (std::size_t j = 0; j < f.dynamic_obstacles.size(); ++j) {
    const double r = s.dynamic_obstacles[j].radius;
    p.Circle(f.dynamic_obstacles[j], r + s.planner.d_safe_dyn, kNone, {0.68, 0.08, 0.34, 0.5});
    p.Circle(f.dynamic_obstacles[j], r, {0.68, 0.08, 0.34, 0.85}, {0.53, 0.05, 0.31});
  }
  p.Fill(f.object, {0.79, 0.64, 0.15, 0.9}, {0.48, 0.37, 0.0});
  for (std::size_t i = 0; i < f.robots.size(); ++i) {
    const RobotFrame& r = f.robots[i];
    Rgba c = kRobotColors[i % std::size(kRobotColors)];
    c.a = 0.8;
    p.Fill(r.base, c, {0.07, 0.07, 0.07});
    Vec2 centre = Vec2::Zero();
    for (const Vec2& v : r.base) centre += v / static_cast<double>(r.base.size());
    p.Line({centre, r.heading_tip}, {1, 1, 1}, 2.0);
    p.Line(r.arm, {0.83, 0.18, 0.18}, 3.0);
    p.Circle(r.grasp, 0.0, {0, 0, 0}, kNone);
  }
}

}  // namespace

void WriteSnapshotPng(const std::string& path, const scenario::Scenario& s, const global::GlobalPlan& plan,
                      const sim::RunResult& run, double t, const SnapshotOptions& options) {
  const Vec2 size = s.workspace.max_corner() - s.workspace.min_corner();
  const double pad = 14.0;
  const double scale = (options.width_px - 2 * pad) / size.x();
  const int height = static_cast<int>(std::lround(size.y() * scale + 2 * pad));
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface(
      cairo_image_surface_create(CAIRO_FORMAT_ARGB32, options.width_px, height), cairo_surface_destroy);
  std::unique_ptr<cairo_t, decltype(&cairo_destroy)> cr(cairo_create(surface.get()), cairo_destroy);
  cairo_set_source_rgb(cr.get(), 1, 1, 1);
  cairo_paint(cr.get());
  Painter p(cr.get(), s.workspace, scale, pad, height);
  DrawPlan(p, s, plan);
  const std::size_t k = RowAt(run.rows, t);
  DrawFrame(p, s, run, k);
  p.Text(pad + 8, pad + 20, fmt::format("{}   t = {:.2f} s", s.name, run.rows[k].t), 15.0);
  cairo_surface_flush(surface.get());
  if (cairo_surface_write_to_png(surface.get(), path.c_str()) != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error("cannot write " + path);
}

}  // namespace coopmmr::io
