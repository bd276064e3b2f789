#include "common/nn/adam.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <stdexcept>

#include "common/core/rng.h"
#include "tests/support/eigen_util.h"

namespace dcada::nn {
namespace {

using test::MaxAbs;

Eigen::VectorXf RandomVector(core::Rng& rng, Eigen::Index n, double lo, double hi) {
  Eigen::VectorXf v(n);
  for (Eigen::Index i = 0; i < n; ++i) v[i] = static_cast<float>(rng.Uniform(lo, hi));
  return v;
}

bool SameBits(const Eigen::VectorXf& a, const Eigen::VectorXf& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), static_cast<std::size_t>(a.size()) * sizeof(float)) == 0;
}

Eigen::VectorXf Vec(std::initializer_list<float> values) {
  Eigen::VectorXf v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (float x : values) v[i++] = x;
  return v;
}

TEST(AdamTest, FirstStepMovesEachCoordinateByLr) {
  // bias correction makes the first step -lr * g / (|g| + eps), i.e. -lr * sign(g) whatever the
  // gradient's scale when |g| >> eps; to 1e-5 * lr plus the rounding of p (1e-7)
  core::Rng rng(1);
  for (double scale : {1e-3, 1.0, 1e3}) {
    Adam adam(50, 0.01F);
    Eigen::VectorXf p = RandomVector(rng, 50, -1.0, 1.0);
    const Eigen::VectorXf p0 = p;
    Eigen::VectorXf g = RandomVector(rng, 50, 0.1 * scale, scale);
    for (Eigen::Index i = 0; i < 50; i += 2) g[i] = -g[i];
    adam.Step(&p, g);
    EXPECT_EQ(adam.step_count(), 1);
    for (Eigen::Index i = 0; i < 50; ++i) {
      const double expected = -0.01 * double{g[i]} / (std::abs(double{g[i]}) + 1e-8);
      EXPECT_NEAR(double{p[i]} - double{p0[i]}, expected, 1e-5 * 0.01 + 1e-7) << scale << " " << i;
    }
  }
}

TEST(AdamTest, TwoStepsMatchHandComputationExactly) {
  // dyadic hyperparameters and gradients (beta1 = beta2 = 0.75, lr = 0.25, eps = 0) keep every
  // intermediate exact in float, so the result is exact whatever the compiler fuses.
  // step 1: c1 = c2 = 1/4, m_hat = g, v_hat = g^2, so p -= lr * sign(g)
  // step 2: c1 = c2 = 7/16; per coordinate (g1, g2) -> (m, v) -> m_hat / sqrt(v_hat):
  //   (-1, 5/2) -> (7/16, 7/4) -> 1 / 2;   (1, -5/2) -> (-7/16, 7/4) -> -1/2
  //   (3, -1/2) -> (7/16, 7/4) -> 1 / 2;   (-3/2, 15/4) -> (21/32, 63/16) -> 3/2 / 3 = 1/2
  Adam adam(4, 0.25F, 0.75F, 0.75F, 0.0F);
  Eigen::VectorXf p = Vec({1.0F, 1.0F, 1.0F, 1.0F});
  adam.Step(&p, Vec({-1.0F, 1.0F, 3.0F, -1.5F}));
  EXPECT_TRUE(SameBits(p, Vec({1.25F, 0.75F, 0.75F, 1.25F})));
  EXPECT_TRUE(SameBits(adam.first_moment(), Vec({-0.25F, 0.25F, 0.75F, -0.375F})));
  EXPECT_TRUE(SameBits(adam.second_moment(), Vec({0.25F, 0.25F, 2.25F, 0.5625F})));
  adam.Step(&p, Vec({2.5F, -2.5F, -0.5F, 3.75F}));
  EXPECT_TRUE(SameBits(p, Vec({1.125F, 0.875F, 0.625F, 1.125F})));
  EXPECT_TRUE(SameBits(adam.first_moment(), Vec({0.4375F, -0.4375F, 0.4375F, 0.65625F})));
  EXPECT_TRUE(SameBits(adam.second_moment(), Vec({1.75F, 1.75F, 1.75F, 3.9375F})));
  EXPECT_EQ(adam.step_count(), 2);
}

