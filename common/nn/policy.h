#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace dcada::nn {

using Vector = Eigen::VectorXf;
using Matrix = Eigen::MatrixXf;  // column-major

/// A named dense tensor, the unit of a checkpoint (row-major data for matrices).
struct NamedTensor {
  std::string name;
  std::vector<int> shape;
  std::vector<float> data;
  bool operator==(const NamedTensor&) const = default;
};

/// Architecture of the shared policy.
struct PolicyArch {
  int obs_dim = 0;
  int hidden = 256;  ///< two hidden layers of this width, ReLU
  int action_dim = 2;
  float log_std_min = -5.0F;
  float log_std_max = 2.0F;
  bool operator==(const PolicyArch&) const = default;
};

/// Output of one forward pass.
struct PolicyOutput {
  Eigen::Vector2f mean;     ///< pre-tanh mean
  Eigen::Vector2f log_std;  ///< clamped to [log_std_min, log_std_max]
};

/// Tanh-squashed Gaussian MLP: obs -> 256 -> 256 (ReLU) -> mean head and log-std head.
/// Weights are immutable after construction; Forward is const and allocation-free.
/// Forward and Act write into per-instance scratch buffers, so one instance must be used from one
/// thread at a time; give every thread its own copy (copies are independent). The same input
/// always gives bit-identical output, whatever the alignment of the caller's buffer.
class Policy {
 public:
  /// Zero weights (used before loading).
  explicit Policy(const PolicyArch& arch);
  /// Glorot-uniform hidden layers, heads scaled by 0.01, zero biases, from a seeded stream.
  static Policy Random(const PolicyArch& arch, std::uint64_t seed);

  const PolicyArch& arch() const { return arch_; }

  /// mean/log-std of the action distribution for one observation of length obs_dim.
  PolicyOutput Forward(const float* obs) const;
  /// deterministic evaluation action: tanh(mean), written to action[0..1].
  void Act(const float* obs, float* action) const;

  /// All weights as named tensors (l1.w [hidden x obs], l1.b, l2.w, l2.b, mean.w, mean.b,
  /// log_std.w, log_std.b), in that order.
  std::vector<NamedTensor> Tensors() const;
  /// Inverse of Tensors(); throws std::invalid_argument naming the tensor whose name or shape
  /// does not match the architecture.
  static Policy FromTensors(const PolicyArch& arch, const std::vector<NamedTensor>& tensors);

  bool operator==(const Policy& other) const;

 private:
  PolicyArch arch_;
  Matrix w1_, w2_;
  Matrix wm_, ws_;  // heads stored transposed, [hidden x action_dim]
  Vector b1_, b2_, bm_, bs_;
  // scratch for Forward (mutable: Forward is logically const)
  mutable Vector x_, h1_, h2_;
};

}  // namespace dcada::nn
