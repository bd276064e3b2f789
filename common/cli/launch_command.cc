// `dcada launch`: the distributed runtime's processes for one experiment, supervised
#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "common/cli/commands.h"
#include "common/cli/flag_checks.h"
#include "common/cli/policy_source.h"
#include "common/cli/subcommand.h"
#include "common/core/atomic_file.h"
#include "common/launch/domain.h"
#include "common/launch/plan.h"
#include "common/launch/run_dir.h"
#include "common/launch/stop_signals.h"
#include "common/launch/supervise.h"
#include "common/launch/supervisor.h"
#include "common/results/journal.h"
#include "common/sim/params.h"
#include "common/wire/live_capture.h"

namespace dcada::cli {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

constexpr int kRobots = 4;

fs::path BinDir(const LaunchOptions& opts) {
  if (!opts.bin_dir.empty()) return opts.bin_dir;
  return fs::read_symlink("/proc/self/exe").parent_path();
}

// the executable `name` in dir; a clear error when it is not there
std::string Executable(const fs::path& dir, const std::string& name) {
  const fs::path exe = dir / name;
  if (::access(exe.c_str(), X_OK) != 0) {
    throw std::invalid_argument(
        exe.string() + ": not found or not executable; build the distributed runtime (cmake " +
        "--build build) or point --bin-dir at the directory that holds " + name);
  }
  return exe.string();
}

// the six processes of a run in start order: simulator, robots, coordinator (last); with a
// plan, those of this host
std::vector<launch::ChildSpec> ChildSpecs(const LaunchOptions& opts, const fs::path& run_dir,
                                          int domain, const fs::path& security_dir,
                                          std::uint32_t resume_checkpoint,
                                          const launch::PlanHost* host) {
  const fs::path bin = BinDir(opts);
  const fs::path run = fs::absolute(run_dir);
  const auto spec = [&](const std::string& name, const std::string& exe) {
    launch::ChildSpec s;
    s.name = name;
    s.argv = {Executable(bin, exe),
              "--config",
              (run / "experiment.pbtxt").string(),
              "--domain",
              std::to_string(domain),
              "--run-dir",
              run.string()};
    if (!security_dir.empty()) s.argv.insert(s.argv.end(), {"--security-dir", security_dir});
    if (resume_checkpoint > 0) {
      s.argv.insert(s.argv.end(), {"--resume-checkpoint", std::to_string(resume_checkpoint)});
    }
    if (host != nullptr) s.argv.insert(s.argv.end(), {"--host", host->name});
    s.log_path = run / "logs" / (name + ".log");
    return s;
  };
  const auto here = [&](const std::string& name) {
    return host == nullptr ||
           std::find(host->roles.begin(), host->roles.end(), name) != host->roles.end();
  };
  std::vector<launch::ChildSpec> specs;
  if (here("sim_server")) specs.push_back(spec("sim_server", "dcada_sim_server"));
  for (int i = 0; i < kRobots; ++i) {
    if (opts.omit_robot && *opts.omit_robot == i) continue;
    const std::string name = "robot" + std::to_string(i);
    if (!here(name)) continue;
    launch::ChildSpec robot = spec(name, "dcada_robot_agent");
    robot.argv.insert(robot.argv.end(), {"--robot", std::to_string(i)});
    specs.push_back(std::move(robot));
  }
  if (here("coordinator")) specs.push_back(spec("coordinator", "dcada_coordinator"));
  return specs;
}

// (an earlier run's results were refused or removed by the RunDirClaim)
void MakeRunSubdirs(const fs::path& run) {
  fs::create_directories(run / "logs");
  fs::create_directories(run / "proc");
}

Json ProcessJson(const launch::ChildResult& r, const fs::path& run) {
  Json j;
  j["name"] = r.name;
  j["pid"] = r.pid;
  j["exit_status"] = r.state == launch::ChildState::kExited ? Json(r.exit_code) : Json(nullptr);
  j["signal"] = r.state == launch::ChildState::kSignaled ? Json(launch::SignalName(r.term_signal))
                                                         : Json(nullptr);
  j["stopped_by_launcher"] = r.stopped;
  j["user_cpu_s"] = r.user_cpu_s;
  j["system_cpu_s"] = r.system_cpu_s;
  j["max_rss_mib"] = r.max_rss_mib;
  j["wall_s"] = r.wall_s;
  j["log"] = (fs::path("logs") / (r.name + ".log")).string();
  // the process's own counters, when it wrote them
  std::ifstream proc(run / "proc" / (r.name + ".json"));
  if (proc) {
    try {
      j["proc"] = Json::parse(proc);
    } catch (const std::exception& e) {
      j["proc_error"] = e.what();
    }
  }
  return j;
}

void WriteProcessesJson(const fs::path& run, const launch::Supervisor& sup, int domain,
                        const std::string& security, const std::string& outcome,
                        const std::string& message, double wall_s, int restarts) {
  Json j;
  j["outcome"] = outcome;
  j["restarts"] = restarts;
  j["message"] = message;
  j["domain"] = domain;
  j["security"] = security;
  j["wall_s"] = wall_s;
  j["processes"] = Json::array();
  for (std::size_t i = 0; i < sup.size(); ++i) {
    j["processes"].push_back(ProcessJson(sup.result(i), run));
  }
  core::WriteFileAtomic(run / "processes.json", j.dump(2) + "\n");
}

// "exit 0", "SIGTERM (stopped)", "SIGKILL (killed)"
std::string ShortStatus(const launch::ChildResult& r) {
  if (r.state == launch::ChildState::kExited) return "exit " + std::to_string(r.exit_code);
  if (r.state == launch::ChildState::kRunning) return "running";
  std::string text = launch::SignalName(r.term_signal);
  if (r.killed) return text.append(" (killed)");
  return r.stopped ? text.append(" (stopped)") : text;
}

void LogProcessTable(const launch::Supervisor& sup) {
  spdlog::info("launch: {:<12} {:>8}  {:<18} {:>7} {:>7} {:>8}", "process", "pid", "status",
               "user s", "sys s", "RSS MiB");
  for (std::size_t i = 0; i < sup.size(); ++i) {
    const launch::ChildResult& r = sup.result(i);
    spdlog::info("launch: {:<12} {:>8}  {:<18} {:>7.2f} {:>7.2f} {:>8.1f}", r.name, r.pid,
                 ShortStatus(r), r.user_cpu_s, r.system_cpu_s, r.max_rss_mib);
  }
}

// the domain id given: --domain, else DCADA_DOMAIN_ID, else the plan's; none: choose one
std::optional<int> GivenDomain(const LaunchOptions& opts, const launch::LaunchPlan* plan,
                               std::string* how) {
  if (opts.domain) {
    *how = "--domain";
    return opts.domain;
  }
  if (const char* env = std::getenv("DCADA_DOMAIN_ID"); env != nullptr && *env != '\0') {
    *how = "DCADA_DOMAIN_ID";
    int d = -1;
    const std::string text(env);
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), d);
    if (ec != std::errc() || end != text.data() + text.size() || d < 0 ||
        d > launch::kMaxDomainId) {
      throw std::invalid_argument("DCADA_DOMAIN_ID=" + text + ": not a DDS domain id; allowed 0.." +
                                  std::to_string(launch::kMaxDomainId) +
                                  " (unset it to have a free one chosen)");
    }
    return d;
  }
  if (plan != nullptr && plan->domain) {
    *how = "the plan's domain";
    return plan->domain;
  }
  return std::nullopt;
}

