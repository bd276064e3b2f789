#include "sim_server/sim_server.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace dcada::simserver {

static_assert(protocol::kNumRobots == sim::kNumRobots);
static_assert(sim::kActionDim == 2);

std::uint64_t SimServerStats::dropped() const {
  return dropped_unknown_robot + dropped_wrong_rollout + dropped_step_mismatch + dropped_duplicate +
         dropped_malformed;
}

SimServer::SimServer(const sim::EnvParams& env, const sim::TeamSensors& sensors,
                     const sim::StressParams& stress)
    : world_(env, sensors, stress) {
  if (world_.obs_dim() > protocol::kMaxObsDim) {
    std::string msg = "observation dimension ";
    msg.append(std::to_string(world_.obs_dim()))
        .append(" exceeds the message capacity ")
        .append(std::to_string(protocol::kMaxObsDim));
    throw std::invalid_argument(msg);
  }
}

void SimServer::Handle(const protocol::RolloutStart& start, protocol::Outbox* out) {
  // ids increase: a repeated or older start is stale
  if (started_any_ && start.rollout_id <= rollout_.rollout_id) {
    ++stats_.dropped_wrong_rollout;
    return;
  }
  if (start.max_steps < 1 || start.prefix_steps < 0 || !std::isfinite(start.gamma)) {
    ++stats_.dropped_malformed;
    return;
  }
  if (active_) ++stats_.preempted;
  started_any_ = true;
  active_ = true;
  rollout_ = start;
  ++stats_.rollouts_started;
  discount_ = 1.0;
  discounted_ = 0.0;
  prefix_ = 0.0;
  world_.Reset(start.episode_seed, &state_);
  received_.fill(false);
  num_received_ = 0;
  previous_ = {};
  SendObservations(out);
}

void SimServer::Handle(const protocol::Action& action, protocol::Outbox* out) {
  // validate: robot, rollout, step, duplicate, values
  if (action.robot < 0 || action.robot >= sim::kNumRobots) {
    ++stats_.dropped_unknown_robot;
    return;
  }
  if (!active_ || action.rollout_id != rollout_.rollout_id) {
    ++stats_.dropped_wrong_rollout;
    return;
  }
  if (action.step != state_.t) {
    ++stats_.dropped_step_mismatch;
    return;
  }
  const auto r = static_cast<std::size_t>(action.robot);
  if (received_[r]) {
    ++stats_.dropped_duplicate;
    return;
  }
  if (!std::isfinite(action.a[0]) || !std::isfinite(action.a[1])) {
    ++stats_.dropped_malformed;
    return;
  }
  received_[r] = true;
  actions_[r] = {action.a[0], action.a[1]};
  if (++num_received_ < sim::kNumRobots) return;
  Advance(out);
}

void SimServer::StepWithFallback(bool hold, protocol::Outbox* out) {
  if (!active_) return;
  for (std::size_t r = 0; r < sim::kNumRobots; ++r) {
    if (received_[r]) continue;
    actions_[r] = hold ? previous_[r] : sim::Action{};
    ++stats_.fallback_actions;
  }
  Advance(out);
}

void SimServer::Advance(protocol::Outbox* out) {
  // all four actions of this step: advance the world
  previous_ = actions_;
  const sim::StepResult result = world_.Step(actions_, &state_);
  ++stats_.steps;
  discounted_ += discount_ * result.reward;
  discount_ *= rollout_.gamma;
  if (state_.t == rollout_.prefix_steps) prefix_ = discounted_;
  received_.fill(false);
  num_received_ = 0;
  if (state_.done || state_.t >= rollout_.max_steps) {
    SendReport(out);
  } else {
    SendObservations(out);
  }
}

void SimServer::SendObservations(protocol::Outbox* out) {
  // one message per robot, carrying only that robot's observation
  const int dim = world_.obs_dim();
  for (int i = 0; i < sim::kNumRobots; ++i) {
    auto& obs = std::get<protocol::Observation>(
        out->emplace_back(std::in_place_type<protocol::Observation>));
    obs.rollout_id = rollout_.rollout_id;
    obs.step = state_.t;
    obs.robot = i;
    obs.dim = dim;
    const float* src = world_.Observation(state_, i);
    std::copy(src, src + dim, obs.values.begin());
  }
}

void SimServer::SendReport(protocol::Outbox* out) {
  active_ = false;
  ++stats_.rollouts_reported;
  // a rollout that ended before prefix_steps reports its whole discounted return
  if (state_.t < rollout_.prefix_steps) prefix_ = discounted_;
  auto& rep = std::get<protocol::RolloutReport>(
      out->emplace_back(std::in_place_type<protocol::RolloutReport>));
  const sim::EpisodeCounters& c = state_.counters;
  rep.rollout_id = rollout_.rollout_id;
  rep.episode_seed = rollout_.episode_seed;
  rep.steps = state_.t;
  rep.max_steps = rollout_.max_steps;
  rep.done = state_.done;
  rep.success = state_.success;
  rep.ret = state_.episode_return;
  rep.discounted_ret = discounted_;
  rep.prefix_discounted_ret = prefix_;
  rep.progress = world_.Progress(state_);
  rep.delivered = c.delivered;
  rep.picked_up = c.picked_up;
  rep.collisions = c.collisions;
  rep.found = c.found;
  rep.rescued = c.rescued;
  rep.rejected_moves = c.rejected_moves;
  rep.explored_cells = state_.grid_explored;
  rep.health_rescued = c.health_rescued;
  rep.coverage = c.coverage;
  rep.dropped_messages = static_cast<std::uint32_t>(stats_.dropped());
}

}  // namespace dcada::simserver
