#pragma once
// The occupancy map a scenario was imported from, as a faint picture for
// plan.svg and report.html to draw under the polygons: the user sees how
// closely the obstacles follow the cells.

#include <optional>
#include <string>

#include "coopmmr/scenario/scenario.hpp"

namespace coopmmr::io {

struct MapUnderlay {
  /// A PNG, one pixel per cell, north up: occupied cells near black,
  /// unknown ones grey (both translucent), free ones transparent; base64.
  std::string png_base64;
  geometry::Box extent;  ///< where the picture lies in the world
};

/// nullopt when the scenario names no map (`map.yaml`) or the map cannot be
/// read any more: the picture is a courtesy, never a reason to fail a run.
std::optional<MapUnderlay> LoadMapUnderlay(const scenario::Scenario& scenario);

}  // namespace coopmmr::io