int ChooseDomainId(const LaunchOptions& opts, const launch::LaunchPlan* plan,
                   launch::DomainLock* lock) {
  constexpr int kParticipants = 2 + kRobots;
  std::string how;
  const std::optional<int> given = GivenDomain(opts, plan, &how);
  if (plan != nullptr && !given) {
    throw std::invalid_argument(
        "--plan " + plan->source.string() +
        ": every host must use the same DDS domain id; set `domain` in the plan, "
        "DCADA_DOMAIN_ID or --domain");
  }
  if (plan != nullptr) {
    // the launchers of a plan's other hosts may share this machine and namespace (they hold
    // the lock, their processes the ports): no lock, no port check
    spdlog::info("launch: DDS domain {} from {} (shared by the plan's hosts)", *given, how);
    return *given;
  }
  if (given) {
    // a given id in use is an error: the runs would meet (and fail on each other's writers)
    const int d = *given;
    const fs::path dir = launch::DefaultLockDir();
    std::optional<launch::DomainLock> held = launch::DomainLock::TryAcquire(dir, d);
    if (!held) {
      const std::optional<long> pid = launch::DomainLock::HolderPid(dir, d);
      throw std::invalid_argument(
          how + " " + std::to_string(d) + ": DDS domain " + std::to_string(d) +
          " is in use by another dcada launch (" +
          (pid ? "pid " + std::to_string(*pid) : std::string("pid unknown")) + ", holding " +
          launch::DomainLockFile(dir, d).string() + "); omit --domain to have a free one chosen");
    }
    if (!launch::DomainPortsFree(d, kParticipants)) {
      if (!opts.share_domain) {
        throw std::invalid_argument(
            how + " " + std::to_string(d) + ": DDS domain " + std::to_string(d) +
            " is in use (its RTPS ports are bound by another process on this machine); omit "
            "--domain to have a free one chosen, or pass --share-domain if its other "
            "participants are expected");
      }
      spdlog::warn("launch: DDS domain {} has other participants (--share-domain)", d);
    }
    *lock = std::move(*held);
    if (how != "--domain") spdlog::info("launch: DDS domain {} from {}", d, how);
    return d;
  }
  launch::DomainChoice choice = launch::ChooseDomain();
  spdlog::info("launch: DDS domain {} chosen (its ports are free here; {} ids skipped)",
               choice.domain, choice.skipped);
  *lock = std::move(choice.lock);
  return choice.domain;
}

