// Map import at scale: the two navigation2 maps and a drawn 1000 x 1700-cell
// warehouse (85 x 50 m at 5 cm: walls with scan noise, hollow racks, one
// turned rack, pillars, specks, an unknown corner), imported with the
// default tolerance and planned for the compare team across the map.
//
//   ./build/bench/import_map [RUNS] [KEEP_DIR]
//
// Prints per map: cells, polygons, vertices, free area lost, and the median
// over RUNS (default 5) of reading the map, covering its cells, and the
// offline plan of the imported scenario. KEEP_DIR keeps the drawn map.

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <png.h>
#include <opencv2/imgproc.hpp>
#include <random>
#include <unistd.h>

#include "coopmmr/scenario/import_map.hpp"
#include "coopmmr/sim/pipeline.hpp"

namespace {

namespace fs = std::filesystem;
using namespace coopmmr;

constexpr double kResolution = 0.05;

// Pixel (x, y) of the world point (m), the image's row 0 at the top.
cv::Point Px(double x, double y, int rows) {
  return {static_cast<int>(x / kResolution), rows - 1 - static_cast<int>(y / kResolution)};
}

// 254 free, 0 occupied, 205 unknown: what map_saver writes.
std::string DrawWarehouse(const fs::path& dir) {
  const int rows = 1000, cols = 1700;
  cv::Mat m(rows, cols, CV_8U, cv::Scalar(254));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  cv::rectangle(m, cv::Point(0, 0), cv::Point(cols - 1, rows - 1), cv::Scalar(0), 3);
  cv::rectangle(m, Px(0, 50, rows), Px(10, 40, rows), cv::Scalar(205), cv::FILLED);  // never scanned
  for (int bay = 0; bay < 6; ++bay)      // hollow racks, 1.2 x 9 m, in rows with 3 m aisles
    for (int rack = 0; rack < 9; ++rack) {
      const double x = 16.0 + rack * 7.0, y = 4.0 + bay * 7.5;
      cv::rectangle(m, Px(x, y + 1.2, rows), Px(x + 4.5, y, rows), cv::Scalar(0), 2);
    }
  const cv::RotatedRect turned(Px(8, 20, rows), cv::Size2f(40 / kResolution / 10, 180 / kResolution / 10), 30.0f);
  cv::Point2f c[4];
  turned.points(c);
  for (int k = 0; k < 4; ++k) cv::line(m, c[k], c[(k + 1) % 4], cv::Scalar(0), 2);
  for (double x = 14.0; x < 84.0; x += 7.0) cv::circle(m, Px(x, 48.0, rows), 4, cv::Scalar(0), cv::FILLED);  // pillars
  for (int r = 0; r < rows; ++r)  // scan noise along the walls and specks everywhere
    for (int col = 0; col < cols; ++col) {
      const bool near_wall = r < 6 || col < 6 || r >= rows - 6 || col >= cols - 6;
      if ((near_wall && u(rng) < 0.15) || u(rng) < 0.0001) m.at<std::uint8_t>(r, col) = 0;
    }
  fs::create_directories(dir);
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  image.width = cols;
  image.height = rows;
  image.format = PNG_FORMAT_GRAY;
  png_image_write_to_file(&image, (dir / "warehouse.png").string().c_str(), 0, m.data, 0, nullptr);
  std::ofstream(dir / "warehouse.yaml") << "image: warehouse.png\nmode: trinary\nresolution: 0.05\n"
                                           "origin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  return (dir / "warehouse.yaml").string();
}

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Case {
  std::string name, yaml;
  geometry::Vec2 start, goal;
};

void Measure(const Case& c, const std::string& template_text, int runs) {
  std::vector<double> load, cover, plan;
  scenario::ImportedMap imported;
  sim::PlannedScenario planned;
  for (int k = 0; k < runs; ++k) {
    auto t0 = std::chrono::steady_clock::now();
    const auto map = scenario::LoadOccupancyMap(c.yaml);
    load.push_back(Seconds(t0));
    scenario::ImportMapOptions o;
    o.start = c.start;
    o.goal = c.goal;
    imported = scenario::ImportMap(map, template_text, "compare.yaml", o);
    cover.push_back(imported.stats.seconds);
    t0 = std::chrono::steady_clock::now();
    planned = sim::PlanScenario(imported.scenario);
    plan.push_back(Seconds(t0));
  }
  const auto& st = imported.stats;
  const auto& p = planned.plan;
  fmt::print("| {} | {} x {} | {} | {} | {:.2f} % | {:.0f} ms | {:.0f} ms | {} | {:.0f} ms | {} |\n", c.name, st.rows, st.cols,
             st.polygons, st.vertices, 100.0 * st.free_area_lost, 1e3 * Median(load), 1e3 * Median(cover),
             p.ok() ? fmt::format("{:.2f} m, {} regions", p.path_length, p.regions.size()) : std::string(ToString(p.status)),
             1e3 * Median(plan), planned.plan.dilated_obstacles.size());
}

}  // namespace

int main(int argc, char** argv) {
  const int runs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
  const fs::path dir = argc > 2 ? fs::path(argv[2]) : fs::temp_directory_path() / ("coopmmr_bench_map_" + std::to_string(::getpid()));
  const std::string source = COOPMMR_SOURCE_DIR;
  std::ifstream in(source + "/scenarios/compare.yaml");
  const std::string template_text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  const std::vector<Case> cases{
      {"depot (navigation2)", source + "/scenarios/maps/depot.yaml", {3.0, 4.0}, {27.0, 9.0}},
      {"tb3_sandbox (navigation2)", source + "/scenarios/maps/tb3_sandbox.yaml", {-1.6, -0.5}, {1.6, 0.5}},
      {"warehouse (drawn)", DrawWarehouse(dir), {3.0, 3.0}, {82.0, 45.0}},
  };
  fmt::print("Map import and offline plan, compare's team (r_f from its formation), median of {} runs\n\n", runs);
  fmt::print("| map | rows x cols | polygons | vertices | free area lost | read | cover | path | plan | dilated groups |\n");
  fmt::print("|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& c : cases) Measure(c, template_text, runs);
  if (argc <= 2) fs::remove_all(dir);
  return 0;
}
