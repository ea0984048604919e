#include "coopmmr/global/planner.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <future>
#include <memory>
#include <mutex>
#include <cmath>
#include <fmt/format.h>
#include <optional>
#include <stdexcept>

#include "coopmmr/geometry/box_tree.hpp"
#include "coopmmr/geometry/polygon.hpp"
#include "coopmmr/geometry/polygon_union.hpp"
#include "coopmmr/geometry/visibility_graph.hpp"
#include "coopmmr/geometry/visibility_polygon.hpp"

namespace coopmmr::global {

namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;
using geometry::MultiPolygon;
using geometry::Polygon;

const char* ToString(GlobalPlanStatus status) {
  switch (status) {
    case GlobalPlanStatus::kSolved: return "solved";
    case GlobalPlanStatus::kInvalidProblem: return "invalid_problem";
    case GlobalPlanStatus::kStartBlocked: return "start_blocked";
    case GlobalPlanStatus::kGoalBlocked: return "goal_blocked";
    case GlobalPlanStatus::kNoPath: return "no_path";
    case GlobalPlanStatus::kRegionFailure: return "region_failure";
    case GlobalPlanStatus::kGeometryFailure: return "geometry_failure";
  }
  return "unknown";
}

bool GlobalPlannerOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(min_clearance > 0 && std::isfinite(min_clearance))) return fail("min_clearance must be > 0 and finite");
  if (dilation.points_per_circle < 8) return fail("dilation.points_per_circle must be >= 8");
  if (!(convexify.epsilon > 0 && convexify.epsilon < 1)) return fail("convexify.epsilon must be in (0, 1)");
  if (!(convexify.on_segment_tolerance >= 0)) return fail("convexify.on_segment_tolerance must be >= 0");
  if (!(convexify.straight_tolerance >= 0)) return fail("convexify.straight_tolerance must be >= 0");
  if (threads < 1) return fail("threads must be >= 1");
  return true;
}

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kOverlapTolerance = 1e-9;  // m^2: touching along an edge is 0
double Seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

std::vector<Polygon> ToPolygons(const std::vector<geometry::VertexList>& obstacles) {
  std::vector<Polygon> out;
  for (const auto& o : obstacles) out.push_back(geometry::ToPolygon(o));
  return out;
}

struct PathSearch {
  MultiPolygon dilated, free;
  geometry::ShortestPathResult result;
};

PathSearch SearchPath(const GlobalProblem& p, const std::vector<Polygon>& obstacles, double radius,
                      const GlobalPlannerOptions& o) {
  PathSearch s;
  s.dilated = geometry::DilateObstacles(obstacles, radius, o.dilation);
  s.free = geometry::FreeSpace(p.workspace, s.dilated, radius);
  s.result = geometry::ShortestPath(s.free, p.start, p.goal);
  return s;
}

// The path's own guarantee, checked against the obstacles as given rather
// than their dilation: the dilation and free space come out of polygon
// overlays, which can fail on near-degenerate input, and an unsafe path
// must never leave the planner. Returns why not, or "".
// An obstacle whose box lies r_f or more from the segment's box is passed
// over: the boxes' distance bounds the segment's from below.
std::string PathClearanceFault(const std::vector<Vec2>& path, const std::vector<Polygon>& obstacles, double radius) {
  constexpr double kTolerance = 1e-9;  // m
  std::vector<geometry::Box> boxes;
  for (const Polygon& o : obstacles) boxes.push_back(bg::return_envelope<geometry::Box>(o));
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const geometry::Segment segment(path[i], path[i + 1]);
    const geometry::Box reach(path[i].cwiseMin(path[i + 1]), path[i].cwiseMax(path[i + 1]));
    for (std::size_t k = 0; k < obstacles.size(); ++k) {
      if (bg::distance(boxes[k], reach) >= radius) continue;
      const double d = bg::distance(segment, obstacles[k]);
      if (d < radius - kTolerance)
        return fmt::format("internal geometry failure: path segment {} passes {:.3g} m from obstacle {}, below r_f = "
                           "{:.3g} m (the obstacle dilation lost part of it); no plan is given",
                           i, d, k, radius);
    }
  }
  return "";
}

