#pragma once

#include <cstddef>
#include <optional>
#include <vector>

namespace dcada::sweep {

/// The CDF of Student's t distribution with dof > 0 degrees of freedom (through the regularised
/// incomplete beta function).
double StudentTCdf(double t, double dof);

/// The p-quantile of Student's t distribution, 0 < p < 1, dof > 0 (the CDF inverted by
/// bisection to double precision). StudentTQuantile(0.975, 4) = 2.7764451...
double StudentTQuantile(double p, double dof);

/// A mean with a two-sided confidence interval.
struct Interval {
  std::size_t n = 0;
  double mean = 0.0;
  double lo = 0.0;
  double hi = 0.0;
};

/// The t-interval of the mean of values: mean +- t_{(1+level)/2, n-1} s / sqrt(n), s the sample
/// standard deviation. Needs n >= 2 (nullopt otherwise).
std::optional<Interval> TInterval(const std::vector<double>& values, double level = 0.95);

/// The median (the mean of the two middle values for an even count); nullopt when empty.
std::optional<double> Median(std::vector<double> values);

}  // namespace dcada::sweep
