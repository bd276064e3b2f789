#include "common/nn/mlp.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "common/core/rng.h"
#include "common/nn/policy.h"
#include "tests/support/eigen_util.h"

namespace dcada::nn {
namespace {

using test::MaxAbs;

Eigen::MatrixXf RandomMatrix(core::Rng& rng, Eigen::Index rows, Eigen::Index cols, double a) {
  Eigen::MatrixXf m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = static_cast<float>(rng.Uniform(-a, a));
  return m;
}

// an MLP with Glorot weights and non-zero biases, so that every parameter has a gradient
Mlp RandomMlp(const std::vector<int>& sizes, std::uint64_t seed) {
  Mlp mlp(sizes);
  core::Rng rng(seed, core::Stream::kPolicyInit);
  mlp.InitGlorot(rng, 1.0F);
  for (int k = 0; k < mlp.num_layers(); ++k) {
    for (int r = 0; r < sizes[static_cast<std::size_t>(k) + 1]; ++r) {
      mlp.mutable_params()[mlp.bias_offset(k) + r] = static_cast<float>(rng.Uniform(-0.2, 0.2));
    }
  }
  return mlp;
}

template <typename A, typename B>
bool SameBits(const Eigen::PlainObjectBase<A>& a, const Eigen::PlainObjectBase<B>& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), static_cast<std::size_t>(a.size()) * sizeof(float)) == 0;
}

// the loss sum(r .* y) in double, and the ReLU pattern of the forward pass (to detect kinks)
struct Eval {
  double loss = 0.0;
  std::vector<bool> active;
};

Eval Evaluate(const Mlp& mlp, const Eigen::MatrixXf& x, const Eigen::MatrixXf& r) {
  MlpCache cache;
  Eigen::MatrixXf y;
  mlp.Forward(x, &cache, &y);
  Eval e;
  e.loss = (y.cast<double>().array() * r.cast<double>().array()).sum();
  for (std::size_t k = 1; k < cache.inputs.size(); ++k) {
    for (Eigen::Index i = 0; i < cache.inputs[k].size(); ++i) {
      e.active.push_back(cache.inputs[k].data()[i] > 0.0F);
    }
  }
  return e;
}

// central difference of the loss w.r.t. *v with step eps (the step actually taken in float);
// returns false when the ReLU pattern changes within the step (a kink: no derivative to compare)
bool CentralDifference(float* v, float eps, const std::vector<bool>& active, double* fd,
                       const auto& eval) {
  const float v0 = *v;
  *v = v0 + eps;
  const float up = *v;
  const Eval plus = eval();
  *v = v0 - eps;
  const float down = *v;
  const Eval minus = eval();
  *v = v0;
  *fd = (plus.loss - minus.loss) / (double{up} - double{down});
  return plus.active == active && minus.active == active;
}

// float finite differences: |analytic - fd| <= kRtol * max(|analytic|, |fd|) + kAtol * scale,
// where scale is the largest analytic entry of the check
constexpr float kEps = 1e-3F;
constexpr double kRtol = 2e-3;
constexpr double kAtol = 2e-4;

// checks every parameter (or every `stride`-th) and every input entry against finite differences
void CheckGradients(Mlp mlp, Eigen::MatrixXf x, const Eigen::MatrixXf& r, Eigen::Index stride) {
  MlpCache cache;
  Eigen::MatrixXf y;
  mlp.Forward(x, &cache, &y);
  Eigen::VectorXf grad = Eigen::VectorXf::Zero(mlp.num_params());
  Eigen::MatrixXf dx;
  mlp.Backward(cache, r, &grad, &dx);
  ASSERT_EQ(dx.rows(), x.rows());
  ASSERT_EQ(dx.cols(), x.cols());

  const double scale = std::max(double{MaxAbs(grad)}, double{MaxAbs(dx)});
  ASSERT_GT(scale, 0.0);
  const auto eval = [&] { return Evaluate(mlp, x, r); };
  const std::vector<bool> active = eval().active;
  int checked = 0;
  int kinks = 0;
  const auto check = [&](float* v, float analytic, const char* what, Eigen::Index i) {
    double fd = 0.0;
    if (!CentralDifference(v, kEps, active, &fd, eval)) {
      ++kinks;
      return;
    }
    ++checked;
    const double tol = kRtol * std::max(std::abs(fd), std::abs(double{analytic})) + kAtol * scale;
    EXPECT_NEAR(analytic, fd, tol) << what << " " << i;
  };
  float* p = mlp.mutable_params().data();
  for (int k = 0; k < mlp.num_layers(); ++k) {
    // every stride-th weight and every bias of each layer
    const Eigen::Index b = mlp.bias_offset(k);
    for (Eigen::Index i = mlp.weight_offset(k); i < b; i += stride) check(p + i, grad[i], "W", i);
    const Eigen::Index end = b + mlp.sizes()[static_cast<std::size_t>(k) + 1];
    for (Eigen::Index i = b; i < end; ++i) check(p + i, grad[i], "b", i);
  }
  for (Eigen::Index i = 0; i < x.size(); i += stride) check(x.data() + i, dx.data()[i], "dx", i);
  // kinks are rare; nearly every entry must have been compared
  EXPECT_LE(kinks, checked / 20 + 1);
  EXPECT_GT(checked, 0);
}

