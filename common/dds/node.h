#pragma once
// The DDS kit shared by the three nodes: each node (sim_server/sim_node.cc,
// robot_agent/robot_node.cc, coordinator/coordinator_node.cc) owns one participant in the run's
// own domain, converts between wire samples and protocol messages, feeds its machine and writes
// what the machine sends; NodeMain is the common main of their executables
// (docs/DISTRIBUTED.md).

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
  /// DDS Security: the run's security directory (docs/SECURITY.md); empty: no security
  std::filesystem::path security_dir;
  std::string command_line;
  /// a restarted or resumed run: continue from this checkpoint of run_dir's journal (0: start)
  std::uint32_t resume_checkpoint = 0;
  /// the host this process runs on (dcada launch --host; default: the machine's host name)
  std::string host;
  /// SHA-256 (hex) of config::ExperimentIdentityText and the checkpoint's content hash (empty:
  /// no checkpoint): what every process of the run must share
  std::string experiment_sha256;
  std::string policy_sha256;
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
  std::uint64_t steps = 0;       ///< simulator: joint steps, over every world of each batch
  std::uint64_t batches = 0;     ///< simulator: batches of rollouts run
  std::uint64_t lock_steps = 0;  ///< simulator: batch steps (one observation-action round trip)
  std::uint64_t fallback_actions = 0;
  std::uint64_t late_actions = 0;
  /// simulator: observations sent again to late robots; robots: actions sent again for them
  std::uint64_t resent = 0;
  std::uint64_t repeated_actions = 0;  ///< simulator: answers to resent observations
  std::uint64_t steps_skipped = 0;     ///< robots: steps whose observation never arrived
  std::uint64_t wakeups = 0;           ///< times the node's thread returned from its waitset
  std::uint64_t idle_wakeups = 0;      ///< of those, with no sample taken (timers, matching, stop)
  double rtt_p50_us = 0, rtt_p99_us = 0, rtt_max_us = 0;
  std::uint64_t written = 0;  ///< samples written, all topics but the process status
  std::map<std::string, TopicCounters> topics;  ///< per topic written, the status included
  /// per topic read or written: the QoS events of its readers and writers (at the end)
  std::map<std::string, config::QosEvents> qos_events;
};

/// The coordinator's progress, for RUN/live/coordinator.json (dcada top).
struct LiveProgress {
  std::uint64_t steps_used = 0;
  std::uint64_t budget = 0;
  std::uint64_t nominal_episodes = 0;
  std::uint64_t rollouts = 0;
};

/// A node's run: runs its node until the run is over and returns its counters; throws
/// std::runtime_error with a message for the user on any failure (after telling the others).
/// RunSimNode, RunRobotNode and RunCoordinatorNode, each in its process's folder.
using NodeRun = NodeCounters (*)(const NodeOptions& options);

/// The common part of each executable's main: flags (--config, --domain, --run-dir, --robot),
/// logging, the experiment, run(options), RUN/proc/<name>.json at exit; returns the exit
/// status (0 ok, 1 failure, 2 usage or config).
int NodeMain(int argc, char** argv, Role role, NodeRun run);

}  // namespace dcada::dds
