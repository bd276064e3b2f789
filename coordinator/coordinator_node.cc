// the coordinator's DDS edge: RolloutReport and ProcessStatus in; RolloutStart, the four team
// topics and RunControl out. It has no reader of observations or actions: they cannot reach it.
#include "coordinator/coordinator_node.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cstring>
#include <map>
#include <utility>

#include "common/config/checkpoint.h"
#include "common/core/atomic_file.h"
#include "common/dds/node_base.h"
#include "common/dds/wire.h"
#include "common/policy/policy_source.h"
#include "common/protocol/topics.h"
#include "common/results/journal.h"
#include "common/results/results.h"
#include "coordinator/coordinator.h"

namespace dcada::dds {
namespace {

using Clock = NodeRunner::Clock;      // of the runner's deadlines
using PeerKey = std::pair<int, int>;  // (role, robot)

// what the policy source of summary.json says; the coordinator never runs the policy
std::string PolicyDescription(const config::Experiment& exp) {
  return policy::DescribePolicy(policy::FindCheckpoint(exp.checkpoint), exp.seed);
}

// the checkpoint's content hash for the run's config hash (read, not kept), as the robots'
// ResolvePolicy finds it; empty for the policy initialised from the seed
std::string PolicySha256(const config::Experiment& exp) {
  const auto file = policy::FindCheckpoint(exp.checkpoint);
  return file ? config::LoadCheckpoint(*file, exp.env.kind, exp.env.world).content_sha256
              : std::string();
}

class CoordinatorNode : internal::NodeBase {
 public:
  explicit CoordinatorNode(const NodeOptions& options)
      : NodeBase(options, Role::kCoordinator),
        coordinator_(coord::CoordinatorConfig::From(options.experiment)) {
    const dds_entity_t p = participant_.get();
    // a rollout start is sent reliably whatever the world topics' QoS: one lost start would
    // stall the run (one sample per rollout; the rollout-control QoS is reliable by validation)
    start_writer_ =
        MakeWriter(MakeTopic(p, &dcada_dds_RolloutStart_desc, protocol::kRolloutStartTopic),
                   &dcada_dds_RolloutStart_desc, TopicQos(protocol::kRolloutStartTopic), 1);
    announce_writer_ = TeamWriter(&dcada_dds_RolloutAnnounce_desc, protocol::kAnnounceTopic);
    return_writer_ = TeamWriter(&dcada_dds_RolloutReturn_desc, protocol::kReturnTopic);
    decision_writer_ = TeamWriter(&dcada_dds_DecisionResult_desc, protocol::kDecisionTopic);
    event_writer_ = TeamWriter(&dcada_dds_TeamEvent_desc, protocol::kEventTopic);
    control_writer_ = MakeWriter(control_topic_, &dcada_dds_RunControl_desc, control_qos_.get(),
                                 protocol::kNumRobots + 1);
    report_reader_ = MakeReader(MakeTopic(p, &dcada_dds_RolloutReport_desc, protocol::kReportTopic),
                                &dcada_dds_RolloutReport_desc, TopicQos(protocol::kReportTopic), 1,
                                [this](const void* s) { OnReport(s); });
    // each process's status on its own topic, written by that process only
    std::vector<PeerKey> peers{{0, -1}};
    for (int r = 0; r < protocol::kNumRobots; ++r) peers.emplace_back(1, r);
    for (const PeerKey& key : peers) {
      const std::string topic =
          protocol::StatusTopic(internal::ProcessName(static_cast<Role>(key.first), key.second));
      status_readers_.push_back(MakeReader(MakeTopic(p, &dcada_dds_ProcessStatus_desc, topic),
                                           &dcada_dds_ProcessStatus_desc, control_qos_.get(), 1,
                                           [this, key](const void* s) { OnStatus(key, s); }));
      status_readers_.back()->set_deliver_before_lock(true);  // who is ready
      status_keys_.push_back(key);
    }
  }

