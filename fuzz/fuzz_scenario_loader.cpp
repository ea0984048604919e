// libFuzzer: scenario files.  build-fuzz/fuzz_scenario_loader fuzz/corpus/scenario_loader
#include "targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  coopmmr::fuzz::ScenarioLoader(data, size);
  return 0;
}
