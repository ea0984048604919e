#include "coopmmr/io/map_underlay.hpp"

#include <boost/archive/iterators/base64_from_binary.hpp>
#include <boost/archive/iterators/transform_width.hpp>
#include <png.h>

#include "coopmmr/scenario/occupancy_map.hpp"

namespace coopmmr::io {

namespace {

std::string Base64(const std::vector<unsigned char>& bytes) {
  namespace it = boost::archive::iterators;
  using Encoder = it::base64_from_binary<it::transform_width<std::vector<unsigned char>::const_iterator, 6, 8>>;
  std::string out(Encoder(bytes.begin()), Encoder(bytes.end()));
  out.append((3 - bytes.size() % 3) % 3, '=');
  return out;
}

}  // namespace

std::optional<MapUnderlay> LoadMapUnderlay(const scenario::Scenario& s) {
  if (s.map_yaml.empty()) return std::nullopt;
  scenario::OccupancyMap m;
  try {
    m = scenario::LoadOccupancyMap(s.map_yaml);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  std::vector<unsigned char> rgba(static_cast<std::size_t>(m.rows) * m.cols * 4, 0);
  for (int row = 0; row < m.rows; ++row) {
    for (int col = 0; col < m.cols; ++col) {
      // Image rows run north to south.
      unsigned char* px = &rgba[(static_cast<std::size_t>(m.rows - 1 - row) * m.cols + col) * 4];
      const auto paint = [px](unsigned char grey, unsigned char alpha) {
        px[0] = px[1] = px[2] = grey;
        px[3] = alpha;
      };
      if (m.IsUnknown(col, row)) s.map_unknown_free ? paint(160, 40) : paint(120, 90);
      else if (!m.IsFree(col, row)) paint(20, 170);
    }
  }
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(m.cols);
  image.height = static_cast<png_uint_32>(m.rows);
  image.format = PNG_FORMAT_RGBA;
  png_alloc_size_t size = 0;
  if (!png_image_write_to_memory(&image, nullptr, &size, 0, rgba.data(), 0, nullptr)) return std::nullopt;
  std::vector<unsigned char> png(size);
  if (!png_image_write_to_memory(&image, png.data(), &size, 0, rgba.data(), 0, nullptr)) return std::nullopt;
  png.resize(size);
  return MapUnderlay{Base64(png), m.Extent()};
}

}  // namespace coopmmr::io
