// the coordinator's interface cannot receive an observation, an action, parameters or gradients
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <type_traits>
#include <vector>

#include "coordinator/coordinator.h"

namespace dcada::coord {
namespace {

// whether a message of type M can be handed to the coordinator at all
template <class M>
concept Receivable = requires(Coordinator& c, const M& m, protocol::Outbox* out) {
  c.Handle(m, out);
};

// the only input: the simulator's scalar report
static_assert(Receivable<protocol::RolloutReport>);
// nothing of the world channel
static_assert(!Receivable<protocol::Observation>);
static_assert(!Receivable<protocol::Action>);
static_assert(!Receivable<protocol::RolloutStart>);
// nor the team channel it sends on
static_assert(!Receivable<protocol::RolloutAnnounce>);
static_assert(!Receivable<protocol::RolloutReturn>);
static_assert(!Receivable<protocol::DecisionResult>);
static_assert(!Receivable<protocol::TeamEvent>);
// nor any parameter, gradient or observation vector
static_assert(!Receivable<Eigen::VectorXf>);
static_assert(!Receivable<Eigen::MatrixXf>);
static_assert(!Receivable<std::vector<float>>);
static_assert(!Receivable<std::vector<double>>);
static_assert(!Receivable<const float*>);
static_assert(!Receivable<protocol::Message>);
// and the report it accepts holds scalars only
static_assert(protocol::IsScalarMessage<protocol::RolloutReport>());
// it is built from scalars and the method's hyperparameters, not from a policy
static_assert(std::is_constructible_v<Coordinator, const CoordinatorConfig&>);
static_assert(!std::is_default_constructible_v<Coordinator>);

TEST(CoordinatorInterfaceTest, AcceptsOnlyScalarReports) {
  EXPECT_TRUE(Receivable<protocol::RolloutReport>);
  EXPECT_FALSE(Receivable<protocol::Observation>);
  EXPECT_FALSE(Receivable<Eigen::VectorXf>);
  // the same through std::is_invocable on a SFINAE-friendly forwarder
  const auto handle = [](auto& c, const auto& m,
                         protocol::Outbox* out) -> decltype(c.Handle(m, out)) { c.Handle(m, out); };
  using H = decltype(handle);
  EXPECT_TRUE(
      (std::is_invocable_v<H, Coordinator&, const protocol::RolloutReport&, protocol::Outbox*>));
  EXPECT_FALSE(
      (std::is_invocable_v<H, Coordinator&, const protocol::Observation&, protocol::Outbox*>));
  EXPECT_FALSE((std::is_invocable_v<H, Coordinator&, const Eigen::VectorXf&, protocol::Outbox*>));
  EXPECT_FALSE(
      (std::is_invocable_v<H, Coordinator&, const std::vector<float>&, protocol::Outbox*>));
}

}  // namespace
}  // namespace dcada::coord