  NodeCounters Run() {
    WaitForPeers([this] { return Missing(internal::kStateReady).empty(); },
                 [this] {
                   return "not ready: " + Missing(internal::kStateReady) +
                          (early_failure_.empty() ? "" : "; " + early_failure_);
                 });
    // a failure reported before the senders were checked counts only now that they are
    if (!early_failure_.empty()) {
      Fail(early_failure_);
      TellOthers(internal::kControlAbort);
      Abort();
    }
    // from here on a process that stops showing signs of life is named, and fails the run
    for (std::size_t i = 0; i < status_readers_.size(); ++i) {
      const PeerKey& key = status_keys_[i];
      WatchLiveliness(status_readers_[i].get(),
                      internal::NodeName(static_cast<Role>(key.first), key.second));
    }
    heartbeat_ = [this] { TellOthers(internal::kControlHeartbeat); };
    watch_liveliness_ = true;
    const Clock::time_point start = Clock::now();
    spdlog::info("coordinator: every process is ready; starting the run");
    last_report_ = Clock::now();
    try {
      StartOrResume();
      Flush();
    } catch (const std::exception& e) {
      Fail(e.what());
    }
    const auto stall = internal::Seconds(transport_.stall_timeout_s);
    Clock::time_point next_progress = Clock::now() + std::chrono::seconds(5);
    while (error_.empty() && !coordinator_.finished()) {
      const Clock::time_point now = Clock::now();
      if (now - last_report_ > stall) {
        Fail("no rollout finished for " +
             std::to_string(static_cast<int>(transport_.stall_timeout_s)) + " s after " +
             std::to_string(coordinator_.log().steps_used) + " steps");
        break;
      }
      if (now >= next_progress) {
        next_progress = now + std::chrono::seconds(5);
        const double secs = std::chrono::duration<double>(now - start).count();
        const double rate = static_cast<double>(coordinator_.log().steps_used) / secs;
        const double left =
            static_cast<double>(options_.experiment.budget - coordinator_.log().steps_used);
        spdlog::info("coordinator: {}/{} steps, {} nominal episodes, {:.0f} steps/s, ETA {:.0f} s",
                     coordinator_.log().steps_used, options_.experiment.budget,
                     coordinator_.log().nominal_episodes, rate, rate > 0 ? left / rate : 0.0);
      }
      progress_ = {coordinator_.log().steps_used, options_.experiment.budget,
                   coordinator_.log().nominal_episodes, coordinator_.log().rollouts.size()};
      Woke(runner_.Wait(std::min(
          {next_progress, last_report_ + stall + Clock::duration(1), LivelinessDeadline()})));
    }
    watch_liveliness_ = false;  // the processes end now
    if (!error_.empty()) {
      TellOthers(internal::kControlAbort);
      Abort();
    }
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    TellOthers(internal::kControlEnd);

    // every process's final counters, for summary.json
    const Clock::time_point finals = Clock::now() + std::chrono::seconds(10);
    bool all = Missing(internal::kStateFinal).empty();
    while (error_.empty() && !all && Clock::now() < finals) {
      Woke(runner_.Wait(finals));
      all = Missing(internal::kStateFinal).empty();
    }
    if (!error_.empty()) Abort();
    if (!all) {
      spdlog::warn("coordinator: no final counters from {}", Missing(internal::kStateFinal));
    }
    journal_->Finish(coordinator_.log());
    WriteResults(seconds);
    WriteTeamFile();
    counters_.written = start_writer_->written() + control_writer_->written();
    for (const Writer* w : TeamWriters()) counters_.written += w->written();
    counters_.dropped = coordinator_.stats().dropped();
    Finish();
    return counters_;
  }

 private:
  std::unique_ptr<Writer> TeamWriter(const dds_topic_descriptor_t* desc, const char* name) {
    const dds_entity_t p = participant_.get();
    return MakeWriter(MakeTopic(p, desc, name), desc, TopicQos(name), protocol::kNumRobots);
  }
  std::array<const Writer*, 4> TeamWriters() const {
    return {announce_writer_.get(), return_writer_.get(), decision_writer_.get(),
            event_writer_.get()};
  }

  // the run from its start, or from the checkpoint the launcher chose (docs/FAULTS.md)
  void StartOrResume() {
    const std::uint32_t k = options_.resume_checkpoint;
    if (k == 0) {
      journal_ = std::make_unique<results::RunJournalWriter>(options_.run_dir,
                                                             options_.experiment.env.kind, nullptr);
      coordinator_.Start(&out_);
      return;
    }
    const results::ResumePoint point =
        results::FindResumePoint(options_.run_dir, protocol::kNumRobots);
    if (point.at.record.index != k) {
      throw std::runtime_error("coordinator: asked to resume from checkpoint " + std::to_string(k) +
                               ", but the journal's newest complete one is " +
                               std::to_string(point.at.record.index));
    }
    out_ = coordinator_.ResumeAt(k, point.reports);
    journal_ = std::make_unique<results::RunJournalWriter>(options_.run_dir,
                                                           options_.experiment.env.kind, &point);
    spdlog::info("coordinator: resuming from checkpoint {} ({} rollouts, {} steps)", k,
                 point.at.record.rollouts, point.at.record.steps_used);
  }

  void TellOthers(std::uint8_t kind) {
    dcada_dds_RunControl c{};
    c.kind = kind;
    c.rollouts = static_cast<std::uint32_t>(coordinator_.log().rollouts.size());
    try {
      control_writer_->Write(&c);
    } catch (const std::exception& e) {
      spdlog::warn("coordinator: could not send the run control: {}", e.what());
    }
  }

