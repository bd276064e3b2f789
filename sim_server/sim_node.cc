// the simulator server's DDS edge: RolloutStart and Action in, one Observation topic per robot
// and RolloutReport out; the action timeout, its fallback and the step round-trip times
#include "sim_server/sim_node.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <vector>

#include "common/dds/node_base.h"
#include "common/dds/wire.h"
#include "common/protocol/topics.h"
#include "sim_server/sim_server.h"
#include "sim_server/step_deadline.h"

namespace dcada::dds {
namespace {

using Clock = NodeRunner::Clock;  // of the runner's deadlines
using internal::Seconds;
using Due = simserver::StepDeadline::Due;

simserver::StepDeadline::Timeouts TimeoutsOf(const config::TransportParams& t) {
  simserver::StepDeadline::Timeouts d;
  d.action = t.action_timeout_ms > 0.0 ? Seconds(t.action_timeout_ms / 1000.0)
                                       : simserver::StepDeadline::Duration::zero();
  d.robot = Seconds(t.robot_timeout_s);
  d.stall = Seconds(t.stall_timeout_s);
  d.resend =
      t.resend_ms > 0.0 ? Seconds(t.resend_ms / 1000.0) : simserver::StepDeadline::Duration::zero();
  return d;
}

double Quantile(std::vector<float> v, double q) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

class SimNode : internal::NodeBase {
 public:
  explicit SimNode(const NodeOptions& options)
      : NodeBase(options, Role::kSimulator),
        sim_(options.experiment.env, options.experiment.sensors, options.experiment.stress),
        deadline_(TimeoutsOf(transport_), Clock::now()) {
    const dds_entity_t p = participant_.get();
    for (int i = 0; i < protocol::kNumRobots; ++i) {
      const dds_entity_t topic =
          MakeTopic(p, &dcada_dds_Observation_desc, protocol::ObservationTopic(i));
      // robot i's observations: read by robot i only (an extra reader fails the run)
      obs_writers_[static_cast<std::size_t>(i)] =
          MakeWriter(topic, &dcada_dds_Observation_desc, TopicQos(protocol::ObservationTopic(i)), 1,
                     /*exact=*/true);
    }
    report_writer_ = MakeWriter(MakeTopic(p, &dcada_dds_RolloutReport_desc, protocol::kReportTopic),
                                &dcada_dds_RolloutReport_desc, TopicQos(protocol::kReportTopic), 1);
    ListenForControl();
    // the rollout-control QoS: reliable whatever the world topics' (coordinator_node.cc)
    start_reader_ =
        MakeReader(MakeTopic(p, &dcada_dds_RolloutStart_desc, protocol::kRolloutStartTopic),
                   &dcada_dds_RolloutStart_desc, TopicQos(protocol::kRolloutStartTopic), 1,
                   [this](const void* s) { OnStart(s); });
    // one action topic per robot, written by that robot only
    for (int i = 0; i < protocol::kNumRobots; ++i) {
      action_readers_[static_cast<std::size_t>(i)] = MakeReader(
          MakeTopic(p, &dcada_dds_Action_desc, protocol::ActionTopic(i)), &dcada_dds_Action_desc,
          TopicQos(protocol::ActionTopic(i)), 1, [this, i](const void* s) { OnAction(i, s); });
    }
    rtt_us_.reserve(1 << 16);
  }

  NodeCounters Run() {
    WaitForPeers({}, [this] {
      std::string d;
      for (int r = 0; r < protocol::kNumRobots; ++r) {
        const auto i = static_cast<std::size_t>(r);
        if (obs_writers_[i]->matched() >= 1 && action_readers_[i]->matched() >= 1) continue;
        d.append(d.empty() ? "robot " : ", robot ").append(std::to_string(r));
      }
      return d.empty() ? std::string("every robot seen") : d + " not seen";
    });
    WatchLiveliness(control_reader_.get(), "the coordinator");
    heartbeat_ = [this] { PublishStatus(internal::kStateReady); };
    refresh_live_ = [this] {
      counters_.steps = sim_.stats().steps;
      counters_.fallback_actions = sim_.stats().fallback_actions;
    };
    watch_liveliness_ = true;
    deadline_.MessageReceived(last_message_);
    while (error_.empty() && !ended_) {
      switch (deadline_.Check(sim_.active(), Clock::now())) {
        case Due::kNothing:
          Woke(runner_.Wait(std::min(deadline_.Next(sim_.active()), LivelinessDeadline())));
          if (ended_) watch_liveliness_ = false;  // the coordinator ends the run, then goes
          deadline_.MessageReceived(last_message_);
          break;
        case Due::kFallback:
          sim_.StepWithFallback(transport_.fallback == config::Fallback::kHold, &out_);
          Flush();
          break;
        case Due::kResend:
          sim_.ResendObservations(&out_);
          deadline_.Resent(Clock::now());
          Flush(/*resend=*/true);
          break;
        case Due::kRobotTimeout:
          Fail(MissingRobots() + " sent no action for " +
               std::to_string(static_cast<int>(transport_.robot_timeout_s)) + " s (batch " +
               std::to_string(current_batch_) + ", step " + std::to_string(sim_.step()) + ")");
          break;
        case Due::kStall:
          Fail("no rollout started for " +
               std::to_string(static_cast<int>(transport_.stall_timeout_s)) +
               " s: is the coordinator alive?");
          break;
      }
    }
    UpdateCounters();
    if (!error_.empty()) Abort();
    Finish();
    spdlog::info(
        "simulator: {} rollouts, {} steps, step round trip p50 {:.0f} us, p99 {:.0f} us, "
        "{} fallback actions, {} dropped",
        sim_.stats().rollouts_reported, sim_.stats().steps, counters_.rtt_p50_us,
        counters_.rtt_p99_us, counters_.fallback_actions, counters_.dropped);
    return counters_;
  }

