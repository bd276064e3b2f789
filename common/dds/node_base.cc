#include "common/dds/node_base.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <stdexcept>

#include "common/dds/stop_signal.h"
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

Clock::duration Seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

NodeBase::NodeBase(const NodeOptions& options, Role role)
    : options_(options),
      transport_(options.experiment.transport),
      role_(role),
      name_(NodeName(role, options.robot)),
      participant_(options.domain, config::TransportProfileXml(transport_.profile)),
      runner_(participant_.get()),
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

std::unique_ptr<SampleReader> NodeBase::MakeReader(dds_entity_t topic,
                                                   const dds_topic_descriptor_t* desc,
                                                   const dds_qos_t* qos,
                                                   SampleReader::Callback cb) {
  auto r = std::make_unique<SampleReader>(participant_.get(), topic, desc, qos, std::move(cb));
  runner_.Add(r.get());
  readers_.push_back(r.get());
  return r;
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
  // the participant goes first, with every reader, writer and condition of it
  participant_.Reset();
}

void NodeBase::Woke(NodeRunner::Wake wake) {
  ++counters_.wakeups;
  if (wake == NodeRunner::Wake::kStopped) {
    Fail(name_ + ": stopped by " + StopSignalName(StopSignal::Received()));
  } else if (wake == NodeRunner::Wake::kFailed) {
    Fail(runner_.failure());
  }
  if (runner_.taken() > 0) {
    last_message_ = Clock::now();
  } else {
    ++counters_.idle_wakeups;
  }
}

void NodeBase::Fail(const std::string& message) {
  if (error_.empty()) error_ = message;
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
  control_reader_ = MakeReader(control_topic_, &dcada_dds_RunControl_desc, control_qos_.get(),
                               [this](const void* sample) {
                                 const auto& m = *static_cast<const dcada_dds_RunControl*>(sample);
                                 if (m.kind == kControlEnd) {
                                   ended_ = true;
                                 } else if (m.kind == kControlAbort) {
                                   Fail("the coordinator aborted the run");
                                 }
                               });
}

void NodeBase::WaitForPeers(const std::function<bool()>& ready,
                            const std::function<std::string()>& describe) {
  // every reader and writer wakes the thread when its matching changes
  for (const Writer* w : writers_) runner_.WatchPublicationMatched(w->get());
  for (const SampleReader* r : readers_) runner_.WatchSubscriptionMatched(r->get());
  const Clock::time_point deadline = Clock::now() + Seconds(transport_.discovery_timeout_s);
  bool ok = ready();
  while (error_.empty() && !ok && Clock::now() < deadline) {
    Woke(runner_.Wait(deadline));
    ok = ready();
  }
  runner_.UnwatchMatches();
  if (!error_.empty()) Abort();
  if (!ok) {
    Fail(name_ + ": not every peer appeared within " +
         std::to_string(static_cast<int>(transport_.discovery_timeout_s)) + " s (" + describe() +
         ")");
    Abort();
  }
  PublishStatus(kStateReady);
  last_message_ = Clock::now();
  spdlog::info("{}: every peer matched; ready", name_);
}

void NodeBase::Finish() {
  PublishStatus(kStateFinal);
  status_writer_->WaitForAcks(std::chrono::milliseconds(2000));
  CollectWriterStats();
}

void NodeBase::Abort() {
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
