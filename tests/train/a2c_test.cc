#include "common/train/a2c_trainer.h"

#include <gtest/gtest.h>

#include <cstring>

#include "common/config/tables.h"
#include "common/eval/summary.h"

namespace dcada::train {
namespace {

// mapping with a short horizon: an easy setting where learning shows within seconds
sim::World EasyMapping(int horizon) {
  sim::EnvParams p = config::LoadEnvParams(sim::EnvKind::kMapping);
  p.common.horizon = horizon;
  return sim::World(p, config::LoadLevel("H0"), config::LoadStress("clean"));
}

A2cConfig Small(int threads) {
  A2cConfig c;
  c.num_envs = 4;
  c.n_steps = 8;
  c.threads = threads;
  return c;
}

bool SameParams(const Eigen::VectorXf& a, const Eigen::VectorXf& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), static_cast<std::size_t>(a.size()) * sizeof(float)) == 0;
}

TEST(A2cTest, SameSeedIsBitIdenticalWhateverTheThreadCountAndAnotherSeedDiffers) {
  const sim::World world = EasyMapping(60);
  A2cTrainer a(world, Small(1), 3);
  A2cTrainer b(world, Small(2), 3);
  A2cTrainer c(world, Small(2), 4);
  std::vector<UpdateStats> sa, sb;
  a.Train(2000, [&](const UpdateStats& s) { sa.push_back(s); });
  b.Train(2000, [&](const UpdateStats& s) { sb.push_back(s); });
  c.Train(2000, nullptr);
  EXPECT_TRUE(SameParams(a.policy_net().params(), b.policy_net().params()));
  EXPECT_TRUE(SameParams(a.value_net().params(), b.value_net().params()));
  ASSERT_EQ(sa.size(), sb.size());
  for (std::size_t k = 0; k < sa.size(); ++k) {
    EXPECT_EQ(sa[k].policy_loss, sb[k].policy_loss);
    EXPECT_EQ(sa[k].recent_return, sb[k].recent_return);
  }
  EXPECT_FALSE(SameParams(a.policy_net().params(), c.policy_net().params()));
  // training moved the parameters
  A2cTrainer fresh(world, Small(1), 3);
  EXPECT_FALSE(SameParams(a.policy_net().params(), fresh.policy_net().params()));
}

TEST(A2cTest, ExportsThePolicyAndTheValueNetwork) {
  const sim::World world = EasyMapping(30);
  A2cTrainer t(world, Small(1), 1);
  t.Train(500, nullptr);
  const nn::Policy p = t.policy();
  EXPECT_EQ(p.arch().obs_dim, 70);
  EXPECT_TRUE(nn::Mlp::FromPolicy(p).params() == t.policy_net().params());
  const auto value = t.value_tensors();
  ASSERT_EQ(value.size(), 6U);
  EXPECT_EQ(value[0].name, "value.l1.w");
  EXPECT_EQ(value[0].shape, (std::vector<int>{64, 70}));
  EXPECT_EQ(value[5].shape, (std::vector<int>{1}));
}

TEST(A2cTest, ShortTrainingImprovesTheReturn) {
  // a real learning test: the deterministic policy's return on held-out seeds before and after
  const sim::World world = EasyMapping(100);
  A2cConfig cfg;
  cfg.num_envs = 8;
  cfg.n_steps = 16;
  A2cTrainer t(world, cfg, 5);
  const auto evaluate = [&](const nn::Policy& p) {
    eval::PolicyController ctl(p);
    return eval::Summarize(eval::RunEpisodes(world, ctl, 777, 20));
  };
  const eval::EpisodeSummary before = evaluate(t.policy());
  t.Train(150000, nullptr);
  const eval::EpisodeSummary after = evaluate(t.policy());
  // beyond the seed-to-seed spread of the evaluation
  EXPECT_GT(after.reward.mean, before.reward.mean + 2.0 * before.reward.std)
      << "before " << before.reward.mean << " +- " << before.reward.std << ", after "
      << after.reward.mean;
  EXPECT_GT(after.progress.mean, before.progress.mean);
}

}  // namespace
}  // namespace dcada::train
