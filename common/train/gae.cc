#include "common/train/gae.h"

namespace dcada::train {

void ComputeGae(const Segment& seg, double gamma, double lambda, std::vector<double>* advantages,
                std::vector<double>* returns) {
  const std::size_t n = seg.rewards.size();
  advantages->assign(n, 0.0);
  returns->assign(n, 0.0);
  double next_value = seg.bootstrap_value;
  double gae = 0.0;
  for (std::size_t k = n; k-- > 0;) {
    const double not_done = seg.dones[k] ? 0.0 : 1.0;
    const double next = seg.dones[k] ? seg.terminal_values[k] : next_value;
    const double delta = seg.rewards[k] + gamma * next - seg.values[k];
    gae = delta + gamma * lambda * not_done * gae;
    (*advantages)[k] = gae;
    (*returns)[k] = gae + seg.values[k];
    next_value = seg.values[k];
  }
}

}  // namespace dcada::train
