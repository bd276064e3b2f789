#pragma once
// small Eigen helpers shared by the nn tests

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace dcada::test {

/// max |entry|; a plain loop: Eigen's AVX-512 max reduction trips a false
/// -Wmaybe-uninitialized in GCC 12
template <typename Derived>
float MaxAbs(const Eigen::DenseBase<Derived>& m) {
  float best = 0.0F;
  for (Eigen::Index c = 0; c < m.cols(); ++c) {
    for (Eigen::Index r = 0; r < m.rows(); ++r) best = std::max(best, std::abs(m(r, c)));
  }
  return best;
}

}  // namespace dcada::test
