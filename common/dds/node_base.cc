#include "common/dds/node_base.h"

#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <stdexcept>

#include "common/dds/domain_config.h"
#include "common/dds/node_files.h"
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

std::string ProcessName(Role role, int robot) {
  switch (role) {
    case Role::kSimulator:
      return protocol::kSimProcess;
    case Role::kRobot:
      return protocol::RobotProcess(robot);
    case Role::kCoordinator:
      break;
  }
  return protocol::kCoordinatorProcess;
}

namespace {

std::string TopicName(dds_entity_t topic) {
  char name[256] = {0};
  if (dds_get_name(topic, name, sizeof name) < 0) return "?";
  return name;
}

}  // namespace

void HexToBytes(std::string_view hex, std::uint8_t (&out)[32]) {
  std::fill(std::begin(out), std::end(out), std::uint8_t{0});
  const auto nibble = [](char ch) -> int {
    if (ch >= '0' && ch <= '9') return ch - '0';
    if (ch >= 'a' && ch <= 'f') return ch - 'a' + 10;
    return -1;
  };
  for (std::size_t i = 0; i + 1 < hex.size() && i / 2 < sizeof out; i += 2) {
    const int hi = nibble(hex[i]);
    const int lo = nibble(hex[i + 1]);
    if (hi < 0 || lo < 0) return;
    out[i / 2] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
}

std::string BytesToHex(const std::uint8_t (&bytes)[32]) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string hex;
  bool any = false;
  for (const std::uint8_t b : bytes) {
    hex.push_back(kDigits[b >> 4]);
    hex.push_back(kDigits[b & 15]);
    any = any || b != 0;
  }
  return any ? hex : "";
}

std::string DomainText(const config::TransportParams& transport, const std::string& node,
                       std::uint32_t domain, bool secured) {
  const DomainConfig c =
      MakeDomainConfig(transport, std::getenv("CYCLONEDDS_URI"), &SystemMtu, secured);
  spdlog::info("{}: DDS domain {} from {}", node, domain, DescribeDomainConfig(c));
  return c.text;
}

Clock::duration Seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

NodeBase::NodeBase(const NodeOptions& options, Role role)
    : options_(options),
      transport_(options.experiment.transport),
      role_(role),
      name_(NodeName(role, options.robot)),
      participant_(options.domain,
                   DomainText(transport_, name_, options.domain, !options.security_dir.empty()),
                   SecurityQos(options.security_dir, ProcessName(role, options.robot)).get()),
      runner_(participant_.get()),
      control_qos_(ControlQos(transport_.liveliness_lease_s)),
      started_unix_ms_(UnixMillisNow()) {
  // the process's own status topic: only the coordinator reads it (and tools that watch)
  status_topic_ = MakeTopic(participant_.get(), &dcada_dds_ProcessStatus_desc,
                            protocol::StatusTopic(ProcessName(role, options.robot)));
  control_topic_ =
      MakeTopic(participant_.get(), &dcada_dds_RunControl_desc, protocol::kControlTopic);
  status_writer_ = MakeWriter(status_topic_, &dcada_dds_ProcessStatus_desc, control_qos_.get(),
                              role == Role::kCoordinator ? 0 : 1);
}

std::unique_ptr<Writer> NodeBase::MakeWriter(dds_entity_t topic, const dds_topic_descriptor_t* desc,
                                             const dds_qos_t* qos, int readers, bool exact) {
  auto w = std::make_unique<Writer>(participant_.get(), topic, desc, qos);
  writers_.push_back(w.get());
  endpoints_.push_back({w->get(), true, TopicName(topic), readers, exact, {}});
  return w;
}

std::unique_ptr<SampleReader> NodeBase::MakeReader(dds_entity_t topic,
                                                   const dds_topic_descriptor_t* desc,
                                                   const dds_qos_t* qos, int writers,
                                                   SampleReader::Callback cb) {
  auto r = std::make_unique<SampleReader>(participant_.get(), topic, desc, qos, std::move(cb));
  r->set_deliver_before_lock(false);  // nothing before the senders are checked
  runner_.Add(r.get());
  readers_.push_back(r.get());
  endpoints_.push_back({r->get(), false, TopicName(topic), writers, true, {}});
  return r;
}

