#pragma once
// Where tests write files: one folder per test process under the system's
// temporary directory, removed with everything in it when the process ends
// (the suite left hundreds of folders in /tmp before).

#include <filesystem>
#include <string>

namespace coopmmr::testing {

/// `<tmp>/coopmmr_tests_<pid>/<name>`, created folder aside: the caller
/// makes the file or directory. The same name gives the same path.
/// @throws std::filesystem::filesystem_error if the folder cannot be made.
std::filesystem::path ScratchPath(const std::string& name);

}  // namespace coopmmr::testing
