#include "support/scratch.hpp"

#include <unistd.h>

#include <system_error>

namespace coopmmr::testing {

namespace {

struct ScratchRoot {
  std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("coopmmr_tests_" + std::to_string(::getpid()));
  ScratchRoot() { std::filesystem::create_directories(dir); }
  ~ScratchRoot() {
    std::error_code ignored;  // nothing to report to at exit
    std::filesystem::remove_all(dir, ignored);
  }
};

}  // namespace

std::filesystem::path ScratchPath(const std::string& name) {
  static const ScratchRoot root;
  return root.dir / name;
}

}  // namespace coopmmr::testing