const dds_qos_t* NodeBase::TopicQos(const std::string& topic) {
  auto it = topic_qos_.find(topic);
  if (it == topic_qos_.end()) {
    it = topic_qos_.emplace(topic, MakeQos(config::TopicQosProfile(transport_, topic))).first;
  }
  return it->second.get();
}

dds_liveliness_changed_status_t NodeBase::LivelinessStatus(dds_entity_t reader) {
  dds_liveliness_changed_status_t st{};
  if (dds_get_liveliness_changed_status(reader, &st) < 0) return st;
  // (the change since the last read: counted when writers became not alive, not when they
  // came back or went)
  if (st.not_alive_count_change <= 0) return st;
  for (Endpoint& e : endpoints_) {
    if (e.entity == reader) e.not_alive += static_cast<std::uint64_t>(st.not_alive_count_change);
  }
  return st;
}

void NodeBase::CollectQosEvents() {
  counters_.qos_events.clear();
  for (const Endpoint& e : endpoints_) {
    config::QosEvents q;
    if (e.writer) {
      dds_offered_deadline_missed_status_t d{};
      if (dds_get_offered_deadline_missed_status(e.entity, &d) == 0) {
        q.offered_deadline_missed = d.total_count;
      }
      dds_liveliness_lost_status_t l{};
      if (dds_get_liveliness_lost_status(e.entity, &l) == 0) q.liveliness_lost = l.total_count;
      dds_offered_incompatible_qos_status_t i{};
      if (dds_get_offered_incompatible_qos_status(e.entity, &i) == 0) {
        q.offered_incompatible_qos = i.total_count;
        if (i.total_count > 0) q.last_policy_id = static_cast<int>(i.last_policy_id);
      }
    } else {
      dds_requested_deadline_missed_status_t d{};
      if (dds_get_requested_deadline_missed_status(e.entity, &d) == 0) {
        q.requested_deadline_missed = d.total_count;
      }
      LivelinessStatus(e.entity);  // the transitions since the last read
      q.liveliness_not_alive = e.not_alive;
      dds_requested_incompatible_qos_status_t i{};
      if (dds_get_requested_incompatible_qos_status(e.entity, &i) == 0) {
        q.requested_incompatible_qos = i.total_count;
        if (i.total_count > 0) q.last_policy_id = static_cast<int>(i.last_policy_id);
      }
    }
    counters_.qos_events[e.topic].Add(q);
  }
}

void NodeBase::MaybeWriteLive(Clock::time_point now, bool force) {
  if ((!force && now < next_live_) || options_.run_dir.empty()) return;
  next_live_ = now + std::chrono::seconds(1);
  if (refresh_live_) refresh_live_();
  CollectWriterStats();
  LiveFile live;
  live.name = ProcessName(role_, options_.robot);
  live.role = name_;
  live.state = ended_ ? "ended" : watch_liveliness_ ? "running" : "starting";
  live.started_unix_ms = started_unix_ms_;
  live.unix_ms = UnixMillisNow();
  live.counters = &counters_;
  if (role_ == Role::kCoordinator) live.progress = &progress_;
  try {
    WriteLiveFile(options_.run_dir, live);
  } catch (const std::exception& e) {
    spdlog::warn("{}: cannot write live/{}.json: {}", name_, live.name, e.what());
  }
}

void NodeBase::WatchLiveliness(const SampleReader* reader, std::string who) {
  runner_.WatchLiveliness(reader->get());
  liveliness_.push_back({reader, std::move(who)});
}

