// Occupancy maps read as map_server reads them, and scenarios imported
// from them: on the two real navigation2 maps and on small written ones.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "coopmmr/geometry/dilation.hpp"
#include "coopmmr/geometry/polygon.hpp"
#include "coopmmr/scenario/import_map.hpp"
#include "coopmmr/scenario/load.hpp"
#include "support/scratch.hpp"
#include "support/source_path.hpp"

namespace {

namespace fs = std::filesystem;
using namespace coopmmr;
using geometry::Vec2;

std::string MapPath(const std::string& name) { return coopmmr::testing::SourcePath({"scenarios/maps/", name}); }

std::string Text(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string CompareTemplate() { return Text(coopmmr::testing::ScenarioPath("compare")); }

// A folder with `name`.yaml and its PGM (rows given top row first).
struct WrittenMap {
  fs::path dir;
  std::string yaml;
};

WrittenMap WriteMap(const std::string& name, const std::vector<std::vector<int>>& rows, const std::string& fields) {
  WrittenMap m{coopmmr::testing::ScratchPath("map_" + name), ""};
  fs::create_directories(m.dir);
  std::ofstream pgm(m.dir / (name + ".pgm"), std::ios::binary);
  pgm << "P5\n" << rows[0].size() << " " << rows.size() << "\n255\n";
  for (const auto& row : rows)
    for (int v : row) pgm.put(static_cast<char>(v));
  pgm.close();
  m.yaml = (m.dir / (name + ".yaml")).string();
  std::ofstream(m.yaml) << "image: " << name << ".pgm\n" << fields;
  return m;
}

const char* kFields = "resolution: 0.5\norigin: [-1.0, 2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.25\n";

TEST(OccupancyMap, ReadsTheRealMapsCellByCellAsMapServerDoes) {
  const auto depot = scenario::LoadOccupancyMap(MapPath("depot.yaml"));
  EXPECT_EQ(depot.cols, 604);
  EXPECT_EQ(depot.rows, 307);
  EXPECT_DOUBLE_EQ(depot.resolution, 0.05);
  long free = 0, occupied = 0, unknown = 0;
  for (auto v : depot.occupancy) (v == 0 ? free : v < 0 ? unknown : occupied)++;
  // Shades 254 and 205 are free under free_thresh 0.25 (occ 0.004 and 0.196); 0 is occupied.
  EXPECT_EQ(occupied, 5947);
  EXPECT_EQ(unknown, 0);
  EXPECT_EQ(free, 604L * 307 - 5947);

  const auto tb3 = scenario::LoadOccupancyMap(MapPath("tb3_sandbox.yaml"));
  free = occupied = unknown = 0;
  for (auto v : tb3.occupancy) (v == 0 ? free : v < 0 ? unknown : occupied)++;
  // free_thresh 0.196 is just below shade 205's occ of 0.19608: unknown.
  EXPECT_EQ(unknown, 138683);
  EXPECT_EQ(occupied, 870);
  EXPECT_EQ(free, 7903);
}

TEST(OccupancyMap, ReadsPngAndEveryNetpbmVariantTheSameWay) {
  // The drawn warehouse is a PNG; these counts are what OpenCV's imread gave
  // for the same file (map_saver thresholds: 205 is unknown).
  const auto wh = scenario::LoadOccupancyMap(coopmmr::testing::SourcePath({"bench/maps/warehouse.yaml"}));
  EXPECT_EQ(wh.cols, 1700);
  EXPECT_EQ(wh.rows, 1000);
  long occupied = 0, unknown = 0;
  for (auto v : wh.occupancy) {
    if (v < 0) ++unknown;
    if (v > 0) ++occupied;
  }
  EXPECT_EQ(occupied, 56970);
  EXPECT_EQ(unknown, 39843);

  // Text P2 and 16-bit P5 of the same two pixels: black and white.
  const fs::path dir = coopmmr::testing::ScratchPath("pnm");
  fs::create_directories(dir);
  std::ofstream(dir / "text.pgm") << "P2\n# a comment\n2 1\n255\n0 255\n";
  std::ofstream wide(dir / "wide.pgm", std::ios::binary);
  wide << "P5\n2 1\n65535\n";
  for (int b : {0, 0, 255, 255}) wide.put(static_cast<char>(b));
  wide.close();
  for (const char* image : {"text.pgm", "wide.pgm"}) {
    std::ofstream(dir / "m.yaml") << "image: " << image << "\n" << kFields;
    const auto m = scenario::LoadOccupancyMap((dir / "m.yaml").string());
    EXPECT_EQ(m.At(0, 0), 100) << image;
    EXPECT_EQ(m.At(1, 0), 0) << image;
  }
  std::ofstream(dir / "short.pgm", std::ios::binary) << "P5\n4 4\n255\nab";
  std::ofstream(dir / "m.yaml") << "image: short.pgm\n" << kFields;
  EXPECT_THROW(scenario::LoadOccupancyMap((dir / "m.yaml").string()), scenario::ScenarioError);
}

TEST(OccupancyMap, RowZeroIsTheImagesBottomRowAndModesFollowMapServer) {
  // Top row: black, white, mid grey (occ 0.5); bottom row: white, white, near black.
  const auto m = WriteMap("modes", {{0, 255, 128}, {255, 255, 10}}, kFields);
  const auto tri = scenario::LoadOccupancyMap(m.yaml);
  EXPECT_EQ(tri.At(0, 1), 100);  // the image's top-left pixel
  EXPECT_EQ(tri.At(2, 1), -1);   // between the thresholds: unknown in trinary
  EXPECT_EQ(tri.At(2, 0), 100);
  EXPECT_EQ(tri.At(0, 0), 0);
  EXPECT_DOUBLE_EQ(tri.Extent().max_corner().x(), 0.5);
  EXPECT_DOUBLE_EQ(tri.Extent().max_corner().y(), 3.0);

  std::ofstream(m.yaml, std::ios::app) << "mode: scale\n";
  const auto scale = scenario::LoadOccupancyMap(m.yaml);
  EXPECT_EQ(scale.At(2, 1), 62);  // (0.498 - 0.25) / 0.4 * 100, rounded

  const auto neg = WriteMap("negate", {{0, 255}}, std::string(kFields).replace(std::string(kFields).find("negate: 0"), 9, "negate: 1"));
  const auto n = scenario::LoadOccupancyMap(neg.yaml);
  EXPECT_EQ(n.At(0, 0), 0);
  EXPECT_EQ(n.At(1, 0), 100);

  const auto raw = WriteMap("raw", {{0, 50, 100, 200}}, std::string(kFields) + "mode: raw\n");
  const auto r = scenario::LoadOccupancyMap(raw.yaml);
  EXPECT_EQ(r.At(0, 0), 0);
  EXPECT_EQ(r.At(1, 0), 50);
  EXPECT_EQ(r.At(2, 0), 100);
  EXPECT_EQ(r.At(3, 0), -1);
}

void ExpectMapError(const std::string& yaml_text, const std::string& field) {
  const auto m = WriteMap("bad", {{255, 255}}, "");
  std::ofstream(m.yaml) << yaml_text;
  try {
    scenario::LoadOccupancyMap(m.yaml);
    ADD_FAILURE() << "no error for field " << field;
  } catch (const scenario::ScenarioError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
  }
}

TEST(OccupancyMap, NamesTheFieldOfEveryBadInput) {
  ExpectMapError(std::string("image: missing.pgm\n") + kFields, "image");
  ExpectMapError("image: bad.pgm\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.25\n", "resolution");
  ExpectMapError("image: bad.pgm\nresolution: 0.05\norigin: [0, 0, 0.3]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.25\n",
                 "origin");
  ExpectMapError(std::string("image: bad.pgm\n") + kFields + "mode: fancy\n", "mode");
  ExpectMapError("image: bad.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.2\nfree_thresh: 0.25\n",
                 "free_thresh");
  const auto not_image = WriteMap("text", {{255}}, kFields);
  std::ofstream(not_image.dir / "text.pgm") << "not an image";
  ExpectMapError("image: " + (not_image.dir / "text.pgm").string() + "\n" + kFields, "image");
  EXPECT_THROW(scenario::LoadOccupancyMap("/nonexistent/map.yaml"), scenario::ScenarioError);
}

// Every non-free cell of the map lies inside the scenario's obstacles
// (cell corners and centre, with the union taken exactly).
void ExpectEveryBlockedCellCovered(const scenario::OccupancyMap& m, const scenario::Scenario& s, bool unknown_free) {
  std::vector<geometry::Polygon> all;
  for (const auto& o : s.static_obstacles) all.push_back(geometry::ToPolygon(o));
  const geometry::MultiPolygon u = geometry::UniteObstacles(all);
  const geometry::CellGrid g = m.Blocked(unknown_free);
  long outside = 0;
  for (int r = 0; r < g.rows; ++r)
    for (int c = 0; c < g.cols; ++c)
      if (g.Blocked(c, r) && !boost::geometry::covered_by(geometry::ToPolygon(g.Cell(c, r)), u)) ++outside;
  EXPECT_EQ(outside, 0);
}

TEST(ImportMap, TheDepotBecomesAScenarioThatCoversEveryBlockedCellAndLosesLittleFreeSpace) {
  const auto map = scenario::LoadOccupancyMap(MapPath("depot.yaml"));
  scenario::ImportMapOptions o;
  o.start = {3.0, 4.0};
  o.goal = {12.0, 4.2};
  const auto imported = scenario::ImportMap(map, CompareTemplate(), "compare.yaml", o);
  const auto& s = imported.scenario;
  ExpectEveryBlockedCellCovered(map, s, false);
  EXPECT_LT(imported.stats.free_area_lost, 0.03);
  EXPECT_LT(imported.stats.free_cells_lost, 0.03 * imported.stats.free_cells);
  EXPECT_GT(imported.stats.free_cells_lost, 0);  // the cover is not exact: simplification costs some cells
  EXPECT_EQ(imported.stats.blocked_cells, 5947);
  // The exact trace has 3428 vertices; one cell of tolerance saves a third.
  EXPECT_LT(imported.stats.vertices, 2400);
  EXPECT_EQ(s.static_obstacles.size(), static_cast<std::size_t>(imported.stats.polygons));
  EXPECT_DOUBLE_EQ(s.workspace.max_corner().x(), 30.2);
  EXPECT_DOUBLE_EQ(s.workspace.max_corner().y(), 15.35);
  EXPECT_DOUBLE_EQ(s.object.start.x, 3.0);
  EXPECT_DOUBLE_EQ(s.object.goal.y, 4.2);
  const auto compare = scenario::ParseScenario(CompareTemplate(), "compare.yaml");
  EXPECT_DOUBLE_EQ(s.object.start.z, compare.object.start.z);
  EXPECT_DOUBLE_EQ(s.object.goal.yaw, compare.object.goal.yaw);
  EXPECT_EQ(s.robots.size(), compare.robots.size());
  EXPECT_EQ(fs::path(s.map_yaml).filename(), "depot.yaml");

  // Round trip: the written text loads to the same obstacles.
  const fs::path file = coopmmr::testing::ScratchPath("depot.yaml");
  std::ofstream(file) << imported.yaml;
  const auto loaded = scenario::LoadScenario(file.string());
  ASSERT_EQ(loaded.static_obstacles.size(), s.static_obstacles.size());
  for (std::size_t i = 0; i < s.static_obstacles.size(); ++i)
    EXPECT_EQ(loaded.static_obstacles[i], s.static_obstacles[i]) << i;
}

TEST(ImportMap, UnknownSpaceIsAnObstacleUnlessToldOtherwise) {
  const auto map = scenario::LoadOccupancyMap(MapPath("tb3_sandbox.yaml"));
  scenario::ImportMapOptions o;
  o.start = {-1.1, -0.5};
  o.goal = {1.1, 0.5};
  const auto cautious = scenario::ImportMap(map, CompareTemplate(), "compare.yaml", o);
  ExpectEveryBlockedCellCovered(map, cautious.scenario, false);
  EXPECT_LT(cautious.stats.free_area_lost, 0.03);
  EXPECT_LT(cautious.stats.free_cells_lost, 0.03 * cautious.stats.free_cells);
  o.unknown_is_free = true;
  const auto bold = scenario::ImportMap(map, CompareTemplate(), "compare.yaml", o);
  ExpectEveryBlockedCellCovered(map, bold.scenario, true);
  EXPECT_EQ(bold.stats.blocked_cells, 870);
  EXPECT_TRUE(bold.scenario.map_unknown_free);
  // Far outside the arena: blocked only when unknown is an obstacle.
  o.start = {-8.0, -8.0};
  EXPECT_NO_THROW(scenario::ImportMap(map, CompareTemplate(), "compare.yaml", o));
  o.unknown_is_free = false;
  EXPECT_THROW(scenario::ImportMap(map, CompareTemplate(), "compare.yaml", o), scenario::ScenarioError);
}

void ExpectImportError(const Vec2& start, const Vec2& goal, const std::string& field) {
  const auto map = scenario::LoadOccupancyMap(MapPath("depot.yaml"));
  scenario::ImportMapOptions o;
  o.start = start;
  o.goal = goal;
  try {
    scenario::ImportMap(map, CompareTemplate(), "compare.yaml", o);
    ADD_FAILURE() << "no error for " << field;
  } catch (const scenario::ScenarioError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
  }
}

TEST(ImportMap, AStartOrGoalOutsideTheMapInABlockedCellOrWhereTheObjectDoesNotFitIsAnError) {
  ExpectImportError({-1.0, 4.0}, {12.0, 4.2}, "start");
  ExpectImportError({3.0, 4.0}, {12.0, 16.0}, "goal");
  ExpectImportError({3.0, 4.0}, {0.01, 0.01}, "goal");  // the wall's corner cell
  ExpectImportError({0.12, 4.0}, {12.0, 4.2}, "start");  // free cell, but the object's end hits the wall
}

}  // namespace
