#include "common/core/rng.h"

#include <cmath>

namespace dcada::core {
namespace {
constexpr std::uint64_t Rotl(std::uint64_t x, int k) {
  return (x << static_cast<unsigned>(k)) | (x >> static_cast<unsigned>(64 - k));
}
}  // namespace

void Rng::Seed(std::uint64_t seed) {
  std::uint64_t sm = seed;
  for (auto& word : s_) word = SplitMix64(sm);
  has_cached_ = false;
  cached_normal_ = 0.0;
}

std::uint64_t Rng::NextU64() {
  const std::uint64_t result = Rotl(s_[0] + s_[3], 23) + s_[0];
  const std::uint64_t t = s_[1] << 17U;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = Rotl(s_[3], 45);
  return result;
}

Rng::State Rng::state() const {
  State st{};
  for (int k = 0; k < 4; ++k) st.s[k] = s_[k];
  st.cached_normal = cached_normal_;
  st.has_cached = has_cached_ ? 1 : 0;
  return st;
}

void Rng::set_state(const State& st) {
  for (int k = 0; k < 4; ++k) s_[k] = st.s[k];
  cached_normal_ = st.cached_normal;
  has_cached_ = st.has_cached != 0;
}

double Rng::Uniform() { return static_cast<double>(NextU64() >> 11U) * 0x1.0p-53; }

std::uint64_t Rng::Below(std::uint64_t n) {
  // rejection sampling removes modulo bias
  const std::uint64_t limit = n == 0 ? 0 : (~std::uint64_t{0} - (~std::uint64_t{0} % n));
  std::uint64_t x = NextU64();
  while (x >= limit) x = NextU64();
  return x % n;
}

double Rng::Normal() {
  if (has_cached_) {
    has_cached_ = false;
    return cached_normal_;
  }
  double u = 0.0;
  double v = 0.0;
  double s = 0.0;
  do {
    u = 2.0 * Uniform() - 1.0;
    v = 2.0 * Uniform() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double f = std::sqrt(-2.0 * std::log(s) / s);
  cached_normal_ = v * f;
  has_cached_ = true;
  return u * f;
}

}  // namespace dcada::core
