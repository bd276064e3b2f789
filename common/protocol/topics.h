#pragma once
// The DDS topic names of a distributed run, one source of truth for the nodes that create the
// topics and for dcada wire, which attributes captured bytes to channels by these names
// (docs/DISTRIBUTED.md, docs/WIRE.md). Header-only, without any Cyclone dependency.

#include <string>
#include <vector>

namespace dcada::protocol {

/// Every topic of a channel starts with its channel's prefix.
inline constexpr const char* kWorldTopicPrefix = "dcada_world_";
inline constexpr const char* kTeamTopicPrefix = "dcada_team_";
inline constexpr const char* kLoggerTopicPrefix = "dcada_log_";

/// One observation topic per robot, so that a robot's reader never matches another robot's
/// observations: the prefix followed by the robot index.
inline constexpr const char* kObservationTopicPrefix = "dcada_world_observation_r";
inline std::string ObservationTopic(int robot) {
  return kObservationTopicPrefix + std::to_string(robot);
}

/// One action topic per robot, so that access control can let robot i publish robot i's actions
/// only (DDS Security grants topics, not keys): the prefix followed by the robot index.
inline constexpr const char* kActionTopicPrefix = "dcada_world_action_r";
inline std::string ActionTopic(int robot) { return kActionTopicPrefix + std::to_string(robot); }
/// The single action topic of captures made before the topics were per robot (dcada wire).
inline constexpr const char* kLegacyActionTopic = "dcada_world_action";

inline constexpr const char* kRolloutStartTopic = "dcada_world_rollout_start";
inline constexpr const char* kAnnounceTopic = "dcada_team_announce";
inline constexpr const char* kReturnTopic = "dcada_team_return";
inline constexpr const char* kDecisionTopic = "dcada_team_decision";
inline constexpr const char* kEventTopic = "dcada_team_event";
inline constexpr const char* kReportTopic = "dcada_log_report";
/// One process-status topic per process, each written by that process only: the prefix
/// followed by the process's file name (StatusTopic("robot2") = "dcada_log_status_robot2").
inline constexpr const char* kStatusTopicPrefix = "dcada_log_status_";
inline std::string StatusTopic(const std::string& process) { return kStatusTopicPrefix + process; }
inline constexpr const char* kControlTopic = "dcada_log_control";

/// The processes of a run by file name (proc/<name>.json, logs/<name>.log, the identity of each
/// in a run's security directory).
inline constexpr const char* kSimProcess = "sim_server";
inline constexpr const char* kCoordinatorProcess = "coordinator";
inline std::string RobotProcess(int robot) { return "robot" + std::to_string(robot); }

/// What one process publishes and subscribes: the whole protocol, topic by topic. The DDS
/// Security permissions of each identity are made from this table (docs/SECURITY.md), and
/// each node creates exactly these endpoints.
struct TopicGrant {
  std::string process;
  std::vector<std::string> publish;
  std::vector<std::string> subscribe;
};

/// The grants of the simulator, robots 0 .. robots-1 and the coordinator, in that order.
inline std::vector<TopicGrant> RunGrants(int robots) {
  std::vector<TopicGrant> g;
  TopicGrant sim{
      kSimProcess, {kReportTopic, StatusTopic(kSimProcess)}, {kRolloutStartTopic, kControlTopic}};
  TopicGrant coord{kCoordinatorProcess,
                   {kRolloutStartTopic, kAnnounceTopic, kReturnTopic, kDecisionTopic, kEventTopic,
                    kControlTopic, StatusTopic(kCoordinatorProcess)},
                   {kReportTopic, StatusTopic(kSimProcess)}};
  for (int r = 0; r < robots; ++r) {
    sim.publish.push_back(ObservationTopic(r));
    sim.subscribe.push_back(ActionTopic(r));
    coord.subscribe.push_back(StatusTopic(RobotProcess(r)));
  }
  g.push_back(sim);
  for (int r = 0; r < robots; ++r) {
    g.push_back({RobotProcess(r),
                 {ActionTopic(r), StatusTopic(RobotProcess(r))},
                 {ObservationTopic(r), kAnnounceTopic, kReturnTopic, kDecisionTopic, kEventTopic,
                  kControlTopic}});
  }
  g.push_back(coord);
  return g;
}

}  // namespace dcada::protocol
