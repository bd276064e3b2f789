#include "common/nn/transform.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace dcada::nn {
namespace {

using ConstMatrixMap = Eigen::Map<const Eigen::MatrixXf>;
using ConstVectorMap = Eigen::Map<const Eigen::VectorXf>;

int CheckedObsDim(int obs_dim) {
  if (obs_dim < 1) {
    throw std::invalid_argument("transform obs_dim must be >= 1, got " + std::to_string(obs_dim));
  }
  return obs_dim;
}

// ReLU in place. A plain loop (which the compiler vectorises) rather than cwiseMax(0): Eigen's
// AVX-512 max packet trips a false -Wmaybe-uninitialized in GCC 12 (GCC bug 105593).
void ReluInPlace(Eigen::VectorXf& v) {
  for (Eigen::Index i = 0; i < v.size(); ++i) v[i] = v[i] > 0.0F ? v[i] : 0.0F;
}

}  // namespace

Transform::Transform(int obs_dim) : obs_dim_(CheckedObsDim(obs_dim)) {
  const Eigen::Index d = obs_dim_;
  off_be_ = Eigen::Index{kLatent} * d;
  off_g_ = off_be_ + kLatent;
  off_beta_ = off_g_ + kLatent;
  off_wh_ = off_beta_ + kLatent;
  off_bh_ = off_wh_ + Eigen::Index{kHidden} * kLatent;
  off_wd_ = off_bh_ + kHidden;
  off_bd_ = off_wd_ + d * kHidden;
  phi_ = Eigen::VectorXf::Zero(off_bd_ + d);
  z_ = Eigen::VectorXf::Zero(kLatent);
  h_ = Eigen::VectorXf::Zero(kHidden);
  delta_ = Eigen::VectorXf::Zero(d);
}

void Transform::set_params(const Eigen::VectorXf& phi) {
  if (phi.size() != phi_.size()) {
    throw std::invalid_argument("transform params: expected " + std::to_string(phi_.size()) +
                                " values for obs_dim " + std::to_string(obs_dim_) + ", got " +
                                std::to_string(phi.size()));
  }
  phi_ = phi;
}

void Transform::Apply(const float* obs, float* out) const {
  // views into phi_, so that perturbing phi_ perturbs the network
  const Eigen::Index d = obs_dim_;
  const float* p = phi_.data();
  const ConstMatrixMap w_e(p, kLatent, d);
  const ConstVectorMap b_e(p + off_be_, kLatent);
  const ConstVectorMap g(p + off_g_, kLatent);
  const ConstVectorMap beta(p + off_beta_, kLatent);
  const ConstMatrixMap w_h(p + off_wh_, kHidden, kLatent);
  const ConstVectorMap b_h(p + off_bh_, kHidden);
  const ConstMatrixMap w_d(p + off_wd_, d, kHidden);
  const ConstVectorMap b_d(p + off_bd_, d);
  const ConstVectorMap o(obs, d);

  // encoder: ReLU(W_e o + b_e)
  z_ = b_e;
  z_.noalias() += w_e * o;
  ReluInPlace(z_);

  // layer norm over the latent units (biased variance)
  const float mean = z_.mean();
  z_.array() -= mean;
  const float var = z_.squaredNorm() / static_cast<float>(kLatent);
  const float std_dev = std::sqrt(var + kLayerNormEps);
  z_ = (z_.array() / std_dev * g.array() + beta.array()).matrix();

  // hidden layer: ReLU(W_h z + b_h)
  h_ = b_h;
  h_.noalias() += w_h * z_;
  ReluInPlace(h_);

  // decoder and residual; with a zero phi delta_ is all (+/-)0, so out == obs exactly
  delta_ = b_d;
  delta_.noalias() += w_d * h_;
  Eigen::Map<Eigen::VectorXf>(out, d) = o + delta_;
}

}  // namespace dcada::nn
