#include "common/nn/transform.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "common/core/rng.h"

namespace dcada::nn {
namespace {

constexpr int kObsDims[] = {73, 71, 70};
constexpr Eigen::Index kL = Transform::kLatent;
constexpr Eigen::Index kH = Transform::kHidden;

// offsets of the blocks of phi as documented in transform.h
struct Layout {
  explicit Layout(Eigen::Index obs_dim) : d(obs_dim) {
    be = kL * d;
    wh = be + kL;
    bh = wh + kH * kL;
    wd = bh + kH;
    bd = wd + d * kH;
    end = bd + d;
  }
  Eigen::Index d, be, wh, bh, wd, bd, end;
};

std::vector<float> RandomVector(core::Rng& rng, std::size_t n, double lo, double hi) {
  std::vector<float> v(n);
  for (float& x : v) x = static_cast<float>(rng.Uniform(lo, hi));
  return v;
}

// a canonical float: finite, not -0.0; half uniform in [-2, 2), half any finite bit pattern
float CanonicalFloat(core::Rng& rng) {
  if (rng.Below(2) == 0) return static_cast<float>(rng.Uniform(-2.0, 2.0));
  while (true) {
    const auto bits = static_cast<std::uint32_t>(rng.NextU64() >> 32U);
    const auto x = std::bit_cast<float>(bits);
    if (std::isfinite(x) && bits != 0x80000000U) return x;
  }
}

void FillUniform(core::Rng& rng, Eigen::VectorXf& phi, Eigen::Index begin, Eigen::Index end,
                 double lo, double hi) {
  for (Eigen::Index i = begin; i < end; ++i) phi[i] = static_cast<float>(rng.Uniform(lo, hi));
}

// a generic non-zero phi
Eigen::VectorXf RandomPhi(Eigen::Index obs_dim, std::uint64_t seed) {
  const Layout l(obs_dim);
  core::Rng rng(seed, core::Stream::kPerturb);
  Eigen::VectorXf phi(l.end);
  FillUniform(rng, phi, 0, l.be, -0.3, 0.3);
  FillUniform(rng, phi, l.be, l.wh, -0.2, 0.2);
  FillUniform(rng, phi, l.wh, l.bh, -0.3, 0.3);
  FillUniform(rng, phi, l.bh, l.wd, -0.2, 0.2);
  FillUniform(rng, phi, l.wd, l.bd, -0.3, 0.3);
  FillUniform(rng, phi, l.bd, l.end, -0.2, 0.2);
  return phi;
}

// straightforward LayerNorm in double, without affine: biased variance over all units
std::vector<double> ReferenceLayerNorm(const std::vector<double>& x) {
  const auto n = static_cast<double>(x.size());
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= n;
  double var = 0.0;
  for (double v : x) var += (v - mean) * (v - mean);
  var /= n;
  std::vector<double> y(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    y[i] = (x[i] - mean) / std::sqrt(var + double{Transform::kLayerNormEps});
  }
  return y;
}

// the whole transform in double, reading phi through the documented layout
std::vector<double> ReferenceApply(const Eigen::VectorXf& phi, const std::vector<float>& o) {
  const auto d = static_cast<Eigen::Index>(o.size());
  const Layout l(d);
  auto at = [&](Eigen::Index i) { return double{phi[i]}; };
  std::vector<double> pre(kL);
  for (Eigen::Index i = 0; i < kL; ++i) {
    double sum = at(l.be + i);
    for (Eigen::Index j = 0; j < d; ++j) sum += at(j * kL + i) * o[static_cast<std::size_t>(j)];
    pre[static_cast<std::size_t>(i)] = std::max(sum, 0.0);
  }
  const std::vector<double> z = ReferenceLayerNorm(pre);
  std::vector<double> h(kH);
  for (Eigen::Index i = 0; i < kH; ++i) {
    double sum = at(l.bh + i);
    for (Eigen::Index j = 0; j < kL; ++j)
      sum += at(l.wh + j * kH + i) * z[static_cast<std::size_t>(j)];
    h[static_cast<std::size_t>(i)] = std::max(sum, 0.0);
  }
  std::vector<double> out(o.size());
  for (Eigen::Index i = 0; i < d; ++i) {
    double sum = at(l.bd + i);
    for (Eigen::Index j = 0; j < kH; ++j)
      sum += at(l.wd + j * d + i) * h[static_cast<std::size_t>(j)];
    out[static_cast<std::size_t>(i)] = o[static_cast<std::size_t>(i)] + sum;
  }
  return out;
}

std::vector<float> Apply(const Transform& t, const std::vector<float>& o) {
  std::vector<float> out(o.size());
  t.Apply(o.data(), out.data());
  return out;
}

bool SameBits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

TEST(TransformTest, NumParamsFormula) {
  for (int d : {1, 70, 71, 73}) {
    const Transform t(d);
    EXPECT_EQ(t.obs_dim(), d);
    EXPECT_EQ(t.num_params(), 32 * d + 32 + 32 * 32 + 32 + d * 32 + d) << d;
    EXPECT_EQ(t.params().size(), t.num_params());
    EXPECT_TRUE((t.params().array() == 0.0F).all());
  }
  // warehouse, search and rescue, mapping (docs/METHODS.md §Transform)
  EXPECT_EQ(Transform(73).num_params(), 5833);
  EXPECT_EQ(Transform(71).num_params(), 5703);
  EXPECT_EQ(Transform(70).num_params(), 5638);
}

TEST(TransformTest, BlocksTilePhiInTheDocumentedLayout) {
  for (int d : {1, 70, 71, 73}) {
    const Transform t(d);
    const Layout l(d);
    const std::vector<Transform::Block> b = t.blocks();
    ASSERT_EQ(b.size(), 6U);
    const std::vector<std::string> names = {"W_e", "b_e", "W_h", "b_h", "W_d", "b_d"};
    const std::vector<Eigen::Index> offsets = {0, l.be, l.wh, l.bh, l.wd, l.bd};
    const std::vector<std::pair<int, int>> shapes = {{32, d}, {32, 1}, {32, 32},
                                                     {32, 1}, {d, 32}, {d, 1}};
    int next = 0;
    for (std::size_t i = 0; i < b.size(); ++i) {
      EXPECT_EQ(b[i].name, names[i]) << d;
      EXPECT_EQ(b[i].offset, offsets[i]) << b[i].name;
      EXPECT_EQ(b[i].offset, next) << b[i].name;
      EXPECT_EQ(std::make_pair(b[i].rows, b[i].cols), shapes[i]) << b[i].name;
      next += b[i].size();
    }
    EXPECT_EQ(next, t.num_params()) << d;
    EXPECT_EQ(l.end, t.num_params()) << d;
  }
}

TEST(TransformTest, ConstructorRejectsNonPositiveDim) {
  EXPECT_THROW(Transform(0), std::invalid_argument);
  EXPECT_THROW(Transform(-3), std::invalid_argument);
}

TEST(TransformTest, ZeroPhiIsExactIdentity) {
  core::Rng rng(1);
  for (int d : kObsDims) {
    const Transform t(d);
    for (int trial = 0; trial < 2000; ++trial) {
      std::vector<float> o(static_cast<std::size_t>(d));
      for (float& x : o) x = CanonicalFloat(rng);
      // include exact zeros, denormals and extremes every few trials
      if (trial % 7 == 0) o[0] = 0.0F;
      if (trial % 11 == 0) o[1] = -1e-40F;
      if (trial % 13 == 0) o[2] = std::numeric_limits<float>::max();
      if (trial % 17 == 0) o[3] = std::numeric_limits<float>::lowest();
      const std::vector<float> out = Apply(t, o);
      ASSERT_TRUE(SameBits(out, o)) << "obs_dim " << d << " trial " << trial;
    }
  }
}

TEST(TransformTest, ZeroPhiTurnsNegativeZeroIntoPositiveZero) {
  // the documented reason why inputs must be canonical
  const Transform t(73);
  std::vector<float> o(73, 1.0F);
  o[4] = -0.0F;
  const std::vector<float> out = Apply(t, o);
  EXPECT_EQ(out[4], 0.0F);
  EXPECT_FALSE(std::signbit(out[4]));
  o[4] = 0.0F;
  EXPECT_TRUE(SameBits(out, o));
}

TEST(TransformTest, PerturbedPhiChangesOutputDeterministically) {
  core::Rng rng(2);
  for (int d : kObsDims) {
    Transform t(d);
    t.set_params(RandomPhi(d, 7));
    const auto o = RandomVector(rng, static_cast<std::size_t>(d), -2.0, 2.0);
    const std::vector<float> out = Apply(t, o);
    int changed = 0;
    for (std::size_t i = 0; i < o.size(); ++i) changed += out[i] != o[i] ? 1 : 0;
    EXPECT_EQ(changed, d);
    // the same phi in another instance, and repeated calls, give the same bits
    Transform copy(d);
    copy.set_params(t.params());
    for (int i = 0; i < 50; ++i) {
      (void)Apply(t, RandomVector(rng, static_cast<std::size_t>(d), -2.0, 2.0));
      ASSERT_TRUE(SameBits(Apply(t, o), out)) << "call " << i;
      ASSERT_TRUE(SameBits(Apply(copy, o), out)) << "call " << i;
    }
  }
}

TEST(TransformTest, MutableParamsAreViewsIntoTheNetwork) {
  const Layout l(73);
  Transform t(73);
  core::Rng rng(3);
  const auto o = RandomVector(rng, 73, -2.0, 2.0);
  // a decoder bias moves exactly one output; the rest stays the identity
  t.mutable_params()[l.bd + 5] = 0.5F;
  std::vector<float> out = Apply(t, o);
  std::vector<float> expected = o;
  expected[5] = o[5] + 0.5F;
  EXPECT_TRUE(SameBits(out, expected));
  // a full perturbation written through mutable_params equals one given to set_params
  const Eigen::VectorXf phi = RandomPhi(73, 8);
  t.mutable_params() = phi;
  Transform other(73);
  other.set_params(phi);
  EXPECT_TRUE(SameBits(Apply(t, o), Apply(other, o)));
  // and changing a single encoder weight then changes the output
  const std::vector<float> before = Apply(t, o);
  t.mutable_params()[0] += 0.25F;
  EXPECT_FALSE(SameBits(Apply(t, o), before));
}

TEST(TransformTest, SetParamsChecksSize) {
  Transform t(71);
  try {
    t.set_params(Eigen::VectorXf::Zero(t.num_params() - 1));
    ADD_FAILURE() << "set_params did not throw";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(std::to_string(t.num_params())), std::string::npos) << what;
    EXPECT_NE(what.find(std::to_string(t.num_params() - 1)), std::string::npos) << what;
  }
  const Eigen::VectorXf phi = RandomPhi(71, 9);
  t.set_params(phi);
  EXPECT_TRUE((t.params().array() == phi.array()).all());
}

TEST(TransformTest, MatchesDoublePrecisionReference) {
  // float32 over at most 73 terms of O(1) values, the LayerNorm dividing by a std of O(0.1..1):
  // the observed error is <= 1e-6; 2e-5 absolute on outputs of O(1) leaves margin
  constexpr double kTol = 2e-5;
  core::Rng rng(4);
  for (int d : kObsDims) {
    Transform t(d);
    t.set_params(RandomPhi(d, 10 + static_cast<std::uint64_t>(d)));
    double max_delta = 0.0;
    for (int trial = 0; trial < 50; ++trial) {
      const auto o = RandomVector(rng, static_cast<std::size_t>(d), -2.0, 2.0);
      const std::vector<float> out = Apply(t, o);
      const std::vector<double> ref = ReferenceApply(t.params(), o);
      for (std::size_t i = 0; i < o.size(); ++i) {
        ASSERT_NEAR(out[i], ref[i], kTol) << "obs_dim " << d << " i " << i;
        max_delta = std::max(max_delta, std::abs(ref[i] - o[i]));
      }
    }
    EXPECT_GT(max_delta, 0.1);
  }
}

// W_h = I with a large b_h (so the ReLU passes everything), W_d = [I; 0] with b_d = -b_h:
// then out[i] - o[i] is the LayerNorm output z[i] for i < 32; the input is zero on those rows
Transform LayerNormProbe(const Eigen::VectorXf& encoder_and_norm) {
  const Layout l(73);
  constexpr float kShift = 10.0F;  // > max |z| = sqrt(31) (a LayerNorm of 32 units)
  Transform t(73);
  Eigen::VectorXf& phi = t.mutable_params();
  phi.head(l.wh) = encoder_and_norm.head(l.wh);
  for (Eigen::Index i = 0; i < kL; ++i) {
    phi[l.wh + i * kH + i] = 1.0F;
    phi[l.bh + i] = kShift;
    phi[l.wd + i * 73 + i] = 1.0F;
    phi[l.bd + i] = -kShift;
  }
  return t;
}

TEST(TransformTest, LayerNormMatchesDoublePrecisionReference) {
  // out[i] = (z[i] + 10) - 10 in float adds up to ulp(10) ~ 1e-6 to the LayerNorm error; the
  // observed total is <= 1.3e-6, against a tolerance of 1e-5
  constexpr double kTol = 1e-5;
  const Layout l(73);
  core::Rng rng(5);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXf phi = RandomPhi(73, 100 + static_cast<std::uint64_t>(trial));
    const Transform t = LayerNormProbe(phi);
    std::vector<float> o = RandomVector(rng, 73, -2.0, 2.0);
    std::fill(o.begin(), o.begin() + kL, 0.0F);
    const std::vector<float> out = Apply(t, o);

    // reference: z = LayerNorm(ReLU(W_e o + b_e)) in double
    std::vector<double> pre(kL);
    for (Eigen::Index i = 0; i < kL; ++i) {
      double sum = phi[l.be + i];
      for (Eigen::Index j = 0; j < 73; ++j)
        sum += double{phi[j * kL + i]} * o[static_cast<std::size_t>(j)];
      pre[static_cast<std::size_t>(i)] = std::max(sum, 0.0);
    }
    const std::vector<double> z = ReferenceLayerNorm(pre);
    for (std::size_t i = 0; i < z.size(); ++i) {
      ASSERT_NEAR(out[i], z[i], kTol) << "trial " << trial << " unit " << i;
    }
    // rows beyond the latent size are untouched
    for (std::size_t i = z.size(); i < o.size(); ++i) ASSERT_EQ(out[i], o[i]);
  }
}

