#include "common/train/gae.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>

#include "common/train/chunk_pool.h"

namespace dcada::train {
namespace {

TEST(GaeTest, MatchesHandComputation) {
  Segment seg;
  seg.rewards = {1.0, 0.0, 2.0};
  seg.values = {0.5, 0.25, 1.0};
  seg.dones = {false, false, false};
  seg.terminal_values = {0.0, 0.0, 0.0};
  seg.bootstrap_value = 4.0;
  const double g = 0.9, l = 0.8;
  std::vector<double> adv, ret;
  ComputeGae(seg, g, l, &adv, &ret);
  const double d2 = 2.0 + g * 4.0 - 1.0;
  const double d1 = 0.0 + g * 1.0 - 0.25;
  const double d0 = 1.0 + g * 0.25 - 0.5;
  EXPECT_DOUBLE_EQ(adv[2], d2);
  EXPECT_DOUBLE_EQ(adv[1], d1 + g * l * d2);
  EXPECT_DOUBLE_EQ(adv[0], d0 + g * l * (d1 + g * l * d2));
  EXPECT_DOUBLE_EQ(ret[1], adv[1] + 0.25);
}

TEST(GaeTest, TerminalStepsCutTheRecursionAndUseTheirTerminalValue) {
  Segment seg;
  seg.rewards = {1.0, 1.0, 1.0};
  seg.values = {0.0, 2.0, 3.0};
  seg.dones = {false, true, false};
  seg.terminal_values = {0.0, 0.0, 0.0};
  seg.bootstrap_value = 10.0;
  std::vector<double> adv, ret;
  ComputeGae(seg, 0.5, 1.0, &adv, &ret);
  // step 1 ends its episode: no bootstrap from step 2's value, nor from its advantage
  EXPECT_DOUBLE_EQ(adv[1], 1.0 - 2.0);
  EXPECT_DOUBLE_EQ(adv[2], 1.0 + 0.5 * 10.0 - 3.0);
  // a success termination bootstrapped with its terminal value
  seg.terminal_values[1] = 2.0;
  ComputeGae(seg, 0.5, 1.0, &adv, &ret);
  EXPECT_DOUBLE_EQ(adv[1], 1.0 + 0.5 * 2.0 - 2.0);
  EXPECT_DOUBLE_EQ(adv[0], (1.0 + 0.5 * 2.0 - 0.0) + 0.5 * adv[1]);
}

TEST(ChunkPoolTest, RunsEveryTaskOnceAndRethrows) {
  for (int threads : {1, 2, 3}) {
    ChunkPool pool(threads);
    for (int round = 0; round < 50; ++round) {
      std::vector<int> hits(7, 0);
      pool.Run(7, [&](int k) { ++hits[static_cast<std::size_t>(k)]; });
      for (int h : hits) ASSERT_EQ(h, 1);
    }
    EXPECT_THROW(pool.Run(3,
                          [](int k) {
                            if (k == 1) throw std::runtime_error("task failed");
                          }),
                 std::runtime_error);
    std::atomic<int> after{0};
    pool.Run(4, [&](int) { ++after; });
    EXPECT_EQ(after.load(), 4);
  }
}

}  // namespace
}  // namespace dcada::train
