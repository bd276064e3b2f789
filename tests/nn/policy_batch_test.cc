// the batched policy calls: each row of a batch must give the bits of Forward/Act on that row
// alone, whatever the batch size, the row's position, the stride and what ran before
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

#include "common/core/rng.h"
#include "common/nn/policy.h"

namespace dcada::nn {
namespace {

constexpr int kMaxRows = 17;

bool SameBits(float x, float y) {
  return std::bit_cast<std::uint32_t>(x) == std::bit_cast<std::uint32_t>(y);
}

bool SameBits(const PolicyOutput& a, const PolicyOutput& b) {
  return SameBits(a.mean[0], b.mean[0]) && SameBits(a.mean[1], b.mean[1]) &&
         SameBits(a.log_std[0], b.log_std[0]) && SameBits(a.log_std[1], b.log_std[1]);
}

// every weight and bias uniform in [-0.2, 0.2]: O(1) outputs, some ReLUs off, every part used
Policy NoisyPolicy(const PolicyArch& arch, std::uint64_t seed) {
  core::Rng rng(seed);
  std::vector<NamedTensor> tensors = Policy(arch).Tensors();
  for (NamedTensor& t : tensors) {
    for (float& v : t.data) v = static_cast<float>(rng.Uniform(-0.2, 0.2));
  }
  return Policy::FromTensors(arch, tensors);
}

// `rows` observations of obs_dim floats, `stride` apart; the padding holds NaN, so reading it
// would show in the output
std::vector<float> Observations(core::Rng& rng, int obs_dim, int rows, int stride) {
  std::vector<float> obs(static_cast<std::size_t>(rows * stride),
                         std::numeric_limits<float>::quiet_NaN());
  for (int r = 0; r < rows; ++r) {
    for (int k = 0; k < obs_dim; ++k) {
      obs[static_cast<std::size_t>(r * stride + k)] = static_cast<float>(rng.Uniform(-2.0, 2.0));
    }
  }
  return obs;
}

// the architectures: the project's (hidden 256, obs 70/71/73), a wide input (>= 128 columns, cut
// into blocks), a narrow hidden layer (one block, no 4-packet tile) and one that is no whole
// number of packets (per-row fallback)
const std::vector<PolicyArch> kArchs = {{.obs_dim = 73},
                                        {.obs_dim = 71},
                                        {.obs_dim = 70},
                                        {.obs_dim = 130},
                                        {.obs_dim = 73, .hidden = 48},
                                        {.obs_dim = 73, .hidden = 40}};

TEST(PolicyBatchTest, EveryRowMatchesForwardBitForBitForEveryBatchSizeAndPosition) {
  // batches of 1..17 rows cut from a pool at every start, so every pool row is seen at every
  // position of every batch size; each must equal Forward/Act on that row exactly
  for (const PolicyArch& arch : kArchs) {
    const Policy policy = NoisyPolicy(arch, 7 + static_cast<std::uint64_t>(arch.obs_dim));
    // the expected values come from another instance, with scratch of its own
    // NOLINTNEXTLINE(performance-unnecessary-copy-initialization): the copy is the point
    const Policy single = policy;
    core::Rng rng(8);
    const int stride = arch.obs_dim;
    const std::vector<float> pool = Observations(rng, arch.obs_dim, 2 * kMaxRows, stride);
    std::vector<PolicyOutput> expected(2 * kMaxRows);
    std::vector<float> expected_actions(4 * kMaxRows);
    for (std::size_t j = 0; j < expected.size(); ++j) {
      expected[j] = single.Forward(pool.data() + j * static_cast<std::size_t>(stride));
      single.Act(pool.data() + j * static_cast<std::size_t>(stride), &expected_actions[2 * j]);
    }

    std::vector<PolicyOutput> out(kMaxRows);
    std::vector<float> actions(2 * kMaxRows);
    int mismatches = 0;
    for (int rows = 1; rows <= kMaxRows; ++rows) {
      for (int start = 0; start <= kMaxRows; ++start) {
        const float* obs = pool.data() + static_cast<std::size_t>(start * stride);
        policy.ForwardBatch(obs, rows, stride, out.data());
        policy.ActBatch(obs, rows, stride, actions.data());
        for (int r = 0; r < rows; ++r) {
          const auto j = static_cast<std::size_t>(start + r);
          const auto ru = static_cast<std::size_t>(r);
          const bool same = SameBits(out[ru], expected[j]) &&
                            SameBits(actions[2 * ru], expected_actions[2 * j]) &&
                            SameBits(actions[2 * ru + 1], expected_actions[2 * j + 1]);
          if (!same) ++mismatches;
        }
      }
    }
    EXPECT_EQ(mismatches, 0) << "obs_dim " << arch.obs_dim << " hidden " << arch.hidden;
  }
}

TEST(PolicyBatchTest, RowResultDoesNotDependOnItsNeighbours) {
  // the same row between different neighbours, at every position of a 17-row batch: the result
  // equals the row in a batch of its own (the batch kernel's own property, stated directly)
  const PolicyArch arch{.obs_dim = 73};
  const Policy policy = NoisyPolicy(arch, 9);
  core::Rng rng(10);
  const std::vector<float> probe = Observations(rng, 73, 1, 73);
  PolicyOutput alone;
  policy.ForwardBatch(probe.data(), 1, 73, &alone);
  std::vector<PolicyOutput> out(kMaxRows);
  for (int pos = 0; pos < kMaxRows; ++pos) {
    std::vector<float> batch = Observations(rng, 73, kMaxRows, 73);
    std::copy(probe.begin(), probe.end(), batch.begin() + pos * 73);
    policy.ForwardBatch(batch.data(), kMaxRows, 73, out.data());
    EXPECT_TRUE(SameBits(out[static_cast<std::size_t>(pos)], alone)) << "position " << pos;
  }
}

TEST(PolicyBatchTest, StrideSkipsPaddingAndScratchKeepsNoHistory) {
  const PolicyArch arch{.obs_dim = 71};
  const Policy policy = NoisyPolicy(arch, 11);
  core::Rng rng(12);
  const std::vector<float> padded = Observations(rng, 71, 9, 80);
  std::vector<float> compact;
  for (int r = 0; r < 9; ++r) {
    compact.insert(compact.end(), padded.begin() + r * 80, padded.begin() + r * 80 + 71);
  }
  std::vector<float> a(18);
  std::vector<float> b(18);
  policy.ActBatch(compact.data(), 9, 71, a.data());
  // a larger batch in between leaves nothing behind in the scratch
  const std::vector<float> other = Observations(rng, 71, 16, 71);
  std::vector<float> ignored(32);
  policy.ActBatch(other.data(), 16, 71, ignored.data());
  policy.ActBatch(padded.data(), 9, 80, b.data());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(SameBits(a[i], b[i])) << i;
    EXPECT_FALSE(std::isnan(b[i])) << i;
  }
}

TEST(PolicyBatchTest, RejectsBadArgumentsAndAcceptsAnEmptyBatch) {
  const Policy policy = NoisyPolicy(PolicyArch{.obs_dim = 70}, 13);
  std::vector<float> obs(140, 0.5F);
  float actions[4] = {2.0F, 2.0F, 2.0F, 2.0F};
  EXPECT_THROW(policy.ActBatch(obs.data(), -1, 70, actions), std::invalid_argument);
  EXPECT_THROW(policy.ActBatch(obs.data(), 2, 69, actions), std::invalid_argument);
  PolicyOutput out;
  EXPECT_THROW(policy.ForwardBatch(obs.data(), 1, 0, &out), std::invalid_argument);
  policy.ActBatch(obs.data(), 0, 70, actions);
  EXPECT_EQ(actions[0], 2.0F);
}

}  // namespace
}  // namespace dcada::nn