// Distance from x to the nearest obstacle or wall.
double Clearance(const Vec2& x, const MultiPolygon& obstacles, const geometry::Box& ws) {
  double c = std::min({x.x() - ws.min_corner().x(), ws.max_corner().x() - x.x(), x.y() - ws.min_corner().y(),
                       ws.max_corner().y() - x.y()});
  if (!obstacles.empty()) c = std::min(c, bg::distance(x, obstacles));
  return c;
}

// Width of the gap at x: the distances to the two nearest distinct obstacles
// (overlapping ones count as one; each wall counts alone) added up.
double GapWidth(const Vec2& x, const MultiPolygon& obstacles, const geometry::Box& ws) {
  std::vector<double> d{x.x() - ws.min_corner().x(), ws.max_corner().x() - x.x(), x.y() - ws.min_corner().y(),
                        ws.max_corner().y() - x.y()};
  for (const Polygon& o : obstacles) d.push_back(bg::distance(x, o));
  std::partial_sort(d.begin(), d.begin() + 2, d.end());
  return d[0] + d[1];
}

// Widest formation that still connects start and goal, and the gap on its
// route that stops a wider one: where two obstacles pinch it most.
std::string DiagnoseNoPath(const GlobalProblem& p, const std::vector<Polygon>& obstacles,
                           const GlobalPlannerOptions& o) {
  if (SearchPath(p, obstacles, 0.0, o).result.status != geometry::PathStatus::kFound)
    return "the goal is walled off: no path exists even for a point";
  double lo = 0.0, hi = p.formation_radius;
  for (int it = 0; it < 18; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (SearchPath(p, obstacles, mid, o).result.status == geometry::PathStatus::kFound) lo = mid;
    else hi = mid;
  }
  const PathSearch widest = SearchPath(p, obstacles, lo, o);
  const MultiPolygon united = geometry::UniteObstacles(obstacles);
  Vec2 where = p.start;
  double narrowest = std::numeric_limits<double>::infinity();
  const auto& path = widest.result.path;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    for (int k = 0; k <= 400; ++k) {
      const Vec2 x = path[i] + (k / 400.0) * (path[i + 1] - path[i]);
      const double w = GapWidth(x, united, p.workspace);
      if (w < narrowest) {
        narrowest = w;
        where = x;
      }
    }
  }
  return fmt::format(
      "no path for formation radius r_f = {:.3f} m: the widest route from start to goal squeezes through a gap of "
      "about {:.3f} m near ({:.2f}, {:.2f}); the formation needs 2 r_f = {:.3f} m (it would pass with r_f <= {:.3f} m)",
      p.formation_radius, narrowest, where.x(), where.y(), 2 * p.formation_radius, lo);
}

std::string BlockedReason(const char* which, const Vec2& x, const GlobalProblem& p,
                          const std::vector<Polygon>& obstacles) {
  const double c = Clearance(x, geometry::UniteObstacles(obstacles), p.workspace);
  return fmt::format("the formation's circle (r_f = {:.3f} m) about the {} ({:.2f}, {:.2f}) hits an obstacle or the "
                     "border: clearance there is only {:.3f} m",
                     p.formation_radius, which, x.x(), x.y(), c);
}

// Up to this many vertex pairs the views' own union (O(n m) edge tests)
// is used; above it Boost's overlay, whose sweep scales.
constexpr std::size_t kVertexPairsForOwnViewsUnion = 40000;

