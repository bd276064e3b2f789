#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "common/core/rng.h"
#include "common/nn/mlp.h"
#include "common/nn/policy.h"
#include "common/nn/tanh_gaussian.h"
#include "common/nn/transform.h"

namespace dcada::nn {
namespace {

constexpr Eigen::Index kL = Transform::kLatent;
constexpr Eigen::Index kH = Transform::kHidden;

// the blocks of phi as documented in transform.h, in layout order
struct Block {
  const char* name;
  Eigen::Index begin, end;
};

std::vector<Block> Blocks(Eigen::Index d) {
  const std::vector<std::pair<const char*, Eigen::Index>> sizes = {
      {"W_e", kL * d}, {"b_e", kL}, {"W_h", kH * kL}, {"b_h", kH}, {"W_d", d * kH}, {"b_d", d}};
  std::vector<Block> blocks;
  Eigen::Index offset = 0;
  for (const auto& [name, n] : sizes) {
    blocks.push_back({name, offset, offset + n});
    offset += n;
  }
  return blocks;
}

std::vector<float> RandomVector(core::Rng& rng, Eigen::Index n, double lo, double hi) {
  std::vector<float> v(static_cast<std::size_t>(n));
  for (float& x : v) x = static_cast<float>(rng.Uniform(lo, hi));
  return v;
}

// a generic non-zero phi, every value small
Eigen::VectorXf RandomPhi(Eigen::Index d, std::uint64_t seed) {
  core::Rng rng(seed, core::Stream::kPerturb);
  Eigen::VectorXf phi(Blocks(d).back().end);
  for (Eigen::Index i = 0; i < phi.size(); ++i) phi[i] = static_cast<float>(rng.Uniform(-0.3, 0.3));
  return phi;
}

// float central differences (eps 1e-3, the rounded step is used) of a loss computed in double,
// compared entry by entry: |analytic - fd| <= kRtol * max(|analytic|, |fd|) + kAtol * scale,
// where scale is the largest analytic entry of the check
constexpr float kEps = 1e-3F;
constexpr double kRtol = 1e-2;
constexpr double kAtol = 1e-3;

// a finite difference, and whether the ReLU pattern changed within the step (a kink, where there
// is no derivative to compare)
struct Difference {
  double value;
  bool kink;
};

Difference CentralDifference(float* v, const auto& loss, const auto& pattern) {
  const std::vector<bool> base = pattern();
  const float v0 = *v;
  *v = v0 + kEps;
  const float up = *v;
  const double plus = loss();
  const bool kink_up = pattern() != base;
  *v = v0 - kEps;
  const float down = *v;
  const double minus = loss();
  const bool kink_down = pattern() != base;
  *v = v0;
  return {(plus - minus) / (double{up} - double{down}), kink_up || kink_down};
}

// counts the compared entries and the skipped kinks; at most 5% may be skipped
struct Tally {
  int checked = 0;
  int kinks = 0;
  void Expect() const {
    EXPECT_GT(checked, 0);
    EXPECT_LE(kinks, checked / 20 + 1) << checked << " compared";
  }
};

double Scale(const float* v, std::size_t n) {
  double scale = 0.0;
  for (std::size_t i = 0; i < n; ++i) scale = std::max(scale, std::abs(double{v[i]}));
  return scale;
}

// the sign of every ReLU pre-activation of g_phi(o), in double through the documented layout
// (plain loops: Eigen's AVX-512 reductions trip a false -Wmaybe-uninitialized in GCC 12)
std::vector<bool> ReluPattern(const Transform& t, const std::vector<float>& o) {
  const auto d = static_cast<Eigen::Index>(o.size());
  const std::vector<Block> b = Blocks(d);
  const auto at = [&](Eigen::Index i) { return double{t.params()[i]}; };
  std::vector<bool> pattern;
  std::vector<double> r(kL);
  double mean = 0.0;
  for (Eigen::Index i = 0; i < kL; ++i) {
    double pre = at(b[1].begin + i);
    for (Eigen::Index j = 0; j < d; ++j) pre += at(j * kL + i) * o[static_cast<std::size_t>(j)];
    pattern.push_back(pre > 0.0);
    r[static_cast<std::size_t>(i)] = pre > 0.0 ? pre : 0.0;
    mean += r[static_cast<std::size_t>(i)] / kL;
  }
  double var = 0.0;
  for (double& x : r) {
    x -= mean;
    var += x * x / kL;
  }
  const double std_dev = std::sqrt(var + double{Transform::kLayerNormEps});
  for (Eigen::Index i = 0; i < kH; ++i) {
    double pre = at(b[3].begin + i);
    for (Eigen::Index j = 0; j < kL; ++j) {
      pre += at(b[2].begin + j * kH + i) * (r[static_cast<std::size_t>(j)] / std_dev);
    }
    pattern.push_back(pre > 0.0);
  }
  return pattern;
}

// sum(r .* g_phi(o)) in double
double LinearLoss(const Transform& t, const std::vector<float>& o, const std::vector<float>& r) {
  std::vector<float> out(o.size());
  t.Apply(o.data(), out.data());
  double sum = 0.0;
  for (std::size_t i = 0; i < o.size(); ++i) sum += double{r[i]} * double{out[i]};
  return sum;
}

TEST(TransformBackwardTest, AtZeroPhiOnlyTheDecoderBiasHasAGradient) {
  // ReLU(0) and the LayerNorm of a constant (exactly 0) stop everything but b_d; d_obs is d_out
  // (exact)
  const Transform t(73);
  core::Rng rng(1);
  const std::vector<float> o = RandomVector(rng, 73, -1.0, 1.0);
  const std::vector<float> d_out = RandomVector(rng, 73, -1.0, 1.0);
  Eigen::VectorXf grad = Eigen::VectorXf::Zero(t.num_params());
  std::vector<float> d_obs(73);
  t.Backward(o.data(), d_out.data(), &grad, d_obs.data());
  const Block bd = Blocks(73).back();
  EXPECT_TRUE((grad.head(bd.begin).array() == 0.0F).all());
  for (Eigen::Index i = 0; i < 73; ++i) {
    EXPECT_EQ(grad[bd.begin + i], d_out[static_cast<std::size_t>(i)]);
  }
  EXPECT_EQ(d_obs, d_out);
}

TEST(TransformBackwardTest, GradientsMatchFiniteDifferencesForEveryBlock) {
  // every parameter of every block and every entry of d_obs at a random non-zero phi, for the
  // loss sum(r .* o_hat); float FD with eps 1e-3, |analytic - fd| <= 1e-2 max(|analytic|, |fd|)
  // + 1e-3 max |analytic|; entries whose step crosses a ReLU kink are skipped (at most 5%)
  core::Rng rng(2);
  for (Eigen::Index d : {7, 73}) {
    Transform t(static_cast<int>(d));
    t.set_params(RandomPhi(d, 10 + static_cast<std::uint64_t>(d)));
    std::vector<float> o = RandomVector(rng, d, -1.0, 1.0);
    const std::vector<float> r = RandomVector(rng, d, -1.0, 1.0);
    Eigen::VectorXf grad = Eigen::VectorXf::Zero(t.num_params());
    std::vector<float> d_obs(static_cast<std::size_t>(d));
    t.Backward(o.data(), r.data(), &grad, d_obs.data());

    const auto loss = [&] { return LinearLoss(t, o, r); };
    const auto pattern = [&] { return ReluPattern(t, o); };
    const double scale = std::max(Scale(grad.data(), static_cast<std::size_t>(grad.size())),
                                  Scale(d_obs.data(), d_obs.size()));
    Tally tally;
    const auto check = [&](float* v, float analytic, const char* what, Eigen::Index i) {
      const Difference fd = CentralDifference(v, loss, pattern);
      if (fd.kink) {
        ++tally.kinks;
        return;
      }
      ++tally.checked;
      const double tol =
          kRtol * std::max(std::abs(fd.value), std::abs(double{analytic})) + kAtol * scale;
      EXPECT_NEAR(analytic, fd.value, tol) << "d " << d << " " << what << " entry " << i;
    };
    for (const Block& b : Blocks(d)) {
      for (Eigen::Index i = b.begin; i < b.end; ++i) {
        check(t.mutable_params().data() + i, grad[i], b.name, i - b.begin);
      }
      // a random phi gives every block a gradient
      EXPECT_GT(Scale(grad.data() + b.begin, static_cast<std::size_t>(b.end - b.begin)), 1e-2)
          << b.name;
    }
    for (std::size_t i = 0; i < o.size(); ++i) {
      check(o.data() + i, d_obs[i], "d_obs", static_cast<Eigen::Index>(i));
    }
    tally.Expect();
  }
}

TEST(TransformBackwardTest, AccumulatesAndAllowsAliasing) {
  Transform t(73);
  t.set_params(RandomPhi(73, 3));
  core::Rng rng(3);
  const std::vector<float> o = RandomVector(rng, 73, -1.0, 1.0);
  const std::vector<float> d_out = RandomVector(rng, 73, -1.0, 1.0);
  Eigen::VectorXf once = Eigen::VectorXf::Zero(t.num_params());
  std::vector<float> d_obs(73);
  t.Backward(o.data(), d_out.data(), &once, d_obs.data());

  // a second call adds the same gradient (to 1e-6 relative: the compiler may fuse the adds)
  Eigen::VectorXf twice = once;
  t.Backward(o.data(), d_out.data(), &twice, nullptr);
  EXPECT_LE((twice - 2.0F * once).norm(), 1e-6F * once.norm());
  EXPECT_GT(once.norm(), 0.0F);

  // d_obs written over d_out or over obs gives the same bits, and so does the gradient
  std::vector<float> in_place = d_out;
  Eigen::VectorXf g1 = Eigen::VectorXf::Zero(t.num_params());
  t.Backward(o.data(), in_place.data(), &g1, in_place.data());
  EXPECT_EQ(in_place, d_obs);
  std::vector<float> over_obs = o;
  Eigen::VectorXf g2 = Eigen::VectorXf::Zero(t.num_params());
  t.Backward(over_obs.data(), d_out.data(), &g2, over_obs.data());
  EXPECT_EQ(over_obs, d_obs);
  EXPECT_EQ(
      std::memcmp(g1.data(), once.data(), sizeof(float) * static_cast<std::size_t>(once.size())),
      0);
  EXPECT_EQ(
      std::memcmp(g2.data(), once.data(), sizeof(float) * static_cast<std::size_t>(once.size())),
      0);

  Eigen::VectorXf wrong = Eigen::VectorXf::Zero(t.num_params() + 1);
  EXPECT_THROW(t.Backward(o.data(), d_out.data(), &wrong), std::invalid_argument);
}

TEST(TransformBackwardTest, PolicyLogProbChainMatchesFiniteDifferences) {
  // d log pi(u | policy(g_phi(o))) / d phi, chained as Mlp::Backward's dx into
  // Transform::Backward, against central differences of the frozen Policy's log-probability
  // (through Policy::Forward and LogProb) for every 13th entry of every block; float FD and
  // tolerance as above
  const PolicyArch arch{.obs_dim = 73};
  Mlp mlp({73, 256, 256, 4});
  core::Rng init(4, core::Stream::kPolicyInit);
  mlp.InitGlorot(init, 0.5F);
  mlp.mutable_params()[mlp.bias_offset(2) + 3] = 6.0F;  // one log-std clamped at the maximum
  const Policy policy = mlp.ToPolicy(arch);
  Transform t(73);
  t.set_params(RandomPhi(73, 5));
  core::Rng rng(6);
  const std::vector<float> o = RandomVector(rng, 73, -1.0, 1.0);

  // analytic: o_hat, the policy head, a fixed sample u, then back through both networks
  Eigen::MatrixXf o_hat(73, 1);
  t.Apply(o.data(), o_hat.data());
  MlpCache cache;
  Eigen::MatrixXf y;
  mlp.Forward(o_hat, &cache, &y);
  const Eigen::Vector2f mean = y.col(0).head<2>();
  const Eigen::Vector2f raw_log_std = y.col(0).tail<2>();
  const Eigen::Vector2f log_std = ClampLogStd(raw_log_std, arch.log_std_min, arch.log_std_max);
  ASSERT_EQ(log_std[1], arch.log_std_max);
  // a sample 1.5 and -2 standard deviations from the mean, so that both heads matter
  const Eigen::Vector2f u(mean[0] + 1.5F * std::exp(log_std[0]),
                          mean[1] - 2.0F * std::exp(log_std[1]));
  const LogProbGrad lg = LogProbGradient(u, mean, log_std);
  Eigen::Vector2f d_log_std = lg.d_log_std;
  MaskClampedGrad(raw_log_std, arch.log_std_min, arch.log_std_max, &d_log_std);
  Eigen::MatrixXf dy(4, 1);
  dy << lg.d_mean[0], lg.d_mean[1], d_log_std[0], d_log_std[1];
  Eigen::VectorXf grad_policy = Eigen::VectorXf::Zero(mlp.num_params());
  Eigen::MatrixXf d_o_hat;
  mlp.Backward(cache, dy, &grad_policy, &d_o_hat);
  Eigen::VectorXf grad = Eigen::VectorXf::Zero(t.num_params());
  t.Backward(o.data(), d_o_hat.data(), &grad);

  // numeric: the frozen policy's log-likelihood as a function of phi
  std::vector<float> adapted(73);
  const auto loss = [&] {
    t.Apply(o.data(), adapted.data());
    const PolicyOutput out = policy.Forward(adapted.data());
    return LogProb(u, out.mean, out.log_std);
  };
  // kinks: the transform's ReLUs and the policy's, from the float forward pass
  const auto pattern = [&] {
    std::vector<bool> p = ReluPattern(t, o);
    Eigen::MatrixXf x(73, 1);
    t.Apply(o.data(), x.data());
    MlpCache c;
    Eigen::MatrixXf out;
    mlp.Forward(x, &c, &out);
    for (std::size_t k = 1; k < c.inputs.size(); ++k) {
      for (Eigen::Index i = 0; i < c.inputs[k].size(); ++i) p.push_back(c.inputs[k](i) > 0.0F);
    }
    return p;
  };
  const double scale = Scale(grad.data(), static_cast<std::size_t>(grad.size()));
  EXPECT_GT(scale, 0.1);
  Tally tally;
  for (const Block& b : Blocks(73)) {
    for (Eigen::Index i = b.begin; i < b.end; i += 13) {
      const Difference fd = CentralDifference(t.mutable_params().data() + i, loss, pattern);
      if (fd.kink) {
        ++tally.kinks;
        continue;
      }
      ++tally.checked;
      const double tol =
          kRtol * std::max(std::abs(fd.value), std::abs(double{grad[i]})) + kAtol * scale;
      EXPECT_NEAR(grad[i], fd.value, tol) << b.name << " entry " << i - b.begin;
    }
  }
  tally.Expect();
}

}  // namespace
}  // namespace dcada::nn
