#pragma once
// The accept/reject rule of a DC-Ada decision (docs/METHODS.md §Decision), as a pure function of
// the scalar returns on the team channel. The coordinator decides with it; every robot applies
// it to the returns it received and checks the coordinator's accepted index against it
// (docs/METHODS.md §Verifiable decisions). Header-only, no dependencies.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace dcada::protocol {

struct DecisionOutcome {
  double baseline_return = 0.0;  ///< R_0: the mean of the S baseline returns
  std::int32_t best = 0;         ///< m* = argmax_m R_m, ties to the lowest m
  double best_return = 0.0;      ///< R_m*
  std::int32_t accepted = -1;    ///< m*, or -1 (kNone) when rejected
};

/// `slot_returns` holds S baseline returns, then S returns per candidate m = 0 .. M-1 (slot
/// (m + 1) * S + s). R_m is their sum in slot order divided by S; the best candidate is accepted
/// iff R_m* - R_0 > tau, or always when `always_accept`.
inline DecisionOutcome Decide(const std::vector<double>& slot_returns, int candidates,
                              int eval_seeds, double tau, bool always_accept) {
  std::vector<double> sums(static_cast<std::size_t>(candidates + 1), 0.0);
  for (std::size_t slot = 0; slot < slot_returns.size(); ++slot) {
    sums[slot / static_cast<std::size_t>(eval_seeds)] += slot_returns[slot];
  }
  const auto s = static_cast<double>(eval_seeds);
  DecisionOutcome d;
  d.baseline_return = sums[0] / s;
  for (std::int32_t m = 1; m < candidates; ++m) {
    if (sums[static_cast<std::size_t>(m + 1)] / s >
        sums[static_cast<std::size_t>(d.best + 1)] / s) {
      d.best = m;
    }
  }
  d.best_return = sums[static_cast<std::size_t>(d.best + 1)] / s;
  const bool accept = always_accept || d.best_return - d.baseline_return > tau;
  d.accepted = accept ? d.best : -1;
  return d;
}

}  // namespace dcada::protocol