// V(w_i) ∪ V(w_i+1), the piece holding the segment. The views share the
// room's collinear edges, on which Boost's overlay is slow (20-50 µs for
// paper_sim's 8-36 vertex views, half the offline stage's regions) and can
// fail; small views go through geometry::UniteSimplePolygons, whose rings
// are simple and apart by construction. Either result must have the area a
// union must have, and Boost's must also be a valid polygon; else the
// larger view alone, which is free and holds the whole segment too, is used.
Polygon UnionAroundSegment(const Polygon& a, const Polygon& b, const Vec2& p0, const Vec2& p1) {
  const double area_a = bg::area(a), area_b = bg::area(b);
  const Polygon& larger = area_a >= area_b ? a : b;
  const double slack = 1e-9 * (1.0 + area_a + area_b);
  auto has_union_area = [&](const Polygon& u) {
    const double area = bg::area(u);
    return area >= std::max(area_a, area_b) - slack && area <= area_a + area_b + slack;
  };
  const Vec2 mid = 0.5 * (p0 + p1);
  if (bg::num_points(a) * bg::num_points(b) <= kVertexPairsForOwnViewsUnion)
    if (std::optional<Polygon> own = geometry::UniteSimplePolygons(a, b))
      return bg::covered_by(mid, *own) && has_union_area(*own) ? *own : larger;
  MultiPolygon both;
  bg::union_(a, b, both);
  const Polygon* around = nullptr;
  for (const Polygon& piece : both)
    if (bg::covered_by(mid, piece)) around = &piece;
  if (around == nullptr || !bg::is_valid(*around) || !has_union_area(*around)) return larger;
  return *around;
}

// The convexified union of the two views; should that fail on a degenerate
// overlay, each view alone, and for r_f > 0 the rectangle reaching 0.7 r_f
// ahead of, behind and beside the segment (its corners 0.99 r_f from the
// ends, inside the free capsule of radius r_f). Each candidate is convex
// after convexification and holds the segment.
// A convex region is used only once it is seen to be free: inside the
// workspace, and zero-area overlap with every obstacle, computed exactly by
// clipping each against it. This catches an overlay that silently lost a
// hole (an obstacle touching the segment at a vertex becomes a hole pinned to
// the boundary of the union).
// The obstacles' boxes in an R-tree: a region's freeness check clips only
// the obstacles whose boxes meet the region's box (the others cannot overlap
// it), not all of them, which on a map of 1786 obstacles was most of the
// regions' time.
class ObstacleIndex {
 public:
  explicit ObstacleIndex(const std::vector<geometry::VertexList>& obstacles)
      : obstacles_(obstacles), index_(geometry::PolygonBoxTree(obstacles)) {}
  template <typename F>
  bool AnyNear(const geometry::Box& box, F&& overlaps) const {
    for (auto it = index_.qbegin(bgi::intersects(box)); it != index_.qend(); ++it)
      if (overlaps(obstacles_[it->second])) return true;
    return false;
  }

 private:
  const std::vector<geometry::VertexList>& obstacles_;
  geometry::BoxTree index_;
};

bool IsFree(const geometry::HPolygon& region, const geometry::Box& workspace, const ObstacleIndex& obstacles) {
  const Vec2 tolerance(1e-9, 1e-9);  // m
  const geometry::Box room(workspace.min_corner() - tolerance, workspace.max_corner() + tolerance);
  for (const Vec2& v : region.vertices())
    if (!bg::covered_by(v, room)) return false;
  Vec2 lo = region.vertices().front(), hi = lo;
  for (const Vec2& v : region.vertices()) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  return !obstacles.AnyNear(geometry::Box(lo - tolerance, hi + tolerance), [&](const geometry::VertexList& o) {
    return region.OverlapArea(o) > kOverlapTolerance;
  });
}

std::optional<geometry::ConvexifyResult> ConvexRegionAround(const Polygon& a, const Polygon& b, const Vec2& p0,
                                                            const Vec2& p1, const GlobalProblem& p,
                                                            const ObstacleIndex& obstacles,
                                                            const geometry::ConvexifyOptions& options) {
  const double r_f = p.formation_radius;
  // About a point (start, goal) both views are the one view: no overlay.
  std::vector<Polygon> candidates;
  if (&a == &b) candidates = {a};
  else candidates = {UnionAroundSegment(a, b, p0, p1), a, b};
  const Vec2 along = (p1 - p0).norm() > 1e-12 ? Vec2((p1 - p0).normalized()) : Vec2::UnitX();
  const Vec2 side = 0.7 * r_f * geometry::Perp(along), ahead = 0.7 * r_f * along;
  if (r_f > 1e-9)
    candidates.push_back(geometry::ToPolygon(
        geometry::VertexList{p0 - ahead - side, p1 + ahead - side, p1 + ahead + side, p0 - ahead + side}));
  for (const Polygon& candidate : candidates) {
    try {
      geometry::ConvexifyResult c = geometry::ConvexifyAroundSegment(candidate, p0, p1, r_f, options);
      if (IsFree(c.region, p.workspace, obstacles)) return c;
    } catch (const std::exception&) {
    }
    // else the next, smaller candidate
  }
  return std::nullopt;
}

