#pragma once

#include <cmath>
#include <cstdint>

namespace dcada::train {

/// Running mean and variance (Welford / parallel merge), deterministic for a given update order.
class RunningMeanVar {
 public:
  void Add(double x) {
    ++count_;
    const double delta = x - mean_;
    mean_ += delta / static_cast<double>(count_);
    m2_ += delta * (x - mean_);
  }
  double mean() const { return mean_; }
  double variance() const { return count_ > 1 ? m2_ / static_cast<double>(count_ - 1) : 1.0; }
  double stddev() const { return std::sqrt(variance()); }
  std::int64_t count() const { return count_; }

 private:
  std::int64_t count_ = 0;
  double mean_ = 0.0;
  double m2_ = 0.0;
};

}  // namespace dcada::train
