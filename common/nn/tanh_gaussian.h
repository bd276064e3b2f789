#pragma once

#include <Eigen/Core>

#include "common/core/rng.h"

namespace dcada::nn {

// Helpers for the policy's tanh-squashed diagonal Gaussian over the 2-D action
// (docs/PRETRAINING.md §Policy):
// u ~ N(mean, diag(sigma^2)) with sigma = exp(log_std), action = tanh(u). Inputs and gradients
// are float (as the networks produce and consume them); every value is computed in double and
// log-probabilities and entropies are returned in double.
//
// A2C scores the stored pre-tanh sample u, so u is held fixed in every gradient here (no
// reparameterisation). log_std is expected already clamped (ClampLogStd); chain its gradient
// back to the raw head output with MaskClampedGrad.

/// d log pi / d (mean, log_std) for a fixed u.
struct LogProbGrad {
  Eigen::Vector2f d_mean;     ///< (u - mean) / sigma^2
  Eigen::Vector2f d_log_std;  ///< ((u - mean) / sigma)^2 - 1
};

/// A sample of the squashed Gaussian.
struct TanhSample {
  Eigen::Vector2f u;       ///< pre-tanh sample, what LogProb scores
  Eigen::Vector2f action;  ///< tanh(u), in [-1, 1]
};

/// log pi(tanh(u)) of the action, by the change of variables from the pre-tanh sample u:
///   sum_j [ -0.5 ((u_j - mean_j) / sigma_j)^2 - log_std_j - 0.5 log(2 pi) - log(1 - tanh^2 u_j) ]
/// with log(1 - tanh^2 u) = 2 (log 2 - u - softplus(-2 u)), finite for any finite u.
double LogProb(const Eigen::Vector2f& u, const Eigen::Vector2f& mean,
               const Eigen::Vector2f& log_std);

/// Gradient of LogProb w.r.t. mean and log_std (the tanh term does not depend on them).
LogProbGrad LogProbGradient(const Eigen::Vector2f& u, const Eigen::Vector2f& mean,
                            const Eigen::Vector2f& log_std);

/// Entropy of the pre-tanh Gaussian, sum_j (log_std_j + 0.5 log(2 pi e)). The entropy of the
/// squashed distribution has no closed form; this is the standard surrogate for regularisation.
double Entropy(const Eigen::Vector2f& log_std);

/// d Entropy / d log_std: one per dimension.
Eigen::Vector2f EntropyGradient(const Eigen::Vector2f& log_std);

/// u = mean + sigma * n with n ~ N(0, I) drawn from `rng` (dimension 0 first), computed in
/// double and rounded to float; action = tanh(u) in float, as Policy::Act squashes the mean.
TanhSample Sample(const Eigen::Vector2f& mean, const Eigen::Vector2f& log_std, core::Rng& rng);

/// The policy's log-std clamp: each entry limited to [lo, hi] (PolicyArch::log_std_min/max).
Eigen::Vector2f ClampLogStd(const Eigen::Vector2f& raw, float lo, float hi);

/// Chains a gradient w.r.t. the clamped log-std back to the raw head output: zeroes grad[j]
/// where raw[j] < lo or raw[j] > hi (the clamp is flat there); at the bounds it passes.
void MaskClampedGrad(const Eigen::Vector2f& raw, float lo, float hi, Eigen::Vector2f* grad);

}  // namespace dcada::nn
