#include "common/nn/policy.h"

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
#include <vector>

#include "common/core/rng.h"

namespace dcada::nn {
namespace {

constexpr int kObsDims[] = {73, 71, 70};

std::vector<float> RandomVector(core::Rng& rng, std::size_t n, double lo, double hi) {
  std::vector<float> v(n);
  for (float& x : v) x = static_cast<float>(rng.Uniform(lo, hi));
  return v;
}

// a full set of tensors with O(1) heads and non-zero biases, so that every part is exercised
std::vector<NamedTensor> RandomTensors(const PolicyArch& arch, std::uint64_t seed) {
  core::Rng rng(seed);
  std::vector<NamedTensor> tensors = Policy(arch).Tensors();
  for (NamedTensor& t : tensors) {
    const double fan_in = t.shape.size() == 2 ? t.shape[1] : 1.0;
    const double limit = t.shape.size() == 2 ? std::sqrt(3.0 / fan_in) : 0.3;
    t.data = RandomVector(rng, t.data.size(), -limit, limit);
  }
  return tensors;
}

const NamedTensor& Find(const std::vector<NamedTensor>& tensors, const std::string& name) {
  for (const NamedTensor& t : tensors) {
    if (t.name == name) return t;
  }
  throw std::runtime_error("no tensor " + name);
}

NamedTensor& Find(std::vector<NamedTensor>& tensors, const std::string& name) {
  for (NamedTensor& t : tensors) {
    if (t.name == name) return t;
  }
  throw std::runtime_error("no tensor " + name);
}

// y = W x + b in double, W row-major [rows x cols] as stored in a checkpoint
std::vector<double> Dense(const NamedTensor& w, const NamedTensor& b, const std::vector<double>& x,
                          bool relu) {
  const auto rows = static_cast<std::size_t>(w.shape[0]);
  const auto cols = static_cast<std::size_t>(w.shape[1]);
  std::vector<double> y(rows);
  for (std::size_t r = 0; r < rows; ++r) {
    double sum = b.data[r];
    for (std::size_t c = 0; c < cols; ++c) sum += double{w.data[r * cols + c]} * x[c];
    y[r] = relu ? std::max(sum, 0.0) : sum;
  }
  return y;
}

struct Reference {
  std::vector<double> mean, log_std;
};

// the naive double-precision forward pass, straight from the checkpoint tensors
Reference ReferenceForward(const PolicyArch& arch, const std::vector<NamedTensor>& t,
                           const std::vector<float>& obs) {
  const std::vector<double> x(obs.begin(), obs.end());
  const auto h1 = Dense(Find(t, "l1.w"), Find(t, "l1.b"), x, true);
  const auto h2 = Dense(Find(t, "l2.w"), Find(t, "l2.b"), h1, true);
  Reference ref{Dense(Find(t, "mean.w"), Find(t, "mean.b"), h2, false),
                Dense(Find(t, "log_std.w"), Find(t, "log_std.b"), h2, false)};
  for (double& s : ref.log_std) {
    s = std::min(std::max(s, double{arch.log_std_min}), double{arch.log_std_max});
  }
  return ref;
}

bool SameBits(float x, float y) {
  return std::bit_cast<std::uint32_t>(x) == std::bit_cast<std::uint32_t>(y);
}

bool SameBits(const PolicyOutput& a, const PolicyOutput& b) {
  return SameBits(a.mean[0], b.mean[0]) && SameBits(a.mean[1], b.mean[1]) &&
         SameBits(a.log_std[0], b.log_std[0]) && SameBits(a.log_std[1], b.log_std[1]);
}

TEST(PolicyTest, ForwardMatchesDoublePrecisionReference) {
  // float32 accumulation over at most 256 terms of O(1) values: the observed error is <= 5e-7,
  // so an absolute tolerance of 2e-5 on O(1) outputs leaves margin but catches any real bug
  constexpr double kTol = 2e-5;
  for (int obs_dim : kObsDims) {
    const PolicyArch arch{.obs_dim = obs_dim};
    const auto tensors = RandomTensors(arch, 100 + static_cast<std::uint64_t>(obs_dim));
    const Policy policy = Policy::FromTensors(arch, tensors);
    core::Rng rng(5);
    double max_abs_mean = 0.0;
    for (int trial = 0; trial < 20; ++trial) {
      const auto obs = RandomVector(rng, static_cast<std::size_t>(obs_dim), -2.0, 2.0);
      const PolicyOutput out = policy.Forward(obs.data());
      const Reference ref = ReferenceForward(arch, tensors, obs);
      for (int k = 0; k < 2; ++k) {
        const auto i = static_cast<std::size_t>(k);
        EXPECT_NEAR(out.mean[k], ref.mean[i], kTol) << "obs_dim " << obs_dim << " k " << k;
        EXPECT_NEAR(out.log_std[k], ref.log_std[i], kTol) << "obs_dim " << obs_dim << " k " << k;
        max_abs_mean = std::max(max_abs_mean, std::abs(ref.mean[i]));
      }
    }
    // the comparison is only meaningful if the outputs are not all tiny
    EXPECT_GT(max_abs_mean, 0.1);
  }
}

TEST(PolicyTest, RandomPolicyMatchesReference) {
  const PolicyArch arch{.obs_dim = 73};
  const Policy policy = Policy::Random(arch, 3);
  const auto tensors = policy.Tensors();
  core::Rng rng(6);
  const auto obs = RandomVector(rng, 73, -1.0, 1.0);
  const PolicyOutput out = policy.Forward(obs.data());
  const Reference ref = ReferenceForward(arch, tensors, obs);
  // the heads are scaled by 0.01, so the outputs are ~1e-2 and the error ~1e-9
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR(out.mean[k], ref.mean[static_cast<std::size_t>(k)], 1e-6);
    EXPECT_NEAR(out.log_std[k], ref.log_std[static_cast<std::size_t>(k)], 1e-6);
  }
}

TEST(PolicyTest, ActIsTanhOfMeanAndBounded) {
  constexpr double kEps = std::numeric_limits<float>::epsilon();
  const PolicyArch arch{.obs_dim = 73};
  auto tensors = RandomTensors(arch, 11);
  core::Rng rng(12);
  for (float big_bias : {0.0F, 40.0F, -40.0F}) {
    // a large mean bias saturates tanh; the action must still stay within [-1, 1]
    Find(tensors, "mean.b").data = {big_bias, -big_bias};
    const Policy policy = Policy::FromTensors(arch, tensors);
    for (int trial = 0; trial < 50; ++trial) {
      const auto obs = RandomVector(rng, 73, -3.0, 3.0);
      float action[2] = {2.0F, 2.0F};
      policy.Act(obs.data(), action);
      const PolicyOutput out = policy.Forward(obs.data());
      for (int k = 0; k < 2; ++k) {
        EXPECT_NEAR(action[k], std::tanh(double{out.mean[k]}), kEps);
        EXPECT_GE(action[k], -1.0F);
        EXPECT_LE(action[k], 1.0F);
      }
    }
  }
}

TEST(PolicyTest, LogStdIsClamped) {
  const PolicyArch arch{.obs_dim = 70, .log_std_min = -3.0F, .log_std_max = 1.0F};
  auto tensors = Policy(arch).Tensors();
  const std::vector<float> obs(70, 0.5F);
  // zero weights: log_std equals its bias, clamped
  Find(tensors, "log_std.b").data = {100.0F, -100.0F};
  PolicyOutput out = Policy::FromTensors(arch, tensors).Forward(obs.data());
  EXPECT_EQ(out.log_std[0], 1.0F);
  EXPECT_EQ(out.log_std[1], -3.0F);
  Find(tensors, "log_std.b").data = {0.75F, -2.5F};
  out = Policy::FromTensors(arch, tensors).Forward(obs.data());
  EXPECT_EQ(out.log_std[0], 0.75F);
  EXPECT_EQ(out.log_std[1], -2.5F);
  // the mean is not clamped
  Find(tensors, "mean.b").data = {100.0F, -100.0F};
  out = Policy::FromTensors(arch, tensors).Forward(obs.data());
  EXPECT_EQ(out.mean[0], 100.0F);
  EXPECT_EQ(out.mean[1], -100.0F);
}

TEST(PolicyTest, ZeroPolicyGivesZeroMean) {
  const PolicyArch arch{.obs_dim = 71};
  const std::vector<float> obs(71, 1.0F);
  const PolicyOutput out = Policy(arch).Forward(obs.data());
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(out.mean[k], 0.0F);
    EXPECT_EQ(out.log_std[k], 0.0F);
  }
}

