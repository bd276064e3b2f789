#pragma once
// Checks of numeric flags whose messages name the flag's real range, whatever the text: a
// value outside it, a negative number, one too large for any integer type or not a number at
// all reads "--budget: 99999999999999999999999 is out of range; allowed 1..1000000000000"
// (CLI11 adds the flag's name); nothing is converted, wrapped or saturated before the check.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <limits>

namespace dcada::cli {

/// A whole number in lo..hi (written in decimal digits only).
CLI::Validator WholeNumberIn(std::uint64_t lo, std::uint64_t hi);

/// WholeNumberIn over the range of the integer type T, from `lo`.
template <class T>
CLI::Validator WholeNumberOf(std::uint64_t lo = 0) {
  return WholeNumberIn(lo, static_cast<std::uint64_t>(std::numeric_limits<T>::max()));
}

/// A finite number >= 0 (NonNegative) or > 0 (Positive).
CLI::Validator NonNegative();
CLI::Validator Positive();

}  // namespace dcada::cli
