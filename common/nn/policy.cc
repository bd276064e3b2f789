#include "common/nn/policy.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>

#include "common/core/rng.h"

namespace dcada::nn {
namespace {

using RowMajorMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using Eigen::Index;
using Packet = Eigen::internal::packet_traits<float>::type;
constexpr Index kPacket = Eigen::internal::packet_traits<float>::size;
// a tile of the batched layers: kTileOut packets of outputs for kTileRows rows, 24 accumulators
// (of AVX-512's 32 registers); measured against 4 x 4, 2 x 8 and 3 x 6 at B = 4..16
constexpr int kTileOut = 4;
constexpr int kTileRows = 6;

constexpr std::array<const char*, 8> kTensorNames = {"l1.w",   "l1.b",   "l2.w",      "l2.b",
                                                     "mean.w", "mean.b", "log_std.w", "log_std.b"};

void ValidateArch(const PolicyArch& arch) {
  if (arch.obs_dim < 1) {
    throw std::invalid_argument("policy obs_dim must be >= 1, got " + std::to_string(arch.obs_dim));
  }
  if (arch.hidden < 1) {
    throw std::invalid_argument("policy hidden must be >= 1, got " + std::to_string(arch.hidden));
  }
  if (arch.action_dim != 2) {
    throw std::invalid_argument("policy action_dim must be 2, got " +
                                std::to_string(arch.action_dim));
  }
  if (!(std::isfinite(arch.log_std_min) && std::isfinite(arch.log_std_max) &&
        arch.log_std_min <= arch.log_std_max)) {
    throw std::invalid_argument("policy log_std range [" + std::to_string(arch.log_std_min) + ", " +
                                std::to_string(arch.log_std_max) +
                                "] must be finite with min <= max");
  }
}

std::string ShapeText(const std::vector<int>& shape) {
  std::string text = "[";
  for (std::size_t i = 0; i < shape.size(); ++i) {
    if (i > 0) text += ", ";
    text += std::to_string(shape[i]);
  }
  return text + "]";
}

// the shape of each tensor in kTensorNames order
std::array<std::vector<int>, 8> ExpectedShapes(const PolicyArch& a) {
  return {{{a.hidden, a.obs_dim},
           {a.hidden},
           {a.hidden, a.hidden},
           {a.hidden},
           {a.action_dim, a.hidden},
           {a.action_dim},
           {a.action_dim, a.hidden},
           {a.action_dim}}};
}

template <typename Derived>
NamedTensor MatrixTensor(const char* name, const Eigen::MatrixBase<Derived>& w) {
  NamedTensor t{name, {static_cast<int>(w.rows()), static_cast<int>(w.cols())}, {}};
  t.data.resize(static_cast<std::size_t>(w.size()));
  Eigen::Map<RowMajorMatrix>(t.data.data(), w.rows(), w.cols()) = w;
  return t;
}

NamedTensor VectorTensor(const char* name, const Vector& b) {
  return {name, {static_cast<int>(b.size())}, {b.data(), b.data() + b.size()}};
}

void CopyInto(const NamedTensor& t, Matrix& w) {
  w = Eigen::Map<const RowMajorMatrix>(t.data.data(), w.rows(), w.cols());
}

// a head tensor [action x hidden] into its transposed storage [hidden x action]
void CopyTransposedInto(const NamedTensor& t, Matrix& w_t) {
  w_t = Eigen::Map<const RowMajorMatrix>(t.data.data(), w_t.cols(), w_t.rows()).transpose();
}

void CopyInto(const NamedTensor& t, Vector& b) {
  b = Eigen::Map<const Vector>(t.data.data(), b.size());
}

// U(-limit, limit) * scale with limit = sqrt(6 / (fan_in + fan_out)), drawn in row-major order
Matrix GlorotUniform(core::Rng& rng, Eigen::Index rows, Eigen::Index cols, double scale) {
  const double limit = std::sqrt(6.0 / static_cast<double>(rows + cols));
  Matrix w(rows, cols);
  for (Eigen::Index r = 0; r < rows; ++r) {
    for (Eigen::Index c = 0; c < cols; ++c) {
      w(r, c) = static_cast<float>(scale * rng.Uniform(-limit, limit));
    }
  }
  return w;
}

// ReLU in place. A plain loop (which the compiler vectorises) rather than cwiseMax(0): Eigen's
// AVX-512 max packet trips a false -Wmaybe-uninitialized in GCC 12 (GCC bug 105593).
void ReluInPlace(Eigen::VectorXf& v) {
  for (Eigen::Index i = 0; i < v.size(); ++i) v[i] = v[i] > 0.0F ? v[i] : 0.0F;
}

void ReluInPlace(float* v, Index n) {
  for (Index i = 0; i < n; ++i) v[i] = v[i] > 0.0F ? v[i] : 0.0F;
}

// The batched dense layer. Output element i of row r is summed exactly as Eigen 3.4's
// column-major matrix-vector product (general_matrix_vector_product, ColMajor) sums it in
// Forward: the input columns are cut into blocks (all of them when there are fewer than 128,
// else 16 at a time); per block a fused multiply-add chain over k in order starts from zero, and
// the block's sum is added to the result, which starts at the bias. Every element has its own
// lane, so the result does not depend on how rows and outputs are grouped into tiles: a row gives
// the same bits alone, in any batch and at any position. What batching buys is the weight tile:
// it is loaded once for up to kTileRows rows instead of once per row.
// The order is Eigen's, not ours: nn_policy_batch_test compares the bits with Forward, so an
// Eigen release that sums differently fails there instead of changing results silently.
Index GemvColumnBlock(Index out, Index in) {
  if (in < 128) return in;
  return out * Index{sizeof(float)} < 32000 ? 16 : 4;
}

// res_r[i, i + NP packets) += sum over k in [k0, k1) of w(i.., k) x_r[k] for NR rows r
template <int NP, int NR>
void DenseTile(const float* w, Index ld, Index i, Index k0, Index k1, const float* x,
               Index x_stride, float* res, Index res_stride) {
  using Eigen::internal::pmadd;
  // plain arrays: std::array would drop the vector type's alignment attribute
  // (the unroll pragmas keep the accumulators in registers; GCC otherwise spills them)
  Packet acc[static_cast<std::size_t>(NP * NR)];
#pragma GCC unroll 32
  for (int a = 0; a < NP * NR; ++a) acc[a] = Eigen::internal::pset1<Packet>(0.0F);
  for (Index k = k0; k < k1; ++k) {
    Packet wk[static_cast<std::size_t>(NP)];
#pragma GCC unroll 8
    for (int p = 0; p < NP; ++p) {
      wk[p] = Eigen::internal::ploadu<Packet>(w + k * ld + i + p * kPacket);
    }
#pragma GCC unroll 8
    for (int r = 0; r < NR; ++r) {
      const Packet xr = Eigen::internal::pset1<Packet>(x[r * x_stride + k]);
#pragma GCC unroll 8
      for (int p = 0; p < NP; ++p) {
        Packet& a = acc[r * NP + p];
        a = pmadd(wk[p], xr, a);
      }
    }
  }
#pragma GCC unroll 8
  for (int r = 0; r < NR; ++r) {
#pragma GCC unroll 8
    for (int p = 0; p < NP; ++p) {
      float* dst = res + r * res_stride + i + p * kPacket;
      Eigen::internal::pstoreu(
          dst, Eigen::internal::padd(Eigen::internal::ploadu<Packet>(dst), acc[r * NP + p]));
    }
  }
}

// DenseTile for the last `left` (< NR) rows of a batch
template <int NP, int NR>
void DenseTileRemainder(const float* w, Index ld, Index i, Index k0, Index k1, const float* x,
                        Index x_stride, Index left, float* res, Index res_stride) {
  if constexpr (NR > 1) {
    if (left == NR - 1) {
      DenseTile<NP, NR - 1>(w, ld, i, k0, k1, x, x_stride, res, res_stride);
    } else {
      DenseTileRemainder<NP, NR - 1>(w, ld, i, k0, k1, x, x_stride, left, res, res_stride);
    }
  }
}

// DenseTile over all rows: groups of NR, then the remainder
template <int NP, int NR>
void DenseTileRows(const float* w, Index ld, Index i, Index k0, Index k1, const float* x,
                   Index x_stride, Index rows, float* res, Index res_stride) {
  Index r = 0;
  for (; r + NR <= rows; r += NR) {
    DenseTile<NP, NR>(w, ld, i, k0, k1, x + r * x_stride, x_stride, res + r * res_stride,
                      res_stride);
  }
  DenseTileRemainder<NP, NR>(w, ld, i, k0, k1, x + r * x_stride, x_stride, rows - r,
                             res + r * res_stride, res_stride);
}

// res_r += w x_r for `rows` rows (row r of x at x + r x_stride, its result column at
// res + r res_stride); w.rows() must be a multiple of kPacket
void DenseBatch(const Matrix& w, const float* x, Index x_stride, Index rows, float* res,
                Index res_stride) {
  const Index out = w.rows();
  const Index in = w.cols();
  const Index block = GemvColumnBlock(out, in);
  for (Index k0 = 0; k0 < in; k0 += block) {
    const Index k1 = std::min(k0 + block, in);
    Index i = 0;
    for (; i + kTileOut * kPacket <= out; i += kTileOut * kPacket) {
      DenseTileRows<kTileOut, kTileRows>(w.data(), out, i, k0, k1, x, x_stride, rows, res,
                                         res_stride);
    }
    for (; i < out; i += kPacket) {
      DenseTileRows<1, kTileRows>(w.data(), out, i, k0, k1, x, x_stride, rows, res, res_stride);
    }
  }
}

void CheckBatch(const PolicyArch& arch, int rows, int stride) {
  if (rows < 0)
    throw std::invalid_argument("policy batch rows must be >= 0, got " + std::to_string(rows));
  if (stride < arch.obs_dim) {
    throw std::invalid_argument("policy batch stride " + std::to_string(stride) +
                                " is shorter than obs_dim " + std::to_string(arch.obs_dim));
  }
}

// The tiles need whole packets of outputs; any other width takes the per-row path, and so does
// a single row, for which Forward's GEMV (eight packets in flight) is the faster kernel. Both
// paths give the same bits.
bool UseBatchKernel(const PolicyArch& arch, int rows) {
  return rows > 1 && arch.hidden % kPacket == 0;
}

}  // namespace

Policy::Policy(const PolicyArch& arch) : arch_(arch) {
  ValidateArch(arch_);
  const Eigen::Index obs = arch_.obs_dim;
  const Eigen::Index hid = arch_.hidden;
  const Eigen::Index act = arch_.action_dim;
  w1_ = Matrix::Zero(hid, obs);
  w2_ = Matrix::Zero(hid, hid);
  // the heads are stored transposed: each output is then one contiguous dot product
  wm_ = Matrix::Zero(hid, act);
  ws_ = Matrix::Zero(hid, act);
  b1_ = Vector::Zero(hid);
  b2_ = Vector::Zero(hid);
  bm_ = Vector::Zero(act);
  bs_ = Vector::Zero(act);
  x_ = Vector::Zero(obs);
  h1_ = Vector::Zero(hid);
  h2_ = Vector::Zero(hid);
}

Policy Policy::Random(const PolicyArch& arch, std::uint64_t seed) {
  Policy p(arch);
  // one stream, drawn layer by layer in checkpoint order; biases stay zero
  core::Rng rng(seed, core::Stream::kPolicyInit);
  const Eigen::Index obs = arch.obs_dim;
  const Eigen::Index hid = arch.hidden;
  const Eigen::Index act = arch.action_dim;
  p.w1_ = GlorotUniform(rng, hid, obs, 1.0);
  p.w2_ = GlorotUniform(rng, hid, hid, 1.0);
  p.wm_ = GlorotUniform(rng, act, hid, 0.01).transpose();
  p.ws_ = GlorotUniform(rng, act, hid, 0.01).transpose();
  return p;
}

PolicyOutput Policy::Forward(const float* obs) const {
  // copy the input into aligned scratch so that every call takes the same code path
  x_ = Eigen::Map<const Vector>(obs, arch_.obs_dim);

  // two hidden layers, ReLU
  h1_ = b1_;
  h1_.noalias() += w1_ * x_;
  ReluInPlace(h1_);
  h2_ = b2_;
  h2_.noalias() += w2_ * h1_;
  ReluInPlace(h2_);
  return Heads(h2_.data());
}

void Policy::Act(const float* obs, float* action) const {
  const PolicyOutput out = Forward(obs);
  action[0] = std::tanh(out.mean[0]);
  action[1] = std::tanh(out.mean[1]);
}

void Policy::ReserveBatch(int rows) const {
  if (h1b_.cols() >= rows) return;
  h1b_.resize(arch_.hidden, rows);
  h2b_.resize(arch_.hidden, rows);
}

void Policy::HiddenBatch(const float* obs, int rows, int stride) const {
  ReserveBatch(rows);
  const Index hid = arch_.hidden;
  // as in Forward, each layer starts at its bias and adds the product
  h1b_.leftCols(rows).colwise() = b1_;
  DenseBatch(w1_, obs, stride, rows, h1b_.data(), hid);
  ReluInPlace(h1b_.data(), hid * rows);
  h2b_.leftCols(rows).colwise() = b2_;
  DenseBatch(w2_, h1b_.data(), hid, rows, h2b_.data(), hid);
  ReluInPlace(h2b_.data(), hid * rows);
}

PolicyOutput Policy::Heads(const float* h2) const {
  // row-major matrix-vector products (2 x hidden each, 1% of the work), per row also in the
  // batched calls; log-std clamped to the architecture's range
  const Eigen::Map<const Vector> h(h2, arch_.hidden);
  PolicyOutput out;
  out.mean = bm_;
  out.mean.noalias() += wm_.transpose() * h;
  out.log_std = bs_;
  out.log_std.noalias() += ws_.transpose() * h;
  out.log_std = out.log_std.cwiseMax(arch_.log_std_min).cwiseMin(arch_.log_std_max);
  return out;
}

void Policy::ForwardBatch(const float* obs, int rows, int stride, PolicyOutput* out) const {
  CheckBatch(arch_, rows, stride);
  if (!UseBatchKernel(arch_, rows)) {
    for (int r = 0; r < rows; ++r) out[r] = Forward(obs + std::ptrdiff_t{r} * stride);
    return;
  }
  HiddenBatch(obs, rows, stride);
  for (int r = 0; r < rows; ++r) out[r] = Heads(h2b_.col(r).data());
}

void Policy::ActBatch(const float* obs, int rows, int stride, float* actions) const {
  CheckBatch(arch_, rows, stride);
  if (!UseBatchKernel(arch_, rows)) {
    for (int r = 0; r < rows; ++r) Act(obs + std::ptrdiff_t{r} * stride, actions + 2 * r);
    return;
  }
  HiddenBatch(obs, rows, stride);
  for (int r = 0; r < rows; ++r) {
    const PolicyOutput out = Heads(h2b_.col(r).data());
    actions[2 * r] = std::tanh(out.mean[0]);
    actions[2 * r + 1] = std::tanh(out.mean[1]);
  }
}

std::vector<NamedTensor> Policy::Tensors() const {
  return {MatrixTensor(kTensorNames[0], w1_),
          VectorTensor(kTensorNames[1], b1_),
          MatrixTensor(kTensorNames[2], w2_),
          VectorTensor(kTensorNames[3], b2_),
          MatrixTensor(kTensorNames[4], wm_.transpose()),
          VectorTensor(kTensorNames[5], bm_),
          MatrixTensor(kTensorNames[6], ws_.transpose()),
          VectorTensor(kTensorNames[7], bs_)};
}

Policy Policy::FromTensors(const PolicyArch& arch, const std::vector<NamedTensor>& tensors) {
  Policy p(arch);
  const auto shapes = ExpectedShapes(arch);

  // every given tensor must be expected and appear once
  std::array<const NamedTensor*, kTensorNames.size()> found = {};
  for (const NamedTensor& t : tensors) {
    std::size_t k = 0;
    while (k < kTensorNames.size() && t.name != kTensorNames[k]) ++k;
    if (k == kTensorNames.size()) {
      throw std::invalid_argument("unexpected policy tensor '" + t.name +
                                  "' (expected l1.w, l1.b, l2.w, l2.b, mean.w, mean.b, "
                                  "log_std.w, log_std.b)");
    }
    if (found[k] != nullptr) {
      throw std::invalid_argument("policy tensor '" + t.name + "' appears more than once");
    }
    found[k] = &t;
  }

  // every expected tensor must be present with the architecture's shape and matching data
  for (std::size_t k = 0; k < kTensorNames.size(); ++k) {
    const std::string name = kTensorNames[k];
    if (found[k] == nullptr) {
      throw std::invalid_argument("policy tensor '" + name + "' is missing (expected shape " +
                                  ShapeText(shapes[k]) + ")");
    }
    const NamedTensor& t = *found[k];
    if (t.shape != shapes[k]) {
      throw std::invalid_argument("policy tensor '" + name + "': expected shape " +
                                  ShapeText(shapes[k]) + ", found " + ShapeText(t.shape));
    }
    std::size_t count = 1;
    for (int n : shapes[k]) count *= static_cast<std::size_t>(n);
    if (t.data.size() != count) {
      throw std::invalid_argument("policy tensor '" + name + "' of shape " + ShapeText(shapes[k]) +
                                  " needs " + std::to_string(count) + " values, found " +
                                  std::to_string(t.data.size()));
    }
  }

  CopyInto(*found[0], p.w1_);
  CopyInto(*found[1], p.b1_);
  CopyInto(*found[2], p.w2_);
  CopyInto(*found[3], p.b2_);
  CopyTransposedInto(*found[4], p.wm_);
  CopyInto(*found[5], p.bm_);
  CopyTransposedInto(*found[6], p.ws_);
  CopyInto(*found[7], p.bs_);
  return p;
}

bool Policy::operator==(const Policy& other) const {
  // weights compare by value (exact); scratch is not part of the state
  return arch_ == other.arch_ && w1_ == other.w1_ && b1_ == other.b1_ && w2_ == other.w2_ &&
         b2_ == other.b2_ && wm_ == other.wm_ && bm_ == other.bm_ && ws_ == other.ws_ &&
         bs_ == other.bs_;
}

}  // namespace dcada::nn