TEST(PolicyTest, RandomIsReproducibleAndSeedDependent) {
  const PolicyArch arch{.obs_dim = 73};
  const Policy a = Policy::Random(arch, 42);
  const Policy b = Policy::Random(arch, 42);
  const Policy c = Policy::Random(arch, 43);
  EXPECT_TRUE(a == b);
  EXPECT_FALSE(a == c);
  EXPECT_FALSE(a == Policy(arch));
  const auto ta = a.Tensors();
  const auto tb = b.Tensors();
  const auto tc = c.Tensors();
  ASSERT_EQ(ta.size(), tb.size());
  for (std::size_t i = 0; i < ta.size(); ++i) {
    ASSERT_EQ(ta[i].data.size(), tb[i].data.size());
    EXPECT_EQ(std::memcmp(ta[i].data.data(), tb[i].data.data(), ta[i].data.size() * sizeof(float)),
              0)
        << ta[i].name;
    const bool is_bias = ta[i].shape.size() == 1;
    // weights differ between seeds; biases are zero for both
    EXPECT_EQ(ta[i].data == tc[i].data, is_bias) << ta[i].name;
  }
}

TEST(PolicyTest, RandomUsesGlorotLimitsAndScaledHeads) {
  const PolicyArch arch{.obs_dim = 73};
  for (const NamedTensor& t : Policy::Random(arch, 9).Tensors()) {
    float max_abs = 0.0F;
    for (float v : t.data) max_abs = std::max(max_abs, std::abs(v));
    if (t.shape.size() == 1) {
      EXPECT_EQ(max_abs, 0.0F) << t.name;
      continue;
    }
    const bool head = t.name == "mean.w" || t.name == "log_std.w";
    const double limit = (head ? 0.01 : 1.0) * std::sqrt(6.0 / (t.shape[0] + t.shape[1]));
    EXPECT_LE(max_abs, limit) << t.name;
    // with hundreds of uniform draws the largest is close to the limit
    EXPECT_GT(max_abs, 0.9 * limit) << t.name;
  }
}

