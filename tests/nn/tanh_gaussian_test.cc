#include "common/nn/tanh_gaussian.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "common/core/rng.h"
#include "common/nn/policy.h"

namespace dcada::nn {
namespace {

Eigen::Vector2f RandomVec2(core::Rng& rng, double lo, double hi) {
  return {static_cast<float>(rng.Uniform(lo, hi)), static_cast<float>(rng.Uniform(lo, hi))};
}

// log of the change-of-variables density p_a(tanh u) = N(u; mean, sigma) / (1 - tanh^2 u),
// naively in double (fine for moderate u; 1 - tanh^2 rounds to 0 near |u| = 19)
double NaiveLogProb(const Eigen::Vector2f& u, const Eigen::Vector2f& mean,
                    const Eigen::Vector2f& log_std) {
  double density = 1.0;
  for (int j = 0; j < 2; ++j) {
    const double sigma = std::exp(double{log_std[j]});
    const double z = (double{u[j]} - double{mean[j]}) / sigma;
    const double normal = std::exp(-0.5 * z * z) / (std::sqrt(2.0 * std::numbers::pi) * sigma);
    const double t = std::tanh(double{u[j]});
    density *= normal / (1.0 - t * t);
  }
  return std::log(density);
}

// log(1 - tanh^2 u) = -2 log cosh u, written to stay exact for large |u|
double LogSech2(double u) {
  const double a = std::abs(u);
  return -2.0 * (a + std::log1p(std::exp(-2.0 * a)) - std::numbers::ln2);
}

TEST(TanhGaussianTest, LogProbMatchesNaiveDensity) {
  // |u| <= 3: the naive formula is accurate; agreement to 1e-10 absolute
  core::Rng rng(1);
  for (int trial = 0; trial < 1000; ++trial) {
    const Eigen::Vector2f u = RandomVec2(rng, -3.0, 3.0);
    const Eigen::Vector2f mean = RandomVec2(rng, -1.5, 1.5);
    const Eigen::Vector2f log_std = RandomVec2(rng, -2.0, 1.0);
    ASSERT_NEAR(LogProb(u, mean, log_std), NaiveLogProb(u, mean, log_std), 1e-10) << trial;
  }
}

TEST(TanhGaussianTest, LogProbIsFiniteAndExactForLargeU) {
  // up to |u| = 20 (and beyond), against the -2 log cosh form, to 1e-9 relative
  const Eigen::Vector2f mean(0.3F, -0.2F);
  const Eigen::Vector2f log_std(0.5F, 1.5F);
  for (float a = -25.0F; a <= 25.0F; a += 0.5F) {
    const Eigen::Vector2f u(a, -a);
    const double lp = LogProb(u, mean, log_std);
    ASSERT_TRUE(std::isfinite(lp)) << a;
    double expected = 0.0;
    for (int j = 0; j < 2; ++j) {
      const double z = (double{u[j]} - double{mean[j]}) / std::exp(double{log_std[j]});
      expected += -0.5 * z * z - double{log_std[j]} - 0.5 * std::log(2.0 * std::numbers::pi) -
                  LogSech2(u[j]);
    }
    ASSERT_NEAR(lp, expected, 1e-9 * std::abs(expected)) << a;
  }
}

TEST(TanhGaussianTest, GradientsMatchFiniteDifferences) {
  // central differences in double on the float inputs (eps 1e-3, the rounded step is used);
  // |analytic - fd| <= 1e-5 max(1, |fd|)
  core::Rng rng(2);
  constexpr float kEps = 1e-3F;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector2f u = RandomVec2(rng, -3.0, 3.0);
    Eigen::Vector2f mean = RandomVec2(rng, -1.5, 1.5);
    Eigen::Vector2f log_std = RandomVec2(rng, -2.0, 1.0);
    const LogProbGrad g = LogProbGradient(u, mean, log_std);
    for (int j = 0; j < 2; ++j) {
      for (Eigen::Vector2f* v : {&mean, &log_std}) {
        const float v0 = (*v)[j];
        (*v)[j] = v0 + kEps;
        const float up = (*v)[j];
        const double plus = LogProb(u, mean, log_std);
        (*v)[j] = v0 - kEps;
        const float down = (*v)[j];
        const double minus = LogProb(u, mean, log_std);
        (*v)[j] = v0;
        const double fd = (plus - minus) / (double{up} - double{down});
        const float analytic = v == &mean ? g.d_mean[j] : g.d_log_std[j];
        ASSERT_NEAR(analytic, fd, 1e-5 * std::max(1.0, std::abs(fd)))
            << trial << (v == &mean ? " mean " : " log_std ") << j;
      }
    }
  }
}

TEST(TanhGaussianTest, EntropyIsTheGaussianEntropyWithUnitGradient) {
  // 0.5 log det(2 pi e Sigma), to 1e-12
  core::Rng rng(3);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Vector2f log_std = RandomVec2(rng, -5.0, 2.0);
    const double s0 = std::exp(double{log_std[0]});
    const double s1 = std::exp(double{log_std[1]});
    const double two_pi_e = 2.0 * std::numbers::pi * std::numbers::e;
    const double expected = 0.5 * std::log(two_pi_e * two_pi_e * s0 * s0 * s1 * s1);
    ASSERT_NEAR(Entropy(log_std), expected, 1e-12) << trial;
    const Eigen::Vector2f g = EntropyGradient(log_std);
    ASSERT_EQ(g[0], 1.0F);
    ASSERT_EQ(g[1], 1.0F);
  }
}

