#pragma once

#include <cstdint>

namespace dcada::core {

/// SplitMix64 step: a strong 64-bit mixer used to derive seeds and to seed generators.
constexpr std::uint64_t SplitMix64(std::uint64_t& state) {
  state += 0x9e3779b97f4a7c15ULL;
  std::uint64_t z = state;
  z = (z ^ (z >> 30U)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27U)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31U);
}

/// Hashes a tuple of integers into one 64-bit seed. Order matters; equal tuples give equal seeds.
constexpr std::uint64_t DeriveSeed(std::uint64_t a, std::uint64_t b, std::uint64_t c = 0,
                                   std::uint64_t d = 0) {
  std::uint64_t s = a ^ 0x6a09e667f3bcc908ULL;
  std::uint64_t h = SplitMix64(s);
  s = h ^ b;
  h = SplitMix64(s);
  s = h ^ c;
  h = SplitMix64(s);
  s = h ^ d;
  return SplitMix64(s);
}

/// Purposes of random streams; each stream is derived from (seed, purpose, index).
enum class Stream : std::uint64_t {
  kLayout = 1,       ///< obstacle, target and spawn placement of an episode
  kSensorNoise = 2,  ///< per-robot sensor noise
  kStress = 3,       ///< per-robot observation-stress noise and dropout
  kPolicyInit = 4,   ///< seeded policy initialisation
  kPerturb = 5,      ///< per-robot perturbations of the transform
  kAction = 6,       ///< stochastic action sampling
};

/// The seed of episode `episode` of a run with seed `run_seed`.
constexpr std::uint64_t EpisodeSeed(std::uint64_t run_seed, std::uint64_t episode) {
  return DeriveSeed(run_seed, 0x45504953ULL /* "EPIS" */, episode);
}

/// xoshiro256++ generator with explicit seeding; copyable so that a stream can be replayed.
class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0) { Seed(seed); }
  Rng(std::uint64_t seed, Stream purpose, std::uint64_t index = 0) {
    Seed(DeriveSeed(seed, static_cast<std::uint64_t>(purpose), index));
  }

  void Seed(std::uint64_t seed);
  std::uint64_t NextU64();
  /// uniform in [0, 1) with 53 random bits
  double Uniform();
  /// uniform in [lo, hi)
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  /// uniform integer in [0, n)
  std::uint64_t Below(std::uint64_t n);
  /// standard normal (Marsaglia polar method; the second value is cached)
  double Normal();

  bool operator==(const Rng&) const = default;

  /// The generator's whole state (for snapshots): four words, the cached normal and its flag.
  struct State {
    std::uint64_t s[4];
    double cached_normal;
    std::uint64_t has_cached;
  };
  State state() const;
  void set_state(const State& state);

 private:
  std::uint64_t s_[4] = {};
  double cached_normal_ = 0.0;
  bool has_cached_ = false;
};

}  // namespace dcada::core
