#include "sim_server/sim_server.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace dcada::simserver {

std::string NonFiniteAction::Describe() const {
  const char* name = std::isnan(value) ? "nan" : (value > 0 ? "inf" : "-inf");
  return "robot " + std::to_string(robot) + " sent a non-finite action (" + name + ") at step " +
         std::to_string(step) + " of rollout " + std::to_string(rollout);
}

static_assert(protocol::kNumRobots == sim::kNumRobots);
static_assert(sim::kActionDim == 2);

std::uint64_t SimServerStats::dropped() const {
  return dropped_unknown_robot + dropped_wrong_rollout + dropped_step_mismatch + dropped_duplicate +
         dropped_malformed + dropped_capacity;
}

SimServer::SimServer(const sim::EnvParams& env, const sim::TeamSensors& sensors,
                     const sim::StressParams& stress)
    : world_(env, sensors, stress), slots_(static_cast<std::size_t>(protocol::kMaxBatch)) {
  for (int k = protocol::kMaxBatch - 1; k >= 0; --k) free_.push_back(k);
  live_.reserve(static_cast<std::size_t>(protocol::kMaxBatch));
  group_.reserve(static_cast<std::size_t>(protocol::kMaxBatch));
  joining_.reserve(static_cast<std::size_t>(protocol::kMaxBatch));
  if (world_.obs_dim() > protocol::kMaxObsDim) {
    std::string msg = "observation dimension ";
    msg.append(std::to_string(world_.obs_dim()))
        .append(" exceeds the message capacity ")
        .append(std::to_string(protocol::kMaxObsDim));
    throw std::invalid_argument(msg);
  }
}

const sim::WorldState& SimServer::state(int k) const {
  if (live_.empty()) return slots_.front().state;
  return slots_[static_cast<std::size_t>(live_.at(static_cast<std::size_t>(k)))].state;
}

void SimServer::Handle(const protocol::RolloutStart& start, protocol::Outbox* out) {
  if (start.max_steps < 1 || start.prefix_steps < 0 || !std::isfinite(start.gamma) ||
      start.batch_size < 1 || start.batch_size > protocol::kMaxBatch) {
    ++stats_.dropped_malformed;
    return;
  }
  // group and rollout ids increase, and a group's starts come together: anything else is
  // stale or repeated
  const bool next_of_group =
      collecting_ && start.batch_id == batch_id_ && start.batch_size == batch_size_;
  const bool new_group = !collecting_ && (!started_any_ || start.batch_id > batch_id_);
  if ((!next_of_group && !new_group) || (started_any_ && start.rollout_id <= last_rollout_)) {
    ++stats_.dropped_wrong_rollout;
    return;
  }
  if (free_.empty()) {
    ++stats_.dropped_capacity;  // more worlds than a message holds: the coordinator's error
    return;
  }
  if (new_group) {
    collecting_ = true;
    batch_id_ = start.batch_id;
    batch_size_ = start.batch_size;
    group_.clear();
  }
  started_any_ = true;
  last_rollout_ = start.rollout_id;
  const int k = free_.back();
  free_.pop_back();
  slots_[static_cast<std::size_t>(k)].start = start;
  group_.push_back(k);
  ++stats_.rollouts_started;
  if (static_cast<std::int32_t>(group_.size()) == batch_size_) Join(out);
}

void SimServer::Join(protocol::Outbox* out) {
  // the group's worlds start; they join the live ones at the next step (now, when none runs)
  collecting_ = false;
  ++stats_.batches;
  for (const int k : group_) {
    Slot& slot = slots_[static_cast<std::size_t>(k)];
    slot.discount = 1.0;
    slot.discounted = 0.0;
    slot.prefix = 0.0;
    slot.previous = {};
    world_.Reset(slot.start.episode_seed, &slot.state);
    joining_.push_back(k);
  }
  group_.clear();
  if (live_.empty()) {
    live_.swap(joining_);
    received_.fill(false);
    num_received_ = 0;
    SendObservations(out);
  }
}

void SimServer::Handle(const protocol::Action& action, protocol::Outbox* out) {
  // validate: robot, batch, step, rows, duplicate, values
  if (action.robot < 0 || action.robot >= sim::kNumRobots) {
    ++stats_.dropped_unknown_robot;
    return;
  }
  if (live_.empty()) {
    ++stats_.dropped_wrong_rollout;
    return;
  }
  const auto r = static_cast<std::size_t>(action.robot);
  if (resent_ && (action.step == t_ - 1 || (action.step == t_ && received_[r]))) {
    ++stats_.repeated_actions;  // an answer to a resent observation
    return;
  }
  if (action.step != t_) {
    ++stats_.dropped_step_mismatch;
    return;
  }
  if (received_[r]) {
    ++stats_.dropped_duplicate;
    return;
  }
  // one action per live world, in the order of the observation's rows
  bool rows_match = action.rows == live();
  for (int k = 0; rows_match && k < action.rows; ++k) {
    const Slot& slot = slots_[static_cast<std::size_t>(live_[static_cast<std::size_t>(k)])];
    rows_match = action.rollout_id[static_cast<std::size_t>(k)] == slot.start.rollout_id;
  }
  if (!rows_match) {
    ++stats_.dropped_wrong_rollout;
    return;
  }
  for (int k = 0; k < 2 * action.rows; ++k) {
    const float value = action.a[static_cast<std::size_t>(k)];
    if (!std::isfinite(value)) {
      ++stats_.dropped_malformed;
      if (!first_non_finite_) {
        const Slot& slot = slots_[static_cast<std::size_t>(live_[static_cast<std::size_t>(k / 2)])];
        first_non_finite_ =
            NonFiniteAction{action.robot, slot.state.t, slot.start.rollout_id, value};
      }
      return;
    }
  }
  received_[r] = true;
  for (int k = 0; k < action.rows; ++k) {
    Slot& slot = slots_[static_cast<std::size_t>(live_[static_cast<std::size_t>(k)])];
    const auto i = static_cast<std::size_t>(2 * k);
    slot.actions[r] = {action.a[i], action.a[i + 1]};
  }
  if (++num_received_ < sim::kNumRobots) return;
  Advance(out);
}

