#include "common/dds/node_base.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <stdexcept>

#include "common/protocol/topics.h"

namespace dcada::dds {

namespace internal {

std::string NodeName(Role role, int robot) {
  switch (role) {
    case Role::kSimulator:
      return "simulator";
    case Role::kRobot:
      return "robot " + std::to_string(robot);
    case Role::kCoordinator:
      break;
  }
  return "coordinator";
}

NodeBase::NodeBase(const NodeOptions& options, Role role)
    : options_(options),
      transport_(options.experiment.transport),
      role_(role),
      name_(NodeName(role, options.robot)),
      participant_(options.domain, config::TransportProfileXml(transport_.profile)),
      world_qos_(MakeQos(transport_.world)),
      team_qos_(MakeQos(transport_.team)),
      logger_qos_(MakeQos(transport_.logger)),
      control_qos_(ControlQos()) {
  status_topic_ =
      MakeTopic(participant_.get(), &dcada_dds_ProcessStatus_desc, protocol::kStatusTopic);
  control_topic_ =
      MakeTopic(participant_.get(), &dcada_dds_RunControl_desc, protocol::kControlTopic);
  status_writer_ = MakeWriter(status_topic_, &dcada_dds_ProcessStatus_desc, control_qos_.get());
}

std::unique_ptr<Writer> NodeBase::MakeWriter(dds_entity_t topic, const dds_topic_descriptor_t* desc,
                                             const dds_qos_t* qos) {
  auto w = std::make_unique<Writer>(participant_.get(), topic, desc, qos);
  writers_.push_back(w.get());
  return w;
}

void NodeBase::CollectWriterStats() {
  counters_.topics.clear();
  for (const Writer* w : writers_) {
    const WriterStats s = w->Stats();
    TopicCounters& t = counters_.topics[s.topic];
    t.samples += s.samples;
    t.serialized_bytes += s.serialized_bytes;
    t.rexmit_bytes += s.rexmit_bytes;
    t.throttle_count += s.throttle_count;
  }
}

NodeBase::~NodeBase() {
  // the participant goes first: its listeners stop before the node's members do
  participant_.Reset();
}

void NodeBase::Guard(const std::function<void()>& f) {
  std::lock_guard<std::mutex> lock(mu_);
  last_message_ = Clock::now();
  if (!error_.empty()) return;
  GuardLocked(f);
}

void NodeBase::GuardLocked(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    FailLocked(e.what());
  }
}

void NodeBase::FailLocked(const std::string& message) {
  if (error_.empty()) error_ = message;
  cv_.notify_all();
}

void NodeBase::PublishStatus(std::uint8_t state) {
  dcada_dds_ProcessStatus s{};
  s.role = static_cast<std::uint8_t>(role_);
  s.robot = role_ == Role::kRobot ? options_.robot : -1;
  s.state = state;
  s.pid = static_cast<std::uint32_t>(getpid());
  const NodeCounters& c = counters_;
  s.received = c.received;
  s.observations = c.observations;
  s.foreign_observations = c.foreign_observations;
  s.actions = c.actions;
  s.dropped = c.dropped + c.malformed;
  s.gradient_updates = c.gradient_updates;
  s.accepted_updates = c.accepted_updates;
  s.perturbations = c.perturbations;
  s.steps = c.steps;
  s.fallback_actions = c.fallback_actions;
  s.late_actions = c.late_actions;
  s.rtt_p50_us = c.rtt_p50_us;
  s.rtt_p99_us = c.rtt_p99_us;
  s.rtt_max_us = c.rtt_max_us;
  status_writer_->Write(&s);
}

void NodeBase::ListenForControl() {
  control_reader_ = std::make_unique<Reader>(
      participant_.get(), control_topic_, control_qos_.get(), [this](const void* sample) {
        const auto& m = *static_cast<const dcada_dds_RunControl*>(sample);
        std::lock_guard<std::mutex> lock(mu_);
        if (m.kind == kControlEnd) {
          ended_ = true;
          cv_.notify_all();
        } else if (m.kind == kControlAbort) {
          FailLocked("the coordinator aborted the run");
        }
      });
}

void NodeBase::WaitForPeers(const std::function<bool()>& ready,
                            const std::function<std::string()>& describe) {
  const auto timeout = std::chrono::duration<double>(transport_.discovery_timeout_s);
  const bool ok = WaitUntil(
      [&] {
        std::lock_guard<std::mutex> lock(mu_);
        return !error_.empty() || ready();
      },
      timeout);
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (!error_.empty()) Abort();
  }
  if (!ok) {
    std::string msg = name_;
    msg.append(": not every peer appeared within ")
        .append(std::to_string(static_cast<int>(transport_.discovery_timeout_s)))
        .append(" s (")
        .append(describe())
        .append(")");
    {
      std::lock_guard<std::mutex> lock(mu_);
      FailLocked(msg);
    }
    Abort();
  }
  std::lock_guard<std::mutex> lock(mu_);
  PublishStatus(kStateReady);
  last_message_ = Clock::now();
  spdlog::info("{}: every peer matched; ready", name_);
}

void NodeBase::Finish() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    PublishStatus(kStateFinal);
  }
  status_writer_->WaitForAcks(std::chrono::milliseconds(2000));
  std::lock_guard<std::mutex> lock(mu_);
  CollectWriterStats();
}

void NodeBase::Abort() {
  // callers hold the node's lock or have stopped the listeners' updates to error_
  const std::string error = error_;
  try {
    PublishStatus(kStateFailed);
    status_writer_->WaitForAcks(std::chrono::milliseconds(500));
  } catch (const std::exception&) {
    // the failure being reported matters more than the report
  }
  throw std::runtime_error(error);
}

}  // namespace internal
}  // namespace dcada::dds
