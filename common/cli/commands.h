#pragma once
// The commands of the dcada tool that other code and tests call directly: each is a function
// RunX(options, out) over a plain options struct. Flag registration is in subcommand.h (the only
// users of CLI11 are the command files and the main).

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "common/config/experiment.h"

namespace dcada::cli {

/// The flags of the commands that build an experiment (--config, --env, --level, ...).
struct ExperimentFlags {
  std::string config_file;
  std::string env;
  std::string world;
  std::string level;
  std::string stress;
  std::optional<std::uint64_t> seed;
  std::optional<std::filesystem::path> ConfigPath() const;
  /// flags left empty keep the file's (or the embedded default's) value
  config::Overrides ToOverrides() const;
};

struct RunOptions {
  ExperimentFlags experiment;
  std::string method;                      ///< overrides the experiment's method
  std::string ablation;                    ///< overrides the method's ablation
  std::optional<std::uint64_t> budget;     ///< joint environment steps
  std::string checkpoint;                  ///< overrides the experiment's checkpoint
  std::optional<int> max_batch;            ///< overrides the experiment's max_batch
  std::optional<int> checkpoint_episodes;  ///< overrides the experiment's checkpoint_episodes
  std::string out;                         ///< result directory
  std::string resume;  ///< continue the stopped run in this directory (docs/FAULTS.md)
  /// remove an earlier run's results from `out` first (else such a directory is refused)
  bool overwrite = false;
  double progress_seconds = 10.0;  ///< seconds between progress lines on stderr (0: none)
  std::string command_line;        ///< recorded in metadata.json
  /// the experiment overrides of these flags (those left empty keep the config's values)
  config::Overrides ToOverrides() const;
};
/// Whether any flag that shapes the experiment (config file, env, level, stress, seed, method,
/// ablation, budget, checkpoint, max batch, checkpoint interval) or --overwrite was given:
/// `--resume` takes none of them.
bool AnyExperimentFlag(const RunOptions& run);
/// `dcada run`: one budgeted experiment in this process; writes DIR/metadata.json,
/// DIR/episodes.jsonl and DIR/summary.json (last) and prints the summary as one JSON line.
int RunRun(const RunOptions& opts, std::ostream& out);

/// The launcher's DDS Security mode when none is given (docs/SECURITY.md §Costs says why).
inline constexpr const char* kDefaultSecurity = "sign";

struct LaunchOptions {
  RunOptions run;  ///< the experiment and the result directory, as for `dcada run`
  /// Cyclone DDS configuration: a profile (configs/transport/<name>.xml), a Cyclone XML file,
  /// or env (CYCLONEDDS_URI); empty: the experiment's, or env when CYCLONEDDS_URI is set
  std::string transport;
  std::string interface;           ///< network interface (name or address); empty: the profile's
  std::vector<std::string> peers;  ///< unicast discovery peers
  std::string multicast;           ///< on or off; empty: the profile's
  std::optional<int> max_message_size;
  /// a launch plan (which roles run on which host) and this host's name in it
  std::string plan;
  std::string host;
  std::string world_qos;  ///< QoS profiles per channel (configs/transport/qos.pbtxt)
  std::string team_qos;
  std::string logger_qos;
  /// per-topic QoS: group profiles, TOPIC=PROFILE overrides, a user QosTable file
  std::string observation_qos, action_qos, rollout_qos, qos_file;
  std::vector<std::string> topic_qos;
  std::optional<double> action_timeout_ms;
  std::optional<double> resend_ms;
  std::optional<int> domain;  ///< DDS domain id; default: one free on this machine
  /// with `domain`: other participants on it are expected (an observer, a test's rogue); its
  /// bound ports are then no error (another dcada launch holding it still is)
  bool share_domain = false;
  std::string bin_dir;            ///< the DDS executables; default: this executable's directory
  std::optional<int> omit_robot;  ///< test hook: robot I is not started
  double timeout_s = 0;           ///< the whole run; 0: none
  bool capture = false;  ///< record the domain's traffic on lo: DIR/capture.pcap, then `wire`
  /// --capture IFACE (repeatable): these interfaces, each into DIR/capture-<iface>.pcap (lo
  /// alone: DIR/capture.pcap); empty with `capture`: lo
  std::vector<std::string> capture_interfaces;
  std::size_t capture_buffer_kib = 32 * 1024;  ///< the kernel's capture buffer per interface
  int capture_stall_ms = 0;  ///< test hook: the capture thread starts reading this late
  /// DDS Security: off, sign or encrypt (docs/SECURITY.md)
  std::string security = kDefaultSecurity;
  /// a persistent security directory (dcada security init); empty: a fresh one per run
  std::string security_dir;
  /// continue the stopped run in this directory from its journal (docs/FAULTS.md)
  std::string resume;
  /// restarts per process that dies by a signal; empty: the config's restarts_per_process
  std::optional<int> max_restarts;
};
/// `dcada launch`: the distributed run of one experiment: writes DIR/experiment.pbtxt, starts
/// dcada_sim_server, four dcada_robot_agent and dcada_coordinator (logs in DIR/logs/), and
/// supervises them: any failure, Ctrl-C or SIGTERM stops them all. On success prints
/// DIR/summary.json as one JSON line. Writes DIR/processes.json (per-process exit, CPU time
/// and memory) in every case once started. Returns 0 on success, 1 when a process failed,
/// 128 + the signal when interrupted (docs/DISTRIBUTED.md).
int RunLaunch(const LaunchOptions& opts, std::ostream& out);
/// The experiment overrides of the launch flags (those left empty keep the config's values).
config::Overrides LaunchOverrides(const LaunchOptions& opts);

struct SweepOptions {
  std::string plan;                     ///< plan file (configs/sweeps/*.pbtxt)
  int jobs = 1;                         ///< runs at a time (results do not depend on it)
  std::string out;                      ///< sweep directory: runs/..., sweep.json
  std::string shard;                    ///< "K/N": runs with index mod N == K - 1; empty: all
  std::optional<std::uint64_t> budget;  ///< overrides the plan's budget
  std::string world;                    ///< overrides the plan's world preset (empty: keep)
  std::string command_line;             ///< recorded in sweep.json and every metadata.json
  /// test hook: stop as on SIGINT once this many runs have finished here (0: never)
  std::size_t stop_after_runs = 0;
};
/// `dcada sweep`: the runs of a plan (or a shard of it) in DIR/runs/<env>/<level>/
/// <method>[-<ablation>]/<stress>/seed<N>/, skipping finished ones (summary.json present);
/// progress on stderr; DIR/sweep.json (or sweep-shard-K-of-N.json) at the end; one JSON line
/// of totals on out. Returns 0 when every run has finished, 130 when stopped by SIGINT or
/// SIGTERM (finished runs stay; the same command resumes).
int RunSweep(const SweepOptions& opts, std::ostream& out);

struct ReportOptions {
  std::vector<std::string> dirs;  ///< sweep directories (searched for summary.json)
  std::string out;                ///< default: <first dir>/report
  bool plots = true;              ///< run deploy/plots/report.py for the PNG figures
  std::string python;             ///< default: /usr/bin/python3 when present, else python3
};
/// `dcada report`: report.md and one CSV per table from every summary.json under the
/// directories; PNG figures when python3 with matplotlib is available (a warning otherwise).
int RunReport(const ReportOptions& opts, std::ostream& out);

struct SecurityInitOptions {
  std::string dir;
  int robots = 4;
  int domain = 0;
  std::string protection = "sign";
  int valid_days = 365;
};
/// `dcada security init DIR`: the DDS Security files of a run's processes (docs/SECURITY.md).
int RunSecurityInit(const SecurityInitOptions& opts, std::ostream& out);
/// The identities of a run's processes: sim_server, robot0 .. robot<robots-1>, coordinator.
std::vector<std::string> RunIdentities(int robots);
/// The security directory of a launch in `mode` (off: empty): `security_dir` checked for every
/// identity and the domain, or a fresh set for this run in RUN/security. Throws naming the file.
std::filesystem::path PrepareSecurity(const std::string& mode, const std::string& security_dir,
                                      const std::filesystem::path& run, int domain);

struct CheckpointRehashOptions {
  std::vector<std::string> files;
};
/// `dcada checkpoint rehash FILE...`: adds the content hash to checkpoints written before they
/// carried one (config::RehashCheckpoint); one line per file on out.
int RunCheckpointRehash(const CheckpointRehashOptions& opts, std::ostream& out);

struct WireOptions {
  std::vector<std::string> run_dirs;  ///< the run directory (several with --aggregate)
  /// capture files (several: interfaces or hosts, merged); default: every capture*.pcap of
  /// RUN_DIR
  std::vector<std::string> pcaps;
  /// the run directories of a launch plan's other hosts: their captures (unless --pcap) and
  /// their processes' counts join RUN_DIR's (docs/WIRE.md §Captures across hosts)
  std::vector<std::string> host_dirs;
  bool endpoints = false;     ///< also print every endpoint's QoS (like ros2 topic info -v)
  bool aggregate = false;     ///< describe the wire.json of several identical runs
  std::string aggregate_out;  ///< with aggregate: write the JSON here (and .md beside it)
};
/// `dcada wire` exits with this when the analysis was written but the capture is invalid
/// (dropped frames, incomplete fragments, samples missing without a transport reason).
inline constexpr int kWireInvalidExit = 3;
/// `dcada wire`: attributes the RTPS traffic of a capture to channels and kinds and writes
/// RUN_DIR/wire.json, wire.md and wire_timeseries.csv beside the run's own counts
/// (docs/WIRE.md); prints the team channel's line as JSON. kWireInvalidExit when invalid.
int RunWire(const WireOptions& opts, std::ostream& out);

}  // namespace dcada::cli
