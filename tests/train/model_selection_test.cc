// model selection during pretraining: the policy kept is the best validated one, and a seed
// selects the same policy bit for bit
#include "common/train/model_selection.h"

#include <gtest/gtest.h>

#include <vector>

#include "common/config/tables.h"

namespace dcada::train {
namespace {

sim::World ShortMapping() {
  sim::EnvParams p = config::LoadEnvParams(sim::EnvKind::kMapping);
  p.common.horizon = 40;
  return sim::World(p, config::LoadLevel("H0"), config::LoadStress("clean"));
}

struct Validation {
  std::int64_t steps;
  eval::EpisodeSummary summary;
  bool best;
};

struct Outcome {
  SelectedPolicy selected;
  std::vector<Validation> validations;
  std::int64_t last_update_steps = 0;
};

Outcome TrainAndSelect(const sim::World& world, std::uint64_t seed) {
  A2cConfig cfg;
  cfg.num_envs = 4;
  cfg.n_steps = 8;
  cfg.threads = 1;
  A2cTrainer trainer(world, cfg, seed);
  SelectionConfig sel;
  sel.steps = 1200;
  sel.eval_every = 300;
  sel.validation_episodes = 2;
  sel.validation_seed = 77;
  Outcome o{{trainer.policy(), {}, 0}, {}, 0};
  o.selected = TrainWithModelSelection(
      &trainer, world, sel, [&](const UpdateStats& s) { o.last_update_steps = s.env_steps; },
      [&](std::int64_t steps, const eval::EpisodeSummary& v, bool best) {
        o.validations.push_back({steps, v, best});
      });
  return o;
}

TEST(ModelSelectionTest, KeepsTheBestValidationAndIsDeterministic) {
  const sim::World world = ShortMapping();
  const Outcome a = TrainAndSelect(world, 3);
  // validations every 300 steps and once at the end, each at a new step count
  ASSERT_GE(a.validations.size(), 4U);
  EXPECT_EQ(a.validations.back().steps, a.last_update_steps);
  for (std::size_t k = 1; k < a.validations.size(); ++k) {
    EXPECT_GT(a.validations[k].steps, a.validations[k - 1].steps);
  }
  EXPECT_TRUE(a.validations.front().best);
  // the selected one is the last marked best, and none validated better
  const Validation* last_best = nullptr;
  for (const Validation& v : a.validations) {
    if (v.best) last_best = &v;
    EXPECT_LE(v.summary.progress.mean, a.selected.validation.progress.mean);
  }
  ASSERT_NE(last_best, nullptr);
  EXPECT_EQ(a.selected.steps, last_best->steps);
  EXPECT_EQ(a.selected.validation.progress.mean, last_best->summary.progress.mean);
  EXPECT_EQ(a.selected.validation.reward.mean, last_best->summary.reward.mean);

  const Outcome b = TrainAndSelect(world, 3);
  EXPECT_TRUE(b.selected.policy == a.selected.policy);
  EXPECT_EQ(b.selected.steps, a.selected.steps);
  EXPECT_EQ(b.selected.validation.reward.mean, a.selected.validation.reward.mean);
}

}  // namespace
}  // namespace dcada::train
