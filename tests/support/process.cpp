#include "support/process.hpp"

#include <sys/wait.h>

#include <array>
#include <cstdio>

namespace coopmmr::testing {

ProcessResult RunShell(const std::string& command) {
  ProcessResult r;
  FILE* pipe = popen(command.c_str(), "r");
  std::array<char, 4096> buf{};
  while (pipe && fgets(buf.data(), buf.size(), pipe)) r.output += buf.data();
  const int raw = pipe ? pclose(pipe) : -1;
  r.status = raw != -1 && WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return r;
}

}  // namespace coopmmr::testing