  // the processes (of five) whose latest state is not at least `state`, e.g. "robot 3"
  std::string Missing(std::uint8_t state) const {
    std::string s;
    std::vector<PeerKey> expected{{0, -1}};
    for (int r = 0; r < protocol::kNumRobots; ++r) expected.emplace_back(1, r);
    for (const PeerKey& key : expected) {
      const auto it = peers_.find(key);
      if (it != peers_.end() && it->second.state >= state) continue;
      if (!s.empty()) s.append(", ");
      s.append(internal::NodeName(static_cast<Role>(key.first), key.second));
    }
    return s;
  }

  void OnReport(const void* sample) {
    ++counters_.received;
    protocol::RolloutReport m;
    if (!FromWire(*static_cast<const dcada_dds_RolloutReport*>(sample), &m)) {
      ++counters_.malformed;
      return;
    }
    last_report_ = Clock::now();
    coordinator_.Handle(m, &out_);
    journal_->Update(coordinator_.log());
    Flush();
  }

  void OnStatus(const PeerKey& key, const void* sample) {
    const auto& s = *static_cast<const dcada_dds_ProcessStatus*>(sample);
    // a process's topic carries that process's status only
    if (s.role != key.first || s.robot != key.second) {
      ++counters_.malformed;
      return;
    }
    dcada_dds_ProcessStatus& kept = peers_[{s.role, s.robot}];
    kept = s;
    kept.qos_events = {};  // the sample's buffer is the reader's: copied below, not kept
    if (s.state == internal::kStateFinal) {
      std::map<std::string, config::QosEvents>& events = peer_qos_events_[{s.role, s.robot}];
      events.clear();
      for (std::uint32_t i = 0; i < s.qos_events._length; ++i) {
        const dcada_dds_TopicQosEvents& w = s.qos_events._buffer[i];
        config::QosEvents& e = events[std::string(w.topic, strnlen(w.topic, sizeof w.topic))];
        e.offered_deadline_missed = w.offered_deadline_missed;
        e.requested_deadline_missed = w.requested_deadline_missed;
        e.liveliness_lost = w.liveliness_lost;
        e.liveliness_not_alive = w.liveliness_not_alive;
        e.offered_incompatible_qos = w.offered_incompatible_qos;
        e.requested_incompatible_qos = w.requested_incompatible_qos;
        e.last_policy_id = w.last_policy_id;
      }
    }
    // a mismatch is refused before the run starts (it waits for every process's ready status)
    const std::string mismatch = IdentityMismatch(s);
    if (!mismatch.empty()) {
      FailOrDefer(mismatch);
      return;
    }
    if (s.state == internal::kStateFailed) {
      FailOrDefer(internal::NodeName(static_cast<Role>(s.role), s.robot) + " failed (see its log)");
    }
  }

  // a failure fails the run once the senders are checked; before, the first one waits for it
  void FailOrDefer(const std::string& failure) {
    if (locked_) {
      Fail(failure);
    } else if (early_failure_.empty()) {
      early_failure_ = failure;
    }
  }

  // what is wrong when the process of `s` runs another experiment or policy than this one
  std::string IdentityMismatch(const dcada_dds_ProcessStatus& s) const {
    const std::string theirs_exp = internal::BytesToHex(s.experiment_sha256);
    const std::string theirs_policy = internal::BytesToHex(s.policy_sha256);
    const bool exp_differs = theirs_exp != options_.experiment_sha256;
    const bool policy_differs = theirs_policy != options_.policy_sha256;
    if (!exp_differs && !policy_differs) return "";
    const std::string host(s.host, strnlen(s.host, sizeof s.host));
    const auto shortened = [](const std::string& h) {
      return h.empty() ? std::string("none") : h.substr(0, 12);
    };
    std::string what = exp_differs ? "experiment" : "policy checkpoint";
    const std::string& mine = exp_differs ? options_.experiment_sha256 : options_.policy_sha256;
    const std::string& theirs = exp_differs ? theirs_exp : theirs_policy;
    return internal::NodeName(static_cast<Role>(s.role), s.robot) + " on host '" + host +
           "' runs a different " + what + " (sha256 " + shortened(theirs) + "...) than the " +
           "coordinator on host '" + options_.host + "' (sha256 " + shortened(mine) +
           "...): every host needs the same experiment and checkpoint files; refusing to run";
  }