// The visibility polygon V(w_k) of each path vertex in the free space
// among the undilated obstacles, built once, by whichever thread asks first.
class PathViews {
 public:
  PathViews(const MultiPolygon& free, const std::vector<Vec2>& path)
      : scene_(free), path_(path), views_(path.size()), once_(std::make_unique<std::once_flag[]>(path.size())) {}
  const Polygon& operator[](std::size_t k) const {
    std::call_once(once_[k], [&] { views_[k] = geometry::VisibilityPolygon(scene_, path_[k]); });
    return views_[k];
  }

 private:
  const geometry::VisibilityScene scene_;
  const std::vector<Vec2>& path_;
  mutable std::vector<Polygon> views_;
  std::unique_ptr<std::once_flag[]> once_;
};

struct RegionInputs {
  const GlobalProblem& problem;
  const std::vector<Vec2>& path;
  const PathViews& views;
  const ObstacleIndex& obstacles;
  const geometry::ConvexifyOptions& convexify;
};

// Room a region leaves the formation about a segment's ends (up to r_f).
double RoomAtEnds(const geometry::HPolygon& region, const Vec2& p0, const Vec2& p1, double r_f) {
  return std::min({r_f, region.Clearance(p0), region.Clearance(p1)});
}

// A region built for an earlier segment serves the next one only while it
// leaves this share of the room it left about its own segment. Holding the
// segment is not enough: a region built about a 0.12 m segment at a
// corridor's mouth reached 3 m down the corridor, narrowing to 0.19 m about
// the path, and served that segment; a 1.44 m wide team then stood at the
// mouth for good, every solve "solved" (campaign seed 500002 on the depot
// map). Convex regions have their least room along a segment at an end.
constexpr double kReusedRoom = 0.9;

// The segments' regions in path order. `done` counts the segments finished,
// for a helper building views ahead. Throws when a segment gets none.
std::vector<ConvexRegion> SegmentRegions(const RegionInputs& in, std::atomic<std::size_t>& done) {
  const std::vector<Vec2>& path = in.path;
  const double r_f = in.problem.formation_radius;
  std::vector<ConvexRegion> regions;
  double built_room = 0.0;  // RoomAtEnds of the last region built, about its own segment
  for (std::size_t i = 0; i + 1 < path.size(); done = ++i) {
    // Around a dilated corner the path is many short segments; the region
    // built for one usually holds the next whole, and then serves it too.
    if (!regions.empty() && RoomAtEnds(regions.back().polygon, path[i], path[i + 1], r_f) >= kReusedRoom * built_room) {
      ConvexRegion reused = regions.back();
      reused.segment = static_cast<int>(i);
      reused.reused = true;
      regions.push_back(reused);
      continue;
    }
    std::optional<geometry::ConvexifyResult> c = ConvexRegionAround(in.views[i], in.views[i + 1], path[i], path[i + 1],
                                                                    in.problem, in.obstacles, in.convexify);
    if (!c) throw std::runtime_error(fmt::format("no convex region could be built around path segment {}", i));
    regions.push_back({static_cast<int>(i), c->region, c->base_ellipse, static_cast<int>(c->cuts.size())});
    built_room = std::max(0.0, RoomAtEnds(c->region, path[i], path[i + 1], r_f));
  }
  return regions;
}

// A region centred on path vertex k itself (the start, the goal): a
// segment's region may be cut close to its end points by a tangent through
// a far corner, leaving no room there for the whole formation (measured on
// concave_clutter: 0.16 m about the goal with r_f = 0.75 m).
std::optional<ConvexRegion> PointRegion(const RegionInputs& in, std::size_t k) {
  const auto c =
      ConvexRegionAround(in.views[k], in.views[k], in.path[k], in.path[k], in.problem, in.obstacles, in.convexify);
  if (!c) return std::nullopt;
  return ConvexRegion{-1, c->region, c->base_ellipse, static_cast<int>(c->cuts.size())};
}

