#include "common/dds/node_runner.h"

#include <algorithm>
#include <exception>

#include "common/dds/stop_signal.h"

namespace dcada::dds {
namespace {

constexpr dds_attach_t kStopArg = 0;  // entry i is attached as i + 1

}  // namespace

dds_time_t DdsDeadline(NodeRunner::Clock::time_point deadline) {
  if (deadline == NodeRunner::Clock::time_point::max()) return DDS_NEVER;
  const auto left =
      std::chrono::duration_cast<std::chrono::nanoseconds>(deadline - NodeRunner::Clock::now())
          .count();
  const dds_time_t now = dds_time();
  if (left <= 0) return now;
  return left >= DDS_NEVER - now ? DDS_NEVER : now + left;
}

NodeRunner::NodeRunner(dds_entity_t participant)
    : waitset_(Check(dds_create_waitset(participant), "creating the node's waitset")),
      stop_(Check(dds_create_guardcondition(participant), "creating the stop condition")) {
  Check(dds_waitset_attach(waitset_.get(), stop_.get(), kStopArg), "attaching the stop condition");
  triggered_.resize(1);
  StopSignal::Attach(stop_.get());
}

NodeRunner::~NodeRunner() { StopSignal::Detach(stop_.get()); }

void NodeRunner::Add(SampleReader* reader) {
  entries_.push_back({reader, reader->condition(), 0, false});
  Attach(entries_.size() - 1);
}

void NodeRunner::WatchPublicationMatched(dds_entity_t writer) {
  Watch(writer, DDS_PUBLICATION_MATCHED_STATUS);
}

void NodeRunner::WatchSubscriptionMatched(dds_entity_t reader) {
  Watch(reader, DDS_SUBSCRIPTION_MATCHED_STATUS);
}

void NodeRunner::WatchLiveliness(dds_entity_t reader) {
  Watch(reader, DDS_LIVELINESS_CHANGED_STATUS);
}

void NodeRunner::Watch(dds_entity_t entity, std::uint32_t mask) {
  // one status condition per entity: a second status of it joins the first one's mask
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    Entry& e = entries_[i];
    if (e.reader != nullptr || e.entity != entity) continue;
    e.mask |= mask;
    Check(dds_set_status_mask(entity, e.mask), "setting a status mask");
    if (!e.attached) Attach(i);
    return;
  }
  Check(dds_set_status_mask(entity, mask), "setting a status mask");
  entries_.push_back({nullptr, entity, mask, false});
  Attach(entries_.size() - 1);
}

void NodeRunner::Attach(std::size_t index) {
  Entry& e = entries_[index];
  Check(dds_waitset_attach(waitset_.get(), e.entity, static_cast<dds_attach_t>(index + 1)),
        "attaching to the node's waitset");
  e.attached = true;
  triggered_.resize(entries_.size() + 1);
}

void NodeRunner::UnwatchMatches() {
  for (Entry& e : entries_) {
    if (e.reader != nullptr || !e.attached) continue;
    Check(dds_waitset_detach(waitset_.get(), e.entity), "detaching from the node's waitset");
    e.attached = false;
  }
}

NodeRunner::Wake NodeRunner::Wait(Clock::time_point deadline) {
  taken_ = 0;
  matches_changed_ = false;
  const dds_return_t n = Check(dds_waitset_wait_until(waitset_.get(), triggered_.data(),
                                                      triggered_.size(), DdsDeadline(deadline)),
                               "waiting on the node's waitset");
  if (n == 0) return Wake::kTimeout;
  // in the order of Add, whatever order Cyclone reports them in
  ready_.clear();
  const auto count = std::min(static_cast<std::size_t>(n), triggered_.size());
  for (std::size_t i = 0; i < count; ++i) {
    if (triggered_[i] == kStopArg) return Wake::kStopped;
    ready_.push_back(static_cast<std::size_t>(triggered_[i] - 1));
  }
  std::sort(ready_.begin(), ready_.end());
  for (const std::size_t index : ready_) {
    const Entry& e = entries_[index];
    if (e.reader != nullptr) {
      try {
        taken_ += e.reader->TakeAll();
      } catch (const std::exception& ex) {
        failure_ = ex.what();
        return Wake::kFailed;
      }
    } else {
      std::uint32_t status = 0;
      dds_take_status(e.entity, &status, e.mask);  // resets the trigger
      matches_changed_ = true;
    }
  }
  return Wake::kEvent;
}

void NodeRunner::Stop() { dds_set_guardcondition(stop_.get(), true); }

bool NodeRunner::stopped() const {
  bool triggered = false;
  dds_read_guardcondition(stop_.get(), &triggered);
  return triggered;
}

}  // namespace dcada::dds
