#pragma once
// The offline stage (paper Section 3.1): dilate, shortest path, convex
// regions, reference.

#include <optional>
#include <string>
#include <vector>

#include "coopmmr/geometry/convexify.hpp"
#include "coopmmr/geometry/dilation.hpp"
#include "coopmmr/geometry/hpolygon.hpp"
#include "coopmmr/geometry/types.hpp"
#include "coopmmr/global/reference.hpp"

namespace coopmmr::global {

using geometry::Vec2;

/// What the offline stage plans for: a disc of radius formation_radius about
/// the object's centre moving from start to goal.
struct GlobalProblem {
  geometry::Box workspace;                       ///< its border is a wall
  std::vector<geometry::VertexList> obstacles;   ///< simple polygons, any orientation
  Vec2 start = Vec2::Zero();
  Vec2 goal = Vec2::Zero();
  double formation_radius = 0.0;  ///< r_f >= 0
  double v_op = 0.15;             ///< m/s, > 0
  double dt = 0.25;               ///< s, > 0
};

struct GlobalPlannerOptions {
  /// Arc vertices per full circle of the dilation. Default 32.
  geometry::DilationOptions dilation;
  /// Tolerances of the convexification. Defaults as documented there.
  geometry::ConvexifyOptions convexify;
  /// On failure, search for the widest formation that would pass and say
  /// where the gap is (costs ~20 extra path searches). Default true.
  bool diagnose_failure = true;
  /// m: the path keeps at least this far from every obstacle and wall, even
  /// when formation_radius is smaller (0 plans for a point). Default 1e-4.
  /// Below about a micrometre Boost.Geometry's overlays of near-degenerate
  /// maps (vertices 1e-12 m apart, cracks 1e-14 m wide between obstacles;
  /// found by the geometry fuzzer) give wrong free space; no robot resolves
  /// a tenth of a millimetre. GlobalPlan::dilation_radius is the radius used.
  /// Must be > 0.
  double min_clearance = 1e-4;
  /// Threads the stage may use. Default 2; must be >= 1. With 1 everything
  /// runs on the caller's thread. With 2 or more a second thread builds the
  /// free space among the undilated obstacles beside the path search, and
  /// the start's and goal's regions (then views ahead) beside the segments'
  /// regions; more are not used. Maps of fewer than 500 obstacle vertices
  /// use one (a thread costs about as much to start as it saves there).
  /// The plan is the same for every value.
  int threads = 2;

  /// True when every option is usable; otherwise false with `error` set.
  bool IsValid(std::string* error) const;
};

enum class GlobalPlanStatus {
  kSolved,
  kInvalidProblem,  ///< the problem itself is malformed (see reason)
  kStartBlocked,    ///< the formation disc does not fit at the start
  kGoalBlocked,     ///< ... at the goal
  kNoPath,          ///< start and goal are not connected for this radius
  kRegionFailure,   ///< a path exists but no convex region could be built around a segment
  kGeometryFailure, ///< the path failed the planner's own clearance check against the raw obstacles
                    ///< (a polygon operation went wrong); no plan is given rather than an unsafe one
};

const char* ToString(GlobalPlanStatus status);

struct ConvexRegion {
  int segment = 0;  ///< path segment it was built around
  geometry::HPolygon polygon;
  geometry::Ellipse base_ellipse;
  int cuts = 0;     ///< tangent cuts made
  /// The previous segment's region, which already holds this whole segment
  /// (short segments around a dilated corner): not built again.
  bool reused = false;
};

struct GlobalPlanTiming {
  double path = 0.0;       ///< s: dilation, free space, visibility graph, search
  double regions = 0.0;    ///< s: visibility polygons, unions, convexification
  double reference = 0.0;  ///< s
  double total() const { return path + regions + reference; }
};

struct GlobalPlan {
  GlobalPlanStatus status = GlobalPlanStatus::kInvalidProblem;
  std::string reason;  ///< empty when solved
  double dilation_radius = 0.0;
  std::vector<Vec2> path;
  double path_length = 0.0;
  std::vector<ConvexRegion> regions;
  /// Convex regions centred on the start and on the goal (segment -1), for
  /// the NMPC's first and last steps; empty when none could be built.
  std::optional<ConvexRegion> start_region, goal_region;
  Reference reference;
  geometry::MultiPolygon dilated_obstacles;  ///< for pictures and checks
  int graph_nodes = 0, graph_edges = 0;
  GlobalPlanTiming timing;

  bool ok() const { return status == GlobalPlanStatus::kSolved; }
  /// One line: status, path length, regions, time.
  std::string BriefReport() const;
  /// Several lines: every stage, every region.
  std::string FullReport() const;
};

/// Runs the offline stage. Never throws for a well-formed problem; a problem
/// without a solution comes back with its status and a reason naming where
/// it fails (for kNoPath: the widest formation that would pass and the gap).
GlobalPlan PlanGlobal(const GlobalProblem& problem, const GlobalPlannerOptions& options = {});

}  // namespace coopmmr::global
