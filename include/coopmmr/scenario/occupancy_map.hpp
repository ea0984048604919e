#pragma once
// ROS map_server occupancy maps (an image plus a YAML file), read the way
// navigation2's map_server reads them.

#include <cstdint>
#include <string>
#include <vector>

#include "coopmmr/geometry/cell_cover.hpp"
#include "coopmmr/geometry/types.hpp"

namespace coopmmr::scenario {

/// map_server's `mode`: how a pixel's shade becomes an occupancy.
enum class MapMode { kTrinary, kScale, kRaw };
const char* ToString(MapMode mode);

/// An occupancy grid as nav_msgs/OccupancyGrid holds it: per cell -1
/// (unknown), 0 (free) or 1..100 (occupied, as a probability in percent).
///
/// With the pixel's shade s in [0, 1] (the mean of its colour channels) and
/// occ = negate ? s : 1 - s:
///   - trinary: 100 if occ > occupied_thresh, 0 if occ < free_thresh, else -1;
///   - scale: -1 if the pixel is not opaque; otherwise as trinary, except that
///     shades between the thresholds become 1..99, linearly;
///   - raw: round(255 s) when it is in 0..100, else -1.
struct OccupancyMap {
  std::string yaml_path;   ///< as given
  std::string image_path;  ///< `image`, resolved against the YAML file's folder
  double resolution = 0.0; ///< m per cell
  geometry::Vec2 origin = geometry::Vec2::Zero();  ///< the lower-left cell's lower-left corner
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  MapMode mode = MapMode::kTrinary;
  int cols = 0;
  int rows = 0;
  /// cols * rows values, row-major from row 0 at the bottom (the image's last row).
  std::vector<std::int8_t> occupancy;

  std::int8_t At(int col, int row) const { return occupancy[static_cast<std::size_t>(row) * cols + col]; }
  /// Free means exactly 0; scale mode's 1..99 count as blocked.
  bool IsFree(int col, int row) const { return At(col, row) == 0; }
  bool IsUnknown(int col, int row) const { return At(col, row) < 0; }
  geometry::Box Extent() const;
  /// Blocked = not free; unknown cells too unless unknown_is_free.
  geometry::CellGrid Blocked(bool unknown_is_free) const;
};

/// Reads the YAML (`image`, `resolution`, `origin`, `negate`,
/// `occupied_thresh`, `free_thresh` required; `mode` optional, trinary by
/// default) and the image (PGM, PNG or anything OpenCV's imread reads;
/// 8 or 16 bits, grey or colour, with or without alpha).
/// @throws ScenarioError naming the file and the field: a missing or
///   unreadable file, a missing or malformed field, origin yaw not 0,
///   resolution <= 0, thresholds outside [0, 1] or free_thresh >= occupied_thresh.
OccupancyMap LoadOccupancyMap(const std::string& yaml_path);

}  // namespace coopmmr::scenario
