#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace dcada::nn {

/// Observation transform g_phi (docs/METHODS.md §Transform), a residual bottleneck with a
/// LayerNorm that has no learned affine (no gain, no bias):
///   x     = ReLU(W_e o + b_e)              d -> latent (32)
///   z     = (x - mean(x)) / sqrt(var(x) + eps)
///   h     = ReLU(W_h z + b_h)              latent -> hidden (32)
///   o_hat = o + (W_d h + b_d)              hidden -> d
/// All parameters live in one flat vector phi (the unit of perturbation); a zero phi is the
/// exact identity. Layout of phi (blocks()): W_e (col-major latent x d), b_e, W_h (col-major
/// hidden x latent), b_h, W_d (col-major d x hidden), b_d. The LayerNorm uses the biased variance
/// over the latent units.
///
/// Inputs are expected canonical: finite and without -0.0 (the simulator guarantees this). With a
/// zero phi the output then equals the input bit for bit; a -0.0 input would come out as +0.0.
/// Apply writes into per-instance scratch, so one instance must be used from one thread at a time.
class Transform {
 public:
  static constexpr int kLatent = 32;
  static constexpr int kHidden = 32;
  static constexpr float kLayerNormEps = 1e-5F;

  explicit Transform(int obs_dim);

  int obs_dim() const { return obs_dim_; }
  /// Number of parameters: latent*d + latent + hidden*latent + hidden + d*hidden + d.
  int num_params() const { return static_cast<int>(phi_.size()); }

  /// One block of phi: a weight matrix (rows x cols, col-major) or a bias vector (rows x 1).
  struct Block {
    const char* name;  ///< W_e, b_e, W_h, b_h, W_d or b_d
    int rows, cols;
    int offset;  ///< index of its first value in phi
    int size() const { return rows * cols; }
  };
  /// The blocks of phi in layout order; they tile [0, num_params()) without gaps.
  std::vector<Block> blocks() const;

  const Eigen::VectorXf& params() const { return phi_; }
  /// Replaces phi; the size must equal num_params() (std::invalid_argument otherwise).
  void set_params(const Eigen::VectorXf& phi);
  Eigen::VectorXf& mutable_params() { return phi_; }

  /// o_hat = g_phi(o) for one observation of length obs_dim; allocation-free. `out` may be the
  /// same buffer as `obs` (in place) but must not otherwise overlap it.
  void Apply(const float* obs, float* out) const;

  /// Back-propagation through g_phi for one observation: given d_out = d loss / d o_hat (length
  /// obs_dim), ADDS d loss / d phi to `grad_phi` (size num_params(), the layout of params();
  /// std::invalid_argument otherwise) and, unless `d_obs` is nullptr, writes d loss / d obs
  /// (length obs_dim) to it. Recomputes the forward pass of Apply; allocation-free. The gradient
  /// of ReLU at 0 is 0 (so at phi = 0 only b_d gets a gradient). `d_obs` may be the same buffer
  /// as `obs` or `d_out` but must not otherwise overlap them.
  void Backward(const float* obs, const float* d_out, Eigen::VectorXf* grad_phi,
                float* d_obs = nullptr) const;

 private:
  int obs_dim_;
  // offsets of the blocks of phi_, in layout order
  Eigen::Index off_be_, off_wh_, off_bh_, off_wd_, off_bd_;
  // read-only maps of the parameter blocks inside phi_ (defined in transform.cc)
  struct Views;
  Views views() const;
  Eigen::VectorXf phi_;
  // scratch for Apply (mutable: Apply is logically const)
  mutable Eigen::VectorXf z_, h_, delta_;
};

}  // namespace dcada::nn