TEST(TransformTest, LayerNormNormalises) {
  // the latent has mean 0 and biased variance var / (var + eps): no gain or bias rescales it
  const Transform t = LayerNormProbe(RandomPhi(73, 11));
  core::Rng rng(6);
  std::vector<float> o = RandomVector(rng, 73, -2.0, 2.0);
  std::fill(o.begin(), o.begin() + kL, 0.0F);
  const std::vector<float> out = Apply(t, o);
  double mean = 0.0;
  double var = 0.0;
  for (Eigen::Index i = 0; i < kL; ++i) mean += out[static_cast<std::size_t>(i)];
  mean /= static_cast<double>(kL);
  for (Eigen::Index i = 0; i < kL; ++i) {
    var += (out[static_cast<std::size_t>(i)] - mean) * (out[static_cast<std::size_t>(i)] - mean);
  }
  var /= static_cast<double>(kL);
  EXPECT_NEAR(mean, 0.0, 1e-5);
  EXPECT_NEAR(var, 1.0, 1e-3);  // var / (var + 1e-5) with var of O(0.1..1)
}

TEST(TransformTest, LayerNormOfConstantLatentIsZero) {
  // all encoder units below zero: the ReLU output is constant, so the LayerNorm gives exactly 0
  // (no learned bias), and then the output is the input bit for bit
  const Layout l(73);
  Eigen::VectorXf phi = RandomPhi(73, 12);
  phi.segment(l.be, kL).setConstant(-100.0F);
  const Transform t = LayerNormProbe(phi);
  core::Rng rng(7);
  std::vector<float> o = RandomVector(rng, 73, -1.0, 1.0);
  std::fill(o.begin(), o.begin() + kL, 0.0F);
  const std::vector<float> out = Apply(t, o);
  // (0 + 10) - 10 is exact
  for (Eigen::Index i = 0; i < kL; ++i) EXPECT_EQ(out[static_cast<std::size_t>(i)], 0.0F) << i;
  EXPECT_TRUE(SameBits(out, o));
}

TEST(TransformTest, InPlaceApplyMatchesOutOfPlace) {
  Transform t(70);
  t.set_params(RandomPhi(70, 13));
  core::Rng rng(8);
  std::vector<float> o = RandomVector(rng, 70, -2.0, 2.0);
  const std::vector<float> out = Apply(t, o);
  t.Apply(o.data(), o.data());
  EXPECT_TRUE(SameBits(o, out));
}

}  // namespace
}  // namespace dcada::nn
