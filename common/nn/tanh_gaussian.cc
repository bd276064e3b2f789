#include "common/nn/tanh_gaussian.h"

#include <cmath>
#include <numbers>

namespace dcada::nn {
namespace {

constexpr double kHalfLog2Pi = 0.91893853320467274178;  // 0.5 log(2 pi)
constexpr double kHalfLog2PiE = kHalfLog2Pi + 0.5;      // 0.5 log(2 pi e)

// log(1 + exp(x)) without overflow or loss of precision
double Softplus(double x) {
  return x > 0.0 ? x + std::log1p(std::exp(-x)) : std::log1p(std::exp(x));
}

// log(1 - tanh(u)^2), stable for large |u| where the naive form rounds to log(0)
double LogOneMinusTanhSquared(double u) {
  return 2.0 * (std::numbers::ln2 - u - Softplus(-2.0 * u));
}

}  // namespace

double LogProb(const Eigen::Vector2f& u, const Eigen::Vector2f& mean,
               const Eigen::Vector2f& log_std) {
  double sum = 0.0;
  for (Eigen::Index j = 0; j < 2; ++j) {
    const double uj = u[j];
    const double ls = log_std[j];
    const double z = (uj - double{mean[j]}) * std::exp(-ls);
    sum += -0.5 * z * z - ls - kHalfLog2Pi - LogOneMinusTanhSquared(uj);
  }
  return sum;
}

LogProbGrad LogProbGradient(const Eigen::Vector2f& u, const Eigen::Vector2f& mean,
                            const Eigen::Vector2f& log_std) {
  LogProbGrad g;
  for (Eigen::Index j = 0; j < 2; ++j) {
    const double inv_sigma = std::exp(-double{log_std[j]});
    const double z = (double{u[j]} - double{mean[j]}) * inv_sigma;
    g.d_mean[j] = static_cast<float>(z * inv_sigma);
    g.d_log_std[j] = static_cast<float>(z * z - 1.0);
  }
  return g;
}

double Entropy(const Eigen::Vector2f& log_std) {
  return double{log_std[0]} + double{log_std[1]} + 2.0 * kHalfLog2PiE;
}

Eigen::Vector2f EntropyGradient(const Eigen::Vector2f&) { return Eigen::Vector2f::Ones(); }

TanhSample Sample(const Eigen::Vector2f& mean, const Eigen::Vector2f& log_std, core::Rng& rng) {
  TanhSample s;
  for (Eigen::Index j = 0; j < 2; ++j) {
    const double n = rng.Normal();
    s.u[j] = static_cast<float>(double{mean[j]} + std::exp(double{log_std[j]}) * n);
    s.action[j] = std::tanh(s.u[j]);
  }
  return s;
}

Eigen::Vector2f ClampLogStd(const Eigen::Vector2f& raw, float lo, float hi) {
  Eigen::Vector2f out;
  for (Eigen::Index j = 0; j < 2; ++j) out[j] = raw[j] < lo ? lo : (raw[j] > hi ? hi : raw[j]);
  return out;
}

void MaskClampedGrad(const Eigen::Vector2f& raw, float lo, float hi, Eigen::Vector2f* grad) {
  for (Eigen::Index j = 0; j < 2; ++j) {
    if (raw[j] < lo || raw[j] > hi) (*grad)[j] = 0.0F;
  }
}

}  // namespace dcada::nn
