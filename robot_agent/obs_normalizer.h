#pragma once

#include <cstdint>
#include <vector>

namespace dcada::robot {

/// Online per-feature mean/variance normalisation of one robot's own observations (the
/// obs_norm baseline). Welford updates in double; the current observation is included before it
/// is normalised: x_hat = clip((x - mean) / sqrt(var + eps), -clip, clip) with the population
/// variance. A feature that has not varied (var = 0) maps to 0.
class ObsNormalizer {
 public:
  static constexpr double kEpsilon = 1e-8;
  static constexpr double kClip = 10.0;

  explicit ObsNormalizer(int dim);

  /// Forgets every observation (a new run).
  void Reset();
  /// Adds one observation of length dim().
  void Update(const float* x);
  /// Normalises x (length dim()) in place with the current statistics.
  void Normalize(float* x) const;

  int dim() const { return static_cast<int>(mean_.size()); }
  std::int64_t count() const { return count_; }
  const std::vector<double>& mean() const { return mean_; }
  /// Population variance of feature k (0 before two observations).
  double variance(int k) const;
  /// The sums of squared deviations (Welford's M2), for snapshots.
  const std::vector<double>& m2() const { return m2_; }
  /// Restores saved statistics (sizes dim(), count >= 0; std::invalid_argument otherwise).
  void SetState(std::int64_t count, const std::vector<double>& mean, const std::vector<double>& m2);

 private:
  std::int64_t count_ = 0;
  std::vector<double> mean_;
  std::vector<double> m2_;
};

}  // namespace dcada::robot
