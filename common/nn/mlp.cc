// GCC 12 reports false -Wmaybe-uninitialized warnings inside Eigen's AVX-512 matrix-matrix
// kernels (the _mm512_undefined_ps() operands of its intrinsics, GCC bug 105593). The batched
// products are the point of this file, so the warning is off for this translation unit only;
// it must precede the first Eigen include.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include "common/nn/mlp.h"

#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>

namespace dcada::nn {
namespace {

using MatrixMap = Eigen::Map<Eigen::MatrixXf>;
using ConstMatrixMap = Eigen::Map<const Eigen::MatrixXf>;
using VectorMap = Eigen::Map<Eigen::VectorXf>;
using ConstVectorMap = Eigen::Map<const Eigen::VectorXf>;
using RowMajorMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

std::string SizesText(const std::vector<int>& sizes) {
  std::string text = "{";
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    if (i > 0) text.append(", ");
    text.append(std::to_string(sizes[i]));
  }
  text.append("}");
  return text;
}

std::vector<int> CheckedSizes(std::vector<int> sizes) {
  bool ok = sizes.size() >= 2;
  for (int n : sizes) ok = ok && n >= 1;
  if (!ok) {
    std::string msg = "mlp sizes ";
    msg.append(SizesText(sizes)).append(" must have at least two entries, each >= 1");
    throw std::invalid_argument(msg);
  }
  return sizes;
}

// ReLU in place. A plain loop (which the compiler vectorises) rather than cwiseMax(0): Eigen's
// AVX-512 max packet trips a false -Wmaybe-uninitialized in GCC 12 (GCC bug 105593).
void ReluInPlace(Eigen::MatrixXf& m) {
  float* p = m.data();
  for (Eigen::Index i = 0; i < m.size(); ++i) p[i] = p[i] > 0.0F ? p[i] : 0.0F;
}

// d ReLU: zero the upstream gradient where the layer's output was not positive
void ReluBackwardInPlace(const Eigen::MatrixXf& out, Eigen::MatrixXf& grad) {
  const float* o = out.data();
  float* g = grad.data();
  for (Eigen::Index i = 0; i < grad.size(); ++i) g[i] = o[i] > 0.0F ? g[i] : 0.0F;
}

}  // namespace

Mlp::Mlp(std::vector<int> sizes) : sizes_(CheckedSizes(std::move(sizes))) {
  Eigen::Index offset = 0;
  for (std::size_t k = 0; k + 1 < sizes_.size(); ++k) {
    weight_offsets_.push_back(offset);
    const Eigen::Index in = sizes_[k];
    const Eigen::Index out = sizes_[k + 1];
    offset += out * in + out;
  }
  weight_offsets_.push_back(offset);
  params_ = Eigen::VectorXf::Zero(offset);
}

Eigen::Index Mlp::weight_offset(int layer) const {
  return weight_offsets_.at(static_cast<std::size_t>(layer));
}

Eigen::Index Mlp::bias_offset(int layer) const {
  const auto k = static_cast<std::size_t>(layer);
  return weight_offsets_.at(k) + Eigen::Index{sizes_.at(k + 1)} * sizes_[k];
}

void Mlp::set_params(const Eigen::VectorXf& params) {
  if (params.size() != params_.size()) {
    std::string msg = "mlp params: expected ";
    msg.append(std::to_string(params_.size()))
        .append(" values for sizes ")
        .append(SizesText(sizes_))
        .append(", got ")
        .append(std::to_string(params.size()));
    throw std::invalid_argument(msg);
  }
  params_ = params;
}

void Mlp::InitGlorot(core::Rng& rng, float last_layer_scale) {
  params_.setZero();
  for (int k = 0; k < num_layers(); ++k) {
    const Eigen::Index in = sizes_[static_cast<std::size_t>(k)];
    const Eigen::Index out = sizes_[static_cast<std::size_t>(k) + 1];
    const double limit = std::sqrt(6.0 / static_cast<double>(in + out));
    const double scale = k + 1 == num_layers() ? double{last_layer_scale} : 1.0;
    MatrixMap w(params_.data() + weight_offset(k), out, in);
    // row-major draw order, as Policy::Random draws its layers
    for (Eigen::Index r = 0; r < out; ++r) {
      for (Eigen::Index c = 0; c < in; ++c) {
        w(r, c) = static_cast<float>(scale * rng.Uniform(-limit, limit));
      }
    }
  }
}

