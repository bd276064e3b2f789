#pragma once
// The DDS edges of the three state machines: each node owns one participant in the run's own
// domain, converts between wire samples and protocol messages, feeds its machine and writes
// what the machine sends. Entry points of the dcada_sim_server, dcada_robot_agent and
// dcada_coordinator executables (docs/DISTRIBUTED.md).

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>

#include "common/config/experiment.h"

namespace dcada::dds {

enum class Role : std::uint8_t { kSimulator = 0, kRobot = 1, kCoordinator = 2 };

struct NodeOptions {
  config::Experiment experiment;
  std::uint32_t domain = 0;
  std::filesystem::path run_dir;
  int robot = -1;  ///< robot agents only
  std::string command_line;
};

/// What a node's writers of one topic sent (docs/WIRE.md, "Application counts").
struct TopicCounters {
  std::uint64_t samples = 0;
  std::uint64_t serialized_bytes = 0;  ///< serialized payloads, as they go into DATA submessages
  std::uint64_t rexmit_bytes = 0;      ///< retransmitted (Cyclone's writer statistics)
  std::uint64_t throttle_count = 0;    ///< times a writer blocked on a full history
};

/// What a node counted (the scalars of its final ProcessStatus).
struct NodeCounters {
  std::uint64_t received = 0;
  std::uint64_t observations = 0;
  std::uint64_t foreign_observations = 0;
  std::uint64_t actions = 0;
  std::uint64_t dropped = 0;
  std::uint64_t malformed = 0;  ///< wire samples that did not convert
  std::uint64_t gradient_updates = 0;
  std::uint64_t accepted_updates = 0;
  std::uint64_t perturbations = 0;
  std::uint64_t steps = 0;
  std::uint64_t fallback_actions = 0;
  std::uint64_t late_actions = 0;
  std::uint64_t steps_skipped = 0;  ///< robots: steps whose observation never arrived
  double rtt_p50_us = 0, rtt_p99_us = 0, rtt_max_us = 0;
  std::uint64_t written = 0;  ///< samples written, all topics but the process status
  std::map<std::string, TopicCounters> topics;  ///< per topic written, the status included
};

/// Each runs its node until the run is over and returns its counters; throws
/// std::runtime_error with a message for the user on any failure (after telling the others).
NodeCounters RunSimNode(const NodeOptions& options);
NodeCounters RunRobotNode(const NodeOptions& options);
NodeCounters RunCoordinatorNode(const NodeOptions& options);

/// The whole main of one executable: flags (--config, --domain, --run-dir, --robot), logging,
/// RUN/proc/<name>.json at exit; returns the exit status (0 ok, 1 failure, 2 usage or config).
int NodeMain(int argc, char** argv, Role role);

/// Topic names: one observation topic per robot, so that a robot's reader never matches another
/// robot's observations.
std::string ObservationTopic(int robot);
inline constexpr const char* kRolloutStartTopic = "dcada_world_rollout_start";
inline constexpr const char* kActionTopic = "dcada_world_action";
inline constexpr const char* kAnnounceTopic = "dcada_team_announce";
inline constexpr const char* kReturnTopic = "dcada_team_return";
inline constexpr const char* kDecisionTopic = "dcada_team_decision";
inline constexpr const char* kEventTopic = "dcada_team_event";
inline constexpr const char* kReportTopic = "dcada_log_report";
inline constexpr const char* kStatusTopic = "dcada_log_status";
inline constexpr const char* kControlTopic = "dcada_log_control";

}  // namespace dcada::dds
