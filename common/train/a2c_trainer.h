#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "common/nn/adam.h"
#include "common/nn/mlp.h"
#include "common/nn/policy.h"
#include "common/sim/world.h"
#include "common/train/running_stats.h"

namespace dcada::train {

/// Hyperparameters of the A2C pretraining (docs/PRETRAINING.md §The algorithm); the shipped values
/// are the defaults of `dcada pretrain` and are recorded in each checkpoint's provenance.
struct A2cConfig {
  int num_envs = 16;  ///< parallel episodes
  int n_steps = 32;   ///< steps per env between updates (batch = envs x steps x 4 robots)
  double gamma = 0.99;
  double gae_lambda = 0.95;
  float learning_rate = 3e-4F;
  float value_learning_rate = 1e-3F;
  double entropy_coef = 0.01;
  double value_coef = 0.5;
  float max_grad_norm = 0.5F;
  int value_hidden = 64;  ///< the light value network: obs -> 64 -> 64 -> 1 per robot
  /// Success ends an episode early (docs/SIMULATOR.md §World) while every env's per-step reward is
  /// mostly positive, so a return-maximising learner would avoid succeeding. With this on, a
  /// success termination is bootstrapped like a time-limit truncation (with the value of the last
  /// state), which trains the policy to pursue the task instead; horizon ends stay terminal
  /// (time remaining is in the observation).
  bool bootstrap_success = true;
  int chunks = 2;  ///< fixed work split (results do not depend on the thread count)
  int threads = 2;
};

/// Statistics of one update, for progress lines and the training curve.
struct UpdateStats {
  std::int64_t update = 0;
  std::int64_t env_steps = 0;  ///< joint environment steps so far
  std::int64_t episodes = 0;   ///< finished training episodes so far
  double recent_return = 0.0;  ///< mean return of the last finished episodes (window 50)
  double recent_success = 0.0;
  double recent_progress = 0.0;
  double policy_loss = 0.0;
  double value_loss = 0.0;
  double entropy = 0.0;
  double grad_norm = 0.0;
};

/// Advantage actor-critic over vectorised copies of one world: one shared policy for all four
/// robots, per-robot log-probabilities and values averaged, the scalar team reward (normalised
/// by a running estimate of the discounted return's scale), GAE advantages.
/// Deterministic for a given seed: every random draw comes from seeded streams and the work is
/// split into a fixed number of chunks whatever the number of threads.
class A2cTrainer {
 public:
  A2cTrainer(const sim::World& world, const A2cConfig& config, std::uint64_t seed);
  ~A2cTrainer();

  /// Runs updates until at least `total_steps` joint steps have been taken; calls `on_update`
  /// after every update.
  void Train(std::int64_t total_steps, const std::function<void(const UpdateStats&)>& on_update);

  /// The current policy in its frozen form.
  nn::Policy policy() const;
  /// The value network as named tensors (l1.w ... out.b), stored beside the policy.
  std::vector<nn::NamedTensor> value_tensors() const;
  const nn::Mlp& policy_net() const { return policy_; }
  const nn::Mlp& value_net() const { return value_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  nn::Mlp policy_;
  nn::Mlp value_;
};

}  // namespace dcada::train
