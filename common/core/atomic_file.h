#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace dcada::core {

/// Writes `content` to `path` atomically: a temporary file in the same directory, flushed and
/// renamed over the target, so a reader never sees a partial file. Throws std::runtime_error
/// naming the path on failure (and removes the temporary file). The file is created with `mode`
/// (0600 for a private key: never readable by others, not even for a moment).
void WriteFileAtomic(const std::filesystem::path& path, std::string_view content,
                     unsigned mode = 0644);

/// The whole content of `path`; throws std::runtime_error naming it when it cannot be read.
std::string ReadFileBytes(const std::filesystem::path& path);

}  // namespace dcada::core
