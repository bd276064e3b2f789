#include "common/dds/wire.h"

#include <algorithm>

namespace dcada::dds {
namespace {

template <class E>
bool EnumFromWire(std::uint8_t v, E last, E* out) {
  if (v > static_cast<std::uint8_t>(last)) return false;
  *out = static_cast<E>(v);
  return true;
}

template <class E>
std::uint8_t EnumToWire(E e) {
  return static_cast<std::uint8_t>(e);
}

// Field-count parity between each IDL type (the C struct idlc generates from idl/dcada.idl) and
// its protocol struct, so that a field added on one side only fails to compile here, next to
// the conversion that must carry it. A sequence or array counts as one field.
template <class Wire, class Plain>
constexpr bool SameFieldCount(int plain_extra = 0) {
  return static_cast<int>(protocol::internal::FieldCount<Wire>()) + plain_extra ==
         static_cast<int>(protocol::internal::FieldCount<Plain>());
}

static_assert(SameFieldCount<dcada_dds_RolloutStart, protocol::RolloutStart>());
// Observation::dim travels as the length of the values sequence
static_assert(SameFieldCount<dcada_dds_Observation, protocol::Observation>(1));
// Action::a (two floats) travels as a0 and a1
static_assert(SameFieldCount<dcada_dds_Action, protocol::Action>(-1));
static_assert(SameFieldCount<dcada_dds_RolloutAnnounce, protocol::RolloutAnnounce>());
static_assert(SameFieldCount<dcada_dds_RolloutReturn, protocol::RolloutReturn>());
static_assert(SameFieldCount<dcada_dds_DecisionResult, protocol::DecisionResult>());
static_assert(SameFieldCount<dcada_dds_TeamEvent, protocol::TeamEvent>());
static_assert(SameFieldCount<dcada_dds_RolloutReport, protocol::RolloutReport>());

}  // namespace

void ToWire(const protocol::RolloutStart& m, dcada_dds_RolloutStart* w) {
  w->rollout_id = m.rollout_id;
  w->episode_seed = m.episode_seed;
  w->max_steps = m.max_steps;
  w->prefix_steps = m.prefix_steps;
  w->gamma = m.gamma;
}

void ToWire(const protocol::Observation& m, dcada_dds_Observation* w) {
  w->rollout_id = m.rollout_id;
  w->step = m.step;
  w->robot = m.robot;
  const auto n = static_cast<std::uint32_t>(std::clamp(m.dim, 0, protocol::kMaxObsDim));
  w->values._maximum = n;
  w->values._length = n;
  w->values._buffer = const_cast<float*>(m.values.data());
  w->values._release = false;
}

void ToWire(const protocol::Action& m, dcada_dds_Action* w) {
  w->rollout_id = m.rollout_id;
  w->step = m.step;
  w->robot = m.robot;
  w->a0 = m.a[0];
  w->a1 = m.a[1];
}

void ToWire(const protocol::RolloutAnnounce& m, dcada_dds_RolloutAnnounce* w) {
  w->seq = m.seq;
  w->rollout_id = m.rollout_id;
  w->purpose = EnumToWire(m.purpose);
  w->robot = m.robot;
  w->candidate = m.candidate;
  w->round = m.round;
  w->repeat = m.repeat;
}

void ToWire(const protocol::RolloutReturn& m, dcada_dds_RolloutReturn* w) {
  w->seq = m.seq;
  w->rollout_id = m.rollout_id;
  w->purpose = EnumToWire(m.purpose);
  w->kind = EnumToWire(m.kind);
  w->value = m.value;
}

void ToWire(const protocol::DecisionResult& m, dcada_dds_DecisionResult* w) {
  w->seq = m.seq;
  w->round = m.round;
  w->robot = m.robot;
  w->accepted = m.accepted;
}

void ToWire(const protocol::TeamEvent& m, dcada_dds_TeamEvent* w) {
  w->seq = m.seq;
  w->kind = EnumToWire(m.kind);
  w->robot = m.robot;
  w->round = m.round;
  w->count = m.count;
}

void ToWire(const protocol::RolloutReport& m, dcada_dds_RolloutReport* w) {
  w->rollout_id = m.rollout_id;
  w->episode_seed = m.episode_seed;
  w->steps = m.steps;
  w->max_steps = m.max_steps;
  w->done = m.done;
  w->success = m.success;
  w->ret = m.ret;
  w->discounted_ret = m.discounted_ret;
  w->prefix_discounted_ret = m.prefix_discounted_ret;
  w->progress = m.progress;
  w->delivered = m.delivered;
  w->picked_up = m.picked_up;
  w->collisions = m.collisions;
  w->found = m.found;
  w->rescued = m.rescued;
  w->rejected_moves = m.rejected_moves;
  w->explored_cells = m.explored_cells;
  w->health_rescued = m.health_rescued;
  w->coverage = m.coverage;
  w->dropped_messages = m.dropped_messages;
}

bool FromWire(const dcada_dds_RolloutStart& w, protocol::RolloutStart* m) {
  m->rollout_id = w.rollout_id;
  m->episode_seed = w.episode_seed;
  m->max_steps = w.max_steps;
  m->prefix_steps = w.prefix_steps;
  m->gamma = w.gamma;
  return true;
}

bool FromWire(const dcada_dds_Observation& w, protocol::Observation* m) {
  if (w.values._length > static_cast<std::uint32_t>(protocol::kMaxObsDim)) return false;
  if (w.values._length > 0 && w.values._buffer == nullptr) return false;
  m->rollout_id = w.rollout_id;
  m->step = w.step;
  m->robot = w.robot;
  m->dim = static_cast<std::int32_t>(w.values._length);
  std::copy(w.values._buffer, w.values._buffer + w.values._length, m->values.begin());
  std::fill(m->values.begin() + m->dim, m->values.end(), 0.0F);
  return true;
}

bool FromWire(const dcada_dds_Action& w, protocol::Action* m) {
  m->rollout_id = w.rollout_id;
  m->step = w.step;
  m->robot = w.robot;
  m->a = {w.a0, w.a1};
  return true;
}

bool FromWire(const dcada_dds_RolloutAnnounce& w, protocol::RolloutAnnounce* m) {
  m->seq = w.seq;
  m->rollout_id = w.rollout_id;
  m->robot = w.robot;
  m->candidate = w.candidate;
  m->round = w.round;
  m->repeat = w.repeat;
  return EnumFromWire(w.purpose, protocol::Purpose::kGradient, &m->purpose);
}

bool FromWire(const dcada_dds_RolloutReturn& w, protocol::RolloutReturn* m) {
  m->seq = w.seq;
  m->rollout_id = w.rollout_id;
  m->value = w.value;
  return EnumFromWire(w.purpose, protocol::Purpose::kGradient, &m->purpose) &&
         EnumFromWire(w.kind, protocol::ReturnKind::kDiscountedPrefix, &m->kind);
}

bool FromWire(const dcada_dds_DecisionResult& w, protocol::DecisionResult* m) {
  m->seq = w.seq;
  m->round = w.round;
  m->robot = w.robot;
  m->accepted = w.accepted;
  return true;
}

bool FromWire(const dcada_dds_TeamEvent& w, protocol::TeamEvent* m) {
  m->seq = w.seq;
  m->robot = w.robot;
  m->round = w.round;
  m->count = w.count;
  return EnumFromWire(w.kind, protocol::EventKind::kRunEnd, &m->kind);
}

bool FromWire(const dcada_dds_RolloutReport& w, protocol::RolloutReport* m) {
  m->rollout_id = w.rollout_id;
  m->episode_seed = w.episode_seed;
  m->steps = w.steps;
  m->max_steps = w.max_steps;
  m->done = w.done;
  m->success = w.success;
  m->ret = w.ret;
  m->discounted_ret = w.discounted_ret;
  m->prefix_discounted_ret = w.prefix_discounted_ret;
  m->progress = w.progress;
  m->delivered = w.delivered;
  m->picked_up = w.picked_up;
  m->collisions = w.collisions;
  m->found = w.found;
  m->rescued = w.rescued;
  m->rejected_moves = w.rejected_moves;
  m->explored_cells = w.explored_cells;
  m->health_rescued = w.health_rescued;
  m->coverage = w.coverage;
  m->dropped_messages = w.dropped_messages;
  return true;
}

}  // namespace dcada::dds
