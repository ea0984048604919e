#pragma once
// The fuzz targets' bodies, shared by the libFuzzer programs (clang) and
// the regression test that replays the corpora and every crash found (any
// compiler). Each returns normally or aborts with a message on a broken
// guarantee; an unexpected exception escapes and is a crash too.

#include <cstddef>
#include <cstdint>

namespace coopmmr::fuzz {

/// Bytes as a scenario file: either refused with a ScenarioError naming a
/// line, or loaded into a scenario that meets the loader's promises.
void ScenarioLoader(const std::uint8_t* data, std::size_t size);

/// Bytes decoded into a workspace, obstacle polygons, a radius, start and
/// goal; the offline planner either fails with a status and a reason or
/// returns a plan meeting every region guarantee (tests/support CheckPlan).
void GeometryPipeline(const std::uint8_t* data, std::size_t size);

}  // namespace coopmmr::fuzz
