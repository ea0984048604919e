#pragma once

#include <string>
#include <vector>

namespace coopmmr::app {

struct BuiltinScenario {
  const char* name;
  const char* yaml;
};

/// Every scenarios/*.yaml of the source tree, compiled in.
const std::vector<BuiltinScenario>& BuiltinScenarios();

}  // namespace coopmmr::app