void Mlp::Forward(const Eigen::MatrixXf& x, MlpCache* cache, Eigen::MatrixXf* y) const {
  if (x.rows() != input_dim() || x.cols() < 1) {
    std::string msg = "mlp forward: expected input [";
    msg.append(std::to_string(input_dim()))
        .append(" x B >= 1], got [")
        .append(std::to_string(x.rows()))
        .append(" x ")
        .append(std::to_string(x.cols()))
        .append("]");
    throw std::invalid_argument(msg);
  }
  MlpCache local;
  MlpCache& c = cache != nullptr ? *cache : local;
  c.inputs.resize(static_cast<std::size_t>(num_layers()));
  c.inputs[0] = x;

  // each layer: out = b + W * in, ReLU on all but the last
  const float* p = params_.data();
  for (int k = 0; k < num_layers(); ++k) {
    const auto uk = static_cast<std::size_t>(k);
    const Eigen::Index in = sizes_[uk];
    const Eigen::Index out = sizes_[uk + 1];
    const ConstMatrixMap w(p + weight_offset(k), out, in);
    const ConstVectorMap b(p + bias_offset(k), out);
    const bool last = k + 1 == num_layers();
    Eigen::MatrixXf& dst = last ? *y : c.inputs[uk + 1];
    dst = b.replicate(1, x.cols());
    dst.noalias() += w * c.inputs[uk];
    if (!last) ReluInPlace(dst);
  }
}

void Mlp::Backward(const MlpCache& cache, const Eigen::MatrixXf& dy, Eigen::VectorXf* grad,
                   Eigen::MatrixXf* dx) const {
  const bool cache_ok = cache.inputs.size() == static_cast<std::size_t>(num_layers()) &&
                        cache.inputs[0].rows() == input_dim();
  const Eigen::Index batch = cache_ok ? cache.inputs[0].cols() : 0;
  if (!cache_ok || dy.rows() != output_dim() || dy.cols() != batch ||
      grad->size() != params_.size()) {
    std::string msg = "mlp backward: expected dy [";
    msg.append(std::to_string(output_dim()))
        .append(" x ")
        .append(std::to_string(batch))
        .append("] of a cached forward and grad of size ")
        .append(std::to_string(params_.size()))
        .append(", got dy [")
        .append(std::to_string(dy.rows()))
        .append(" x ")
        .append(std::to_string(dy.cols()))
        .append("] and grad of size ")
        .append(std::to_string(grad->size()));
    throw std::invalid_argument(msg);
  }

  // delta holds d loss / d (pre-activation output) of layer k, from the last layer down
  const float* p = params_.data();
  Eigen::MatrixXf delta = dy;
  Eigen::MatrixXf upstream;
  for (int k = num_layers() - 1; k >= 0; --k) {
    const auto uk = static_cast<std::size_t>(k);
    const Eigen::Index in = sizes_[uk];
    const Eigen::Index out = sizes_[uk + 1];
    const Eigen::MatrixXf& a = cache.inputs[uk];

    // parameter gradients: dW += delta a^T, db += sum over the batch
    MatrixMap gw(grad->data() + weight_offset(k), out, in);
    VectorMap gb(grad->data() + bias_offset(k), out);
    gw.noalias() += delta * a.transpose();
    gb += delta.rowwise().sum();

    // gradient w.r.t. this layer's input, through the previous layer's ReLU
    if (k == 0 && dx == nullptr) break;
    const ConstMatrixMap w(p + weight_offset(k), out, in);
    Eigen::MatrixXf& dst = k == 0 ? *dx : upstream;
    dst.noalias() = w.transpose() * delta;
    if (k == 0) break;
    ReluBackwardInPlace(a, upstream);
    delta.swap(upstream);
  }
}

