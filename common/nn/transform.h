#pragma once

#include <Eigen/Core>
#include <cstdint>

namespace dcada::nn {

/// Observation transform g_phi (SPEC §4), a residual bottleneck with LayerNorm:
///   z     = LayerNorm(ReLU(W_e o + b_e))   d -> latent (32), LayerNorm gain g and bias beta
///   h     = ReLU(W_h z + b_h)              latent -> hidden (32)
///   o_hat = o + (W_d h + b_d)              hidden -> d
/// All parameters live in one flat vector phi (the unit of perturbation); a zero phi is the
/// exact identity. Layout of phi: W_e (col-major latent x d), b_e, g, beta, W_h, b_h, W_d, b_d.
class Transform {
 public:
  static constexpr int kLatent = 32;
  static constexpr int kHidden = 32;
  static constexpr float kLayerNormEps = 1e-5F;

  explicit Transform(int obs_dim);

  int obs_dim() const { return obs_dim_; }
  /// Number of parameters: latent*d + latent + 2*latent + hidden*latent + hidden + d*hidden + d.
  int num_params() const { return static_cast<int>(phi_.size()); }

  const Eigen::VectorXf& params() const { return phi_; }
  /// Replaces phi; the size must equal num_params() (std::invalid_argument otherwise).
  void set_params(const Eigen::VectorXf& phi);
  Eigen::VectorXf& mutable_params() { return phi_; }

  /// o_hat = g_phi(o) for one observation of length obs_dim; allocation-free.
  void Apply(const float* obs, float* out) const;

 private:
  int obs_dim_;
  Eigen::VectorXf phi_;
  // scratch for Apply (mutable: Apply is logically const)
  mutable Eigen::VectorXf z_, h_, delta_;
};

}  // namespace dcada::nn
