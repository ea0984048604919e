#pragma once

#include <string>

namespace coopmmr::io {

/// Writes `contents` to `path` so that readers see the old file or the whole
/// new one, never a part: a temporary name in the same directory, flushed,
/// then renamed over `path`.
/// @throws std::runtime_error naming the path when any step fails.
void WriteFileAtomically(const std::string& path, const std::string& contents);

}  // namespace coopmmr::io
