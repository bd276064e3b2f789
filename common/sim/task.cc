#include "common/sim/task.h"

#include <algorithm>

namespace dcada::sim {

namespace internal {
bool OverlapsAny(Vec2 p, double r, const std::vector<Circle>& circles, double clearance) {
  return std::any_of(circles.begin(), circles.end(), [&](const Circle& c) {
    const double reach = r + c.r + clearance;
    return (p - Vec2{c.x, c.y}).SquaredNorm() < reach * reach;
  });
}
}  // namespace internal

}  // namespace dcada::sim
