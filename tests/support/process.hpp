#pragma once
// Runs a shell command for tests that drive the programs as users do.

#include <string>

namespace coopmmr::testing {

struct ProcessResult {
  int status = -1;     ///< exit status; -1 when it did not exit normally
  std::string output;  ///< what it printed on stdout (redirect stderr in `command` to get it too)
};

ProcessResult RunShell(const std::string& command);

}  // namespace coopmmr::testing
