// checks that the forward passes never touch the heap: this executable interposes the glibc
// allocation functions (Eigen allocates through malloc, operator new ends in malloc too) and
// counts calls; it is not built under sanitizers, which interpose them themselves
#include <gtest/gtest.h>

#include <cstddef>
#include <cstdlib>
#include <vector>

#include "common/nn/policy.h"
#include "common/nn/transform.h"
#include "tests/support/allocation_counter.h"

namespace dcada::nn {
namespace {

using dcada::test::Allocations;

TEST(AllocationTest, CounterSeesAllocations) {
  // the probe itself must work, or the test below would pass vacuously
  const long before = Allocations();
  const Policy policy(PolicyArch{.obs_dim = 73});
  const Transform transform(73);
  EXPECT_GT(Allocations() - before, 0);
  EXPECT_EQ(policy.arch().obs_dim, transform.obs_dim());
}

TEST(AllocationTest, ForwardActAndApplyDoNotAllocate) {
  for (int obs_dim : {73, 71, 70}) {
    const Policy policy = Policy::Random(PolicyArch{.obs_dim = obs_dim}, 1);
    Transform transform(obs_dim);
    transform.mutable_params().setConstant(0.01F);
    const std::vector<float> obs(static_cast<std::size_t>(obs_dim), 0.5F);
    std::vector<float> out(obs.size());
    float action[2] = {0.0F, 0.0F};
    float sum = 0.0F;

    const long before = Allocations();
    for (int i = 0; i < 10; ++i) {
      sum += policy.Forward(obs.data()).mean[0];
      policy.Act(obs.data(), action);
      transform.Apply(obs.data(), out.data());
      sum += action[1] + out[0];
    }
    const long allocations = Allocations() - before;

    EXPECT_EQ(allocations, 0) << "obs_dim " << obs_dim;
    EXPECT_NE(sum, 0.0F);
  }
}

TEST(AllocationTest, BatchedCallsDoNotAllocateOnceWarm) {
  const Policy policy = Policy::Random(PolicyArch{.obs_dim = 73}, 1);
  constexpr int kRows = 16;
  const std::vector<float> obs(73 * kRows, 0.5F);
  std::vector<float> actions(2 * kRows);
  std::vector<PolicyOutput> out(kRows);
  // the first batch of the largest size sizes the scratch
  policy.ActBatch(obs.data(), kRows, 73, actions.data());
  float sum = 0.0F;

  const long before = Allocations();
  for (int rows = 1; rows <= kRows; ++rows) {
    policy.ActBatch(obs.data(), rows, 73, actions.data());
    policy.ForwardBatch(obs.data(), rows, 73, out.data());
    sum += actions[0] + out[0].mean[1];
  }
  const long allocations = Allocations() - before;

  EXPECT_EQ(allocations, 0);
  EXPECT_NE(sum, 0.0F);

  // ReserveBatch sizes it ahead: a policy reserved for 16 rows never allocates in ActBatch
  const Policy reserved = Policy::Random(PolicyArch{.obs_dim = 73}, 2);
  reserved.ReserveBatch(kRows);
  const long before_reserved = Allocations();
  reserved.ActBatch(obs.data(), kRows, 73, actions.data());
  EXPECT_EQ(Allocations() - before_reserved, 0);
}

}  // namespace
}  // namespace dcada::nn
