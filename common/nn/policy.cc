#include "common/nn/policy.h"

#include <array>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>

#include "common/core/rng.h"

namespace dcada::nn {
namespace {

using RowMajorMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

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

  // heads; log-std clamped to the architecture's range
  PolicyOutput out;
  out.mean = bm_;
  out.mean.noalias() += wm_.transpose() * h2_;
  out.log_std = bs_;
  out.log_std.noalias() += ws_.transpose() * h2_;
  out.log_std = out.log_std.cwiseMax(arch_.log_std_min).cwiseMin(arch_.log_std_max);
  return out;
}

void Policy::Act(const float* obs, float* action) const {
  const PolicyOutput out = Forward(obs);
  action[0] = std::tanh(out.mean[0]);
  action[1] = std::tanh(out.mean[1]);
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
