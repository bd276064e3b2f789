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

}  // namespace
}  // namespace dcada::nn