  void Flush() {
    for (const protocol::Message& msg : out_) {
      std::visit([this](const auto& m) { Send(m); }, msg);
    }
    out_.clear();
  }
  void Send(const protocol::RolloutStart& m) { SendAs<dcada_dds_RolloutStart>(m, *start_writer_); }
  void Send(const protocol::RolloutAnnounce& m) {
    SendAs<dcada_dds_RolloutAnnounce>(m, *announce_writer_);
  }
  void Send(const protocol::RolloutReturn& m) {
    SendAs<dcada_dds_RolloutReturn>(m, *return_writer_);
  }
  void Send(const protocol::DecisionResult& m) {
    SendAs<dcada_dds_DecisionResult>(m, *decision_writer_);
  }
  void Send(const protocol::TeamEvent& m) { SendAs<dcada_dds_TeamEvent>(m, *event_writer_); }
  template <class T>
  void Send(const T&) {
    ++counters_.dropped;  // the coordinator sends nothing else
  }
  template <class Wire, class Msg>
  void SendAs(const Msg& m, Writer& w) {
    Wire s{};
    ToWire(m, &s);
    w.Write(&s);
  }

  void WriteResults(double seconds) {
    const config::Experiment& exp = options_.experiment;
    results::PeerCounters counts;
    for (const auto& [key, st] : peers_) {
      if (key.first == 0) {
        counts.dropped_simulator = st.dropped;
        counts.fallback_actions = st.fallback_actions;
      } else {
        counts.dropped_robots += st.dropped;
        counts.gradient_updates[static_cast<std::size_t>(key.second)] = st.gradient_updates;
      }
    }
    // the QoS events of every process per topic, the coordinator's own included
    CollectQosEvents();
    for (const auto& [topic, e] : counters_.qos_events) counts.qos_events[topic].Add(e);
    for (const auto& [key, events] : peer_qos_events_) {
      for (const auto& [topic, e] : events) counts.qos_events[topic].Add(e);
    }
    results::RunInfo info;
    info.command_line = options_.command_line;
    info.policy_source = PolicyDescription(exp);
    info.policy_sha256 = PolicySha256(exp);
    const results::RunSummary s = results::FinishSummary(exp, coordinator_, counts, seconds, info);
    const std::filesystem::path& dir = options_.run_dir;
    results::StartRunFiles(dir, exp, info);
    results::WriteRunFiles(dir, exp, coordinator_.log(), s);
    spdlog::info("coordinator: {} nominal episodes in {:.1f} s ({:.0f} steps/s); results in {}",
                 s.episodes, seconds, s.steps_per_second, dir.string());
  }

  // the coordinator's host gathers what each process reported of itself over DDS (its host,
  // pid, hashes and final counters): RUN/team.json, also for processes on other hosts
  void WriteTeamFile() const {
    nlohmann::ordered_json team = nlohmann::ordered_json::array();
    team.push_back({{"name", protocol::kCoordinatorProcess},
                    {"host", options_.host},
                    {"pid", ::getpid()},
                    {"experiment_sha256", options_.experiment_sha256},
                    {"policy_sha256", options_.policy_sha256}});
    for (const auto& [key, st] : peers_) {
      team.push_back({{"name", internal::ProcessName(static_cast<Role>(key.first), key.second)},
                      {"host", std::string(st.host, strnlen(st.host, sizeof st.host))},
                      {"pid", st.pid},
                      {"experiment_sha256", internal::BytesToHex(st.experiment_sha256)},
                      {"policy_sha256", internal::BytesToHex(st.policy_sha256)},
                      {"state", st.state == internal::kStateFinal ? "final" : "not final"},
                      {"counters",
                       {{"received", st.received},
                        {"observations", st.observations},
                        {"actions", st.actions},
                        {"dropped", st.dropped},
                        {"steps", st.steps},
                        {"gradient_updates", st.gradient_updates},
                        {"accepted_updates", st.accepted_updates},
                        {"perturbations", st.perturbations},
                        {"fallback_actions", st.fallback_actions},
                        {"late_actions", st.late_actions},
                        {"step_rtt_p50_us", st.rtt_p50_us},
                        {"step_rtt_p99_us", st.rtt_p99_us}}}});
    }
    core::WriteFileAtomic(options_.run_dir / "team.json",
                          nlohmann::ordered_json{{"processes", team}}.dump(2) + "\n");
  }

  coord::Coordinator coordinator_;
  std::unique_ptr<Writer> start_writer_, announce_writer_, return_writer_, decision_writer_,
      event_writer_, control_writer_;
  std::unique_ptr<SampleReader> report_reader_;
  std::vector<std::unique_ptr<SampleReader>> status_readers_;
  std::vector<PeerKey> status_keys_;  // whose status each reader reads
  std::map<PeerKey, dcada_dds_ProcessStatus> peers_;
  std::map<PeerKey, std::map<std::string, config::QosEvents>> peer_qos_events_;
  protocol::Outbox out_;
  std::unique_ptr<results::RunJournalWriter> journal_;
  Clock::time_point last_report_ = Clock::now();
  std::string early_failure_;  // a failed status before the peers were checked
};

}  // namespace

NodeCounters RunCoordinatorNode(const NodeOptions& options) {
  CoordinatorNode node(options);
  return node.Run();
}

}  // namespace dcada::dds
