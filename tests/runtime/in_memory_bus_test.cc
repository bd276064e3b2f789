// the in-memory bus: routing by topic, FIFO order, bounded queue
#include "common/runtime/in_memory_bus.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "common/runtime/in_process_run.h"
#include "tests/runtime/runtime_test_util.h"

namespace dcada::runtime {
namespace {

TEST(InMemoryBusTest, RoutesEveryMessageToItsTopicOnly) {
  const config::Experiment e = test::SmallExperiment("mapping", "dcada", "none", 1500);
  const nn::Policy policy = test::TestPolicy(e);
  InProcessRun run(e, policy);
  std::array<std::uint64_t, 4> observations{};
  std::size_t max_pending = 0;
  run.bus().set_observer([&](const protocol::Message& m) {
    max_pending = std::max(max_pending, run.bus().pending());
    if (const auto* o = std::get_if<protocol::Observation>(&m)) {
      ++observations[static_cast<std::size_t>(o->robot)];
    }
  });
  run.Run();
  const coord::RunLog& log = run.coordinator().log();
  ASSERT_EQ(log.steps_used, 1500U);
  // rollouts ran side by side: fewer round trips than joint steps
  const std::uint64_t lock_steps = run.sim().stats().lock_steps;
  EXPECT_EQ(run.sim().stats().steps, log.steps_used);
  EXPECT_LT(lock_steps, log.steps_used);
  EXPECT_GT(run.sim().stats().batches, 1U);
  // one observation and one action message per robot and batch step, one action per world; no
  // robot saw another's observation
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(observations[static_cast<std::size_t>(i)], lock_steps);
    EXPECT_EQ(run.robot(i).stats().actions_sent, log.steps_used);
    EXPECT_EQ(run.robot(i).stats().dropped(), 0U);
  }
  const BusStats& s = run.bus().stats();
  EXPECT_EQ(s.world_messages, 8 * lock_steps + log.rollouts.size());
  EXPECT_EQ(s.team_messages, log.team_messages);
  EXPECT_EQ(s.logger_messages, log.rollouts.size());
  EXPECT_EQ(s.undeliverable, 0U);
  EXPECT_EQ(run.sim().stats().dropped(), 0U);
  EXPECT_EQ(run.coordinator().stats().dropped(), 0U);
  // the queue never holds more than a batch's start (an announcement and a start per rollout,
  // two events) or a step's messages
  EXPECT_LE(max_pending, 2U * protocol::kMaxBatch + 2U);
}

TEST(InMemoryBusTest, DeliversInFifoOrderAndCountsUndeliverable) {
  config::Experiment e = test::SmallExperiment("mapping", "shared", "none", 200);
  e.max_batch = 1;
  const nn::Policy policy = test::TestPolicy(e);
  InProcessRun run(e, policy);
  InMemoryBus& bus = run.bus();
  protocol::Observation stray;
  stray.robot = 7;
  bus.Post(stray);
  bus.Start();
  ASSERT_NE(bus.Peek(), nullptr);
  EXPECT_TRUE(std::holds_alternative<protocol::Observation>(*bus.Peek()));
  EXPECT_EQ(bus.pending(), 4U);  // the stray, RunStart, the announcement, the start
  EXPECT_TRUE(bus.DeliverOne());
  EXPECT_EQ(bus.stats().undeliverable, 1U);
  EXPECT_TRUE(std::holds_alternative<protocol::TeamEvent>(*bus.Peek()));
  bus.RunUntilIdle();
  EXPECT_FALSE(bus.DeliverOne());
  EXPECT_EQ(bus.Peek(), nullptr);
  EXPECT_TRUE(run.coordinator().finished());
}

TEST(InMemoryBusTest, AStalledRunIsReported) {
  const config::Experiment e = test::SmallExperiment("mapping", "shared", "none", 200);
  const nn::Policy policy = test::TestPolicy(e);
  InProcessRun run(e, policy);
  EXPECT_THROW(run.CheckFinished(), std::runtime_error);
  run.Run();
  EXPECT_NO_THROW(run.CheckFinished());
}

TEST(InMemoryBusTest, RejectsAPolicyOfAnotherEnvironment) {
  const config::Experiment e = test::SmallExperiment("mapping", "shared", "none", 200);
  const config::Experiment w = test::SmallExperiment("warehouse", "shared", "none", 200);
  const nn::Policy policy = test::TestPolicy(w);
  EXPECT_THROW(InProcessRun(e, policy), std::invalid_argument);
}

}  // namespace
}  // namespace dcada::runtime