void NodeBase::CheckLiveliness(Clock::time_point now) {
  for (Liveliness& l : liveliness_) {
    const dds_liveliness_changed_status_t st = LivelinessStatus(l.reader->get());
    const bool alive = st.alive_count > 0;
    if (alive) {
      if (l.lost) {
        spdlog::info("{}: {} is back after {:.1f} s", name_, l.who,
                     std::chrono::duration<double>(now - l.lost_at).count());
      }
      l.seen = true;
      l.lost = false;
      continue;
    }
    if (!l.seen || !watch_liveliness_) continue;
    if (!l.lost) {
      l.lost = true;
      l.lost_at = now;
      spdlog::warn(
          "{}: {} shows no sign of life for {:.1f} s (stopped, hung or cut off); the "
          "run fails if it is not back within {:.1f} s",
          name_, l.who, transport_.liveliness_lease_s, transport_.hang_timeout_s);
    }
    if (now >= l.lost_at + Seconds(transport_.hang_timeout_s)) {
      const std::string msg = fmt::format(
          "{} stopped: no sign of life for {:.1f} s (its DDS liveliness lease of {:g} s expired "
          "and it was not back within hang_timeout_s = {:g} s): stopped, hung or cut off",
          l.who,
          std::chrono::duration<double>(now - l.lost_at).count() + transport_.liveliness_lease_s,
          transport_.liveliness_lease_s, transport_.hang_timeout_s);
      spdlog::error("{}: {}", name_, msg);  // now: stopping the others may take a while
      Fail(msg);
    }
  }
}

Clock::time_point NodeBase::LivelinessDeadline() const {
  if (!watch_liveliness_) return Clock::time_point::max();
  Clock::time_point t = heartbeat_ ? next_heartbeat_ : Clock::time_point::max();
  for (const Liveliness& l : liveliness_) {
    if (l.lost)
      t = std::min(t, l.lost_at + Seconds(transport_.hang_timeout_s) + Clock::duration(1));
  }
  return t;
}

void NodeBase::CheckMatches() {
  for (const Endpoint& e : endpoints_) {
    if (e.writer && !e.exact) continue;  // extra readers of a topic that is not private
    const std::vector<dds_instance_handle_t> matched = MatchedHandles(e.entity, e.writer);
    std::vector<dds_instance_handle_t> foreign;
    if (locked_) {
      for (const dds_instance_handle_t h : matched) {
        if (!std::binary_search(e.allowed.begin(), e.allowed.end(), h)) foreign.push_back(h);
      }
    } else if (matched.size() > static_cast<std::size_t>(e.peers)) {
      foreign = matched;  // which of them is not the run's cannot be told yet: name them all
    }
    if (foreign.empty()) continue;
    Fail(ForeignEndpoint(e, matched.size(), foreign));
    return;
  }
}

std::string NodeBase::ForeignEndpoint(const Endpoint& e, std::size_t matched,
                                      const std::vector<dds_instance_handle_t>& foreign) const {
  const char* kind = e.writer ? "reader" : "writer";
  std::string msg = name_ + ": a " + kind + " on topic " + e.topic +
                    " that is not one of the run's (the run has " + std::to_string(e.peers) + ", " +
                    std::to_string(matched) + " matched";
  msg.append(locked_ ? "; the foreign one: " : "; one of these is foreign: ");
  for (std::size_t i = 0; i < foreign.size(); ++i) {
    if (i > 0) msg.append("; ");
    msg.append(DescribeMatched(e.entity, foreign[i], !e.writer));
  }
  msg.append("): a foreign participant in the run's domain; stopping the run");
  return msg;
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
  if (runner_.matches_changed()) CheckMatches();
  if (watch_liveliness_) {
    const Clock::time_point now = Clock::now();
    MaybeWriteLive(now);
    if (heartbeat_ && now >= next_heartbeat_) {
      next_heartbeat_ = now + Seconds(transport_.liveliness_lease_s / 3.0);
      heartbeat_();
    }
    // (a loss or return wakes the node; a lost one is watched until its deadline)
    const bool any_lost = std::any_of(liveliness_.begin(), liveliness_.end(),
                                      [](const Liveliness& l) { return l.lost; });
    if (runner_.matches_changed() || any_lost) CheckLiveliness(now);
  }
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
  options_.host.copy(s.host, sizeof s.host - 1);
  HexToBytes(options_.experiment_sha256, s.experiment_sha256);
  HexToBytes(options_.policy_sha256, s.policy_sha256);
  // the QoS events go with the final status only (the coordinator sums them in summary.json)
  std::vector<dcada_dds_TopicQosEvents> events;
  if (state == kStateFinal) {
    for (const auto& [topic, e] : c.qos_events) {
      if (events.size() >= 32) break;  // the IDL bound; a run has fewer topics per process
      dcada_dds_TopicQosEvents w{};
      topic.copy(w.topic, sizeof w.topic - 1);
      const auto u32 = [](std::uint64_t v) {
        return static_cast<std::uint32_t>(std::min<std::uint64_t>(v, UINT32_MAX));
      };
      w.offered_deadline_missed = u32(e.offered_deadline_missed);
      w.requested_deadline_missed = u32(e.requested_deadline_missed);
      w.liveliness_lost = u32(e.liveliness_lost);
      w.liveliness_not_alive = u32(e.liveliness_not_alive);
      w.offered_incompatible_qos = u32(e.offered_incompatible_qos);
      w.requested_incompatible_qos = u32(e.requested_incompatible_qos);
      w.last_policy_id = e.last_policy_id;
      events.push_back(w);
    }
  }
  s.qos_events._length = static_cast<std::uint32_t>(events.size());
  s.qos_events._maximum = s.qos_events._length;
  s.qos_events._buffer = events.empty() ? nullptr : events.data();
  s.qos_events._release = false;
  status_writer_->Write(&s);
}

