#pragma once
// internal: reads and checks the fields of a (merged) config message by name, failing through
// its Locator with messages like "0 is out of range; allowed 1..1024"

#include <google/protobuf/message.h>

#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "common/config/internal/locator.h"

namespace dcada::config::internal {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

// an interval of reals, printed as "(0, 1]", "[0, inf)"
struct RealRange {
  double lo = -kInf;
  double hi = kInf;
  bool lo_open = false;
  bool hi_open = false;

  static RealRange Closed(double lo, double hi) { return {lo, hi, false, false}; }
  static RealRange Open(double lo, double hi) { return {lo, hi, true, true}; }
  static RealRange LeftOpen(double lo, double hi) { return {lo, hi, true, false}; }
  static RealRange Positive() { return {0.0, kInf, true, true}; }
  static RealRange NonNegative() { return {0.0, kInf, false, true}; }

  bool Contains(double v) const;
  std::string Text() const;
};

// an inclusive integer range, printed as "1..1024"
struct IntRange {
  std::int64_t lo = 0;
  std::int64_t hi = 0;
  bool Contains(std::int64_t v) const { return v >= lo && v <= hi; }
  std::string Text() const { return std::to_string(lo) + ".." + std::to_string(hi); }
};

enum class Presence { kRequired, kOptional };

// shortest text that reads back as the same double ("0.05", "inf")
std::string RealText(double v);
// "a, b, c"
std::string JoinNames(const std::vector<std::string>& names);

class Checker {
 public:
  Checker(const Locator& locator, const pb::Message& message, FieldPath base = {});

  const pb::Message& message() const { return *message_; }
  bool Has(std::string_view field) const;
  int Size(std::string_view field) const;
  // the checker of a singular (index -1) or repeated message field; an absent singular
  // message reads as empty, so its required fields report as missing
  Checker Child(std::string_view field, int index = -1) const;

  // the value when set (and valid), else 0 / false / "" (absent and optional)
  double Real(std::string_view field, const RealRange& range,
              Presence presence = Presence::kRequired) const;
  std::int64_t Int(std::string_view field, const IntRange& range,
                   Presence presence = Presence::kRequired) const;
  std::int64_t IntIn(std::string_view field, const std::vector<std::int64_t>& allowed,
                     Presence presence = Presence::kRequired) const;
  std::uint64_t UInt(std::string_view field, std::uint64_t lo, std::uint64_t hi,
                     Presence presence = Presence::kRequired) const;
  bool Bool(std::string_view field, Presence presence = Presence::kRequired) const;
  std::string String(std::string_view field, Presence presence = Presence::kRequired) const;
  // every value of a repeated string field, in order (none when absent)
  std::vector<std::string> Strings(std::string_view field) const;
  // a string that must be one of allowed: "unknown value 'x'; allowed: a, b"
  std::string OneOf(std::string_view field, const std::vector<std::string>& allowed,
                    Presence presence = Presence::kRequired) const;

  [[noreturn]] void Fail(std::string_view field, std::string_view problem) const;
  [[noreturn]] void FailAt(std::string_view field, int index, std::string_view problem) const;
  [[noreturn]] void FailHere(std::string_view problem) const;

 private:
  const pb::FieldDescriptor* Field(std::string_view name) const;
  // false when absent (after failing if required)
  bool Present(std::string_view field, Presence presence) const;

  const Locator* locator_;
  const pb::Message* message_;
  FieldPath base_;
};

}  // namespace dcada::config::internal
