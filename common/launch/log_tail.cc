#include "common/launch/log_tail.h"

#include <fstream>
#include <sstream>
#include <string_view>

namespace dcada::launch {
namespace {

// the line without leading blanks and log prefixes such as "[12:00:01.250] [error] "
std::string_view StripPrefix(std::string_view line) {
  while (true) {
    const std::size_t start = line.find_first_not_of(" \t");
    if (start == std::string_view::npos) return {};
    line.remove_prefix(start);
    const std::size_t close = line.find(']');
    if (!line.starts_with('[') || close == std::string_view::npos) return line;
    line.remove_prefix(close + 1);
  }
}

}  // namespace

std::string LastErrorLine(const std::filesystem::path& log, std::size_t max_bytes) {
  std::ifstream in(log, std::ios::binary | std::ios::ate);
  if (!in) return "";
  const std::streamoff size = in.tellg();
  const std::streamoff from = size > static_cast<std::streamoff>(max_bytes)
                                  ? size - static_cast<std::streamoff>(max_bytes)
                                  : 0;
  in.seekg(from);
  std::ostringstream tail;
  tail << in.rdbuf();
  std::istringstream lines(tail.str());
  std::string line, last, last_error;
  while (std::getline(lines, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string_view text = StripPrefix(line);
    if (text.empty()) continue;
    if (text.starts_with("error:")) last_error = text;
    last = text;
  }
  return last_error.empty() ? last : last_error;
}

}  // namespace dcada::launch