TEST(MlpTest, LayoutAndSizes) {
  const Mlp mlp({3, 4, 2});
  EXPECT_EQ(mlp.num_layers(), 2);
  EXPECT_EQ(mlp.input_dim(), 3);
  EXPECT_EQ(mlp.output_dim(), 2);
  EXPECT_EQ(mlp.num_params(), 4 * 3 + 4 + 2 * 4 + 2);
  EXPECT_EQ(mlp.weight_offset(0), 0);
  EXPECT_EQ(mlp.bias_offset(0), 12);
  EXPECT_EQ(mlp.weight_offset(1), 16);
  EXPECT_EQ(mlp.bias_offset(1), 24);
  EXPECT_TRUE((mlp.params().array() == 0.0F).all());
  EXPECT_EQ(Mlp({73, 256, 256, 4}).num_params(), 256 * 73 + 256 + 256 * 256 + 256 + 4 * 256 + 4);
}

TEST(MlpTest, RejectsBadSizesAndShapes) {
  EXPECT_THROW(Mlp({}), std::invalid_argument);
  EXPECT_THROW(Mlp({3}), std::invalid_argument);
  EXPECT_THROW(Mlp({3, 0, 2}), std::invalid_argument);
  Mlp mlp({3, 4, 2});
  EXPECT_THROW(mlp.set_params(Eigen::VectorXf::Zero(5)), std::invalid_argument);
  Eigen::MatrixXf y;
  MlpCache cache;
  EXPECT_THROW(mlp.Forward(Eigen::MatrixXf::Zero(2, 5), &cache, &y), std::invalid_argument);
  mlp.Forward(Eigen::MatrixXf::Zero(3, 5), &cache, &y);
  Eigen::VectorXf grad = Eigen::VectorXf::Zero(mlp.num_params());
  EXPECT_THROW(mlp.Backward(cache, Eigen::MatrixXf::Zero(2, 4), &grad, nullptr),
               std::invalid_argument);
  Eigen::VectorXf short_grad = Eigen::VectorXf::Zero(3);
  EXPECT_THROW(mlp.Backward(cache, Eigen::MatrixXf::Zero(2, 5), &short_grad, nullptr),
               std::invalid_argument);
}

TEST(MlpTest, ForwardFollowsTheDocumentedLayout) {
  // one hidden unit with hand-set weights: y = w2 * relu(w1 . x + b1) + b2
  Mlp mlp({2, 1, 1});
  mlp.mutable_params() << 2.0F, -1.0F, 0.5F, 3.0F, -0.25F;  // W_0 (1x2), b_0, W_1 (1x1), b_1
  Eigen::MatrixXf x(2, 2);
  x << 1.0F, 0.0F, 1.0F, 4.0F;  // columns (1, 1) and (0, 4)
  Eigen::MatrixXf y;
  mlp.Forward(x, nullptr, &y);
  EXPECT_EQ(y(0, 0), 3.0F * 1.5F - 0.25F);  // pre-activation 2 - 1 + 0.5
  EXPECT_EQ(y(0, 1), -0.25F);               // pre-activation -4 + 0.5 is cut by ReLU

  // column-major W: entry (r, c) of a 3x2 first layer sits at c * 3 + r
  Mlp wide({2, 3, 1});
  wide.mutable_params()[1 * 3 + 2] = 1.0F;                  // W_0(2, 1)
  wide.mutable_params()[wide.weight_offset(1) + 2] = 1.0F;  // W_1(0, 2)
  Eigen::MatrixXf x1(2, 1);
  x1 << 5.0F, 7.0F;
  wide.Forward(x1, nullptr, &y);
  EXPECT_EQ(y(0, 0), 7.0F);
}