TEST(AdamTest, TwoStepsWithDefaultsMatchDoubleReference) {
  // the default hyperparameters against the same formula in double, to 1e-6 relative
  const float lr = 3e-4F;
  Adam adam(3, lr);
  Eigen::VectorXf p = Vec({0.5F, -2.0F, 0.0F});
  const Eigen::VectorXf g1 = Vec({0.3F, -1.5F, 1e-6F});
  const Eigen::VectorXf g2 = Vec({-0.1F, -0.5F, 2e-6F});
  adam.Step(&p, g1);
  adam.Step(&p, g2);
  const double b1 = 0.9F, b2 = 0.999F, eps = 1e-8F;
  for (Eigen::Index i = 0; i < 3; ++i) {
    double q = i == 0 ? 0.5 : (i == 1 ? -2.0 : 0.0);
    double m = 0.0, v = 0.0;
    for (int t = 1; t <= 2; ++t) {
      const double g = t == 1 ? g1[i] : g2[i];
      m = b1 * m + (1 - b1) * g;
      v = b2 * v + (1 - b2) * g * g;
      q -= double{lr} * (m / (1 - std::pow(b1, t))) / (std::sqrt(v / (1 - std::pow(b2, t))) + eps);
    }
    EXPECT_NEAR(p[i], q, 1e-6 * std::abs(q) + 1e-9) << i;
  }
}

TEST(AdamTest, EpsIsAddedOutsideTheSquareRoot) {
  // g = eps: the first step is lr * g / (|g| + eps) = lr / 2 (to 1e-5 relative); inside the
  // root it would be about lr * 1e-4
  Adam adam(1, 1.0F, 0.9F, 0.999F, 1e-8F);
  Eigen::VectorXf p = Vec({0.0F});
  adam.Step(&p, Vec({1e-8F}));
  EXPECT_NEAR(p[0], -0.5F, 0.5e-5F);
}

TEST(AdamTest, ConvergesOnAQuadratic) {
  // f(x) = 0.5 sum a_i (x_i - c_i)^2 with curvatures from 0.1 to 10; a decaying lr through
  // set_lr; every coordinate ends within 1e-3 of the minimum
  core::Rng rng(2);
  const Eigen::VectorXf a = RandomVector(rng, 20, 0.1, 10.0);
  const Eigen::VectorXf c = RandomVector(rng, 20, -3.0, 3.0);
  Eigen::VectorXf x = Eigen::VectorXf::Zero(20);
  Adam adam(20, 0.1F);
  for (int phase = 0; phase < 3; ++phase) {
    adam.set_lr(0.1F * std::pow(0.1F, static_cast<float>(phase)));
    for (int step = 0; step < 1000; ++step) {
      const Eigen::VectorXf grad = a.cwiseProduct(x - c);
      adam.Step(&x, grad);
    }
  }
  EXPECT_FLOAT_EQ(adam.lr(), 1e-3F);
  EXPECT_EQ(adam.step_count(), 3000);
  EXPECT_LT(MaxAbs(x - c), 1e-3F);
}

TEST(AdamTest, StateIsACopyableValue) {
  core::Rng rng(3);
  Adam adam(10, 0.01F);
  Eigen::VectorXf p = RandomVector(rng, 10, -1.0, 1.0);
  adam.Step(&p, RandomVector(rng, 10, -1.0, 1.0));
  Adam copy = adam;
  EXPECT_TRUE(copy == adam);

  // the same gradients from the same state give the same bits; the copy is independent
  Eigen::VectorXf q = p;
  const Eigen::VectorXf g = RandomVector(rng, 10, -1.0, 1.0);
  adam.Step(&p, g);
  EXPECT_FALSE(copy == adam);
  EXPECT_EQ(copy.step_count(), 1);
  copy.Step(&q, g);
  EXPECT_TRUE(copy == adam);
  EXPECT_TRUE(SameBits(p, q));

  // saved through the accessors and restored into a fresh optimiser
  Adam restored(10, 0.01F);
  restored.SetState(adam.step_count(), adam.first_moment(), adam.second_moment());
  EXPECT_TRUE(restored == adam);
  EXPECT_THROW(restored.SetState(-1, adam.first_moment(), adam.second_moment()),
               std::invalid_argument);
  EXPECT_THROW(restored.SetState(1, Eigen::VectorXf::Zero(3), adam.second_moment()),
               std::invalid_argument);
  EXPECT_THROW(restored.SetState(1, adam.first_moment(), -adam.second_moment()),
               std::invalid_argument);
}

