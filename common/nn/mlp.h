#pragma once

#include <Eigen/Core>
#include <vector>

#include "common/core/rng.h"
#include "common/nn/policy.h"

namespace dcada::nn {

/// What Mlp::Forward keeps for Mlp::Backward: the input of every layer for one batch.
/// inputs[0] is a copy of the batch x; inputs[k] (k >= 1) is the ReLU output of layer k - 1.
/// Reusing one cache for batches of the same size does not reallocate its matrices.
struct MlpCache {
  std::vector<Eigen::MatrixXf> inputs;  ///< inputs[k] is [sizes[k] x batch]
};

/// Dense MLP: ReLU hidden layers and a linear output layer, float32, trainable.
///
/// All parameters live in one flat vector (the unit the optimiser updates). For layers
/// k = 0 .. num_layers() - 1 in order, with in = sizes[k] and out = sizes[k + 1], it holds
///   W_k  [out x in], column-major (entry (r, c) at weight_offset(k) + c * out + r), then
///   b_k  [out]       (entry r at bias_offset(k) + r),
/// so weight_offset(0) = 0, bias_offset(k) = weight_offset(k) + out * in and
/// weight_offset(k + 1) = bias_offset(k) + out. Gradients use the same layout.
///
/// Forward and Backward are const, keep no scratch in the instance and are single-threaded
/// (Eigen without OpenMP), so on one machine the same inputs give bit-identical outputs and
/// gradients. A batch is computed with matrix-matrix products, which sum in another order than
/// Policy's matrix-vector products: the two agree to rounding (about 1e-7), not bit for bit.
class Mlp {
 public:
  /// Layer widths from input to output, e.g. {73, 256, 256, 4}: at least two, each >= 1
  /// (std::invalid_argument otherwise). Parameters start at zero.
  explicit Mlp(std::vector<int> sizes);

  const std::vector<int>& sizes() const { return sizes_; }
  int input_dim() const { return sizes_.front(); }
  int output_dim() const { return sizes_.back(); }
  /// Number of weight layers, sizes().size() - 1.
  int num_layers() const { return static_cast<int>(sizes_.size()) - 1; }
  int num_params() const { return static_cast<int>(params_.size()); }
  /// Offsets of W_k and b_k in the flat vector (see the class comment).
  Eigen::Index weight_offset(int layer) const;
  Eigen::Index bias_offset(int layer) const;

  const Eigen::VectorXf& params() const { return params_; }
  Eigen::VectorXf& mutable_params() { return params_; }
  /// Replaces the parameters; the size must equal num_params() (std::invalid_argument otherwise).
  void set_params(const Eigen::VectorXf& params);

  /// Glorot-uniform weights U(-l, l) with l = sqrt(6 / (in + out)), drawn layer by layer in
  /// row-major order; the last layer's weights are multiplied by last_layer_scale; zero biases.
  void InitGlorot(core::Rng& rng, float last_layer_scale);

  /// y = f(x) for a batch x [input_dim x B] (B >= 1), y [output_dim x B]. Fills `cache` for
  /// Backward (nullptr: forward only). `y` must not alias `x`.
  void Forward(const Eigen::MatrixXf& x, MlpCache* cache, Eigen::MatrixXf* y) const;

  /// Back-propagates dy = d loss / d y [output_dim x B] through the batch cached by Forward:
  /// ADDS d loss / d params to `grad` (size num_params(), same layout as params()) and, unless
  /// `dx` is nullptr, writes d loss / d x [input_dim x B] to it. The gradient of ReLU at 0 is 0.
  /// Allocates its per-layer temporaries (as Eigen's matrix products allocate their workspace).
  void Backward(const MlpCache& cache, const Eigen::MatrixXf& dy, Eigen::VectorXf* grad,
                Eigen::MatrixXf* dx) const;

  /// The MLP {obs_dim, hidden, hidden, 2 * action_dim} of a policy: output rows 0 .. 1 are the
  /// mean head, rows 2 .. 3 the raw (unclamped) log-std head. Exact copy of the weights.
  static Mlp FromPolicy(const Policy& policy);
  /// The inverse of FromPolicy: sizes() must be {obs_dim, hidden, hidden, 2 * action_dim} of
  /// `arch` (std::invalid_argument otherwise). The policy then clamps the log-std rows.
  Policy ToPolicy(const PolicyArch& arch) const;

 private:
  std::vector<int> sizes_;
  std::vector<Eigen::Index> weight_offsets_;  // one per layer, then the total size
  Eigen::VectorXf params_;
};

}  // namespace dcada::nn
