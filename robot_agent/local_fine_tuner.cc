#include "robot_agent/local_fine_tuner.h"

#include <cmath>

namespace dcada::robot {

LocalFineTuner::LocalFineTuner(const nn::Policy& policy, int num_params,
                               const FineTuneParams& params)
    : arch_(policy.arch()),
      mlp_(nn::Mlp::FromPolicy(policy)),
      params_(params),
      adam_(num_params, params.learning_rate),
      num_params_(num_params),
      grad_theta_(Eigen::VectorXf::Zero(mlp_.num_params())),
      grad_phi_(Eigen::VectorXf::Zero(num_params)) {}

void LocalFineTuner::Clear() {
  inputs_.clear();
  u_.clear();
}

void LocalFineTuner::Record(const float* transform_input, const Eigen::Vector2f& u) {
  inputs_.insert(inputs_.end(), transform_input, transform_input + arch_.obs_dim);
  u_.push_back(u[0]);
  u_.push_back(u[1]);
}

void LocalFineTuner::ResetOptimizer() { adam_ = nn::Adam(num_params_, params_.learning_rate); }

void LocalFineTuner::ForwardBatch(const nn::Transform& transform) const {
  // o_hat_t = g_phi(o_t), one column per step, then the policy MLP on the batch
  const Eigen::Index n = size();
  const auto d = static_cast<std::size_t>(arch_.obs_dim);
  x_.resize(arch_.obs_dim, n);
  for (Eigen::Index t = 0; t < n; ++t) {
    transform.Apply(inputs_.data() + static_cast<std::size_t>(t) * d, x_.col(t).data());
  }
  mlp_.Forward(x_, &cache_, &y_);
}

double LocalFineTuner::Loss(const nn::Transform& transform, double advantage) const {
  if (size() == 0) return 0.0;
  ForwardBatch(transform);
  double sum = 0.0;
  for (Eigen::Index t = 0; t < y_.cols(); ++t) {
    const auto k = static_cast<std::size_t>(2 * t);
    const Eigen::Vector2f u(u_[k], u_[k + 1]);
    const Eigen::Vector2f mean(y_(0, t), y_(1, t));
    const Eigen::Vector2f raw(y_(2, t), y_(3, t));
    const Eigen::Vector2f log_std = nn::ClampLogStd(raw, arch_.log_std_min, arch_.log_std_max);
    sum += advantage * nn::LogProb(u, mean, log_std) + params_.entropy_coef * nn::Entropy(log_std);
  }
  return -sum / static_cast<double>(y_.cols());
}

double LocalFineTuner::Gradient(const nn::Transform& transform, double advantage,
                                Eigen::VectorXf* grad) const {
  grad->setZero(num_params_);
  if (size() == 0) return 0.0;
  ForwardBatch(transform);
  const Eigen::Index n = y_.cols();
  const double inv_n = 1.0 / static_cast<double>(n);

  // d L / d (mean, raw log-std) per step; the clamp is flat outside its bounds
  dy_.resize(y_.rows(), n);
  double sum = 0.0;
  for (Eigen::Index t = 0; t < n; ++t) {
    const auto k = static_cast<std::size_t>(2 * t);
    const Eigen::Vector2f u(u_[k], u_[k + 1]);
    const Eigen::Vector2f mean(y_(0, t), y_(1, t));
    const Eigen::Vector2f raw(y_(2, t), y_(3, t));
    const Eigen::Vector2f log_std = nn::ClampLogStd(raw, arch_.log_std_min, arch_.log_std_max);
    sum += advantage * nn::LogProb(u, mean, log_std) + params_.entropy_coef * nn::Entropy(log_std);
    const nn::LogProbGrad g = nn::LogProbGradient(u, mean, log_std);
    const Eigen::Vector2f ent = nn::EntropyGradient(log_std);
    Eigen::Vector2f d_ls;
    for (Eigen::Index j = 0; j < 2; ++j) {
      d_ls[j] = static_cast<float>(
          -inv_n * (advantage * double{g.d_log_std[j]} + params_.entropy_coef * double{ent[j]}));
      dy_(j, t) = static_cast<float>(-inv_n * advantage * double{g.d_mean[j]});
    }
    nn::MaskClampedGrad(raw, arch_.log_std_min, arch_.log_std_max, &d_ls);
    dy_(2, t) = d_ls[0];
    dy_(3, t) = d_ls[1];
  }

  // through the frozen policy to its input o_hat, then through the transform to phi
  grad_theta_.setZero();
  mlp_.Backward(cache_, dy_, &grad_theta_, &dx_);
  const auto d = static_cast<std::size_t>(arch_.obs_dim);
  for (Eigen::Index t = 0; t < n; ++t) {
    transform.Backward(inputs_.data() + static_cast<std::size_t>(t) * d, dx_.col(t).data(), grad);
  }
  return -sum / static_cast<double>(n);
}

int LocalFineTuner::Update(nn::Transform* transform, double advantage) {
  int applied = 0;
  for (int s = 0; s < params_.grad_steps; ++s) {
    Gradient(*transform, advantage, &grad_phi_);
    const float norm = nn::ClipGradNorm(&grad_phi_, params_.grad_clip);
    if (!std::isfinite(norm)) continue;
    adam_.Step(&transform->mutable_params(), grad_phi_);
    ++applied;
  }
  return applied;
}

}  // namespace dcada::robot
