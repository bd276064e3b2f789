#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace dcada::config {

/// The methods the code implements (docs/METHODS.md §Hyperparameters), in that order. Parsed once,
/// from the config's method name; names appear only at the edges (configs, flags, JSON, sweep
/// paths).
enum class Method : std::uint8_t { kDcada, kRandomPerturb, kObsNorm, kLocalFt, kShared };

/// Every method's name, indexed by Method.
inline constexpr std::array<std::string_view, 5> kMethodNames = {"dcada", "random_perturb",
                                                                 "obs_norm", "local_ft", "shared"};

/// "dcada", "random_perturb", "obs_norm", "local_ft" or "shared".
constexpr std::string_view MethodName(Method m) {
  return kMethodNames[static_cast<std::size_t>(m)];
}

/// The method named `name`, or nullopt for a name that is not a method.
constexpr std::optional<Method> ParseMethod(std::string_view name) {
  for (std::size_t i = 0; i < kMethodNames.size(); ++i) {
    if (kMethodNames[i] == name) return static_cast<Method>(i);
  }
  return std::nullopt;
}

/// Hyperparameters of one method (docs/METHODS.md §Hyperparameters), resolved from
/// configs/methods.pbtxt, the ablation and the experiment's overrides. A field the method does not
/// use is zero (false).
struct MethodParams {
  Method kind = Method::kShared;        ///< the method these parameters are for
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
