#pragma once

#include <vector>

namespace dcada::train {

/// One environment's rollout segment of n steps: rewards, values and whether step t ended the
/// episode (then the next episode's values are not bootstrapped across it).
struct Segment {
  std::vector<double> rewards;
  std::vector<double> values;
  std::vector<bool> dones;
  /// value bootstrapped at a terminal step (0: a true terminal; see A2cConfig::bootstrap_success)
  std::vector<double> terminal_values;
  double bootstrap_value = 0.0;  ///< value of the observation after the last step (0 if done)
};

/// Generalised advantage estimation: writes advantages and returns (advantage + value).
void ComputeGae(const Segment& seg, double gamma, double lambda, std::vector<double>* advantages,
                std::vector<double>* returns);

}  // namespace dcada::train
