#pragma once
// A scenario from an occupancy map (`coopmmr import-map`): the map's
// blocked cells become static obstacles, its extent the workspace, and
// everything else comes from a template scenario.

#include <string>

#include "coopmmr/geometry/cell_cover.hpp"
#include "coopmmr/scenario/occupancy_map.hpp"
#include "coopmmr/scenario/scenario.hpp"

namespace coopmmr::scenario {

struct ImportMapOptions {
  Vec2 start = Vec2::Zero();  ///< the object's start x, y (z and yaw from the template). Required.
  Vec2 goal = Vec2::Zero();   ///< the object's goal x, y. Required.
  bool unknown_is_free = false;  ///< Default false: unknown cells are obstacles, as a cautious robot treats them.
  double tolerance = -1.0;       ///< m, how far a boundary may move out to save vertices; < 0: one cell. Default -1.
  /// Where the scenario will be written: the loaded scenario's `source`,
  /// and what `map.yaml` (the map for the report's cell underlay) is
  /// written relative to. Default empty: not written; `map.yaml` absolute.
  std::string output_path;
};

struct ImportStats {
  int cols = 0, rows = 0;
  long free_cells = 0, occupied_cells = 0, unknown_cells = 0;
  long blocked_cells = 0;   ///< occupied, scale-mode partial, and unknown unless unknown_is_free
  int polygons = 0;
  int vertices = 0;
  /// Free area inside the obstacles over the whole free area (exact, from
  /// the union of the polygons): what the cover costs the planner.
  double free_area_lost = 0.0;
  /// Free cells whose centre lies strictly inside an obstacle: what a
  /// cell-by-cell comparison would call lost.
  long free_cells_lost = 0;
  geometry::CellCoverStats cover;
  double seconds = 0.0;     ///< wall time of the cover and the checks
};

struct ImportedMap {
  std::string yaml;  ///< the scenario file's text
  Scenario scenario; ///< the same text, loaded by the ordinary loader
  ImportStats stats;
};

/// @param template_yaml a scenario of the contract; every field but the
///   workspace, the static obstacles and the object's start and goal x, y is
///   kept (dynamic obstacles too, in the template's coordinates).
/// @throws ScenarioError for an invalid template (naming it), for a start
///   or goal outside the map or in a blocked cell (field `start` / `goal`,
///   file the map's YAML), or when the object placed there overlaps the
///   imported obstacles.
ImportedMap ImportMap(const OccupancyMap& map, const std::string& template_yaml, const std::string& template_source,
                      const ImportMapOptions& options);

}  // namespace coopmmr::scenario