TEST(PolicyTest, TensorsRoundTripExactly) {
  const PolicyArch arch{.obs_dim = 71};
  const auto tensors = RandomTensors(arch, 21);
  const Policy p = Policy::FromTensors(arch, tensors);
  EXPECT_EQ(p.Tensors(), tensors);
  EXPECT_TRUE(Policy::FromTensors(arch, p.Tensors()) == p);

  // names, order and shapes as documented
  const auto t = p.Tensors();
  const std::vector<std::string> names = {"l1.w",   "l1.b",   "l2.w",      "l2.b",
                                          "mean.w", "mean.b", "log_std.w", "log_std.b"};
  const std::vector<std::vector<int>> shapes = {{256, 71}, {256}, {256, 256}, {256},
                                                {2, 256},  {2},   {2, 256},   {2}};
  ASSERT_EQ(t.size(), names.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_EQ(t[i].name, names[i]);
    EXPECT_EQ(t[i].shape, shapes[i]);
  }

  // the order of the given tensors does not matter, but every weight of every tensor does
  auto reversed = tensors;
  std::reverse(reversed.begin(), reversed.end());
  EXPECT_TRUE(Policy::FromTensors(arch, reversed) == p);
  for (std::size_t i = 0; i < tensors.size(); ++i) {
    auto changed = tensors;
    changed[i].data.back() += 1e-3F;
    EXPECT_FALSE(Policy::FromTensors(arch, changed) == p) << changed[i].name;
  }
  // the architecture is part of the identity too
  const PolicyArch wider_range{.obs_dim = 71, .log_std_max = 3.0F};
  EXPECT_FALSE(Policy::FromTensors(wider_range, tensors) == p);
}

TEST(PolicyTest, TensorsAreRowMajor) {
  // a single non-zero weight l1.w[r][c] routes obs[c] to hidden unit r only
  const PolicyArch arch{.obs_dim = 73};
  auto tensors = Policy(arch).Tensors();
  Find(tensors, "l1.w").data[5 * 73 + 7] = 1.0F;  // row 5, column 7
  Find(tensors, "l2.w").data[0 * 256 + 5] = 1.0F;
  Find(tensors, "mean.w").data[0 * 256 + 0] = 1.0F;
  const Policy p = Policy::FromTensors(arch, tensors);
  std::vector<float> obs(73, 0.0F);
  obs[7] = 0.25F;
  EXPECT_EQ(p.Forward(obs.data()).mean[0], 0.25F);
  obs[7] = 0.0F;
  obs[5] = 0.25F;
  EXPECT_EQ(p.Forward(obs.data()).mean[0], 0.0F);
}

