#include "common/nn/transform.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace dcada::nn {
namespace {

using ConstMatrixMap = Eigen::Map<const Eigen::MatrixXf>;
using ConstVectorMap = Eigen::Map<const Eigen::VectorXf>;
using MatrixMap = Eigen::Map<Eigen::MatrixXf>;
using VectorMap = Eigen::Map<Eigen::VectorXf>;
using LatentVector = Eigen::Matrix<float, Transform::kLatent, 1>;
using HiddenVector = Eigen::Matrix<float, Transform::kHidden, 1>;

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

// d ReLU: zero the upstream gradient where the pre-activation was not positive
template <typename V>
void ReluBackwardInPlace(const V& pre, V& grad) {
  for (Eigen::Index i = 0; i < grad.size(); ++i) grad[i] = pre[i] > 0.0F ? grad[i] : 0.0F;
}

}  // namespace

Transform::Transform(int obs_dim) : obs_dim_(CheckedObsDim(obs_dim)) {
  const Eigen::Index d = obs_dim_;
  off_be_ = Eigen::Index{kLatent} * d;
  off_wh_ = off_be_ + kLatent;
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

std::vector<Transform::Block> Transform::blocks() const {
  const auto at = [](Eigen::Index offset) { return static_cast<int>(offset); };
  return {{"W_e", kLatent, obs_dim_, 0},           {"b_e", kLatent, 1, at(off_be_)},
          {"W_h", kHidden, kLatent, at(off_wh_)},  {"b_h", kHidden, 1, at(off_bh_)},
          {"W_d", obs_dim_, kHidden, at(off_wd_)}, {"b_d", obs_dim_, 1, at(off_bd_)}};
}

struct Transform::Views {
  ConstMatrixMap w_e;
  ConstVectorMap b_e;
  ConstMatrixMap w_h;
  ConstVectorMap b_h;
  ConstMatrixMap w_d;
  ConstVectorMap b_d;
};

Transform::Views Transform::views() const {
  // views into phi_, so that perturbing phi_ perturbs the network
  const Eigen::Index d = obs_dim_;
  const float* p = phi_.data();
  return Views{ConstMatrixMap(p, kLatent, d),
               ConstVectorMap(p + off_be_, kLatent),
               ConstMatrixMap(p + off_wh_, kHidden, kLatent),
               ConstVectorMap(p + off_bh_, kHidden),
               ConstMatrixMap(p + off_wd_, d, kHidden),
               ConstVectorMap(p + off_bd_, d)};
}

void Transform::Apply(const float* obs, float* out) const {
  const Eigen::Index d = obs_dim_;
  const auto [w_e, b_e, w_h, b_h, w_d, b_d] = views();
  const ConstVectorMap o(obs, d);

  // encoder: ReLU(W_e o + b_e)
  z_ = b_e;
  z_.noalias() += w_e * o;
  ReluInPlace(z_);

  // layer norm over the latent units (biased variance), no learned affine; a zero latent stays
  // exactly zero
  const float mean = z_.mean();
  z_.array() -= mean;
  const float var = z_.squaredNorm() / static_cast<float>(kLatent);
  const float std_dev = std::sqrt(var + kLayerNormEps);
  z_ /= std_dev;

  // hidden layer: ReLU(W_h z + b_h)
  h_ = b_h;
  h_.noalias() += w_h * z_;
  ReluInPlace(h_);

  // decoder and residual; with a zero phi delta_ is all (+/-)0, so out == obs exactly
  delta_ = b_d;
  delta_.noalias() += w_d * h_;
  Eigen::Map<Eigen::VectorXf>(out, d) = o + delta_;
}

void Transform::Backward(const float* obs, const float* d_out, Eigen::VectorXf* grad_phi,
                         float* d_obs) const {
  if (grad_phi->size() != phi_.size()) {
    std::string msg = "transform backward: expected grad_phi of size ";
    msg.append(std::to_string(phi_.size()))
        .append(" for obs_dim ")
        .append(std::to_string(obs_dim_))
        .append(", got ")
        .append(std::to_string(grad_phi->size()));
    throw std::invalid_argument(msg);
  }
  const Eigen::Index d = obs_dim_;
  const auto [w_e, b_e, w_h, b_h, w_d, b_d] = views();
  const ConstVectorMap o(obs, d);
  const ConstVectorMap dout(d_out, d);
  float* gp = grad_phi->data();

  // forward again, as in Apply, keeping the pre-activations and the normalised latent
  LatentVector pre_z = b_e;
  pre_z.noalias() += w_e * o;
  LatentVector centred;
  for (Eigen::Index i = 0; i < kLatent; ++i) centred[i] = pre_z[i] > 0.0F ? pre_z[i] : 0.0F;
  const float mean = centred.mean();
  centred.array() -= mean;
  const float var = centred.squaredNorm() / static_cast<float>(kLatent);
  const float std_dev = std::sqrt(var + kLayerNormEps);
  const LatentVector z = centred / std_dev;
  HiddenVector pre_h = b_h;
  pre_h.noalias() += w_h * z;
  HiddenVector h;
  for (Eigen::Index i = 0; i < kHidden; ++i) h[i] = pre_h[i] > 0.0F ? pre_h[i] : 0.0F;

  // decoder and residual: d b_d = d_out, d W_d = d_out h^T
  VectorMap(gp + off_bd_, d) += dout;
  MatrixMap(gp + off_wd_, d, kHidden).noalias() += dout * h.transpose();

  // hidden layer
  HiddenVector dh;
  dh.noalias() = w_d.transpose() * dout;
  ReluBackwardInPlace(pre_h, dh);
  VectorMap(gp + off_bh_, kHidden) += dh;
  MatrixMap(gp + off_wh_, kHidden, kLatent).noalias() += dh * z.transpose();

  // layer norm: dx = (dz - mean(dz) - z mean(dz .* z)) / std
  LatentVector dz;
  dz.noalias() = w_h.transpose() * dh;
  const float mean_dz = dz.mean();
  const float mean_dz_z = dz.dot(z) / static_cast<float>(kLatent);
  LatentVector dz_pre = (dz.array() - mean_dz - z.array() * mean_dz_z) / std_dev;

  // encoder
  ReluBackwardInPlace(pre_z, dz_pre);
  VectorMap(gp + off_be_, kLatent) += dz_pre;
  MatrixMap(gp, kLatent, d).noalias() += dz_pre * o.transpose();

  // input: the residual path plus the encoder; written last, so d_obs may alias obs or d_out
  if (d_obs != nullptr) {
    VectorMap d_o(d_obs, d);
    d_o = dout;
    d_o.noalias() += w_e.transpose() * dz_pre;
  }
}

}  // namespace dcada::nn