// a death by a signal the launcher did not send (kill -9, a crash): the run restarts from its
// newest checkpoint; an error exit (a failed check, a hostile sender) does not
bool DiedBySignal(const launch::ChildResult& r) {
  return r.state == launch::ChildState::kSignaled && !r.stopped;
}

// the experiment flags that --resume does not take (it continues the recorded experiment)
void RefuseExperimentFlags(const LaunchOptions& opts) {
  const RunOptions& r = opts.run;
  const bool any = AnyExperimentFlag(r) || !opts.transport.empty() || !opts.world_qos.empty() ||
                   !opts.team_qos.empty() || !opts.logger_qos.empty() ||
                   !opts.observation_qos.empty() || !opts.action_qos.empty() ||
                   !opts.rollout_qos.empty() || !opts.qos_file.empty() || !opts.topic_qos.empty() ||
                   opts.action_timeout_ms || opts.resend_ms || opts.omit_robot ||
                   !opts.interface.empty() || !opts.peers.empty() || !opts.multicast.empty() ||
                   opts.max_message_size;
  if (any) {
    throw std::invalid_argument(
        "--resume continues the experiment recorded in " +
        (fs::path(opts.resume) / "experiment.pbtxt").string() +
        "; drop the experiment, transport and --overwrite flags (or start a new run with --out)");
  }
  if (!r.out.empty() && fs::path(r.out) != fs::path(opts.resume)) {
    throw std::invalid_argument("--out " + r.out + " and --resume " + opts.resume +
                                " name different directories; give --resume alone");
  }
}

// the experiment file: --config, else the plan's
std::optional<fs::path> LaunchConfigPath(const LaunchOptions& opts,
                                         const std::optional<launch::LaunchPlan>& plan) {
  std::optional<fs::path> path = opts.run.experiment.ConfigPath();
  if (!path && plan) path = plan->experiment;
  return path;
}

config::Overrides PlanOverrides(const LaunchOptions& opts,
                                const std::optional<launch::LaunchPlan>& plan,
                                const launch::PlanHost* host) {
  config::Overrides o = LaunchOverrides(opts);
  if (plan) {
    if (!o.transport) o.transport = plan->transport;
    if (!o.peers && !plan->peers.empty()) o.peers = plan->peers;
    if (!o.multicast && !plan->multicast.empty()) o.multicast = plan->multicast;
    if (!o.interface && host != nullptr && !host->interface.empty()) o.interface = host->interface;
  }
  // CYCLONEDDS_URI is honoured as Cyclone DDS users expect, unless a transport is chosen here
  const char* uri = std::getenv("CYCLONEDDS_URI");
  if (!o.transport && uri != nullptr && *uri != '\0') {
    o.transport = std::string(config::kEnvProfile);
    spdlog::info(
        "launch: CYCLONEDDS_URI is set: the processes take their Cyclone DDS configuration from "
        "it (transport 'env'; --transport chooses another)");
  }
  return o;
}

}  // namespace

