#include "common/core/build_info.h"

#include <array>
#include <cstdio>
#include <ctime>

namespace dcada::core {

std::string GitRevision() {
  std::string cmd = "git -C '";
  cmd.append(DCADA_SOURCE_DIR).append("' describe --always --dirty 2>/dev/null");
  std::FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) return "unknown";
  std::array<char, 128> buf{};
  std::string out;
  while (std::fgets(buf.data(), static_cast<int>(buf.size()), p) != nullptr) out += buf.data();
  const int status = ::pclose(p);
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return status == 0 && !out.empty() ? out : "unknown";
}

std::string CompilerVersion() {
#if defined(__clang__)
  return std::string("clang ") + __clang_version__;
#elif defined(__GNUC__)
  return std::string("gcc ") + __VERSION__;
#else
  return "unknown";
#endif
}

std::string UtcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  std::array<char, 32> buf{};
  std::strftime(buf.data(), buf.size(), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf.data();
}

std::string JoinCommandLine(int argc, const char* const* argv) {
  std::string line;
  for (int k = 0; k < argc; ++k) {
    std::string arg = argv[k];
    if (!line.empty()) line += ' ';
    if (arg.find_first_of(" \t\"'") != std::string::npos) {
      line.append("'").append(arg).append("'");
    } else {
      line += arg;
    }
  }
  return line;
}

}  // namespace dcada::core