 private:
  void OnStart(const void* sample) {
    ++counters_.received;
    protocol::RolloutStart m;
    if (!FromWire(*static_cast<const dcada_dds_RolloutStart*>(sample), &m)) {
      ++counters_.malformed;
      return;
    }
    sim_.Handle(m, &out_);
    Flush();
  }

  void OnAction(int robot, const void* sample) {
    ++counters_.received;
    protocol::Action m;
    // robot i's topic carries robot i's actions only
    if (!FromWire(*static_cast<const dcada_dds_Action*>(sample), &m) || m.robot != robot) {
      ++counters_.malformed;
      return;
    }
    ++counters_.actions;
    sim_.Handle(m, &out_);
    Flush();
    // a policy that output NaN or an infinity fails the run at once, naming the robot
    if (error_.empty() && sim_.first_non_finite()) Fail(sim_.first_non_finite()->Describe());
  }

  // writes what the machine sent; a new step's observations start its clock
  // (a resend repeats the current step's observations: no new step, no round trip)
  void Flush(bool resend = false) {
    bool stepped = resend;
    for (const protocol::Message& msg : out_) {
      if (const auto* obs = std::get_if<protocol::Observation>(&msg)) {
        if (!stepped) {
          const Clock::time_point now = Clock::now();
          if (obs->step > 0 && obs->batch_id == current_batch_) {
            rtt_us_.push_back(static_cast<float>(
                std::chrono::duration<double, std::micro>(now - deadline_.step_sent()).count()));
          }
          deadline_.StepSent(now);
          current_batch_ = obs->batch_id;
          stepped = true;
        }
        dcada_dds_Observation w{};
        ToWire(*obs, &w);
        obs_writers_[static_cast<std::size_t>(obs->robot)]->Write(&w);
      } else if (const auto* rep = std::get_if<protocol::RolloutReport>(&msg)) {
        rtt_us_.push_back(static_cast<float>(
            std::chrono::duration<double, std::micro>(Clock::now() - deadline_.step_sent())
                .count()));
        dcada_dds_RolloutReport w{};
        ToWire(*rep, &w);
        report_writer_->Write(&w);
      }
    }
    out_.clear();
  }

  std::string MissingRobots() const {
    std::string s;
    for (int r = 0; r < protocol::kNumRobots; ++r) {
      if (sim_.has_action(r)) continue;
      s.append(s.empty() ? "robot " : ", robot ").append(std::to_string(r));
    }
    return s.empty() ? std::string("a robot") : s;
  }

  void UpdateCounters() {
    const simserver::SimServerStats& st = sim_.stats();
    counters_.steps = st.steps;
    counters_.batches = st.batches;
    counters_.lock_steps = st.lock_steps;
    counters_.dropped = st.dropped();
    counters_.fallback_actions = st.fallback_actions;
    counters_.late_actions = st.dropped_step_mismatch + st.dropped_wrong_rollout;
    counters_.resent = st.observations_resent;
    counters_.repeated_actions = st.repeated_actions;
    counters_.rtt_p50_us = Quantile(rtt_us_, 0.5);
    counters_.rtt_p99_us = Quantile(rtt_us_, 0.99);
    counters_.rtt_max_us = Quantile(rtt_us_, 1.0);
    counters_.written = report_writer_->written();
    for (const auto& w : obs_writers_) counters_.written += w->written();
  }

  simserver::SimServer sim_;
  std::array<std::unique_ptr<Writer>, protocol::kNumRobots> obs_writers_;
  std::unique_ptr<Writer> report_writer_;
  simserver::StepDeadline deadline_;
  std::unique_ptr<SampleReader> start_reader_;
  std::array<std::unique_ptr<SampleReader>, protocol::kNumRobots> action_readers_;
  protocol::Outbox out_;
  std::uint32_t current_batch_ = 0;
  std::vector<float> rtt_us_;
};

}  // namespace

NodeCounters RunSimNode(const NodeOptions& options) {
  SimNode node(options);
  return node.Run();
}

}  // namespace dcada::dds
