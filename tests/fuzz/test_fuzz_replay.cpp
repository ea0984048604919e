// Replays the fuzz targets (fuzz/targets.cpp) on their seed corpora and on
// every input a fuzzer ever crashed on (tests/data/fuzz_regressions), in
// the ordinary build: a regression aborts this test.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "targets.hpp"

namespace {

namespace fs = std::filesystem;

std::vector<fs::path> Inputs(const std::string& target) {
  std::vector<fs::path> files;
  for (const fs::path& dir : {fs::path(COOPMMR_SOURCE_DIR) / "fuzz/corpus" / target,
                             fs::path(COOPMMR_SOURCE_DIR) / "tests/data/fuzz_regressions" / target})
    if (fs::exists(dir))
      for (const auto& e : fs::directory_iterator(dir))
        if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<std::uint8_t> Bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(FuzzReplay, ScenarioLoaderCorpusAndRegressions) {
  const auto files = Inputs("scenario_loader");
  EXPECT_GE(files.size(), 10u);
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    const auto b = Bytes(f);
    coopmmr::fuzz::ScenarioLoader(b.data(), b.size());
  }
}

TEST(FuzzReplay, GeometryPipelineCorpusAndRegressions) {
  const auto files = Inputs("geometry_pipeline");
  EXPECT_GE(files.size(), 10u);
  bool regression_seen = false;
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    regression_seen |= f.string().find("fuzz_regressions") != std::string::npos;
    const auto b = Bytes(f);
    coopmmr::fuzz::GeometryPipeline(b.data(), b.size());
  }
  EXPECT_TRUE(regression_seen);
}

}  // namespace
