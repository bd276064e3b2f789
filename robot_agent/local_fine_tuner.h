#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "common/nn/adam.h"
#include "common/nn/mlp.h"
#include "common/nn/policy.h"
#include "common/nn/tanh_gaussian.h"
#include "common/nn/transform.h"

namespace dcada::robot {

/// Hyperparameters of local fine-tuning (docs/METHODS.md §Hyperparameters; from
/// config::MethodParams).
struct FineTuneParams {
  float learning_rate = 3e-4F;
  float grad_clip = 1.0F;
  double entropy_coef = 0.01;
  int grad_steps = 1;
};

/// Policy-gradient fine-tuning of one robot's transform phi through the frozen policy.
/// It records the rollout's (transform input o_t, pre-tanh action u_t) pairs; given the
/// advantage A = R - b of the rollout's scalar return it minimises
///   L(phi) = -(1/n) sum_t [ A log pi(u_t | g_phi(o_t)) + c H(g_phi(o_t)) ]
/// (REINFORCE with a baseline, and the entropy bonus c of the pre-tanh Gaussian) with Adam
/// and global-norm clipping. The gradient chains Mlp::Backward (d/d o_hat) into
/// Transform::Backward (d/d phi); the policy's weights never change.
class LocalFineTuner {
 public:
  /// `num_params` is the transform's parameter count (the Adam state's size).
  LocalFineTuner(const nn::Policy& policy, int num_params, const FineTuneParams& params);

  /// Forgets the recorded rollout.
  void Clear();
  /// Records one step: the transform's input (obs_dim floats) and the pre-tanh sample.
  void Record(const float* transform_input, const Eigen::Vector2f& u);
  int size() const { return static_cast<int>(u_.size() / 2); }

  /// L(phi) of the recorded rollout for `transform`'s current phi (in double).
  double Loss(const nn::Transform& transform, double advantage) const;
  /// d L / d phi into `grad` (resized to num_params); returns L.
  double Gradient(const nn::Transform& transform, double advantage, Eigen::VectorXf* grad) const;
  /// grad_steps Adam steps on transform's phi with the clipped gradient of L; a step whose
  /// gradient is not finite is skipped. Returns the number of steps applied.
  int Update(nn::Transform* transform, double advantage);

  /// Resets the optimiser state (a new run).
  void ResetOptimizer();
  const nn::Adam& adam() const { return adam_; }
  /// Restores a saved optimiser state (nn::Adam::SetState).
  void SetOptimizerState(std::int64_t step, const Eigen::VectorXf& m, const Eigen::VectorXf& v) {
    adam_.SetState(step, m, v);
  }

 private:
  // forward pass of the recorded batch through g_phi and the policy MLP into x_ and y_
  void ForwardBatch(const nn::Transform& transform) const;

  nn::PolicyArch arch_;
  nn::Mlp mlp_;
  FineTuneParams params_;
  nn::Adam adam_;
  int num_params_;
  std::vector<float> inputs_;  // obs_dim per recorded step
  std::vector<float> u_;       // 2 per recorded step
  // scratch (mutable: Loss and Gradient are logically const)
  mutable Eigen::MatrixXf x_, y_, dy_, dx_;
  mutable nn::MlpCache cache_;
  mutable Eigen::VectorXf grad_theta_;
  Eigen::VectorXf grad_phi_;
};

}  // namespace dcada::robot
