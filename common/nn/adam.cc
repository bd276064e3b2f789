#include "common/nn/adam.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace dcada::nn {
namespace {

void Require(bool ok, const char* what, double value) {
  if (!ok) {
    std::string msg = "adam: ";
    msg.append(what).append(", got ").append(std::to_string(value));
    throw std::invalid_argument(msg);
  }
}

void CheckLr(float lr) {
  Require(std::isfinite(lr) && lr >= 0.0F, "lr must be finite and >= 0", lr);
}

}  // namespace

Adam::Adam(int num_params, float lr, float beta1, float beta2, float eps)
    : lr_(lr), beta1_(beta1), beta2_(beta2), eps_(eps) {
  Require(num_params >= 0, "num_params must be >= 0", num_params);
  CheckLr(lr);
  Require(beta1 >= 0.0F && beta1 < 1.0F, "beta1 must be in [0, 1)", beta1);
  Require(beta2 >= 0.0F && beta2 < 1.0F, "beta2 must be in [0, 1)", beta2);
  Require(std::isfinite(eps) && eps >= 0.0F, "eps must be finite and >= 0", eps);
  m_ = Eigen::VectorXf::Zero(num_params);
  v_ = Eigen::VectorXf::Zero(num_params);
}

void Adam::set_lr(float lr) {
  CheckLr(lr);
  lr_ = lr;
}

void Adam::Step(Eigen::VectorXf* params, const Eigen::VectorXf& grad) {
  if (params->size() != m_.size() || grad.size() != m_.size()) {
    std::string msg = "adam step: expected params and grad of size ";
    msg.append(std::to_string(m_.size()))
        .append(", got ")
        .append(std::to_string(params->size()))
        .append(" and ")
        .append(std::to_string(grad.size()));
    throw std::invalid_argument(msg);
  }
  ++step_;
  const auto t = static_cast<double>(step_);
  const auto c1 = static_cast<float>(1.0 - std::pow(double{beta1_}, t));
  const auto c2 = static_cast<float>(1.0 - std::pow(double{beta2_}, t));

  // moments, then the bias-corrected descent step; a plain loop, because Eigen's AVX-512 sqrt
  // packet trips a false -Wmaybe-uninitialized in GCC 12 (GCC bug 105593)
  const float a1 = 1.0F - beta1_;
  const float a2 = 1.0F - beta2_;
  float* p = params->data();
  float* m = m_.data();
  float* v = v_.data();
  const float* g = grad.data();
  for (Eigen::Index i = 0; i < m_.size(); ++i) {
    m[i] = beta1_ * m[i] + a1 * g[i];
    v[i] = beta2_ * v[i] + a2 * (g[i] * g[i]);
    p[i] -= lr_ * (m[i] / c1) / (std::sqrt(v[i] / c2) + eps_);
  }
}

void Adam::SetState(std::int64_t step, const Eigen::VectorXf& m, const Eigen::VectorXf& v) {
  Require(step >= 0, "step must be >= 0", static_cast<double>(step));
  Require(m.size() == m_.size(), "first moment has the wrong size", static_cast<double>(m.size()));
  Require(v.size() == v_.size(), "second moment has the wrong size", static_cast<double>(v.size()));
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    Require(v[i] >= 0.0F, "second moment entries must be >= 0", v[i]);
  }
  step_ = step;
  m_ = m;
  v_ = v;
}

bool Adam::operator==(const Adam& other) const {
  return lr_ == other.lr_ && beta1_ == other.beta1_ && beta2_ == other.beta2_ &&
         eps_ == other.eps_ && step_ == other.step_ && m_.size() == other.m_.size() &&
         m_ == other.m_ && v_ == other.v_;
}

float ClipGradNorm(Eigen::VectorXf* grad, float max_norm) {
  const double norm = std::sqrt(grad->cast<double>().squaredNorm());
  if (max_norm > 0.0F && std::isfinite(norm) && norm > double{max_norm}) {
    *grad *= static_cast<float>(double{max_norm} / norm);
  }
  return static_cast<float>(norm);
}

}  // namespace dcada::nn
