// libFuzzer: random polygons, radii, starts and goals through the offline planner.
//   build-fuzz/fuzz_geometry_pipeline fuzz/corpus/geometry_pipeline
#include "targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  coopmmr::fuzz::GeometryPipeline(data, size);
  return 0;
}
