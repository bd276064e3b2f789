// a robot agent's DDS edge: its own Observation topic and the four team topics in, Action out.
// It has no reader on any other robot's observation topic, so those samples never reach it.
#include "robot_agent/robot_node.h"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "common/core/atomic_file.h"
#include "common/core/journal_paths.h"
#include "common/dds/node_base.h"
#include "common/dds/wire.h"
#include "common/policy/policy_source.h"
#include "common/protocol/topics.h"
#include "robot_agent/robot_agent.h"

namespace dcada::dds {
namespace {

std::unique_ptr<nn::Policy> LoadPolicy(const config::Experiment& exp, int robot) {
  policy::PolicySource source =
      policy::ResolvePolicy(exp, policy::PolicyChoice::kCheckpoint, false);
  spdlog::info("robot {}: policy {}", robot, source.description);
  return std::move(source.policy);
}

robot::RobotConfig RobotConfigOf(const NodeOptions& options) {
  robot::RobotConfig rc;
  rc.robot = options.robot;
  rc.run_seed = options.experiment.seed;
  rc.method = options.experiment.method;
  return rc;
}

class RobotNode : internal::NodeBase {
 public:
  explicit RobotNode(const NodeOptions& options)
      : NodeBase(options, Role::kRobot),
        policy_(LoadPolicy(options.experiment, options.robot)),
        agent_(RobotConfigOf(options), *policy_) {
    if (options.resume_checkpoint > 0) {
      // this robot's own state at the checkpoint, from its own journal (never from the team)
      const std::filesystem::path file =
          core::RobotCheckpointFile(options.run_dir, options.robot, options.resume_checkpoint);
      agent_.Restore(core::ReadFileBytes(file), file.string());
      spdlog::info("robot {}: resuming from checkpoint {} ({})", options.robot,
                   options.resume_checkpoint, file.string());
    }
    const dds_entity_t p = participant_.get();
    action_writer_ =
        MakeWriter(MakeTopic(p, &dcada_dds_Action_desc, protocol::ActionTopic(options.robot)),
                   &dcada_dds_Action_desc, TopicQos(protocol::ActionTopic(options.robot)), 1);
    ListenForControl();
    obs_reader_ = MakeReader(
        MakeTopic(p, &dcada_dds_Observation_desc, protocol::ObservationTopic(options.robot)),
        &dcada_dds_Observation_desc, TopicQos(protocol::ObservationTopic(options.robot)), 1,
        [this](const void* s) { OnObservation(s); });
    team_readers_[0] = TeamReader<dcada_dds_RolloutAnnounce, protocol::RolloutAnnounce>(
        &dcada_dds_RolloutAnnounce_desc, protocol::kAnnounceTopic);
    team_readers_[1] = TeamReader<dcada_dds_RolloutReturn, protocol::RolloutReturn>(
        &dcada_dds_RolloutReturn_desc, protocol::kReturnTopic);
    team_readers_[2] = TeamReader<dcada_dds_DecisionResult, protocol::DecisionResult>(
        &dcada_dds_DecisionResult_desc, protocol::kDecisionTopic);
    team_readers_[3] = TeamReader<dcada_dds_TeamEvent, protocol::TeamEvent>(
        &dcada_dds_TeamEvent_desc, protocol::kEventTopic);
  }

  NodeCounters Run() {
    WaitForPeers();
    WatchLiveliness(control_reader_.get(), "the coordinator");
    heartbeat_ = [this] { PublishStatus(internal::kStateReady); };
    watch_liveliness_ = true;
    const auto idle = internal::Seconds(transport_.stall_timeout_s);
    while (error_.empty() && !ended_) {
      if (NodeRunner::Clock::now() - last_message_ > idle) {
        Fail(name_ + ": no message for " +
             std::to_string(static_cast<int>(transport_.stall_timeout_s)) +
             " s: are the simulator and the coordinator alive?");
        break;
      }
      Woke(runner_.Wait(
          std::min(last_message_ + idle + NodeRunner::Clock::duration(1), LivelinessDeadline())));
      if (ended_) watch_liveliness_ = false;  // the coordinator ends the run, then goes
    }
    UpdateCounters();
    if (!error_.empty()) Abort();
    Finish();
    spdlog::info(
        "{}: {} observations ({} of other robots), {} actions, {} accepted updates, {} "
        "dropped",
        name_, counters_.observations, counters_.foreign_observations, counters_.actions,
        counters_.accepted_updates, counters_.dropped);
    return counters_;
  }

 private:
  template <class Wire, class Msg>
  std::unique_ptr<SampleReader> TeamReader(const dds_topic_descriptor_t* desc, const char* name) {
    const dds_entity_t p = participant_.get();
    return MakeReader(MakeTopic(p, desc, name), desc, TopicQos(name), 1,
                      [this](const void* sample) {
                        ++counters_.received;
                        Msg m;
                        if (!FromWire(*static_cast<const Wire*>(sample), &m)) {
                          ++counters_.malformed;
                          return;
                        }
                        agent_.Handle(m, &out_);
                        Flush();
                      });
  }

  void OnObservation(const void* sample) {
    ++counters_.received;
    ++counters_.observations;
    protocol::Observation m;
    if (!FromWire(*static_cast<const dcada_dds_Observation*>(sample), &m)) {
      ++counters_.malformed;
      return;
    }
    if (m.robot != options_.robot) ++counters_.foreign_observations;
    agent_.Handle(m, &out_);
    Flush();
  }

  void Flush() {
    // a checkpoint's state is durable before anything this robot does after it is sent
    if (std::optional<robot::RobotCheckpoint> c = agent_.TakeCheckpoint()) {
      core::WriteRobotCheckpoint(options_.run_dir, options_.robot, c->index, c->state);
    }
    for (const protocol::Message& msg : out_) {
      if (const auto* a = std::get_if<protocol::Action>(&msg)) {
        dcada_dds_Action w{};
        ToWire(*a, &w);
        action_writer_->Write(&w);
      }
    }
    out_.clear();
  }

  void UpdateCounters() {
    const robot::RobotStats& st = agent_.stats();
    counters_.actions = st.actions_sent;
    counters_.dropped = st.dropped();
    counters_.gradient_updates = st.gradient_updates;
    counters_.accepted_updates = st.accepted_updates;
    counters_.perturbations = st.perturbations;
    counters_.steps_skipped = st.steps_skipped;
    counters_.resent = st.actions_resent;
    counters_.written = action_writer_->written();
  }

  std::unique_ptr<nn::Policy> policy_;
  robot::RobotAgent agent_;
  std::unique_ptr<Writer> action_writer_;
  std::unique_ptr<SampleReader> obs_reader_;
  std::array<std::unique_ptr<SampleReader>, 4> team_readers_;
  protocol::Outbox out_;
};

}  // namespace

NodeCounters RunRobotNode(const NodeOptions& options) {
  if (options.robot < 0 || options.robot >= protocol::kNumRobots) {
    throw std::invalid_argument("--robot: " + std::to_string(options.robot) +
                                " is out of range; allowed 0..3");
  }
  RobotNode node(options);
  return node.Run();
}

}  // namespace dcada::dds
