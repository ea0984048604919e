#include "coopmmr/io/map_underlay.hpp"

#include <boost/archive/iterators/base64_from_binary.hpp>
#include <boost/archive/iterators/transform_width.hpp>
#include <opencv2/imgcodecs.hpp>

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
  cv::Mat picture(m.rows, m.cols, CV_8UC4, cv::Scalar(0, 0, 0, 0));
  for (int row = 0; row < m.rows; ++row) {
    for (int col = 0; col < m.cols; ++col) {
      auto& px = picture.at<cv::Vec4b>(m.rows - 1 - row, col);  // image rows run north to south
      if (m.IsUnknown(col, row)) px = s.map_unknown_free ? cv::Vec4b(160, 160, 160, 40) : cv::Vec4b(120, 120, 120, 90);
      else if (!m.IsFree(col, row)) px = cv::Vec4b(20, 20, 20, 170);
    }
  }
  std::vector<unsigned char> png;
  if (!cv::imencode(".png", picture, png)) return std::nullopt;
  return MapUnderlay{Base64(png), m.Extent()};
}

}  // namespace coopmmr::io
