#include "common/core/rng.h"

#include <gtest/gtest.h>

#include <cmath>

namespace dcada::core {
namespace {

TEST(RngTest, SameSeedSameStreamAndCopyReplays) {
  Rng a(42, Stream::kLayout, 3);
  Rng b(42, Stream::kLayout, 3);
  for (int i = 0; i < 100; ++i) ASSERT_EQ(a.NextU64(), b.NextU64());
  Rng copy = a;
  const double x = a.Normal();
  EXPECT_EQ(x, copy.Normal());
}

TEST(RngTest, DifferentPurposeOrIndexDiverges) {
  Rng a(42, Stream::kLayout, 3);
  Rng b(42, Stream::kLayout, 4);
  Rng c(42, Stream::kSensorNoise, 3);
  EXPECT_NE(a.NextU64(), b.NextU64());
  EXPECT_NE(Rng(42, Stream::kLayout, 3).NextU64(), c.NextU64());
  EXPECT_NE(EpisodeSeed(0, 1), EpisodeSeed(0, 2));
  EXPECT_NE(EpisodeSeed(0, 1), EpisodeSeed(1, 1));
}

TEST(RngTest, UniformAndNormalMoments) {
  Rng r(7);
  constexpr int kN = 200000;
  double sum = 0, sum2 = 0, usum = 0;
  for (int i = 0; i < kN; ++i) {
    const double z = r.Normal();
    sum += z;
    sum2 += z * z;
    const double u = r.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    usum += u;
  }
  // 5-sigma bounds on the sample moments
  EXPECT_NEAR(sum / kN, 0.0, 5.0 / std::sqrt(kN));
  EXPECT_NEAR(sum2 / kN, 1.0, 5.0 * std::sqrt(2.0 / kN));
  EXPECT_NEAR(usum / kN, 0.5, 5.0 * std::sqrt(1.0 / 12.0 / kN));
}

TEST(RngTest, BelowStaysInRange) {
  Rng r(1);
  int counts[3] = {0, 0, 0};
  for (int i = 0; i < 3000; ++i) ++counts[r.Below(3)];
  for (int c : counts) EXPECT_GT(c, 800);
}

}  // namespace
}  // namespace dcada::core
