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
/// Forward, Act and the batched calls write into per-instance scratch buffers, so one instance
/// must be used from one thread at a time; give every thread its own copy (copies are
/// independent). The same input always gives bit-identical output, whatever the alignment of the
/// caller's buffer, and a row of a batch gives the same bits as Forward/Act on that row alone,
/// whatever the batch size and the row's position in it.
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

  /// Forward for `rows` observations: row r starts at obs + r * stride (stride >= obs_dim floats)
  /// and its result goes to out[r]. Bit-identical to Forward on each row. The hidden layers run
  /// as one pass over the weights for all rows; allocation-free once the scratch holds `rows`
  /// (it grows on the first larger batch; ReserveBatch sizes it ahead). Throws
  /// std::invalid_argument for rows < 0 or stride < obs_dim.
  void ForwardBatch(const float* obs, int rows, int stride, PolicyOutput* out) const;
  /// Act for `rows` observations laid out as in ForwardBatch; the action of row r goes to
  /// actions[2 r] and actions[2 r + 1]. Bit-identical to Act on each row.
  void ActBatch(const float* obs, int rows, int stride, float* actions) const;
  /// Sizes the batch scratch for batches of up to `rows` observations (allocates at most once).
  void ReserveBatch(int rows) const;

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
  // the two hidden layers for rows [0, rows) into the first columns of h1b_ and h2b_
  void HiddenBatch(const float* obs, int rows, int stride) const;
  PolicyOutput Heads(const float* h2) const;

  // scratch for Forward (mutable: Forward is logically const)
  mutable Vector x_, h1_, h2_;
  // scratch for the batched calls, [hidden x capacity], one column per row
  mutable Matrix h1b_, h2b_;
};

}  // namespace dcada::nn
