// report.html and the PNG snapshots: what they hold, checked on a real run,
// and the page rendered by a real headless Chromium.

#include <cairo.h>
#include <gtest/gtest.h>

#include "support/process.hpp"
#include "support/scratch.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>

namespace {

namespace fs = std::filesystem;

std::string Capture(const std::string& cmd, int* status = nullptr) {
  const coopmmr::testing::ProcessResult r = coopmmr::testing::RunShell(cmd);
  if (status) *status = r.status;
  return r.output;
}

std::string ReadAll(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// One short closed-loop run shared by every test here (it takes seconds).
const fs::path& RunDir() {
  static const fs::path dir = [] {
    const fs::path d = coopmmr::testing::ScratchPath("report");
    int status = -1;
    const std::string log = Capture(std::string(COOPMMR_CLI) + " run " + COOPMMR_SOURCE_DIR +
                                        "/tests/data/short_hop.yaml --out " + d.string() +
                                        " --solve-time-cap 60 --snapshots 0,4.5,1000 -q 2>&1",
                                    &status);
    EXPECT_EQ(status, 0) << log;
    return d;
  }();
  return dir;
}

// The report's data block, parsed.
nlohmann::json ReportData() {
  const std::string page = ReadAll(RunDir() / "report.html");
  const std::string open = "<script id=\"coopmmr-data\" type=\"application/json\">";
  const std::size_t a = page.find(open);
  const std::size_t b = page.find("</script>", a);
  EXPECT_NE(a, std::string::npos);
  return nlohmann::json::parse(page.substr(a + open.size(), b - a - open.size()));
}

struct Image {
  int width = 0, height = 0, distinct_colours = 0;
  std::vector<unsigned char> pixels;
};

Image ReadPng(const fs::path& p) {
  Image img;
  cairo_surface_t* s = cairo_image_surface_create_from_png(p.c_str());
  if (cairo_surface_status(s) == CAIRO_STATUS_SUCCESS) {
    img.width = cairo_image_surface_get_width(s);
    img.height = cairo_image_surface_get_height(s);
    const unsigned char* data = cairo_image_surface_get_data(s);
    const int stride = cairo_image_surface_get_stride(s);
    img.pixels.assign(data, data + static_cast<std::size_t>(stride) * img.height);
    std::set<std::uint32_t> colours;
    for (std::size_t i = 0; i + 3 < img.pixels.size(); i += 4)
      colours.insert(static_cast<std::uint32_t>(img.pixels[i]) << 16 | img.pixels[i + 1] << 8 | img.pixels[i + 2]);
    img.distinct_colours = static_cast<int>(colours.size());
  }
  cairo_surface_destroy(s);
  return img;
}

TEST(Report, IsSelfContainedAndHoldsEveryRowAndHorizon) {
  const std::string page = ReadAll(RunDir() / "report.html");
  ASSERT_FALSE(page.empty());
  // Nothing fetched from anywhere: no external script, style, image or font.
  EXPECT_FALSE(std::regex_search(page, std::regex(R"((src|href)\s*=\s*["']?(https?:)?//)"))) << "external resource";
  EXPECT_EQ(page.find("@import"), std::string::npos);
  EXPECT_EQ(page.find("__COOPMMR_"), std::string::npos) << "a template marker was left";
  const auto data = ReportData();
  const auto summary = nlohmann::json::parse(ReadAll(RunDir() / "summary.json"));
  EXPECT_EQ(data.at("summary"), summary);
  const std::string csv = ReadAll(RunDir() / "trajectory.csv");
  const auto rows = static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')) - 1;
  const auto& f = data.at("frames");
  EXPECT_EQ(f.at("t").size(), rows);
  for (const char* series : {"object", "robots", "dynamic", "static_margin", "dynamic_margin", "object_z"})
    EXPECT_EQ(f.at(series).size(), rows) << series;
  EXPECT_EQ(f.at("robots")[0].size(), 2u);
  EXPECT_EQ(data.at("horizons").size(), summary.at("horizons").size());
  // The plotted margins are the verifier's: their minimum is the summary's.
  double least = 1e9;
  for (const auto& m : f.at("static_margin")) least = std::min(least, m.get<double>());
  EXPECT_NEAR(least, summary.at("min_static_margin").get<double>(), 1e-4);
  // Each horizon carries the planner's constant-velocity prediction.
  EXPECT_EQ(data.at("horizons")[0].at("predicted").size(), 1u);
  EXPECT_EQ(data.at("horizons")[0].at("predicted")[0].size(), 13u);  // T_h 3 s / dt 0.25 + 1
  // Fixed end-effector distances hold to well under a millimetre.
  for (const auto& e : f.at("ee_distance_error_mm")[0]) EXPECT_LT(std::abs(e.get<double>()), 1.0);
}

TEST(Report, SnapshotsArePngTopViewsThatChangeWithTime) {
  const Image first = ReadPng(RunDir() / "snapshot_t0000.00.png");
  const Image middle = ReadPng(RunDir() / "snapshot_t0004.50.png");
  const Image late = ReadPng(RunDir() / "snapshot_t1000.00.png");  // after arrival: the last row
  ASSERT_EQ(first.width, 1000);
  EXPECT_NEAR(first.height, 1000.0 * 3 / 4, 20);  // the 4 m x 3 m room's aspect
  EXPECT_GT(first.distinct_colours, 30) << "blank picture";
  EXPECT_EQ(middle.width, first.width);
  EXPECT_NE(first.pixels, middle.pixels);
  EXPECT_NE(middle.pixels, late.pixels);
  EXPECT_TRUE(fs::exists(RunDir() / "plan.svg"));
}

// ---- a real browser -----------------------------------------------------------

std::string Chromium() {
  for (const char* c : {"/usr/bin/chromium", "/usr/bin/chromium-browser", "/usr/bin/google-chrome"})
    if (fs::exists(c)) return c;
  return "";
}

std::string Headless(const std::string& browser, const fs::path& profile) {
  return browser + " --headless --no-sandbox --disable-gpu --disable-background-networking --no-first-run "
                   "--user-data-dir=" + profile.string() + " --window-size=1400,1500 ";
}

class Browser : public ::testing::Test {
 protected:
  void SetUp() override {
    browser_ = Chromium();
    if (browser_.empty()) {
      if (std::getenv("COOPMMR_REQUIRE_BROWSER")) FAIL() << "chromium not found (scripts/setup.sh installs it)";
      GTEST_SKIP() << "chromium not installed";
    }
    profile_ = fs::temp_directory_path() / ("coopmmr_chromium_" + std::to_string(::getpid()) + "_" +
                                           ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(profile_);
  }
  void TearDown() override { fs::remove_all(profile_); }
  std::string browser_;
  fs::path profile_;
};

TEST_F(Browser, RendersTheReportWithoutErrorsAndTheSliderMovesTheScene) {
  const std::string url = "file://" + fs::absolute(RunDir() / "report.html").string();
  int status = -1;
  const std::string dom = Capture("timeout 120 " + Headless(browser_, profile_) + "--dump-dom '" + url + "#selftest' 2>/dev/null", &status);
  ASSERT_EQ(status, 0) << dom.substr(0, 500);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(dom, m, std::regex(R"(<pre id="selftest-result">(.*?)</pre>)")))
      << "the page's script did not finish (an error stopped it?)";
  const auto result = nlohmann::json::parse(m[1].str());
  EXPECT_TRUE(result.at("errors").empty()) << result.dump();
  EXPECT_GT(result.at("distinct_colors").get<int>(), 30) << "blank scene";
  EXPECT_TRUE(result.at("slider_changes_view").get<bool>());
  EXPECT_GT(result.at("frames").get<int>(), 10);
}

TEST_F(Browser, ScreenshotsAtTwoTimesDifferAndAreNotBlank) {
  const std::string url = "file://" + fs::absolute(RunDir() / "report.html").string();
  const fs::path a = profile_.string() + "_start.png", b = profile_.string() + "_end.png";
  for (const auto& [shot, at] : {std::pair{a, std::string("t=0")}, std::pair{b, std::string("t=end")}}) {
    int status = -1;
    const std::string log = Capture("timeout 120 " + Headless(browser_, profile_) + "--screenshot=" + shot.string() + " '" +
                                        url + "#" + at + "' 2>&1",
                                    &status);
    ASSERT_EQ(status, 0) << log;
  }
  const Image start = ReadPng(a), end = ReadPng(b);
  ASSERT_GT(start.width, 0);
  EXPECT_GT(start.distinct_colours, 100) << "blank page";
  EXPECT_EQ(start.width, end.width);
  EXPECT_NE(start.pixels, end.pixels) << "moving the time changed nothing";
  fs::remove(a);
  fs::remove(b);
}

}  // namespace
