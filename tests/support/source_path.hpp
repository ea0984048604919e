#pragma once
// The project's own files (scenarios, maps, fixtures) as a test finds them:
// under COOPMMR_SOURCE_DIR, which the test targets define.

#include <initializer_list>
#include <string>
#include <string_view>

namespace coopmmr::testing {

/// COOPMMR_SOURCE_DIR "/" followed by the pieces, e.g.
/// SourcePath({"scenarios/", name, ".yaml"}). Appended in place: chains of
/// std::string operator+ set off GCC 12's -Warray-bounds false positive.
inline std::string SourcePath(std::initializer_list<std::string_view> pieces) {
  std::string path(COOPMMR_SOURCE_DIR);
  path += '/';
  for (std::string_view piece : pieces) path += piece;
  return path;
}

/// The shipped scenario `name`: scenarios/NAME.yaml.
inline std::string ScenarioPath(std::string_view name) { return SourcePath({"scenarios/", name, ".yaml"}); }

}  // namespace coopmmr::testing
