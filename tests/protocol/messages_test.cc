// the message structs: what may travel on which channel
#include "common/protocol/messages.h"

#include <gtest/gtest.h>

#include <string>
#include <type_traits>
#include <vector>

namespace dcada::protocol {
namespace {

// structs the scalar-only check must reject
struct WithCArray {
  std::int32_t a;
  float values[2];
};
struct WithStdArray {
  std::int32_t a;
  std::array<float, 2> values;
};
struct WithPointer {
  std::int32_t a;
  const float* values;
};
struct WithString {
  std::int32_t a;
  std::string name;
};
struct WithVector {
  std::int32_t a;
  std::vector<float> values;
};
struct Inner {
  float x, y;
};
struct WithNested {
  std::int32_t a;
  Inner inner;
};
struct AllScalars {
  std::uint32_t a;
  double b;
  bool c;
  Purpose d;
};

static_assert(!IsScalarMessage<WithCArray>());
static_assert(!IsScalarMessage<WithStdArray>());
static_assert(!IsScalarMessage<WithPointer>());
static_assert(!IsScalarMessage<WithString>());
static_assert(!IsScalarMessage<WithVector>());
static_assert(!IsScalarMessage<WithNested>());
static_assert(IsScalarMessage<AllScalars>());

TEST(MessagesTest, TeamChannelTypesAreFixedSizeScalars) {
  EXPECT_TRUE(IsScalarMessage<RolloutAnnounce>());
  EXPECT_TRUE(IsScalarMessage<RolloutReturn>());
  EXPECT_TRUE(IsScalarMessage<DecisionResult>());
  EXPECT_TRUE(IsScalarMessage<TeamEvent>());
  EXPECT_EQ(internal::FieldCount<RolloutAnnounce>(), 7U);
  EXPECT_EQ(internal::FieldCount<RolloutReturn>(), 5U);
  EXPECT_EQ(internal::FieldCount<DecisionResult>(), 4U);
  EXPECT_EQ(internal::FieldCount<TeamEvent>(), 5U);
  // small enough for a radio: at most 32 bytes each
  EXPECT_LE(sizeof(RolloutAnnounce), 32U);
  EXPECT_LE(sizeof(RolloutReturn), 32U);
  EXPECT_LE(sizeof(DecisionResult), 32U);
  EXPECT_LE(sizeof(TeamEvent), 32U);
}

TEST(MessagesTest, ReturnIsA64BitFloat) {
  EXPECT_TRUE((std::is_same_v<decltype(RolloutReturn::value), double>));
  EXPECT_TRUE((std::is_same_v<decltype(RolloutReport::ret), double>));
}

TEST(MessagesTest, ObservationIsTheOnlyArrayCarrier) {
  EXPECT_FALSE(IsScalarMessage<Observation>());
  EXPECT_FALSE(IsScalarMessage<Action>());
  EXPECT_TRUE(IsScalarMessage<RolloutStart>());
  EXPECT_TRUE(IsScalarMessage<RolloutReport>());
  EXPECT_GE(kMaxObsDim, 73);
}

TEST(MessagesTest, EveryTypeHasItsChannel) {
  EXPECT_EQ(ChannelOf(Message{RolloutStart{}}), Channel::kWorld);
  EXPECT_EQ(ChannelOf(Message{Observation{}}), Channel::kWorld);
  EXPECT_EQ(ChannelOf(Message{Action{}}), Channel::kWorld);
  EXPECT_EQ(ChannelOf(Message{RolloutAnnounce{}}), Channel::kTeam);
  EXPECT_EQ(ChannelOf(Message{RolloutReturn{}}), Channel::kTeam);
  EXPECT_EQ(ChannelOf(Message{DecisionResult{}}), Channel::kTeam);
  EXPECT_EQ(ChannelOf(Message{TeamEvent{}}), Channel::kTeam);
  EXPECT_EQ(ChannelOf(Message{RolloutReport{}}), Channel::kLogger);
}

TEST(MessagesTest, DefaultsNameNothing) {
  EXPECT_EQ(RolloutAnnounce{}.robot, kNone);
  EXPECT_EQ(RolloutAnnounce{}.candidate, kNone);
  EXPECT_EQ(DecisionResult{}.accepted, kNone);
  Observation o;
  for (float v : o.values) EXPECT_EQ(v, 0.0F);
}

}  // namespace
}  // namespace dcada::protocol
