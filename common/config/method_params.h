#pragma once

#include <string>

namespace dcada::config {

/// Hyperparameters of one method (SPEC §5), resolved from configs/methods.pbtxt, the ablation
/// and the experiment's overrides. A field the method does not use is zero (false).
struct MethodParams {
  std::string name;                     ///< dcada, random_perturb, obs_norm, local_ft or shared
  std::string ablation;                 ///< "none" or a design ablation of dcada (no_crn, m1, ...)
  int update_interval = 0;              ///< K, episodes between adaptation rounds
  int candidates = 0;                   ///< M
  double sigma = 0.0;                   ///< perturbation noise scale
  double alpha = 0.0;                   ///< step size of an accepted candidate
  double short_rollout_fraction = 0.0;  ///< Tc / T
  double accept_margin = 0.0;           ///< tau
  bool crn = false;                     ///< common random numbers across a decision's rollouts
  bool always_accept = false;           ///< accept the best candidate whatever the baseline says
  int eval_seeds = 0;                   ///< S, evaluation seeds per decision
  bool normalize_obs = false;           ///< running mean/variance normalisation of observations
  double learning_rate = 0.0;
  double gamma = 0.0;
  double entropy_coef = 0.0;
  double grad_clip = 0.0;
  int grad_steps_per_episode = 0;
  bool operator==(const MethodParams&) const = default;
};

}  // namespace dcada::config