void NodeBase::ListenForControl() {
  control_reader_ = MakeReader(control_topic_, &dcada_dds_RunControl_desc, control_qos_.get(), 1,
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
  // every reader and writer wakes the thread when its matching changes, for the whole run
  for (const Writer* w : writers_) runner_.WatchPublicationMatched(w->get());
  for (const SampleReader* r : readers_) runner_.WatchSubscriptionMatched(r->get());
  const auto matched = [](const Endpoint& e) { return MatchedHandles(e.entity, e.writer).size(); };
  const auto all_ready = [&] {
    for (const Endpoint& e : endpoints_) {
      if (matched(e) < static_cast<std::size_t>(e.peers)) return false;
    }
    return !ready || ready();
  };
  const Clock::time_point deadline = Clock::now() + Seconds(transport_.discovery_timeout_s);
  CheckMatches();
  bool ok = error_.empty() && all_ready();
  while (error_.empty() && !ok && Clock::now() < deadline) {
    Woke(runner_.Wait(deadline));
    ok = all_ready();
  }
  if (!error_.empty()) Abort();
  if (!ok) {
    std::string missing;
    for (const Endpoint& e : endpoints_) {
      const std::size_t m = matched(e);
      if (m >= static_cast<std::size_t>(e.peers)) continue;
      if (!missing.empty()) missing.append(", ");
      missing.append(e.topic)
          .append(": ")
          .append(std::to_string(m))
          .append(" of ")
          .append(std::to_string(e.peers))
          .append(e.writer ? " readers" : " writers");
    }
    if (describe) missing.append(missing.empty() ? "" : "; ").append(describe());
    Fail(name_ + ": not every peer appeared within " +
         std::to_string(static_cast<int>(transport_.discovery_timeout_s)) + " s (" + missing + ")");
    Abort();
  }
  // the senders (and the readers of observations) of the run are these, no more than it has
  for (Endpoint& e : endpoints_) {
    e.allowed = MatchedHandles(e.entity, e.writer);
    std::sort(e.allowed.begin(), e.allowed.end());
    if ((!e.writer || e.exact) && e.allowed.size() > static_cast<std::size_t>(e.peers)) {
      Fail(ForeignEndpoint(e, e.allowed.size(), e.allowed));
    }
  }
  if (!error_.empty()) Abort();
  for (SampleReader* r : readers_) {
    const auto it = std::find_if(endpoints_.begin(), endpoints_.end(),
                                 [&](const Endpoint& e) { return e.entity == r->get(); });
    r->LockWriters(it->allowed);
  }
  locked_ = true;
  CheckMatches();  // anything that matched since the snapshot
  if (!error_.empty()) Abort();
  PublishStatus(kStateReady);
  last_message_ = Clock::now();
  spdlog::info("{}: every peer matched; ready", name_);
}

void NodeBase::Finish() {
  CollectQosEvents();
  PublishStatus(kStateFinal);
  status_writer_->WaitForAcks(std::chrono::milliseconds(2000));
  ended_ = true;
  MaybeWriteLive(Clock::now(), /*force=*/true);  // the live file ends as the proc file does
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
