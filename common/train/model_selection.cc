#include "common/train/model_selection.h"

#include "common/eval/controller.h"

namespace dcada::train {

SelectedPolicy TrainWithModelSelection(A2cTrainer* trainer, const sim::World& world,
                                       const SelectionConfig& config,
                                       const std::function<void(const UpdateStats&)>& on_update,
                                       const ValidationCallback& on_validation) {
  std::optional<SelectedPolicy> best;
  std::int64_t next_eval = config.eval_every;
  std::int64_t last_steps = 0;
  std::int64_t validated_at = -1;
  // validates the current policy once per step count; keeps it when it is the best so far
  const auto validate = [&](std::int64_t steps) {
    if (steps == validated_at) return;
    validated_at = steps;
    const nn::Policy candidate = trainer->policy();
    eval::PolicyController ctl(candidate);
    const eval::EpisodeSummary v = eval::Summarize(
        eval::RunEpisodes(world, ctl, config.validation_seed, config.validation_episodes));
    const bool better = !best || v.progress.mean > best->validation.progress.mean ||
                        (v.progress.mean == best->validation.progress.mean &&
                         v.reward.mean > best->validation.reward.mean);
    if (on_validation) on_validation(steps, v, better);
    if (better) best = SelectedPolicy{candidate, v, steps};
  };
  trainer->Train(config.steps, [&](const UpdateStats& s) {
    last_steps = s.env_steps;
    if (config.eval_every > 0 && s.env_steps >= next_eval) {
      next_eval += config.eval_every;
      validate(s.env_steps);
    }
    if (on_update) on_update(s);
  });
  validate(last_steps);
  return std::move(*best);
}

}  // namespace dcada::train
