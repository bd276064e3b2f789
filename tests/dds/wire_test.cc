// the wire conversion: every protocol message survives ToWire/FromWire exactly, and malformed
// samples are refused (the caller counts and drops them)
#include <gtest/gtest.h>

#include <bit>

#include "common/dds/wire.h"

namespace dcada::dds {
namespace {

// FromWire(ToWire(m)) is accepted and equals m
template <class Wire, class Plain>
void ExpectRoundTrip(const Plain& m) {
  Wire w{};
  ToWire(m, &w);
  Plain back;
  ASSERT_TRUE(FromWire(w, &back));
  EXPECT_EQ(back, m);
}

// the field counts this test sets: a field added to a message must be set below too
static_assert(protocol::internal::FieldCount<protocol::RolloutStart>() == 7);
static_assert(protocol::internal::FieldCount<protocol::Observation>() == 7);
static_assert(protocol::internal::FieldCount<protocol::Action>() == 6);
static_assert(protocol::internal::FieldCount<protocol::RolloutAnnounce>() == 7);
static_assert(protocol::internal::FieldCount<protocol::RolloutReturn>() == 5);
static_assert(protocol::internal::FieldCount<protocol::DecisionResult>() == 4);
static_assert(protocol::internal::FieldCount<protocol::TeamEvent>() == 5);
static_assert(protocol::internal::FieldCount<protocol::RolloutReport>() == 20);

// every field of every message set to a value of its own (none equal to its default), so a
// field that ToWire or FromWire forgets comes back different
TEST(Wire, EveryFieldOfEveryMessageRoundTrips) {
  const protocol::RolloutStart start{101, 0x0123456789ABCDEFULL, 102, 103, 0.875, 104, 15};
  ExpectRoundTrip<dcada_dds_RolloutStart>(start);

  // a full batch: every row and every value of the message in use
  protocol::Observation obs{201, 202, 3, protocol::kMaxObsDim, protocol::kMaxBatch, {}, {}};
  for (int k = 0; k < protocol::kMaxBatch; ++k) {
    obs.rollout_id[static_cast<std::size_t>(k)] = 1000U + static_cast<std::uint32_t>(k);
  }
  for (std::size_t i = 0; i < obs.values.size(); ++i) {
    obs.values[i] = 0.25F * static_cast<float>(i) + 1.0F;
  }
  ExpectRoundTrip<dcada_dds_Observation>(obs);

  protocol::Action action{301, 302, 2, protocol::kMaxBatch, {}, {}};
  for (int k = 0; k < protocol::kMaxBatch; ++k) {
    action.rollout_id[static_cast<std::size_t>(k)] = 2000U + static_cast<std::uint32_t>(k);
  }
  for (std::size_t i = 0; i < action.a.size(); ++i) {
    action.a[i] = 0.5F - 0.0625F * static_cast<float>(i);
  }
  ExpectRoundTrip<dcada_dds_Action>(action);

  const protocol::RolloutAnnounce ann{401, 402, protocol::Purpose::kGradient, 1, 404, 405, 406};
  ExpectRoundTrip<dcada_dds_RolloutAnnounce>(ann);

  const protocol::RolloutReturn ret{501, 502, protocol::Purpose::kCandidate,
                                    protocol::ReturnKind::kDiscounted, -5.03125};
  ExpectRoundTrip<dcada_dds_RolloutReturn>(ret);

  const protocol::DecisionResult dec{601, 602, 3, 604};
  ExpectRoundTrip<dcada_dds_DecisionResult>(dec);

  const protocol::TeamEvent ev{701, protocol::EventKind::kPerturb, 2, 703, 704};
  ExpectRoundTrip<dcada_dds_TeamEvent>(ev);

  // the two booleans take opposite values, then swap, so neither can stand in for the other
  protocol::RolloutReport rep{.rollout_id = 801,
                              .episode_seed = 0xFEDCBA9876543210ULL,
                              .steps = 802,
                              .max_steps = 803,
                              .done = true,
                              .success = false,
                              .ret = 804.5,
                              .discounted_ret = 805.25,
                              .prefix_discounted_ret = 806.125,
                              .progress = 0.8125,
                              .delivered = 807,
                              .picked_up = 808,
                              .collisions = 809,
                              .found = 810,
                              .rescued = 811,
                              .rejected_moves = 812,
                              .explored_cells = 813,
                              .health_rescued = 814.0625,
                              .coverage = 0.53125,
                              .dropped_messages = 815};
  ExpectRoundTrip<dcada_dds_RolloutReport>(rep);
  rep.done = false;
  rep.success = true;
  ExpectRoundTrip<dcada_dds_RolloutReport>(rep);
}

TEST(Wire, AMessageThatDiffersInOneFieldIsNotEqual) {
  // operator== compares every field (a defaulted comparison that a test can rely on)
  protocol::RolloutReport a;
  protocol::RolloutReport b;
  EXPECT_EQ(a, b);
  b.dropped_messages = 1;
  EXPECT_NE(a, b);
  protocol::Observation o;
  protocol::Observation p;
  p.values[protocol::kMaxObsDim - 1] = 1.0F;
  EXPECT_NE(o, p);
}

TEST(Wire, ObservationRoundTripsAndBorrowsItsValues) {
  // three rows of 70: only 3 x 70 values travel, packed
  protocol::Observation obs;
  obs.batch_id = 9;
  obs.rows = 3;
  obs.rollout_id = {7, 8, 10};
  obs.step = 42;
  obs.robot = 3;
  obs.dim = 70;
  for (int i = 0; i < obs.rows * obs.dim; ++i) {
    obs.values[static_cast<std::size_t>(i)] = 0.5F * static_cast<float>(i) - 3.0F;
  }
  dcada_dds_Observation w{};
  ToWire(obs, &w);
  EXPECT_EQ(w.values._length, 210U);
  EXPECT_EQ(w.rollout_ids._length, 3U);
  EXPECT_EQ(w.values._buffer, obs.values.data());
  protocol::Observation back;
  ASSERT_TRUE(FromWire(w, &back));
  EXPECT_EQ(back.batch_id, 9U);
  EXPECT_EQ(back.rows, 3);
  EXPECT_EQ(back.rollout_id, obs.rollout_id);
  EXPECT_EQ(back.step, 42);
  EXPECT_EQ(back.robot, 3);
  EXPECT_EQ(back.dim, 70);
  for (std::size_t i = 0; i < obs.values.size(); ++i) {
    EXPECT_EQ(std::bit_cast<std::uint32_t>(back.values[i]),
              std::bit_cast<std::uint32_t>(obs.values[i]))
        << i;
  }
}

TEST(Wire, ObservationsAndActionsOfTheWrongShapeAreMalformed) {
  std::vector<float> values(2000, 0.0F);
  std::vector<std::uint32_t> ids(20, 0U);
  auto obs = [&](std::uint32_t rows, std::int32_t dim, std::uint32_t n) {
    dcada_dds_Observation w{};
    w.dim = dim;
    w.rollout_ids = {rows, rows, ids.data(), false};
    w.values = {n, n, values.data(), false};
    protocol::Observation back;
    return FromWire(w, &back);
  };
  EXPECT_TRUE(obs(2, 70, 140));
  EXPECT_FALSE(obs(2, 70, 139));                       // not rows x dim values
  EXPECT_FALSE(obs(0, 70, 0));                         // no row
  EXPECT_FALSE(obs(17, 70, 17 * 70));                  // more rows than a batch holds
  EXPECT_FALSE(obs(1, protocol::kMaxObsDim + 1, 81));  // a row longer than an observation
  EXPECT_FALSE(obs(1, 0, 0));
  auto act = [&](std::uint32_t rows, std::uint32_t n) {
    dcada_dds_Action w{};
    w.rollout_ids = {rows, rows, ids.data(), false};
    w.a = {n, n, values.data(), false};
    protocol::Action back;
    return FromWire(w, &back);
  };
  EXPECT_TRUE(act(3, 6));
  EXPECT_FALSE(act(3, 5));
  EXPECT_FALSE(act(0, 0));
  EXPECT_FALSE(act(17, 34));
}

TEST(Wire, TeamMessagesRoundTripAndCheckTheirEnumerations) {
  protocol::RolloutReturn ret;
  ret.seq = 11;
  ret.rollout_id = 5;
  ret.purpose = protocol::Purpose::kCandidate;
  ret.kind = protocol::ReturnKind::kDiscountedPrefix;
  ret.value = -123.456789012345;
  dcada_dds_RolloutReturn w{};
  ToWire(ret, &w);
  protocol::RolloutReturn back;
  ASSERT_TRUE(FromWire(w, &back));
  EXPECT_EQ(back.seq, 11U);
  EXPECT_EQ(back.purpose, protocol::Purpose::kCandidate);
  EXPECT_EQ(back.kind, protocol::ReturnKind::kDiscountedPrefix);
  EXPECT_EQ(back.value, ret.value);  // a 64-bit float, bit for bit
  w.kind = 9;
  EXPECT_FALSE(FromWire(w, &back));
  w.kind = 0;
  w.purpose = 4;
  EXPECT_FALSE(FromWire(w, &back));

  protocol::RolloutAnnounce ann;
  ann.seq = 3;
  ann.rollout_id = 8;
  ann.purpose = protocol::Purpose::kBaseline;
  ann.robot = 2;
  ann.candidate = protocol::kNone;
  ann.round = 4;
  ann.repeat = 1;
  dcada_dds_RolloutAnnounce wa{};
  ToWire(ann, &wa);
  protocol::RolloutAnnounce ann_back;
  ASSERT_TRUE(FromWire(wa, &ann_back));
  EXPECT_EQ(ann_back.robot, 2);
  EXPECT_EQ(ann_back.candidate, protocol::kNone);
  EXPECT_EQ(ann_back.round, 4U);
  EXPECT_EQ(ann_back.repeat, 1U);

  protocol::TeamEvent ev;
  ev.seq = 1;
  ev.kind = protocol::EventKind::kDecisionStart;
  ev.robot = 1;
  ev.count = 8;
  dcada_dds_TeamEvent we{};
  ToWire(ev, &we);
  protocol::TeamEvent ev_back;
  ASSERT_TRUE(FromWire(we, &ev_back));
  EXPECT_EQ(ev_back.kind, protocol::EventKind::kDecisionStart);
  EXPECT_EQ(ev_back.count, 8);
  we.kind = 4;  // the newest kind, a checkpoint marker
  ASSERT_TRUE(FromWire(we, &ev_back));
  EXPECT_EQ(ev_back.kind, protocol::EventKind::kCheckpoint);
  we.kind = 5;
  EXPECT_FALSE(FromWire(we, &ev_back));
}

TEST(Wire, ReportAndActionRoundTrip) {
  protocol::RolloutReport rep;
  rep.rollout_id = 9;
  rep.episode_seed = 0xFEDCBA9876543210ULL;
  rep.steps = 125;
  rep.max_steps = 125;
  rep.done = false;
  rep.success = true;
  rep.ret = 1.0 / 3.0;
  rep.discounted_ret = 2.0 / 7.0;
  rep.prefix_discounted_ret = 5.5;
  rep.progress = 0.25;
  rep.rescued = 2;
  rep.coverage = 0.8125;
  rep.dropped_messages = 4;
  dcada_dds_RolloutReport w{};
  ToWire(rep, &w);
  protocol::RolloutReport back;
  ASSERT_TRUE(FromWire(w, &back));
  EXPECT_EQ(back.episode_seed, rep.episode_seed);
  EXPECT_EQ(back.ret, rep.ret);
  EXPECT_EQ(back.discounted_ret, rep.discounted_ret);
  EXPECT_TRUE(back.success);
  EXPECT_EQ(back.rescued, 2);
  EXPECT_EQ(back.coverage, 0.8125);
  EXPECT_EQ(back.dropped_messages, 4U);

  protocol::Action a;
  a.batch_id = 2;
  a.rows = 1;
  a.rollout_id[0] = 2;
  a.step = 17;
  a.robot = 1;
  a.a[0] = 0.25F;
  a.a[1] = -1.0F;
  dcada_dds_Action wa{};
  ToWire(a, &wa);
  protocol::Action a_back;
  ASSERT_TRUE(FromWire(wa, &a_back));
  EXPECT_EQ(a_back.a, a.a);
  EXPECT_EQ(a_back.step, 17);
}

}  // namespace
}  // namespace dcada::dds
