#pragma once
// Reading the image of a map_server map: PNG through libpng's simplified
// API, PGM and PPM (binary P5 / P6, text P2) by their few header lines.
// Not OpenCV's imread: its imgcodecs library links GDAL and ~140 shared
// libraries, which cost every run of the program ~80 ms of start-up.

#include <cstdint>
#include <string>
#include <vector>

namespace coopmmr::scenario {

/// Pixels row by row from the top, channels interleaved (grey, grey+alpha,
/// RGB or RGBA), each sample in [0, maxval].
struct RasterImage {
  int cols = 0, rows = 0, channels = 0;
  int maxval = 255;
  std::vector<std::uint16_t> samples;
  bool HasAlpha() const { return channels == 2 || channels == 4; }
  std::uint16_t At(int row, int col, int channel) const {
    return samples[(static_cast<std::size_t>(row) * cols + col) * channels + channel];
  }
};

/// @throws std::runtime_error saying what is wrong (missing file, unknown
///   format, truncated data).
RasterImage ReadRasterImage(const std::string& path);

}  // namespace coopmmr::scenario
