#pragma once
// The DDS topic names of a distributed run, one source of truth for the nodes that create the
// topics and for dcada wire, which attributes captured bytes to channels by these names
// (docs/DISTRIBUTED.md, docs/WIRE.md). Header-only, without any Cyclone dependency.

#include <string>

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

inline constexpr const char* kRolloutStartTopic = "dcada_world_rollout_start";
inline constexpr const char* kActionTopic = "dcada_world_action";
inline constexpr const char* kAnnounceTopic = "dcada_team_announce";
inline constexpr const char* kReturnTopic = "dcada_team_return";
inline constexpr const char* kDecisionTopic = "dcada_team_decision";
inline constexpr const char* kEventTopic = "dcada_team_event";
inline constexpr const char* kReportTopic = "dcada_log_report";
inline constexpr const char* kStatusTopic = "dcada_log_status";
inline constexpr const char* kControlTopic = "dcada_log_control";

}  // namespace dcada::protocol