// Runs `task` on a second thread when `threads` > 1, else on the caller's
// when its result is asked for.
template <typename F>
auto Beside(int threads, F&& task) {
  return std::async(threads > 1 ? std::launch::async : std::launch::deferred, std::forward<F>(task));
}

// Below this many obstacle vertices a second thread is not worth starting:
// in a fresh process its start and its own malloc arena cost about 0.1 ms,
// as much as it saved on paper_sim (1.35 ms median of cold runs either way;
// on depot's 2152 vertices it saves a fifth).
constexpr std::size_t kVerticesForTwoThreads = 500;

int ThreadsFor(const GlobalProblem& p, const GlobalPlannerOptions& o) {
  std::size_t vertices = 0;
  for (const auto& obstacle : p.obstacles) vertices += obstacle.size();
  return vertices >= kVerticesForTwoThreads ? o.threads : 1;
}

struct EndRegions {
  std::optional<ConvexRegion> start, goal;
};

// The segments' regions on the caller's thread; the start's and the goal's
// beside them, after which the helper builds views from the path's end
// backwards until it meets the segments' progress.
std::vector<ConvexRegion> BuildRegions(const GlobalProblem& p, const MultiPolygon& free0,
                                       const std::vector<Vec2>& path, const GlobalPlannerOptions& o, int threads,
                                       std::optional<ConvexRegion>* start_region, std::optional<ConvexRegion>* goal_region) {
  const PathViews views(free0, path);
  const ObstacleIndex index(p.obstacles);
  const RegionInputs in{p, path, views, index, o.convexify};
  std::atomic<std::size_t> done{0};
  auto ends = Beside(threads, [&] {
    EndRegions e{PointRegion(in, 0), PointRegion(in, path.size() - 1)};
    if (threads > 1)
      for (std::size_t k = path.size() - 1; k-- > 1 && k > done;) views[k];
    return e;
  });
  std::vector<ConvexRegion> regions;
  try {
    regions = SegmentRegions(in, done);  // at its end `done` stops the helper's views ahead
  } catch (...) {
    done = path.size();  // so it stops now; `ends` waits for it as it goes out of scope
    throw;
  }
  EndRegions e = ends.get();
  *start_region = std::move(e.start);
  *goal_region = std::move(e.goal);
  return regions;
}

// Free space among the obstacles as given: the views' visibility.
MultiPolygon RawFreeSpace(const geometry::Box& workspace, const std::vector<Polygon>& obstacles) {
  return geometry::FreeSpace(workspace, geometry::UniteObstacles(obstacles), 0.0);
}

}  // namespace

