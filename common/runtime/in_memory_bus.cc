#include "common/runtime/in_memory_bus.h"

#include <type_traits>

namespace dcada::runtime {
namespace {

constexpr std::size_t kCompactAfter = 64;

}  // namespace

InMemoryBus::InMemoryBus(simserver::SimServer* sim,
                         std::array<robot::RobotAgent*, protocol::kNumRobots> robots,
                         coord::Coordinator* coordinator)
    : sim_(sim), robots_(robots), coordinator_(coordinator) {
  // the most one delivery sends: a report per world that ended, the next step's four
  // observations, a group's announcements and starts; the queue holds a few of those
  outbox_.reserve(4 * protocol::kMaxBatch + 8);
  queue_.reserve(8 * protocol::kMaxBatch + 16);
}

void InMemoryBus::Start() {
  outbox_.clear();
  coordinator_->Start(&outbox_);
  queue_.insert(queue_.end(), outbox_.begin(), outbox_.end());
}

void InMemoryBus::Post(const protocol::Message& message) { queue_.push_back(message); }

const protocol::Message* InMemoryBus::Peek() const {
  return head_ < queue_.size() ? &queue_[head_] : nullptr;
}

bool InMemoryBus::DeliverOne() {
  if (head_ >= queue_.size()) return false;
  // the handler writes into outbox_, never into queue_, so the reference stays valid
  const protocol::Message& message = queue_[head_];
  if (observer_) observer_(message);
  outbox_.clear();
  Dispatch(message);
  ++head_;
  queue_.insert(queue_.end(), outbox_.begin(), outbox_.end());
  // drop the delivered prefix once it dominates (keeps the capacity, moves a few messages)
  if (head_ == queue_.size()) {
    queue_.clear();
    head_ = 0;
  } else if (head_ >= kCompactAfter && 2 * head_ >= queue_.size()) {
    queue_.erase(queue_.begin(), queue_.begin() + static_cast<std::ptrdiff_t>(head_));
    head_ = 0;
  }
  return true;
}

std::uint64_t InMemoryBus::RunUntilIdle() {
  std::uint64_t n = 0;
  while (DeliverOne()) ++n;
  return n;
}

void InMemoryBus::Dispatch(const protocol::Message& message) {
  std::visit(
      [&](const auto& m) {
        using T = std::decay_t<decltype(m)>;
        constexpr protocol::Channel kChannel = protocol::ChannelOf<T>();
        if constexpr (kChannel == protocol::Channel::kTeam) {
          ++stats_.team_messages;
          for (robot::RobotAgent* r : robots_) r->Handle(m, &outbox_);
        } else if constexpr (kChannel == protocol::Channel::kLogger) {
          ++stats_.logger_messages;
          coordinator_->Handle(m, &outbox_);
        } else if constexpr (std::is_same_v<T, protocol::Observation>) {
          ++stats_.world_messages;
          if (m.robot < 0 || m.robot >= protocol::kNumRobots) {
            ++stats_.undeliverable;
            return;
          }
          robots_[static_cast<std::size_t>(m.robot)]->Handle(m, &outbox_);
        } else {
          ++stats_.world_messages;
          sim_->Handle(m, &outbox_);
        }
      },
      message);
}

}  // namespace dcada::runtime