TEST(TanhGaussianTest, SampleIsSeededGaussianAndSquashed) {
  const Eigen::Vector2f mean(0.4F, -1.2F);
  const Eigen::Vector2f log_std(-0.5F, 0.3F);
  core::Rng rng(4, core::Stream::kAction);
  core::Rng replay = rng;

  // it draws two standard normals, dimension 0 first
  const TanhSample s = Sample(mean, log_std, rng);
  for (int j = 0; j < 2; ++j) {
    const double n = replay.Normal();
    const double u = double{mean[j]} + std::exp(double{log_std[j]}) * n;
    EXPECT_EQ(s.u[j], static_cast<float>(u));
    EXPECT_EQ(s.action[j], std::tanh(s.u[j]));
  }
  EXPECT_TRUE(rng == replay);

  // moments over 40000 draws: the mean within 5 standard errors, the std within 2 percent
  constexpr int kN = 40000;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  Eigen::Vector2d sum_sq = Eigen::Vector2d::Zero();
  for (int i = 0; i < kN; ++i) {
    const TanhSample t = Sample(mean, log_std, rng);
    const Eigen::Vector2d u = t.u.cast<double>();
    sum += u;
    sum_sq += u.cwiseProduct(u);
    ASSERT_LE(t.action.cwiseAbs().maxCoeff(), 1.0F);
  }
  for (int j = 0; j < 2; ++j) {
    const double m = sum[j] / kN;
    const double sd = std::sqrt(sum_sq[j] / kN - m * m);
    const double sigma = std::exp(double{log_std[j]});
    EXPECT_NEAR(m, mean[j], 5.0 * sigma / std::sqrt(double{kN})) << j;
    EXPECT_NEAR(sd, sigma, 0.02 * sigma) << j;
  }
}

TEST(TanhGaussianTest, ClampMatchesPolicyAndMasksGradient) {
  const float lo = PolicyArch{}.log_std_min;
  const float hi = PolicyArch{}.log_std_max;
  const Eigen::Vector2f raw(-7.0F, 0.5F);
  const Eigen::Vector2f clamped = ClampLogStd(raw, lo, hi);
  EXPECT_EQ(clamped[0], lo);
  EXPECT_EQ(clamped[1], 0.5F);
  EXPECT_EQ(ClampLogStd(Eigen::Vector2f(3.0F, hi), lo, hi), Eigen::Vector2f(hi, hi));

  // the gradient passes inside the range and at the bounds, and is zero outside
  Eigen::Vector2f g(2.0F, -3.0F);
  MaskClampedGrad(raw, lo, hi, &g);
  EXPECT_EQ(g, Eigen::Vector2f(0.0F, -3.0F));
  g = Eigen::Vector2f(2.0F, -3.0F);
  MaskClampedGrad(Eigen::Vector2f(lo, hi), lo, hi, &g);
  EXPECT_EQ(g, Eigen::Vector2f(2.0F, -3.0F));
  g = Eigen::Vector2f(2.0F, -3.0F);
  MaskClampedGrad(Eigen::Vector2f(hi + 1e-3F, lo - 1e-3F), lo, hi, &g);
  EXPECT_EQ(g, Eigen::Vector2f(0.0F, 0.0F));

  // the same clamp as Policy::Forward: a policy whose log-std head is just its biases
  Policy zero(PolicyArch{.obs_dim = 3});
  std::vector<NamedTensor> t = zero.Tensors();
  t[7].data = {-7.0F, 2.5F};
  const Policy policy = Policy::FromTensors(zero.arch(), t);
  const float obs[3] = {0.1F, 0.2F, 0.3F};
  EXPECT_EQ(policy.Forward(obs).log_std, ClampLogStd(Eigen::Vector2f(-7.0F, 2.5F), lo, hi));
}

}  // namespace
}  // namespace dcada::nn
