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
// Observation::rows and Action::rows travel as the length of the rollout_ids sequence
static_assert(SameFieldCount<dcada_dds_Observation, protocol::Observation>(1));
static_assert(SameFieldCount<dcada_dds_Action, protocol::Action>(1));
static_assert(protocol::kMaxBatch == 16 && protocol::kMaxObsDim == 80);  // the IDL's bounds

// a borrowed sequence over n elements of `data`
template <class Seq, class T>
void Borrow(T* data, std::uint32_t n, Seq* seq) {
  seq->_maximum = n;
  seq->_length = n;
  seq->_buffer = data;
  seq->_release = false;
}

// the batch's row count: the length of its rollout_ids, in [1, kMaxBatch]
template <class Seq>
bool RowsFromWire(const Seq& ids, std::int32_t* rows) {
  if (ids._length < 1 || ids._length > static_cast<std::uint32_t>(protocol::kMaxBatch)) {
    return false;
  }
  if (ids._buffer == nullptr) return false;
  *rows = static_cast<std::int32_t>(ids._length);
  return true;
}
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
  w->batch_id = m.batch_id;
  w->batch_size = m.batch_size;
}

void ToWire(const protocol::Observation& m, dcada_dds_Observation* w) {
  w->batch_id = m.batch_id;
  w->step = m.step;
  w->robot = m.robot;
  w->dim = m.dim;
  const auto rows = static_cast<std::uint32_t>(std::clamp(m.rows, 0, protocol::kMaxBatch));
  const auto dim = static_cast<std::uint32_t>(std::clamp(m.dim, 0, protocol::kMaxObsDim));
  Borrow(const_cast<std::uint32_t*>(m.rollout_id.data()), rows, &w->rollout_ids);
  Borrow(const_cast<float*>(m.values.data()), rows * dim, &w->values);
}

void ToWire(const protocol::Action& m, dcada_dds_Action* w) {
  w->batch_id = m.batch_id;
  w->step = m.step;
  w->robot = m.robot;
  const auto rows = static_cast<std::uint32_t>(std::clamp(m.rows, 0, protocol::kMaxBatch));
  Borrow(const_cast<std::uint32_t*>(m.rollout_id.data()), rows, &w->rollout_ids);
  Borrow(const_cast<float*>(m.a.data()), 2 * rows, &w->a);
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
  m->batch_id = w.batch_id;
  m->batch_size = w.batch_size;
  return true;
}

bool FromWire(const dcada_dds_Observation& w, protocol::Observation* m) {
  // rows x dim floats, at most 16 rows of at most 80
  std::int32_t rows = 0;
  if (!RowsFromWire(w.rollout_ids, &rows)) return false;
  if (w.dim < 1 || w.dim > protocol::kMaxObsDim) return false;
  const auto n = static_cast<std::uint32_t>(rows * w.dim);
  if (w.values._length != n || w.values._buffer == nullptr) return false;
  m->batch_id = w.batch_id;
  m->step = w.step;
  m->robot = w.robot;
  m->dim = w.dim;
  m->rows = rows;
  std::copy(w.rollout_ids._buffer, w.rollout_ids._buffer + rows, m->rollout_id.begin());
  std::fill(m->rollout_id.begin() + rows, m->rollout_id.end(), 0U);
  std::copy(w.values._buffer, w.values._buffer + n, m->values.begin());
  std::fill(m->values.begin() + n, m->values.end(), 0.0F);
  return true;
}

bool FromWire(const dcada_dds_Action& w, protocol::Action* m) {
  std::int32_t rows = 0;
  if (!RowsFromWire(w.rollout_ids, &rows)) return false;
  const auto n = static_cast<std::uint32_t>(2 * rows);
  if (w.a._length != n || w.a._buffer == nullptr) return false;
  m->batch_id = w.batch_id;
  m->step = w.step;
  m->robot = w.robot;
  m->rows = rows;
  std::copy(w.rollout_ids._buffer, w.rollout_ids._buffer + rows, m->rollout_id.begin());
  std::fill(m->rollout_id.begin() + rows, m->rollout_id.end(), 0U);
  std::copy(w.a._buffer, w.a._buffer + n, m->a.begin());
  std::fill(m->a.begin() + n, m->a.end(), 0.0F);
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
  return EnumFromWire(w.kind, protocol::EventKind::kCheckpoint, &m->kind);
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
