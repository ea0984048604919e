#include "coopmmr/scenario/import_map.hpp"

#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include "coopmmr/geometry/box_tree.hpp"
#include "coopmmr/geometry/dilation.hpp"
#include "coopmmr/geometry/polygon.hpp"
#include "coopmmr/scenario/load.hpp"

namespace coopmmr::scenario {

namespace {

namespace bg = boost::geometry;

// Six decimals (a micrometre): CoverBlockedCells leaves that margin.
YAML::Node Number(double v) { return YAML::Node(fmt::format("{}", std::round(v * 1e6) / 1e6)); }

YAML::Node Point(const Vec2& p) {
  YAML::Node n(YAML::NodeType::Sequence);
  n.SetStyle(YAML::EmitterStyle::Flow);
  n.push_back(Number(p.x()));
  n.push_back(Number(p.y()));
  return n;
}

YAML::Node Points(const VertexList& v) {
  YAML::Node n(YAML::NodeType::Sequence);
  n.SetStyle(YAML::EmitterStyle::Flow);
  for (const Vec2& p : v) n.push_back(Point(p));
  return n;
}

// The cell under p (row 0 at the bottom); false outside the map.
bool CellOf(const OccupancyMap& m, const Vec2& p, int& col, int& row) {
  const Vec2 q = (p - m.origin) / m.resolution;
  if (!(q.x() >= 0.0 && q.y() >= 0.0 && q.x() < m.cols && q.y() < m.rows)) return false;
  col = static_cast<int>(q.x());
  row = static_cast<int>(q.y());
  return true;
}

void CheckEnd(const OccupancyMap& m, const geometry::CellGrid& blocked, const Vec2& p, const char* field) {
  int col = 0, row = 0;
  const auto box = m.Extent();
  if (!CellOf(m, p, col, row))
    throw ScenarioError(m.yaml_path, field, 0,
                        fmt::format("({}, {}) is outside the map [{}, {}] x [{}, {}]", p.x(), p.y(),
                                    box.min_corner().x(), box.max_corner().x(), box.min_corner().y(),
                                    box.max_corner().y()));
  if (blocked.Blocked(col, row))
    throw ScenarioError(m.yaml_path, field, 0,
                        fmt::format("({}, {}) is in a blocked cell (column {}, row {} from the bottom: {})", p.x(), p.y(),
                                    col, row, m.IsUnknown(col, row) ? "unknown" : "occupied"));
}

void Count(const OccupancyMap& m, const geometry::CellGrid& blocked, ImportStats& st) {
  st.cols = m.cols;
  st.rows = m.rows;
  for (std::size_t i = 0; i < m.occupancy.size(); ++i) {
    if (m.occupancy[i] == 0) ++st.free_cells;
    else if (m.occupancy[i] < 0) ++st.unknown_cells;
    else ++st.occupied_cells;
  }
  st.blocked_cells = blocked.CountBlocked();
}

// Free cells whose centre lies strictly inside an obstacle. OpenCV's
// fillPoly marks every pixel whose centre is inside, and also the pixels its
// edges pass through; each marked free cell is then tested exactly
// (Boost within, on the polygons whose boxes hold its centre).
long FreeCellsCovered(const OccupancyMap& m, const geometry::CellGrid& blocked, const std::vector<VertexList>& polygons,
                      const std::vector<geometry::Polygon>& shapes) {
  namespace bgi = bg::index;
  constexpr int kShift = 8;  // fillPoly's fixed point: 1/256 pixel
  cv::Mat marked(m.rows, m.cols, CV_8U, cv::Scalar(0));
  std::vector<std::vector<cv::Point>> rings;
  for (const VertexList& polygon : polygons) {
    std::vector<cv::Point> ring;
    for (const Vec2& v : polygon) {
      const Vec2 q = (v - m.origin) / m.resolution - Vec2(0.5, 0.5);  // pixel centres at integers
      ring.emplace_back(static_cast<int>(std::lround(q.x() * (1 << kShift))),
                        static_cast<int>(std::lround(q.y() * (1 << kShift))));
    }
    rings.push_back(std::move(ring));
  }
  cv::fillPoly(marked, rings, cv::Scalar(1), cv::LINE_8, kShift);
  const geometry::BoxTree index = geometry::PolygonBoxTree(shapes);
  long lost = 0;
  for (int r = 0; r < m.rows; ++r)
    for (int c = 0; c < m.cols; ++c) {
      if (blocked.Blocked(c, r) || !marked.at<std::uint8_t>(r, c)) continue;
      const Vec2 centre = m.origin + m.resolution * Vec2(c + 0.5, r + 0.5);
      for (auto it = index.qbegin(bgi::contains(centre)); it != index.qend(); ++it)
        if (bg::within(centre, shapes[it->second])) {
          ++lost;
          break;
        }
    }
  return lost;
}

// The map's YAML relative to the written scenario's folder, or absolute.
std::string MapReference(const OccupancyMap& m, const ImportMapOptions& o) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path map = fs::absolute(m.yaml_path, ec);
  if (o.output_path.empty()) return map.string();
  const fs::path folder = fs::absolute(o.output_path, ec).parent_path();
  const fs::path relative = map.lexically_relative(folder);
  return relative.empty() ? map.string() : relative.string();
}

std::string ScenarioText(const OccupancyMap& m, const std::string& template_yaml, const std::string& template_source,
                         const std::vector<VertexList>& obstacles, const ImportMapOptions& o) {
  YAML::Node root = YAML::Load(template_yaml);
  const auto box = m.Extent();
  const std::string stem = std::filesystem::path(m.yaml_path).stem().string();
  root["name"] = fmt::format("{} on {}", root["name"].IsDefined() ? root["name"].Scalar() : "imported", stem);
  YAML::Node ws(YAML::NodeType::Sequence);
  ws.push_back(Point(box.min_corner()));
  ws.push_back(Point(box.max_corner()));
  root["workspace"] = ws;
  YAML::Node obs(YAML::NodeType::Sequence);
  for (const auto& p : obstacles) obs.push_back(Points(p));
  root["static_obstacles"] = obs;
  root["object"]["start"][0] = Number(o.start.x());
  root["object"]["start"][1] = Number(o.start.y());
  root["object"]["goal"][0] = Number(o.goal.x());
  root["object"]["goal"][1] = Number(o.goal.y());
  YAML::Node map(YAML::NodeType::Map);
  map["yaml"] = MapReference(m, o);
  map["unknown"] = o.unknown_is_free ? "free" : "obstacle";
  root["map"] = map;
  YAML::Emitter out;
  out << root;
  return fmt::format("# Imported by `coopmmr import-map` from {} (resolution {} m, {} x {} cells, {} mode),\n"
                     "# with everything but the map from {}.\n{}\n",
                     m.yaml_path, m.resolution, m.cols, m.rows, ToString(m.mode), template_source, out.c_str());
}

}  // namespace

