#pragma once

#include <cstddef>
#include <filesystem>
#include <string>

namespace dcada::launch {

/// The last line of a log that starts with "error:" (after leading blanks and bracketed log
/// prefixes such as "[12:00:01.250] [error] ", which are left out), else its last non-empty
/// line; "" when the file is missing or empty. Reads at most the last `max_bytes`.
std::string LastErrorLine(const std::filesystem::path& log, std::size_t max_bytes = 64 * 1024);

}  // namespace dcada::launch
