#include "robot_agent/obs_normalizer.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dcada::robot {

ObsNormalizer::ObsNormalizer(int dim)
    : mean_(static_cast<std::size_t>(dim), 0.0), m2_(static_cast<std::size_t>(dim), 0.0) {}

void ObsNormalizer::Reset() {
  count_ = 0;
  std::fill(mean_.begin(), mean_.end(), 0.0);
  std::fill(m2_.begin(), m2_.end(), 0.0);
}

void ObsNormalizer::Update(const float* x) {
  ++count_;
  const double n = static_cast<double>(count_);
  for (std::size_t k = 0; k < mean_.size(); ++k) {
    const double v = x[k];
    const double delta = v - mean_[k];
    mean_[k] += delta / n;
    m2_[k] += delta * (v - mean_[k]);
  }
}

double ObsNormalizer::variance(int k) const {
  if (count_ < 1) return 0.0;
  return m2_[static_cast<std::size_t>(k)] / static_cast<double>(count_);
}

void ObsNormalizer::Normalize(float* x) const {
  const double n = static_cast<double>(std::max<std::int64_t>(count_, 1));
  for (std::size_t k = 0; k < mean_.size(); ++k) {
    const double var = m2_[k] / n;
    const double z = (static_cast<double>(x[k]) - mean_[k]) / std::sqrt(var + kEpsilon);
    // + 0.0F keeps the output canonical (no -0.0), as the transform expects
    x[k] = static_cast<float>(std::clamp(z, -kClip, kClip)) + 0.0F;
  }
}

void ObsNormalizer::SetState(std::int64_t count, const std::vector<double>& mean,
                             const std::vector<double>& m2) {
  if (count < 0 || mean.size() != mean_.size() || m2.size() != m2_.size()) {
    throw std::invalid_argument("observation statistics of another size");
  }
  count_ = count;
  mean_ = mean;
  m2_ = m2;
}

}  // namespace dcada::robot
