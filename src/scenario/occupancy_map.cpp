#include "coopmmr/scenario/occupancy_map.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fmt/format.h>

#include "coopmmr/scenario/load.hpp"
#include "raster_image.hpp"

namespace coopmmr::scenario {

const char* ToString(MapMode mode) {
  switch (mode) {
    case MapMode::kTrinary: return "trinary";
    case MapMode::kScale: return "scale";
    case MapMode::kRaw: return "raw";
  }
  return "?";
}

geometry::Box OccupancyMap::Extent() const {
  return {origin, origin + resolution * geometry::Vec2(cols, rows)};
}

geometry::CellGrid OccupancyMap::Blocked(bool unknown_is_free) const {
  geometry::CellGrid g{cols, rows, resolution, origin, std::vector<std::uint8_t>(occupancy.size())};
  for (std::size_t i = 0; i < occupancy.size(); ++i)
    g.blocked[i] = occupancy[i] > 0 || (occupancy[i] < 0 && !unknown_is_free);
  return g;
}

namespace {

int LineOf(const YAML::Node& n) { return n.IsDefined() ? n.Mark().line + 1 : 0; }

class MapYaml {
 public:
  MapYaml(std::string file, YAML::Node root) : file_(std::move(file)), root_(std::move(root)) {}

  [[noreturn]] void Fail(const std::string& field, const std::string& message) const {
    throw ScenarioError(file_, field, LineOf(root_[field]), message);
  }
  YAML::Node Require(const std::string& field) const {
    const YAML::Node n = root_[field];
    if (!n.IsDefined() || n.IsNull()) throw ScenarioError(file_, field, LineOf(root_), "missing (map_server needs it)");
    return n;
  }
  double Number(const YAML::Node& n, const std::string& field) const {
    double v = 0.0;
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v))
      throw ScenarioError(file_, field, LineOf(n), "must be a finite number");
    return v;
  }
  double Number(const std::string& field) const { return Number(Require(field), field); }
  bool Flag(const std::string& field) const {
    const YAML::Node n = Require(field);
    bool b = false;
    int i = 0;
    if (n.IsScalar() && YAML::convert<int>::decode(n, i) && (i == 0 || i == 1)) return i == 1;
    if (n.IsScalar() && YAML::convert<bool>::decode(n, b)) return b;
    Fail(field, "must be 0 or 1");
  }
  std::string Text(const std::string& field) const {
    const YAML::Node n = Require(field);
    if (!n.IsScalar()) Fail(field, "must be text");
    return n.Scalar();
  }
  const YAML::Node& root() const { return root_; }

 private:
  std::string file_;
  YAML::Node root_;
};

void ReadFields(const MapYaml& y, OccupancyMap& m) {
  m.resolution = y.Number("resolution");
  if (!(m.resolution > 0.0)) y.Fail("resolution", "must be > 0 (metres per cell)");
  const YAML::Node origin = y.Require("origin");
  if (!origin.IsSequence() || origin.size() != 3) y.Fail("origin", "must be [x, y, yaw]");
  m.origin = {y.Number(origin[0], "origin[0]"), y.Number(origin[1], "origin[1]")};
  if (y.Number(origin[2], "origin[2]") != 0.0)
    y.Fail("origin", "yaw must be 0: a rotated map would need rotated obstacles and workspace");
  m.negate = y.Flag("negate");
  m.occupied_thresh = y.Number("occupied_thresh");
  m.free_thresh = y.Number("free_thresh");
  if (!(m.occupied_thresh >= 0.0 && m.occupied_thresh <= 1.0)) y.Fail("occupied_thresh", "must be in [0, 1]");
  if (!(m.free_thresh >= 0.0 && m.free_thresh <= 1.0)) y.Fail("free_thresh", "must be in [0, 1]");
  if (!(m.free_thresh < m.occupied_thresh)) y.Fail("free_thresh", "must be below occupied_thresh");
  if (const YAML::Node mode = y.root()["mode"]; mode.IsDefined() && !mode.IsNull()) {
    const std::string s = mode.IsScalar() ? mode.Scalar() : "";
    if (s == "trinary") m.mode = MapMode::kTrinary;
    else if (s == "scale") m.mode = MapMode::kScale;
    else if (s == "raw") m.mode = MapMode::kRaw;
    else y.Fail("mode", fmt::format("unknown mode '{}' (expected trinary, scale or raw)", s));
  }
}

// map_server's rule for one pixel (see the header).
std::int8_t Occupancy(const OccupancyMap& m, double shade, bool opaque) {
  if (m.mode == MapMode::kRaw) {
    const double value = std::round(shade * 255.0);
    return value >= 0.0 && value <= 100.0 ? static_cast<std::int8_t>(value) : -1;
  }
  const double occ = m.negate ? shade : 1.0 - shade;
  if (m.mode == MapMode::kScale && !opaque) return -1;
  if (occ > m.occupied_thresh) return 100;
  if (occ < m.free_thresh) return 0;
  if (m.mode == MapMode::kTrinary) return -1;
  return static_cast<std::int8_t>(std::lround((occ - m.free_thresh) / (m.occupied_thresh - m.free_thresh) * 100.0));
}

void ReadImage(const MapYaml& y, OccupancyMap& m) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(m.image_path, ec))
    y.Fail("image", fmt::format("cannot open the image '{}' (missing or not a file)", m.image_path));
  RasterImage image;
  try {
    image = ReadRasterImage(m.image_path);
  } catch (const std::exception& e) {
    y.Fail("image", fmt::format("cannot read the image '{}': {}", m.image_path, e.what()));
  }
  const int colours = image.HasAlpha() ? image.channels - 1 : image.channels;
  const double full = image.maxval;
  m.cols = image.cols;
  m.rows = image.rows;
  m.occupancy.assign(static_cast<std::size_t>(m.cols) * m.rows, 0);
  for (int r = 0; r < image.rows; ++r) {
    for (int c = 0; c < image.cols; ++c) {
      double sum = 0.0;
      for (int k = 0; k < colours; ++k) sum += image.At(r, c, k);
      const bool opaque = !image.HasAlpha() || image.At(r, c, colours) == image.maxval;
      const int row_from_bottom = image.rows - 1 - r;
      m.occupancy[static_cast<std::size_t>(row_from_bottom) * m.cols + c] = Occupancy(m, sum / colours / full, opaque);
    }
  }
}

}  // namespace

OccupancyMap LoadOccupancyMap(const std::string& yaml_path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(yaml_path, ec))
    throw ScenarioError(yaml_path, "", 0, "cannot open the map YAML (missing or not a file)");
  YAML::Node root;
  try {
    root = YAML::LoadFile(yaml_path);
  } catch (const YAML::ParserException& e) {
    throw ScenarioError(yaml_path, "", e.mark.line + 1, "malformed YAML: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(yaml_path, "", 0, std::string("cannot read the map YAML: ") + e.what());
  }
  if (!root.IsMap()) throw ScenarioError(yaml_path, "", LineOf(root), "the map YAML must be a mapping of keys");
  const MapYaml y(yaml_path, root);
  OccupancyMap m;
  m.yaml_path = yaml_path;
  const std::filesystem::path image = y.Text("image");
  m.image_path = (image.is_absolute() ? image : std::filesystem::path(yaml_path).parent_path() / image).string();
  ReadFields(y, m);
  ReadImage(y, m);
  return m;
}

}  // namespace coopmmr::scenario
