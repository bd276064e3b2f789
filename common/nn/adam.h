#pragma once

#include <Eigen/Core>
#include <cstdint>

namespace dcada::nn {

/// Adam optimiser over one flat parameter vector (gradient descent). Per coordinate, in float,
/// step t = step_count() after the increment:
///   m = beta1 m + (1 - beta1) g,   v = beta2 v + (1 - beta2) g^2
///   p -= lr (m / c1) / (sqrt(v / c2) + eps),   c_i = 1 - beta_i^t (in double, rounded to float)
/// The moments start at zero. The whole state is a value: copies are independent, compare with
/// ==, and can be saved and restored through the accessors and SetState.
class Adam {
 public:
  /// num_params >= 0, lr >= 0, 0 <= beta1, beta2 < 1, eps >= 0, all finite
  /// (std::invalid_argument otherwise).
  Adam(int num_params, float lr, float beta1 = 0.9F, float beta2 = 0.999F, float eps = 1e-8F);

  /// One update of `params` (size num_params()) with the gradient `grad` of the loss to minimise.
  void Step(Eigen::VectorXf* params, const Eigen::VectorXf& grad);

  int num_params() const { return static_cast<int>(m_.size()); }
  float lr() const { return lr_; }
  /// Changes the learning rate of the following steps (e.g. a schedule); lr >= 0 and finite.
  void set_lr(float lr);
  float beta1() const { return beta1_; }
  float beta2() const { return beta2_; }
  float eps() const { return eps_; }

  /// Number of Step calls so far (the t of the bias correction).
  std::int64_t step_count() const { return step_; }
  const Eigen::VectorXf& first_moment() const { return m_; }
  const Eigen::VectorXf& second_moment() const { return v_; }
  /// Restores a saved state: step >= 0, sizes num_params(), v >= 0 (std::invalid_argument).
  void SetState(std::int64_t step, const Eigen::VectorXf& m, const Eigen::VectorXf& v);

  /// Exact equality of hyperparameters and state.
  bool operator==(const Adam& other) const;

 private:
  float lr_, beta1_, beta2_, eps_;
  std::int64_t step_ = 0;
  Eigen::VectorXf m_, v_;
};

/// Global L2-norm clipping: if max_norm > 0 and the norm of `grad` exceeds it, scales `grad` by
/// max_norm / norm. Returns the norm before clipping (summed in double). max_norm <= 0 disables
/// clipping; a non-finite norm leaves `grad` untouched (the caller should skip that step).
float ClipGradNorm(Eigen::VectorXf* grad, float max_norm);

}  // namespace dcada::nn