void ExpectInvalid(const PolicyArch& arch, const std::vector<NamedTensor>& tensors,
                   const std::vector<std::string>& fragments) {
  try {
    (void)Policy::FromTensors(arch, tensors);
    ADD_FAILURE() << "FromTensors did not throw";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    for (const std::string& f : fragments) {
      EXPECT_NE(what.find(f), std::string::npos) << "'" << f << "' not in: " << what;
    }
  }
}

TEST(PolicyTest, FromTensorsRejectsWrongShape) {
  const PolicyArch arch{.obs_dim = 73};
  // a checkpoint for obs_dim 71 loaded into an obs_dim 73 architecture
  ExpectInvalid(arch, Policy(PolicyArch{.obs_dim = 71}).Tensors(),
                {"l1.w", "[256, 73]", "[256, 71]"});
  auto tensors = Policy(arch).Tensors();
  Find(tensors, "l2.b").shape = {255};
  Find(tensors, "l2.b").data.resize(255);
  ExpectInvalid(arch, tensors, {"l2.b", "[256]", "[255]"});
  tensors = Policy(arch).Tensors();
  Find(tensors, "mean.w").shape = {256, 2};
  ExpectInvalid(arch, tensors, {"mean.w", "[2, 256]", "[256, 2]"});
  // shape right but data of the wrong length
  tensors = Policy(arch).Tensors();
  Find(tensors, "log_std.b").data.resize(3);
  ExpectInvalid(arch, tensors, {"log_std.b", "[2]", "3"});
}

TEST(PolicyTest, FromTensorsRejectsMissingUnexpectedOrDuplicateName) {
  const PolicyArch arch{.obs_dim = 70};
  auto tensors = Policy(arch).Tensors();
  tensors.erase(tensors.begin() + 5);  // mean.b
  ExpectInvalid(arch, tensors, {"mean.b", "missing"});
  tensors = Policy(arch).Tensors();
  tensors.push_back({"value.w", {1, 256}, std::vector<float>(256)});
  ExpectInvalid(arch, tensors, {"value.w", "unexpected"});
  tensors = Policy(arch).Tensors();
  tensors.push_back(tensors[1]);
  ExpectInvalid(arch, tensors, {"l1.b", "more than once"});
}

TEST(PolicyTest, ConstructorRejectsBadArch) {
  EXPECT_THROW(Policy(PolicyArch{.obs_dim = 0}), std::invalid_argument);
  EXPECT_THROW(Policy(PolicyArch{.obs_dim = 73, .hidden = 0}), std::invalid_argument);
  EXPECT_THROW(Policy(PolicyArch{.obs_dim = 73, .action_dim = 3}), std::invalid_argument);
  EXPECT_THROW(Policy(PolicyArch{.obs_dim = 73, .log_std_min = 1.0F, .log_std_max = 0.0F}),
               std::invalid_argument);
}

TEST(PolicyTest, RepeatedForwardIsBitIdentical) {
  const PolicyArch arch{.obs_dim = 73};
  const Policy policy = Policy::FromTensors(arch, RandomTensors(arch, 31));
  core::Rng rng(32);
  const auto obs = RandomVector(rng, 73, -2.0, 2.0);
  const PolicyOutput first = policy.Forward(obs.data());
  // NOLINTNEXTLINE(performance-unnecessary-copy-initialization): the copy is under test
  const Policy copy = policy;
  // a misaligned copy of the input must not change the result
  std::vector<float> shifted(80, 0.0F);
  std::copy(obs.begin(), obs.end(), shifted.begin() + 1);
  for (int i = 0; i < 100; ++i) {
    // other inputs in between must leave no trace in the scratch buffers
    const auto other = RandomVector(rng, 73, -2.0, 2.0);
    (void)policy.Forward(other.data());
    ASSERT_TRUE(SameBits(policy.Forward(obs.data()), first)) << "call " << i;
    ASSERT_TRUE(SameBits(policy.Forward(shifted.data() + 1), first)) << "call " << i;
    ASSERT_TRUE(SameBits(copy.Forward(obs.data()), first)) << "call " << i;
  }
  float a[2];
  float b[2];
  policy.Act(obs.data(), a);
  policy.Act(shifted.data() + 1, b);
  EXPECT_TRUE(SameBits(a[0], b[0]) && SameBits(a[1], b[1]));
}

}  // namespace
}  // namespace dcada::nn