void SimServer::StepWithFallback(bool hold, protocol::Outbox* out) {
  if (live_.empty()) return;
  for (std::size_t r = 0; r < sim::kNumRobots; ++r) {
    if (received_[r]) continue;
    for (const int k : live_) {
      Slot& slot = slots_[static_cast<std::size_t>(k)];
      slot.actions[r] = hold ? slot.previous[r] : sim::Action{};
      ++stats_.fallback_actions;
    }
  }
  Advance(out);
}

void SimServer::Advance(protocol::Outbox* out) {
  // every robot's actions of this step: advance each live world; finished worlds leave
  std::size_t kept = 0;
  for (const int k : live_) {
    Slot& slot = slots_[static_cast<std::size_t>(k)];
    slot.previous = slot.actions;
    const sim::StepResult result = world_.Step(slot.actions, &slot.state);
    ++stats_.steps;
    slot.discounted += slot.discount * result.reward;
    slot.discount *= slot.start.gamma;
    if (slot.state.t == slot.start.prefix_steps) slot.prefix = slot.discounted;
    if (slot.state.done || slot.state.t >= slot.start.max_steps) {
      SendReport(slot, out);
      free_.push_back(k);
    } else {
      live_[kept++] = k;
    }
  }
  live_.resize(kept);
  // worlds of a group that came during the step join now (their rollout ids are the newest)
  live_.insert(live_.end(), joining_.begin(), joining_.end());
  joining_.clear();
  ++t_;
  ++stats_.lock_steps;
  received_.fill(false);
  num_received_ = 0;
  if (!live_.empty()) SendObservations(out);
}

void SimServer::SendObservations(protocol::Outbox* out) {
  // one message per robot, carrying only that robot's observation in each live world
  for (int i = 0; i < sim::kNumRobots; ++i) SendObservation(i, out);
}

void SimServer::SendObservation(int robot, protocol::Outbox* out) {
  const int dim = world_.obs_dim();
  auto& obs =
      std::get<protocol::Observation>(out->emplace_back(std::in_place_type<protocol::Observation>));
  obs.batch_id = batch_id_;  // the newest group started
  obs.step = t_;
  obs.robot = robot;
  obs.dim = dim;
  obs.rows = live();
  for (int k = 0; k < obs.rows; ++k) {
    const Slot& slot = slots_[static_cast<std::size_t>(live_[static_cast<std::size_t>(k)])];
    obs.rollout_id[static_cast<std::size_t>(k)] = slot.start.rollout_id;
    const float* src = world_.Observation(slot.state, robot);
    std::copy(src, src + dim, obs.row(k));
  }
}

void SimServer::ResendObservations(protocol::Outbox* out) {
  if (live_.empty()) return;
  resent_ = true;
  for (int i = 0; i < sim::kNumRobots; ++i) {
    if (received_[static_cast<std::size_t>(i)]) continue;
    SendObservation(i, out);
    ++stats_.observations_resent;
  }
}

void SimServer::SendReport(const Slot& slot, protocol::Outbox* out) {
  ++stats_.rollouts_reported;
  const sim::WorldState& state = slot.state;
  auto& rep = std::get<protocol::RolloutReport>(
      out->emplace_back(std::in_place_type<protocol::RolloutReport>));
  const sim::EpisodeCounters& c = state.counters;
  rep.rollout_id = slot.start.rollout_id;
  rep.episode_seed = slot.start.episode_seed;
  rep.steps = state.t;
  rep.max_steps = slot.start.max_steps;
  rep.done = state.done;
  rep.success = state.success;
  rep.ret = state.episode_return;
  rep.discounted_ret = slot.discounted;
  // a rollout that ended before prefix_steps reports its whole discounted return
  rep.prefix_discounted_ret = state.t < slot.start.prefix_steps ? slot.discounted : slot.prefix;
  rep.progress = world_.Progress(state);
  rep.delivered = c.delivered;
  rep.picked_up = c.picked_up;
  rep.collisions = c.collisions;
  rep.found = c.found;
  rep.rescued = c.rescued;
  rep.rejected_moves = c.rejected_moves;
  rep.explored_cells = state.grid_explored;
  rep.health_rescued = c.health_rescued;
  rep.coverage = c.coverage;
  rep.dropped_messages = static_cast<std::uint32_t>(stats_.dropped());
}

}  // namespace dcada::simserver
