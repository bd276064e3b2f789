#pragma once

#include <optional>
#include <string_view>
#include <vector>

namespace dcada::config {

/// Contents of a file under configs/ embedded into the binary at build time (see
/// cmake/embed.cmake), by its path relative to the source root, e.g.
/// "configs/envs/mapping.pbtxt"; std::nullopt if no such file was embedded.
std::optional<std::string_view> EmbeddedFile(std::string_view path);

/// Paths of all embedded files, in the order they were listed in common/config/CMakeLists.txt.
std::vector<std::string_view> EmbeddedFileNames();

}  // namespace dcada::config