TEST(AdamTest, RejectsBadArguments) {
  EXPECT_THROW(Adam(-1, 0.1F), std::invalid_argument);
  EXPECT_THROW(Adam(3, -0.1F), std::invalid_argument);
  EXPECT_THROW(Adam(3, 0.1F, 1.0F), std::invalid_argument);
  EXPECT_THROW(Adam(3, 0.1F, 0.9F, -0.1F), std::invalid_argument);
  EXPECT_THROW(Adam(3, 0.1F, 0.9F, 0.999F, -1e-8F), std::invalid_argument);
  Adam adam(3, 0.1F);
  EXPECT_THROW(adam.set_lr(std::numeric_limits<float>::quiet_NaN()), std::invalid_argument);
  Eigen::VectorXf p = Eigen::VectorXf::Zero(3);
  EXPECT_THROW(adam.Step(&p, Eigen::VectorXf::Zero(2)), std::invalid_argument);
  Eigen::VectorXf wrong = Eigen::VectorXf::Zero(4);
  EXPECT_THROW(adam.Step(&wrong, Eigen::VectorXf::Zero(4)), std::invalid_argument);
  EXPECT_EQ(adam.step_count(), 0);
}

TEST(ClipGradNormTest, ScalesToMaxNormAndReturnsTheOriginalNorm) {
  // (3, 4, 0) * 10 has norm 50; clipped to 1 it is (0.06, 0.08, 0), norm 1 to 1e-6
  Eigen::VectorXf g = Vec({30.0F, 40.0F, 0.0F});
  EXPECT_FLOAT_EQ(ClipGradNorm(&g, 1.0F), 50.0F);
  EXPECT_NEAR(g.norm(), 1.0F, 1e-6F);
  EXPECT_NEAR(g[0], 0.6F, 1e-6F);
  EXPECT_NEAR(g[1], 0.8F, 1e-6F);
  EXPECT_EQ(g[2], 0.0F);

  // a long random gradient keeps its direction
  core::Rng rng(4);
  Eigen::VectorXf r = RandomVector(rng, 5897, -1.0, 1.0);
  const Eigen::VectorXf r0 = r;
  const float norm = ClipGradNorm(&r, 0.5F);
  EXPECT_NEAR(norm, r0.norm(), 1e-5F * r0.norm());
  EXPECT_NEAR(r.norm(), 0.5F, 1e-6F);
  EXPECT_NEAR(r.dot(r0) / (r.norm() * r0.norm()), 1.0F, 1e-6F);
}

TEST(ClipGradNormTest, NoOpUnderTheLimitDisabledOrNonFinite) {
  Eigen::VectorXf g = Vec({0.3F, -0.4F});
  const Eigen::VectorXf g0 = g;
  EXPECT_FLOAT_EQ(ClipGradNorm(&g, 1.0F), 0.5F);
  EXPECT_TRUE(SameBits(g, g0));
  EXPECT_FLOAT_EQ(ClipGradNorm(&g, 0.5F), 0.5F);  // at the limit: unchanged
  EXPECT_TRUE(SameBits(g, g0));

  Eigen::VectorXf big = Vec({300.0F, -400.0F});
  const Eigen::VectorXf big0 = big;
  EXPECT_FLOAT_EQ(ClipGradNorm(&big, 0.0F), 500.0F);
  EXPECT_FLOAT_EQ(ClipGradNorm(&big, -1.0F), 500.0F);
  EXPECT_TRUE(SameBits(big, big0));

  Eigen::VectorXf inf = Vec({std::numeric_limits<float>::infinity(), 1.0F});
  const Eigen::VectorXf inf0 = inf;
  EXPECT_FALSE(std::isfinite(ClipGradNorm(&inf, 1.0F)));
  EXPECT_TRUE(SameBits(inf, inf0));
}

}  // namespace
}  // namespace dcada::nn