config::Overrides LaunchOverrides(const LaunchOptions& opts) {
  config::Overrides o = opts.run.ToOverrides();
  if (!opts.transport.empty()) o.transport = opts.transport;
  if (!opts.world_qos.empty()) o.world_qos = opts.world_qos;
  if (!opts.team_qos.empty()) o.team_qos = opts.team_qos;
  if (!opts.logger_qos.empty()) o.logger_qos = opts.logger_qos;
  if (!opts.observation_qos.empty()) o.observation_qos = opts.observation_qos;
  if (!opts.action_qos.empty()) o.action_qos = opts.action_qos;
  if (!opts.rollout_qos.empty()) o.rollout_qos = opts.rollout_qos;
  if (!opts.qos_file.empty()) o.qos_file = opts.qos_file;
  for (const std::string& spec : opts.topic_qos) {
    const std::size_t eq = spec.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == spec.size()) {
      throw std::invalid_argument("--topic-qos " + spec +
                                  ": expected TOPIC=PROFILE, e.g. "
                                  "dcada_world_observation_r2=sensor_data");
    }
    o.topic_qos.emplace_back(spec.substr(0, eq), spec.substr(eq + 1));
  }
  o.action_timeout_ms = opts.action_timeout_ms;
  o.resend_ms = opts.resend_ms;
  if (!opts.interface.empty()) o.interface = opts.interface;
  if (!opts.peers.empty()) o.peers = opts.peers;
  if (!opts.multicast.empty()) o.multicast = opts.multicast;
  o.max_message_size = opts.max_message_size;
  return o;
}