ImportedMap ImportMap(const OccupancyMap& m, const std::string& template_yaml, const std::string& template_source,
                      const ImportMapOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  ParseScenario(template_yaml, template_source);  // names the template's own problems first
  const geometry::CellGrid blocked = m.Blocked(o.unknown_is_free);
  CheckEnd(m, blocked, o.start, "start");
  CheckEnd(m, blocked, o.goal, "goal");

  ImportedMap result;
  ImportStats& st = result.stats;
  Count(m, blocked, st);
  const double tolerance = o.tolerance < 0.0 ? m.resolution : o.tolerance;
  const std::vector<VertexList> obstacles = geometry::CoverBlockedCells(blocked, tolerance, &st.cover);
  st.polygons = static_cast<int>(obstacles.size());
  for (const auto& p : obstacles) st.vertices += static_cast<int>(p.size());
  std::vector<geometry::Polygon> shapes;
  for (const auto& p : obstacles) shapes.push_back(geometry::ToPolygon(p));
  const double cell_area = m.resolution * m.resolution;
  if (st.blocked_cells < static_cast<long>(m.occupancy.size()))
    st.free_area_lost = (bg::area(geometry::UniteObstacles(shapes)) - st.blocked_cells * cell_area) /
                        ((static_cast<double>(m.occupancy.size()) - st.blocked_cells) * cell_area);
  st.free_cells_lost = FreeCellsCovered(m, blocked, obstacles, shapes);
  result.yaml = ScenarioText(m, template_yaml, template_source, obstacles, o);
  try {
    result.scenario = ParseScenario(result.yaml, o.output_path.empty() ? "<imported " + m.yaml_path + ">" : o.output_path);
  } catch (const ScenarioError& e) {
    const bool start = e.field().rfind("object.start", 0) == 0, goal = e.field().rfind("object.goal", 0) == 0;
    if (!start && !goal) throw;
    throw ScenarioError(m.yaml_path, start ? "start" : "goal", 0,
                        "the template's object, placed there, does not fit: " + e.message());
  }
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace coopmmr::scenario
