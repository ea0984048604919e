#pragma once
// Simple polygons that cover the blocked cells of a grid: how an occupancy
// map becomes static obstacles. Nothing here knows image files or robots.

#include <cstdint>
#include <vector>

#include "coopmmr/geometry/types.hpp"

namespace coopmmr::geometry {

/// A rectangle of square cells, each blocked or free. Row 0 is at the
/// bottom: cell (col, row) is the square
///   [x0 + col h, x0 + (col + 1) h] x [y0 + row h, y0 + (row + 1) h],
/// with (x0, y0) = origin and h = resolution.
struct CellGrid {
  int cols = 0;
  int rows = 0;
  double resolution = 1.0;
  Vec2 origin = Vec2::Zero();
  /// cols * rows flags, row-major from row 0; non-zero means blocked.
  std::vector<std::uint8_t> blocked;

  bool Blocked(int col, int row) const { return blocked[static_cast<std::size_t>(row) * cols + col] != 0; }
  Box Cell(int col, int row) const;
  Box Extent() const;
  long CountBlocked() const;
};

/// What CoverBlockedCells made, for reports and tests.
struct CellCoverStats {
  int components = 0;        ///< 8-connected groups of blocked cells
  int exact_fallbacks = 0;   ///< groups whose traced boundary touched itself, rebuilt from cell rows
  int kept_unsimplified = 0; ///< rings whose simplification failed its check, kept exact
  int hole_cuts = 0;         ///< vertical cuts that opened holes into simple pieces
};

/// Simple polygons (no holes; they may overlap or touch) whose union U
///   - contains every blocked cell (never a blocked point outside U), and
///   - lies within max(tolerance, h / sqrt 2) of the blocked cells: a free
///     cell whose four corners all touch blocked cells closes (gaps one cell
///     wide, diagonal pinches), and a boundary moves out by at most `tolerance`.
///
/// Boundaries are traced exactly on the cell corners (OpenCV findContours on
/// the corner lattice), then simplified by a one-sided Douglas-Peucker that
/// only moves them onto free cells (approxPolyDP moves them both ways), each
/// result checked to hold its exact ring (Boost covered_by) or else kept
/// exact. A polygon with holes is cut along vertical lines through its holes
/// into simple pieces. Vertices are rounded to six decimals, after a push of
/// 1e-6 m that keeps the rounding conservative.
///
/// @pre grid.blocked.size() == cols * rows, resolution > 0, tolerance >= 0.
/// @throws std::invalid_argument when a precondition does not hold.
std::vector<VertexList> CoverBlockedCells(const CellGrid& grid, double tolerance, CellCoverStats* stats = nullptr);

}  // namespace coopmmr::geometry
