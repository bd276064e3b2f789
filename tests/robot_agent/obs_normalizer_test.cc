// running mean/variance normalisation of one robot's observations
#include "robot_agent/obs_normalizer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace dcada::robot {
namespace {

TEST(ObsNormalizerTest, TracksMeanAndPopulationVariance) {
  ObsNormalizer n(2);
  const std::vector<std::vector<float>> xs = {{1.0F, 5.0F}, {2.0F, 5.0F}, {4.0F, 5.0F}};
  for (const auto& x : xs) n.Update(x.data());
  EXPECT_EQ(n.count(), 3);
  EXPECT_NEAR(n.mean()[0], 7.0 / 3.0, 1e-12);
  const double m = 7.0 / 3.0;
  const double var = ((1 - m) * (1 - m) + (2 - m) * (2 - m) + (4 - m) * (4 - m)) / 3.0;
  EXPECT_NEAR(n.variance(0), var, 1e-12);
  EXPECT_EQ(n.variance(1), 0.0);

  // a constant feature maps to 0; the others to (x - mean) / sqrt(var + eps)
  std::vector<float> x = {4.0F, 5.0F};
  n.Normalize(x.data());
  EXPECT_FLOAT_EQ(x[0], static_cast<float>((4.0 - m) / std::sqrt(var + ObsNormalizer::kEpsilon)));
  EXPECT_EQ(x[1], 0.0F);
  EXPECT_FALSE(std::signbit(x[1]));
}

TEST(ObsNormalizerTest, ClipsAndResets) {
  ObsNormalizer n(1);
  for (int k = 0; k < 100; ++k) {
    const float v = static_cast<float>(k % 2) * 1e-3F;
    n.Update(&v);
  }
  float far = 1.0F;
  n.Normalize(&far);
  EXPECT_EQ(far, static_cast<float>(ObsNormalizer::kClip));
  n.Reset();
  EXPECT_EQ(n.count(), 0);
  EXPECT_EQ(n.mean()[0], 0.0);
  EXPECT_EQ(n.variance(0), 0.0);
}

}  // namespace
}  // namespace dcada::robot
