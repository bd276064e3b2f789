// once warm, the per-step traffic (observations and actions through the bus, the simulator and
// the robots) never touches the heap: this executable interposes the glibc allocation functions
// and counts calls; it is not built under sanitizers, which interpose them themselves
#include <gtest/gtest.h>

#include <cstddef>
#include <cstdlib>

#include "common/runtime/in_process_run.h"
#include "tests/runtime/runtime_test_util.h"
#include "tests/support/allocation_counter.h"

namespace dcada::runtime {
namespace {

using dcada::test::Allocations;

TEST(BusAllocationTest, CounterSeesAllocations) {
  const long before = Allocations();
  auto* p = static_cast<int*>(std::malloc(16));
  std::free(p);
  EXPECT_GT(Allocations(), before);
}

TEST(BusAllocationTest, StepTrafficAllocatesNothingOnceWarm) {
  for (const char* method : {"shared", "obs_norm", "dcada", "random_perturb", "local_ft"}) {
    for (const int max_batch : {1, 16}) {
      config::Experiment e = test::SmallExperiment("warehouse", method, "none", 4000, 100);
      e.max_batch = max_batch;
      const nn::Policy policy = test::TestPolicy(e);
      InProcessRun run(e, policy);
      InMemoryBus& bus = run.bus();
      bus.Start();
      long world_allocations = 0;
      std::uint64_t world_deliveries = 0;
      while (const protocol::Message* next = bus.Peek()) {
        const bool world = std::holds_alternative<protocol::Observation>(*next) ||
                           std::holds_alternative<protocol::Action>(*next);
        // warm: every kind of rollout of the method has run once
        const bool warm = run.coordinator().log().steps_used >= 2000;
        const long before = Allocations();
        bus.DeliverOne();
        if (world && warm) {
          world_allocations += Allocations() - before;
          ++world_deliveries;
        }
      }
      run.CheckFinished();
      // at least one observation and one action message per robot in each of the last 1000
      // steps' rounds (batches of up to 16 worlds)
      EXPECT_GT(world_deliveries, 8000U / 16U) << method << " max_batch " << max_batch;
      EXPECT_EQ(world_allocations, 0) << method << " max_batch " << max_batch;
    }
  }
}

}  // namespace
}  // namespace dcada::runtime