Subcommand RegisterLaunch(CLI::App& app) {
  auto opts = std::make_shared<LaunchOptions>();
  CLI::App* cmd = app.add_subcommand(
      "launch",
      "the distributed run: simulator, four robot agents and coordinator as processes over "
      "Cyclone DDS; writes the same results as run plus processes.json");
  AddRunFlags(*cmd, &opts->run);
  cmd->add_option("--out", opts->run.out, "run directory (results, logs/, proc/, journal/)");
  cmd->add_option("--resume", opts->resume,
                  "continue the stopped run in DIR (Ctrl-C, a killed launcher, a reboot) from "
                  "the newest checkpoint of its journal; it ends identical to an undisturbed "
                  "run (docs/FAULTS.md)")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--max-restarts", opts->max_restarts,
                  "restarts of the run from its newest checkpoint per process that dies by a "
                  "signal (default: the config's transport.restarts_per_process, 3; 0: none)")
      ->check(WholeNumberIn(0, 1000));
  AddOverwriteFlag(*cmd, &opts->run);
  const auto join = [](const std::vector<std::string>& names) {
    std::string text;
    for (const std::string& n : names) text.append(text.empty() ? "" : ", ").append(n);
    return text;
  };
  cmd->add_option("--transport", opts->transport,
                  "Cyclone DDS configuration: a profile (" + join(config::TransportProfileNames()) +
                      "), a Cyclone XML file (*.xml) or env (CYCLONEDDS_URI, the default when "
                      "it is set); dcada adds only the settings below and its discovery "
                      "headroom, and logs them (docs/DISTRIBUTED.md)");
  cmd->add_option("--interface", opts->interface,
                  "network interface (name or IPv4 address) for every process of this host; "
                  "with a profile that does not pin one (udp, a file, env)");
  cmd->add_option("--peer", opts->peers,
                  "unicast discovery peer (address or host name; repeat it for every host)");
  cmd->add_option("--multicast", opts->multicast,
                  "multicast discovery and data: on or off (default: the profile's; off needs "
                  "--peer)")
      ->check(CLI::IsMember({"on", "off"}));
  cmd->add_option("--max-message-size", opts->max_message_size,
                  "Cyclone's MaxMessageSize in bytes (default: the profile's; with --interface "
                  "its MTU less 28, so that no datagram is IP-fragmented)")
      ->check(WholeNumberIn(1400, 65000));
  cmd->add_option("--plan", opts->plan,
                  "a launch plan (protobuf text: which roles run on which host; "
                  "docs/DISTRIBUTED.md §Across hosts): start the roles of --host only")
      ->check(CLI::ExistingFile);
  cmd->add_option("--host", opts->host, "with --plan: the plan's name of this host");
  const std::string qos = join(config::QosProfileNames());
  cmd->add_option("--qos", opts->world_qos, "QoS profile of the world channel: " + qos);
  cmd->add_option("--team-qos", opts->team_qos, "QoS profile of the team channel");
  cmd->add_option("--logger-qos", opts->logger_qos, "QoS profile of the logger channel");
  cmd->add_option("--observation-qos", opts->observation_qos,
                  "QoS profile of the observation topics (default: --qos)");
  cmd->add_option("--action-qos", opts->action_qos,
                  "QoS profile of the action topics (default: --qos)");
  cmd->add_option("--rollout-qos", opts->rollout_qos,
                  "QoS profile of dcada_world_rollout_start (default: --team-qos)");
  cmd->add_option("--topic-qos", opts->topic_qos,
                  "TOPIC=PROFILE: one topic's QoS profile, over its group's (repeatable; "
                  "replaces the config's topic_qos list)");
  cmd->add_option("--qos-file", opts->qos_file,
                  "a QosTable file (as configs/transport/qos.pbtxt) whose profiles are added to "
                  "the shipped ones or replace them by name")
      ->check(CLI::ExistingFile);
  cmd->add_option("--action-timeout-ms", opts->action_timeout_ms,
                  "how long the simulator waits for a step's actions (0: for ever)")
      ->check(NonNegative());
  cmd->add_option("--resend-ms", opts->resend_ms,
                  "send a step's observations again to robots whose actions are this late, and "
                  "answer them again (0: never); with a best-effort world channel a lost sample "
                  "then costs this instead of a fallback (docs/WIRE.md)")
      ->check(NonNegative());
  cmd->add_option("--domain", opts->domain,
                  "DDS domain id (default: DCADA_DOMAIN_ID, the plan's, else one free on this "
                  "machine in 0..101, below the ephemeral ports)")
      ->check(WholeNumberIn(0, launch::kMaxDomainId));
  cmd->add_flag("--share-domain", opts->share_domain,
                "with --domain: other participants on it are expected (an observer, a test's "
                "rogue), so its bound ports are no error; another dcada launch holding the "
                "domain still is")
      ->needs("--domain");
  cmd->add_option("--bin-dir", opts->bin_dir,
                  "directory of dcada_sim_server, dcada_robot_agent and dcada_coordinator "
                  "(default: this executable's directory)")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--timeout", opts->timeout_s, "stop the run after this many seconds (0: none)")
      ->check(NonNegative());
  cmd->add_option("--capture", opts->capture_interfaces,
                  "record the run's DDS traffic (needs root or CAP_NET_RAW) and write "
                  "DIR/wire.json and DIR/wire.md at the end (dcada wire); without a value on "
                  "lo into DIR/capture.pcap, repeatable with an interface each (--capture lo "
                  "--capture veth0) into DIR/capture-<iface>.pcap (docs/WIRE.md)")
      ->expected(0, 1)
      ->default_str("lo")
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("--capture-buffer-kib", opts->capture_buffer_kib,
                  "the kernel's capture buffer per interface in KiB (default 32768)")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1} << 21));
  cmd->add_option("--capture-stall-ms", opts->capture_stall_ms,
                  "test hook: the capture thread starts reading this late (a starved capture)")
      ->check(WholeNumberIn(0, 600000));
  cmd->add_option("--security", opts->security,
                  "DDS Security: off, sign (authenticated, access-controlled, signed data) or "
                  "encrypt (the same, data encrypted); default " +
                      std::string(kDefaultSecurity) + " (docs/SECURITY.md)")
      ->check(CLI::IsMember({"off", "sign", "encrypt"}));
  cmd->add_option("--security-dir", opts->security_dir,
                  "use this security directory (dcada security init; the same on every host) "
                  "instead of a fresh one in DIR/security")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--omit-robot", opts->omit_robot,
                  "test hook: do not start robot I (a robot that never appears)")
      ->check(WholeNumberIn(0, kRobots - 1));
  cmd->footer(
      "Exit status 0 when every process exited with status 0 and summary.json was written; 1 "
      "when a process failed (all are stopped; the message names it); 128 + the signal on "
      "Ctrl-C or SIGTERM; 2 on a usage or config error; 3 when the run finished but its "
      "--capture is invalid (docs/WIRE.md). See docs/DISTRIBUTED.md.");
  return Bind(cmd, opts, &RunLaunch);
}

