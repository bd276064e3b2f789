#include "common/runtime/in_memory_bus.h"

#include <type_traits>

namespace dcada::runtime {

InMemoryBus::InMemoryBus(simserver::SimServer* sim,
                         std::array<robot::RobotAgent*, protocol::kNumRobots> robots,
                         coord::Coordinator* coordinator)
    : sim_(sim), robots_(robots), coordinator_(coordinator) {
  // the most one delivery sends: a report per world that ended, the next step's four
  // observations, a group's announcements and starts; a round holds a few of those
  current_.reserve(8 * protocol::kMaxBatch + 16);
  next_.reserve(8 * protocol::kMaxBatch + 16);
}

void InMemoryBus::Start() { coordinator_->Start(&next_); }

void InMemoryBus::Post(const protocol::Message& message) { next_.push_back(message); }

const protocol::Message* InMemoryBus::Peek() const {
  if (head_ < current_.size()) return &current_[head_];
  return next_.empty() ? nullptr : &next_.front();
}

bool InMemoryBus::DeliverOne() {
  // FIFO in rounds: the messages sent while a round is delivered form the next round, so a
  // machine writes straight into the queue and no message is copied
  if (head_ == current_.size()) {
    if (next_.empty()) return false;
    current_.swap(next_);
    next_.clear();
    head_ = 0;
  }
  const protocol::Message& message = current_[head_];
  if (observer_) observer_(message);
  Dispatch(message);
  ++head_;
  return true;
}

std::uint64_t InMemoryBus::RunUntilIdle() {
  std::uint64_t n = 0;
  while (DeliverOne()) ++n;
  return n;
}

void InMemoryBus::Dispatch(const protocol::Message& message) {
  protocol::Outbox* out = &next_;
  std::visit(
      [&](const auto& m) {
        using T = std::decay_t<decltype(m)>;
        constexpr protocol::Channel kChannel = protocol::ChannelOf<T>();
        if constexpr (kChannel == protocol::Channel::kTeam) {
          ++stats_.team_messages;
          for (robot::RobotAgent* r : robots_) r->Handle(m, out);
        } else if constexpr (kChannel == protocol::Channel::kLogger) {
          ++stats_.logger_messages;
          coordinator_->Handle(m, out);
        } else if constexpr (std::is_same_v<T, protocol::Observation>) {
          ++stats_.world_messages;
          if (m.robot < 0 || m.robot >= protocol::kNumRobots) {
            ++stats_.undeliverable;
            return;
          }
          robots_[static_cast<std::size_t>(m.robot)]->Handle(m, out);
        } else {
          ++stats_.world_messages;
          sim_->Handle(m, out);
        }
      },
      message);
}

}  // namespace dcada::runtime
