#include "common/cli/flag_checks.h"

#include <charconv>
#include <cmath>
#include <string>
#include <system_error>

namespace dcada::cli {
namespace {

bool AllDigits(const std::string& text) {
  if (text.empty()) return false;
  for (const char c : text) {
    if (c < '0' || c > '9') return false;
  }
  return true;
}

CLI::Validator AtLeastZero(bool strict) {
  const std::string allowed = strict ? "a number > 0" : "a number >= 0";
  return CLI::Validator(
      [strict, allowed](std::string& text) -> std::string {
        double value = 0;
        const char* end = text.data() + text.size();
        const auto [ptr, ec] = std::from_chars(text.data(), end, value);
        if (text.empty() || ptr != end ||
            (ec != std::errc() && ec != std::errc::result_out_of_range)) {
          return "'" + text + "' is not a number; allowed " + allowed;
        }
        const bool in =
            std::isfinite(value) && ec == std::errc() && (strict ? value > 0 : value >= 0);
        return in ? std::string() : text + " is out of range; allowed " + allowed;
      },
      strict ? "NUMBER > 0" : "NUMBER >= 0");
}

}  // namespace

CLI::Validator WholeNumberIn(std::uint64_t lo, std::uint64_t hi) {
  const std::string range = std::to_string(lo) + ".." + std::to_string(hi);
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        // "-1" is a number out of range; "1e3", "+1", "x" and "" are not whole numbers
        const bool negative = text.size() > 1 && text[0] == '-' && AllDigits(text.substr(1));
        if (!negative && !AllDigits(text)) {
          return "'" + text + "' is not a whole number; allowed " + range;
        }
        std::uint64_t value = 0;
        const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
        const bool in = !negative && ec == std::errc() && value >= lo && value <= hi;
        return in ? std::string() : text + " is out of range; allowed " + range;
      },
      "INT in " + range);
}

CLI::Validator NonNegative() { return AtLeastZero(/*strict=*/false); }
CLI::Validator Positive() { return AtLeastZero(/*strict=*/true); }

}  // namespace dcada::cli