int RunLaunch(const LaunchOptions& opts, std::ostream& out) {
  const auto wall_start = std::chrono::steady_clock::now();
  const bool resume = !opts.resume.empty();
  if (resume) RefuseExperimentFlags(opts);
  if (!resume && opts.run.out.empty()) {
    throw std::invalid_argument("--out: a result directory is required (or --resume DIR)");
  }
  if (opts.domain && (*opts.domain < 0 || *opts.domain > launch::kMaxDomainId)) {
    throw std::invalid_argument("--domain: " + std::to_string(*opts.domain) +
                                " is out of range; allowed 0.." +
                                std::to_string(launch::kMaxDomainId));
  }
  if (opts.omit_robot && (*opts.omit_robot < 0 || *opts.omit_robot >= kRobots)) {
    throw std::invalid_argument("--omit-robot: allowed 0..3");
  }
  if (opts.timeout_s < 0) throw std::invalid_argument("--timeout: must not be negative");

  // everything that can be wrong with the config is reported before any process starts
  const fs::path recorded = fs::path(opts.resume) / "experiment.pbtxt";
  if (resume && !fs::exists(recorded)) {
    throw std::invalid_argument("--resume " + opts.resume + ": " + recorded.string() +
                                " is missing: not the directory of a dcada launch");
  }
  // a plan: this host's roles, the plan's experiment file and transport
  std::optional<launch::LaunchPlan> plan;
  const launch::PlanHost* host = nullptr;
  if (!opts.plan.empty()) {
    if (resume) {
      throw std::invalid_argument(
          "--plan with --resume: a run across hosts cannot be resumed yet (docs/DISTRIBUTED.md "
          "§Across hosts); start it again");
    }
    plan = launch::LoadLaunchPlan(opts.plan);
    if (opts.host.empty()) {
      std::string names;
      for (const launch::PlanHost& h : plan->hosts) names += (names.empty() ? "" : ", ") + h.name;
      throw std::invalid_argument("--plan needs --host NAME, the host this is: one of " + names);
    }
    host = &plan->Host(opts.host);
    if (opts.security != "off" && opts.security_dir.empty()) {
      throw std::invalid_argument(
          "--plan with DDS Security '" + opts.security +
          "': every host needs the same identities; run `dcada security init DIR` once, copy DIR "
          "to every host and pass --security-dir DIR (or --security off)");
    }
  } else if (!opts.host.empty()) {
    throw std::invalid_argument("--host names a host of a launch plan: give --plan FILE too");
  }
  const config::Experiment exp = resume ? config::LoadExperiment(recorded, {})
                                        : config::LoadExperiment(LaunchConfigPath(opts, plan),
                                                                 PlanOverrides(opts, plan, host));
  // (the checkpoint is loaded to check it, then dropped: each robot loads its own copy)
  const std::string policy_source =
      ResolvePolicy(exp, PolicyChoice::kCheckpoint, !opts.run.checkpoint.empty()).description;
  const fs::path run = resume ? fs::path(opts.resume) : fs::path(opts.run.out);
  if (resume && fs::exists(run / "summary.json")) {
    spdlog::info("launch: {} is a finished run; nothing to resume", run.string());
    std::ifstream summary(run / "summary.json");
    out << Json::parse(summary).dump() << "\n";
    return 0;
  }
  launch::DomainLock domain_lock;
  const int domain = ChooseDomainId(opts, plan ? &*plan : nullptr, &domain_lock);
  // the run directory is this run's until it ends: refused when it holds an earlier run's
  // results (unless --overwrite or --resume) or another run holds it
  const launch::RunDirClaim claim(run, opts.run.overwrite, resume ? "--resume" : "--out", resume);
  // DDS Security: a fresh PKI for this run (or the user's, checked) before anything starts
  const fs::path security_dir = PrepareSecurity(opts.security, opts.security_dir, run, domain);
  if (!security_dir.empty()) {
    spdlog::info("launch: DDS Security '{}' with the identities in {}", opts.security,
                 security_dir.string());
  }
  if (opts.omit_robot) {
    spdlog::info("launch: robot{} is not started (--omit-robot)", *opts.omit_robot);
  }
  // the capture starts before anything else: a missing permission fails here, clearly
  std::vector<std::unique_ptr<wire::LiveCapture>> captures;
  std::vector<std::string> capture_files;  // this run's, analysed at the end
  // (with a plan, a bare --capture takes the interfaces the plan lists for this host)
  const std::vector<std::string> capture_ifaces =
      host != nullptr && !host->capture.empty() &&
              opts.capture_interfaces == std::vector<std::string>{"lo"}
          ? host->capture
          : opts.capture_interfaces;
  if (opts.capture || !capture_ifaces.empty()) {
    for (const auto& [iface, file] : wire::CaptureFiles(capture_ifaces, run)) {
      capture_files.push_back(file.string());
      wire::CaptureOptions copts;
      copts.buffer_bytes = opts.capture_buffer_kib * 1024;
      copts.stall_ms = opts.capture_stall_ms;
      captures.push_back(
          std::make_unique<wire::LiveCapture>(iface, wire::DomainFilter(domain), file, copts));
      spdlog::info("launch: capturing '{}' on {} into {}", wire::DomainFilter(domain), iface,
                   file.string());
    }
  }
  MakeRunSubdirs(run);
  if (!resume) core::WriteFileAtomic(run / "experiment.pbtxt", config::ExperimentToText(exp));
  spdlog::info(
      "launch: {} {} {} {} ({}) seed {} budget {} with {}; transport '{}', {} "
      "processes{} on domain {} -> {}",
      sim::EnvName(exp.env.kind), exp.level, config::MethodName(exp.method.kind),
      exp.method.ablation, exp.stress.name, exp.seed, exp.budget, policy_source,
      exp.transport.profile,
      host != nullptr ? host->roles.size() : std::size_t{opts.omit_robot ? 5U : 6U},
      host != nullptr ? " of host " + host->name : std::string(), domain, run.string());

  // start and supervise; Ctrl-C and SIGTERM stop the children in order. A process that dies
  // by a signal restarts the run from its newest checkpoint (docs/FAULTS.md §Restart)
  const launch::StopSignals signals;
  // (across hosts a restart would need every host's launcher: none, docs/DISTRIBUTED.md)
  const int max_restarts =
      plan ? 0 : opts.max_restarts.value_or(exp.transport.restarts_per_process);
  std::map<std::string, int> restarts_of;
  int restarts = 0;
  std::uint32_t checkpoint = 0;
  if (resume) {
    const results::ResumePoint point = results::FindResumePoint(run, kRobots);
    checkpoint = point.at.record.index;
    spdlog::info("launch: resuming {} from checkpoint {} ({} of {} steps; {} steps to redo)",
                 run.string(), checkpoint, point.at.record.steps_used, exp.budget,
                 point.steps_after);
  }
  std::unique_ptr<launch::Supervisor> attempt;  // one team per attempt
  launch::SupervisePolicy policy;
  launch::Outcome outcome;
  for (;;) {
    const std::vector<launch::ChildSpec> specs =
        ChildSpecs(opts, run, domain, security_dir, checkpoint, host);
    attempt = std::make_unique<launch::Supervisor>();
    launch::Supervisor& sup = *attempt;
    for (const launch::ChildSpec& spec : specs) {
      const std::size_t i = sup.Start(spec);
      spdlog::info("launch: started {} (pid {}), log {}", spec.name, sup.result(i).pid,
                   spec.log_path.string());
    }
    // (a launcher killed from here on leaves this file saying "running", with the pids)
    WriteProcessesJson(run, sup, domain, opts.security, "running", "", 0.0, restarts);
    policy = launch::SupervisePolicy();
    policy.primary = specs.size() - 1;
    if (opts.timeout_s > 0) {
      constexpr double kLongest = 1e9;  // seconds: "none" in practice, and no overflow
      policy.timeout = std::chrono::milliseconds(
          static_cast<std::int64_t>(std::min(opts.timeout_s, kLongest) * 1000));
    }
    policy.stop_requested = [] { return launch::StopSignals::Received(); };
    policy.end_at_once = [&](const launch::ChildResult& r) {
      return DiedBySignal(r) && restarts_of[r.name] < max_restarts;
    };
    outcome = launch::Supervise(&sup, policy);
    if (outcome.kind != launch::Outcome::Kind::kChildFailed || outcome.children.empty()) break;
    const launch::ChildResult& dead = sup.result(outcome.children.front());
    if (!DiedBySignal(dead) || restarts_of[dead.name] >= max_restarts ||
        launch::StopSignals::Received() != 0) {
      break;
    }
    // the whole team continues from the newest checkpoint every process recorded
    const std::int64_t detected = dead.reaped_unix_ms;
    ++restarts_of[dead.name];
    ++restarts;
    const results::ResumePoint point = results::FindResumePoint(run, kRobots);
    checkpoint = point.at.record.index;
    Json r;
    r["restart"] = restarts;
    r["process"] = dead.name;
    r["pid"] = dead.pid;
    r["signal"] = launch::SignalName(dead.term_signal);
    r["detected_unix_ms"] = detected;
    r["restarted_unix_ms"] = launch::UnixMillis();  // the others stopped; the new team starts now
    r["resumed_from_checkpoint"] = checkpoint;
    r["steps_at_checkpoint"] = point.at.record.steps_used;
    r["rollouts_redone"] = point.reports_after;
    r["steps_redone"] = point.steps_after;
    {
      std::ofstream log(run / "restarts.jsonl", std::ios::app);
      log << r.dump() << "\n";
    }
    spdlog::warn(
        "launch: {} (pid {}) died by {}; restart {} of at most {} for it: the run continues "
        "from checkpoint {} ({} steps; {} steps of {} rollouts redone)",
        dead.name, dead.pid, launch::SignalName(dead.term_signal), restarts_of[dead.name],
        max_restarts, checkpoint, point.at.record.steps_used, point.steps_after,
        point.reports_after);
  }
  const launch::Supervisor& sup = *attempt;
  if (!captures.empty()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));  // the last packets
    for (const auto& capture : captures) {
      const wire::CaptureStats s = capture->Stop();
      spdlog::info(
          "launch: captured {} frames on {} (kernel: {} received, {} dropped, {} "
          "dropped by the interface)",
          s.frames, s.interface, s.ps_recv, s.ps_drop, s.ps_ifdrop);
    }
  }

  // a run is finished only with summary.json from the coordinator; a host without it is done
  // when its processes are
  std::string message = launch::Explain(outcome, sup, policy);
  if (host != nullptr &&
      std::find(host->roles.begin(), host->roles.end(), "coordinator") == host->roles.end()) {
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    WriteProcessesJson(run, sup, domain, opts.security, launch::OutcomeName(outcome.kind), message,
                       secs, restarts);
    LogProcessTable(sup);
    if (!outcome.ok()) {
      spdlog::error("launch: host {} failed: {}", host->name, message);
      return outcome.kind == launch::Outcome::Kind::kInterrupted ? 128 + outcome.signal : 1;
    }
    spdlog::info("launch: host {} done in {:.1f} s; the results are on the coordinator's host '{}'",
                 host->name, secs, plan->HostOf("coordinator").name);
    return 0;
  }
  const fs::path summary_file = run / "summary.json";
  const bool summary_ok = outcome.ok() && fs::exists(summary_file);
  if (outcome.ok() && !summary_ok) {
    message = "every process exited with status 0, but " + summary_file.string() + " is missing";
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  WriteProcessesJson(run, sup, domain, opts.security, launch::OutcomeName(outcome.kind), message,
                     wall_s, restarts);
  LogProcessTable(sup);
  if (!summary_ok) {
    spdlog::error("launch: failed: {}", message);
    spdlog::error("launch: logs in {}", (run / "logs").string());
    return outcome.kind == launch::Outcome::Kind::kInterrupted ? 128 + outcome.signal : 1;
  }
  int wire_status = 0;
  if (!captures.empty()) {
    WireOptions wire_opts;
    wire_opts.run_dirs = {run.string()};
    wire_opts.pcaps = capture_files;
    std::ostringstream team;
    try {
      wire_status = RunWire(wire_opts, team);
    } catch (const std::exception& e) {
      spdlog::error("launch: the run finished but the wire analysis failed: {}", e.what());
      return 1;
    }
    std::string line = team.str();
    if (!line.empty() && line.back() == '\n') line.pop_back();
    spdlog::info("launch: team channel on the wire: {}", line);
    if (wire_status != 0) {
      spdlog::error(
          "launch: the run finished but its capture is invalid ({}/wire.json "
          "invalid_reasons); exit status {}",
          run.string(), wire_status);
    }
  }
  std::ifstream summary(summary_file);
  out << Json::parse(summary).dump() << "\n";
  spdlog::info(
      "launch: finished in {:.1f} s; results in {} (summary.json, episodes.jsonl, "
      "metadata.json, processes.json, logs/)",
      wall_s, run.string());
  return wire_status;
}

}  // namespace dcada::cli