Mlp Mlp::FromPolicy(const Policy& policy) {
  const PolicyArch& arch = policy.arch();
  Mlp mlp({arch.obs_dim, arch.hidden, arch.hidden, 2 * arch.action_dim});
  const std::vector<NamedTensor> t = policy.Tensors();
  const Eigen::Index obs = arch.obs_dim;
  const Eigen::Index hid = arch.hidden;
  const Eigen::Index act = arch.action_dim;
  float* p = mlp.params_.data();

  // tensors are row-major, in the order l1.w, l1.b, l2.w, l2.b, mean.w, mean.b, log_std.w,
  // log_std.b; the heads stack into the last layer as rows [mean; log_std]
  MatrixMap(p + mlp.weight_offset(0), hid, obs) =
      Eigen::Map<const RowMajorMatrix>(t[0].data.data(), hid, obs);
  VectorMap(p + mlp.bias_offset(0), hid) = ConstVectorMap(t[1].data.data(), hid);
  MatrixMap(p + mlp.weight_offset(1), hid, hid) =
      Eigen::Map<const RowMajorMatrix>(t[2].data.data(), hid, hid);
  VectorMap(p + mlp.bias_offset(1), hid) = ConstVectorMap(t[3].data.data(), hid);
  MatrixMap w3(p + mlp.weight_offset(2), 2 * act, hid);
  w3.topRows(act) = Eigen::Map<const RowMajorMatrix>(t[4].data.data(), act, hid);
  w3.bottomRows(act) = Eigen::Map<const RowMajorMatrix>(t[6].data.data(), act, hid);
  VectorMap b3(p + mlp.bias_offset(2), 2 * act);
  b3.head(act) = ConstVectorMap(t[5].data.data(), act);
  b3.tail(act) = ConstVectorMap(t[7].data.data(), act);
  return mlp;
}

Policy Mlp::ToPolicy(const PolicyArch& arch) const {
  const std::vector<int> expected = {arch.obs_dim, arch.hidden, arch.hidden, 2 * arch.action_dim};
  if (sizes_ != expected) {
    std::string msg = "mlp sizes ";
    msg.append(SizesText(sizes_))
        .append(" do not match the policy architecture, which needs ")
        .append(SizesText(expected));
    throw std::invalid_argument(msg);
  }
  const Eigen::Index obs = arch.obs_dim;
  const Eigen::Index hid = arch.hidden;
  const Eigen::Index act = arch.action_dim;
  const float* p = params_.data();

  // matrices as row-major tensors; the last layer splits into the two heads
  const auto matrix = [](const char* name, const auto& w) {
    NamedTensor t{name, {static_cast<int>(w.rows()), static_cast<int>(w.cols())}, {}};
    t.data.resize(static_cast<std::size_t>(w.size()));
    Eigen::Map<RowMajorMatrix>(t.data.data(), w.rows(), w.cols()) = w;
    return t;
  };
  const auto vector = [](const char* name, const float* data, Eigen::Index n) {
    return NamedTensor{name, {static_cast<int>(n)}, {data, data + n}};
  };
  const ConstMatrixMap w3(p + weight_offset(2), 2 * act, hid);
  const float* b3 = p + bias_offset(2);
  const std::vector<NamedTensor> tensors = {
      matrix("l1.w", ConstMatrixMap(p + weight_offset(0), hid, obs)),
      vector("l1.b", p + bias_offset(0), hid),
      matrix("l2.w", ConstMatrixMap(p + weight_offset(1), hid, hid)),
      vector("l2.b", p + bias_offset(1), hid),
      matrix("mean.w", w3.topRows(act)),
      vector("mean.b", b3, act),
      matrix("log_std.w", w3.bottomRows(act)),
      vector("log_std.b", b3 + act, act)};
  return Policy::FromTensors(arch, tensors);
}

}  // namespace dcada::nn