TEST(MlpTest, GradientsMatchFiniteDifferencesOnSmallNets) {
  // every weight, bias and input entry of every layer; float central differences with eps 1e-3,
  // |analytic - fd| <= 2e-3 max(|analytic|, |fd|) + 2e-4 max |analytic|; entries whose step
  // crosses a ReLU kink are skipped (at most 5%)
  core::Rng rng(11);
  const std::vector<std::vector<int>> shapes = {{3, 2}, {5, 7, 3}, {4, 6, 5, 2}, {6, 9, 8, 7, 4}};
  for (std::size_t s = 0; s < shapes.size(); ++s) {
    SCOPED_TRACE(static_cast<int>(s));
    const Mlp mlp = RandomMlp(shapes[s], 100 + s);
    for (Eigen::Index batch : {1, 3}) {
      const Eigen::MatrixXf x = RandomMatrix(rng, shapes[s].front(), batch, 1.0);
      const Eigen::MatrixXf r = RandomMatrix(rng, shapes[s].back(), batch, 1.0);
      CheckGradients(mlp, x, r, 1);
    }
  }
}

TEST(MlpTest, GradientsMatchFiniteDifferencesOnPolicyShape) {
  // {73, 256, 256, 4}, batch 4: every 97th weight, every bias, every 7th input entry; same
  // tolerance as above
  core::Rng rng(12);
  const Mlp mlp = RandomMlp({73, 256, 256, 4}, 7);
  const Eigen::MatrixXf x = RandomMatrix(rng, 73, 4, 1.0);
  const Eigen::MatrixXf r = RandomMatrix(rng, 4, 4, 1.0);
  CheckGradients(mlp, x, r, 97);
}

TEST(MlpTest, BackwardAccumulatesAndDxIsOptional) {
  core::Rng rng(13);
  const Mlp mlp = RandomMlp({5, 8, 3}, 3);
  const Eigen::MatrixXf x = RandomMatrix(rng, 5, 4, 1.0);
  const Eigen::MatrixXf dy = RandomMatrix(rng, 3, 4, 1.0);
  MlpCache cache;
  Eigen::MatrixXf y;
  mlp.Forward(x, &cache, &y);
  Eigen::VectorXf once = Eigen::VectorXf::Zero(mlp.num_params());
  Eigen::MatrixXf dx;
  mlp.Backward(cache, dy, &once, &dx);
  // without dx the parameter gradient is the same bits; a second call adds (to 1e-6 relative)
  Eigen::VectorXf twice = Eigen::VectorXf::Zero(mlp.num_params());
  mlp.Backward(cache, dy, &twice, nullptr);
  EXPECT_TRUE(SameBits(twice, once));
  mlp.Backward(cache, dy, &twice, nullptr);
  EXPECT_LE((twice - 2.0F * once).norm(), 1e-6F * once.norm());
  EXPECT_GT(once.norm(), 0.0F);
}

TEST(MlpTest, ForwardAndBackwardAreBitIdenticalWhenRepeated) {
  core::Rng rng(14);
  const Mlp mlp = RandomMlp({73, 256, 256, 4}, 5);
  const Mlp copy = mlp;
  for (Eigen::Index batch : {1, 7, 256}) {
    const Eigen::MatrixXf x = RandomMatrix(rng, 73, batch, 1.0);
    const Eigen::MatrixXf dy = RandomMatrix(rng, 4, batch, 1.0);
    MlpCache cache;
    Eigen::MatrixXf y0, dx0;
    mlp.Forward(x, &cache, &y0);
    Eigen::VectorXf g0 = Eigen::VectorXf::Zero(mlp.num_params());
    mlp.Backward(cache, dy, &g0, &dx0);
    for (int rep = 0; rep < 3; ++rep) {
      // a reused cache, a fresh cache, and a copy of the network
      const Mlp& net = rep == 2 ? copy : mlp;
      MlpCache fresh;
      MlpCache& c = rep == 0 ? cache : fresh;
      Eigen::MatrixXf y, dx;
      net.Forward(x, &c, &y);
      Eigen::VectorXf g = Eigen::VectorXf::Zero(net.num_params());
      net.Backward(c, dy, &g, &dx);
      EXPECT_TRUE(SameBits(y, y0)) << batch << " " << rep;
      EXPECT_TRUE(SameBits(g, g0)) << batch << " " << rep;
      EXPECT_TRUE(SameBits(dx, dx0)) << batch << " " << rep;
    }
  }
}