GlobalPlan PlanGlobal(const GlobalProblem& given, const GlobalPlannerOptions& o) {
  GlobalPlan plan;
  plan.dilation_radius = given.formation_radius;
  std::string why;
  if (!o.IsValid(&why)) {
    plan.reason = "invalid options: " + why;
    return plan;
  }
  if (!(given.formation_radius >= 0) || !(given.v_op > 0) || !(given.dt > 0)) {
    plan.reason = "formation_radius must be >= 0 and v_op, dt > 0";
    return plan;
  }
  // Planned as if the formation were at least min_clearance wide (see the
  // option): the path then never grazes an obstacle, and the overlays below
  // see no cracks between near-touching obstacles.
  GlobalProblem p = given;
  p.formation_radius = std::max(given.formation_radius, o.min_clearance);
  plan.dilation_radius = p.formation_radius;
  const std::vector<Polygon> obstacles = ToPolygons(p.obstacles);

  const auto t0 = Clock::now();
  const int threads = ThreadsFor(p, o);
  auto raw_free = Beside(threads, [&] { return RawFreeSpace(p.workspace, obstacles); });
  PathSearch search = SearchPath(p, obstacles, p.formation_radius, o);
  const auto t1 = Clock::now();
  plan.timing.path = Seconds(t0, t1);
  plan.dilated_obstacles = std::move(search.dilated);
  plan.graph_nodes = search.result.graph_nodes;
  plan.graph_edges = search.result.graph_edges;
  switch (search.result.status) {
    case geometry::PathStatus::kFound: break;
    case geometry::PathStatus::kStartOutside:
      plan.status = GlobalPlanStatus::kStartBlocked;
      plan.reason = BlockedReason("start", p.start, p, obstacles);
      return plan;
    case geometry::PathStatus::kGoalOutside:
      plan.status = GlobalPlanStatus::kGoalBlocked;
      plan.reason = BlockedReason("goal", p.goal, p, obstacles);
      return plan;
    case geometry::PathStatus::kDisconnected:
      plan.status = GlobalPlanStatus::kNoPath;
      plan.reason = o.diagnose_failure ? DiagnoseNoPath(p, obstacles, o)
                                       : "start and goal are not connected for this formation radius";
      return plan;
  }
  plan.path = search.result.path;
  plan.path_length = search.result.length;
  if (std::string fault = PathClearanceFault(plan.path, obstacles, p.formation_radius); !fault.empty()) {
    plan.status = GlobalPlanStatus::kGeometryFailure;
    plan.reason = std::move(fault);
    return plan;
  }

  try {
    plan.regions = BuildRegions(p, raw_free.get(), plan.path, o, threads, &plan.start_region, &plan.goal_region);
  } catch (const std::exception& e) {
    plan.status = GlobalPlanStatus::kRegionFailure;
    plan.reason = e.what();
    plan.regions.clear();
    plan.timing.regions = Seconds(t1, Clock::now());
    return plan;
  }
  const auto t2 = Clock::now();
  plan.timing.regions = Seconds(t1, t2);

  // One reference sample per dt: a crawl (tiny v_op * dt) over a long path
  // would fill memory. The reference is never longer than the path.
  constexpr double kMaxReferenceSamples = 1e6;
  if (plan.path_length / (p.v_op * p.dt) > kMaxReferenceSamples) {
    plan.status = GlobalPlanStatus::kInvalidProblem;
    plan.reason = fmt::format("the reference would take {:.3g} samples of dt (path {:.1f} m at v_op {} m/s); at most {:.0e}: "
                              "raise planner.v_op or planner.dt",
                              plan.path_length / (p.v_op * p.dt), plan.path_length, p.v_op, kMaxReferenceSamples);
    return plan;
  }
  std::vector<geometry::HPolygon> hpolys;
  for (const ConvexRegion& r : plan.regions) hpolys.push_back(r.polygon);
  plan.reference = BuildReference(plan.path, hpolys, p.v_op, p.dt);
  plan.timing.reference = Seconds(t2, Clock::now());
  plan.status = GlobalPlanStatus::kSolved;
  return plan;
}

std::string GlobalPlan::BriefReport() const {
  if (!ok()) return fmt::format("global plan: {} ({})", ToString(status), reason);
  return fmt::format("global plan: solved, r_f {:.3f} m, path {:.3f} m in {} segments, {} convex regions, "
                     "reference {:.3f} m / {:.1f} s, {:.3f} ms",
                     dilation_radius, path_length, path.size() - 1, regions.size(), reference.length,
                     reference.duration(), 1e3 * timing.total());
}

std::string GlobalPlan::FullReport() const {
  std::string out = BriefReport() + "\n";
  out += fmt::format("  visibility graph: {} nodes, {} edges\n", graph_nodes, graph_edges);
  out += fmt::format("  timing: path {:.3f} ms, regions {:.3f} ms, reference {:.3f} ms\n", 1e3 * timing.path,
                     1e3 * timing.regions, 1e3 * timing.reference);
  for (std::size_t i = 0; i < path.size(); ++i) out += fmt::format("  w{} = ({:.3f}, {:.3f})\n", i, path[i].x(), path[i].y());
  for (const ConvexRegion& r : regions)
    out += fmt::format("  region {}: {} faces, area {:.3f} m^2, {} cuts, ellipse a {:.3f} b {:.3f}\n", r.segment,
                       r.polygon.num_faces(), r.polygon.Area(), r.cuts, r.base_ellipse.a, r.base_ellipse.b);
  return out;
}

}  // namespace coopmmr::global
