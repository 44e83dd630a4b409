// Atomic file output: write to a temporary name in the same directory, then rename, so a killed
// or failed job never leaves a half-written file under the final name.
#pragma once

#include <string>

namespace pg {

// Writes `bytes` to `path` atomically. Throws pg::Error naming `path` and the cause; on failure
// the temporary file is removed and nothing appears under `path`.
void WriteFileAtomic(const std::string& path, const std::string& bytes);

// The temporary name WriteFileAtomic and the dataset writer use for `path` in this process.
std::string TempNameFor(const std::string& path);

}  // namespace pg