TEST(MlpTest, InitGlorotIsSeededBoundedAndScalesTheLastLayer) {
  Mlp a({10, 20, 4});
  Mlp b({10, 20, 4});
  core::Rng r1(1, core::Stream::kPolicyInit);
  core::Rng r2(1, core::Stream::kPolicyInit);
  a.InitGlorot(r1, 0.01F);
  b.InitGlorot(r2, 0.01F);
  EXPECT_TRUE(SameBits(a.params(), b.params()));
  core::Rng r3(2, core::Stream::kPolicyInit);
  b.InitGlorot(r3, 0.01F);
  EXPECT_FALSE(SameBits(a.params(), b.params()));

  const Eigen::VectorXf& p = a.params();
  const float limit0 = std::sqrt(6.0F / 30.0F);
  const float limit1 = 0.01F * std::sqrt(6.0F / 24.0F);
  const auto w0 = p.segment(a.weight_offset(0), 200);
  const auto w1 = p.segment(a.weight_offset(1), 80);
  EXPECT_LE(MaxAbs(w0), limit0);
  EXPECT_GT(MaxAbs(w0), 0.8F * limit0);
  EXPECT_LE(MaxAbs(w1), limit1 * 1.0001F);
  EXPECT_GT(MaxAbs(w1), 0.8F * limit1);
  EXPECT_TRUE((p.segment(a.bias_offset(0), 20).array() == 0.0F).all());
  EXPECT_TRUE((p.segment(a.bias_offset(1), 4).array() == 0.0F).all());
}

TEST(MlpTest, PolicyRoundTripIsExact) {
  const PolicyArch arch{.obs_dim = 73};
  const Policy policy = Policy::Random(arch, 3);
  const Mlp mlp = Mlp::FromPolicy(policy);
  EXPECT_EQ(mlp.sizes(), (std::vector<int>{73, 256, 256, 4}));
  EXPECT_TRUE(mlp.ToPolicy(arch) == policy);

  // the other way round, with every parameter non-zero
  const Mlp random = RandomMlp({71, 256, 256, 4}, 9);
  const PolicyArch arch71{.obs_dim = 71};
  EXPECT_TRUE(SameBits(Mlp::FromPolicy(random.ToPolicy(arch71)).params(), random.params()));

  // where the heads go: mean rows first, then log-std rows, from row-major tensors
  const std::vector<NamedTensor> t = policy.Tensors();
  const Eigen::VectorXf& p = mlp.params();
  EXPECT_EQ(p[mlp.weight_offset(0) + 5 * 256 + 3], t[0].data[3 * 73 + 5]);   // l1.w(3, 5)
  EXPECT_EQ(p[mlp.weight_offset(2) + 10 * 4 + 1], t[4].data[1 * 256 + 10]);  // mean.w(1, 10)
  EXPECT_EQ(p[mlp.weight_offset(2) + 10 * 4 + 2], t[6].data[0 * 256 + 10]);  // log_std.w(0, 10)

  EXPECT_THROW((void)random.ToPolicy(arch), std::invalid_argument);
  EXPECT_THROW((void)Mlp({73, 256, 4}).ToPolicy(arch), std::invalid_argument);
}

TEST(MlpTest, ForwardMatchesPolicyForward) {
  // mean rows equal Policy's mean and clamped log-std rows its log-std to 2e-6 absolute (outputs
  // are O(1); the batched and single-vector products sum in different orders, which was measured
  // to differ by at most 3e-7)
  const PolicyArch arch{.obs_dim = 73};
  Mlp mlp = RandomMlp({73, 256, 256, 4}, 21);
  // push one log-std row above and one below the clamp range
  mlp.mutable_params()[mlp.bias_offset(2) + 2] = -9.0F;
  mlp.mutable_params()[mlp.bias_offset(2) + 3] = 6.0F;
  const Policy policy = mlp.ToPolicy(arch);
  core::Rng rng(22);
  const Eigen::MatrixXf x = RandomMatrix(rng, 73, 16, 1.0);
  Eigen::MatrixXf y;
  mlp.Forward(x, nullptr, &y);
  EXPECT_GT(MaxAbs(y.topRows(2)), 0.1F);
  for (Eigen::Index b = 0; b < x.cols(); ++b) {
    const Eigen::VectorXf obs = x.col(b);
    const PolicyOutput out = policy.Forward(obs.data());
    EXPECT_NEAR(out.mean[0], y(0, b), 2e-6F) << b;
    EXPECT_NEAR(out.mean[1], y(1, b), 2e-6F) << b;
    EXPECT_EQ(out.log_std[0], arch.log_std_min) << y(2, b);
    EXPECT_EQ(out.log_std[1], arch.log_std_max) << y(3, b);
  }
  // inside the range the log-std rows match too
  mlp.mutable_params()[mlp.bias_offset(2) + 2] = 0.0F;
  mlp.mutable_params()[mlp.bias_offset(2) + 3] = 0.0F;
  const Policy inside = mlp.ToPolicy(arch);
  mlp.Forward(x, nullptr, &y);
  for (Eigen::Index b = 0; b < x.cols(); ++b) {
    const Eigen::VectorXf obs = x.col(b);
    const PolicyOutput out = inside.Forward(obs.data());
    EXPECT_NEAR(out.log_std[0], y(2, b), 2e-6F) << b;
    EXPECT_NEAR(out.log_std[1], y(3, b), 2e-6F) << b;
  }
}

}  // namespace
}  // namespace dcada::nn
